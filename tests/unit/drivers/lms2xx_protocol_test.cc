#include "drivers/sick_lms200/lms2xx_protocol.h"

#include <cmath>

#include <gtest/gtest.h>

namespace pilesafe::drivers::lms2xx {
namespace {

using Bytes = std::vector<std::uint8_t>;

// Telegrams as SICK's LMS2xx telegram listing prints them, CRC included.
TEST(Lms2xxProtocolTest, CrcMatchesTheTelegramListing) {
  const std::vector<Bytes> listed = {
      {0x02, 0x00, 0x02, 0x00, 0x20, 0x42, 0x52, 0x08},  // switch to 9600 baud
      {0x02, 0x00, 0x02, 0x00, 0x20, 0x40, 0x50, 0x08},  // switch to 38400 baud
      {0x02, 0x00, 0x02, 0x00, 0x20, 0x48, 0x58, 0x08},  // switch to 500 kBd
      {0x02, 0x00, 0x02, 0x00, 0x20, 0x24, 0x34, 0x08},  // continuous output of all values
      {0x02, 0x00, 0x02, 0x00, 0x20, 0x25, 0x35, 0x08},  // stop continuous output
      {0x02, 0x00, 0x01, 0x00, 0x31, 0x15, 0x12},        // request status
  };
  for (const Bytes& telegram : listed) {
    const std::uint16_t crc = telegram[telegram.size() - 2] | (telegram[telegram.size() - 1] << 8);
    EXPECT_EQ(Crc(std::span(telegram.data(), telegram.size() - 2)), crc);
    const Bytes data(telegram.begin() + 5, telegram.end() - 2);
    EXPECT_EQ(Encode({telegram[1], telegram[4], data}), telegram) << "re-encoded byte for byte";
  }
  EXPECT_EQ(BaudMode(38400), std::optional<std::uint8_t>(0x40));
  EXPECT_EQ(BaudMode(500000), std::optional<std::uint8_t>(0x48));
  EXPECT_FALSE(BaudMode(115200));
}

TEST(Lms2xxProtocolTest, TheParserSkipsNoiseWaitsForTruncatedTelegramsAndDropsBadOnes) {
  const Telegram a{kSensorAddress, kChangeModeAnswer, {0x00, 0x10}};
  const Telegram b{kSensorAddress, kMeasuredValues, EncodeMeasuredValues(std::vector<std::uint16_t>{1234, 50}, 0x10)};
  Bytes corrupt = Encode(b);
  corrupt[6] ^= 0x01;
  Bytes stream = {kAck, 0x55, kNak};  // an ACK, noise, a NAK
  for (const Bytes& part : {Encode(a), corrupt, Bytes{0x02, 0x80, 0xff, 0x7f}, Encode(b)}) {
    stream.insert(stream.end(), part.begin(), part.end());
  }
  Parser parser;
  // Fed a byte at a time: every telegram is truncated until its last byte.
  std::vector<Telegram> got;
  for (std::uint8_t byte : stream) {
    parser.Feed(std::span(&byte, 1));
    while (auto t = parser.Next()) got.push_back(*t);
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], a);
  EXPECT_EQ(got[1], b);
  EXPECT_EQ(parser.crc_errors(), 1u);
  EXPECT_GE(parser.length_errors(), 1u) << "a length of 32767 is impossible";
}

TEST(Lms2xxProtocolTest, MeasuredValuesDecodeInTheirUnitWithFlagsAsNoReturn) {
  const std::vector<std::uint16_t> mm = {1000, 8191, 25};
  const Scan scan = DecodeMeasuredValues(EncodeMeasuredValues(mm, 0x10));
  ASSERT_EQ(scan.ranges_m.size(), 3u);
  EXPECT_FLOAT_EQ(scan.ranges_m[0], 1.0f);
  EXPECT_FLOAT_EQ(scan.ranges_m[1], 8.191f);
  EXPECT_FLOAT_EQ(scan.ranges_m[2], 0.025f);
  EXPECT_EQ(scan.status, 0x10);
  // Centimetres (unit bits 00), and a dazzled value (flag bit 13).
  const Scan cm = DecodeMeasuredValues(Bytes{0x02, 0x00, 0x2c, 0x01, 0x10, 0x20, 0x00});
  EXPECT_FLOAT_EQ(cm.ranges_m[0], 3.0f);
  EXPECT_TRUE(std::isnan(cm.ranges_m[1]));
  EXPECT_THROW(DecodeMeasuredValues(Bytes{0x05, 0x40, 0x01, 0x02, 0x00}), std::invalid_argument);
}

}  // namespace
}  // namespace pilesafe::drivers::lms2xx
