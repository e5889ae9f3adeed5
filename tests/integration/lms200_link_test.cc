// The LMS-200 serial link against an emulator on a pseudo-terminal that speaks the LMS2xx
// telegram protocol: baud switch, variant, continuous output, corrupted and truncated
// telegrams, and a sensor that stops answering.
#include "drivers/sick_lms200/lms200_link.h"

#include <cmath>

#include <gtest/gtest.h>

#include "drivers/sick_lms200/lms200_emulator.h"

namespace pilesafe::drivers {
namespace {

using namespace std::chrono_literals;

void ExpectScan(const lms2xx::Scan& scan, std::size_t count) {
  ASSERT_EQ(scan.ranges_m.size(), count);
  // Emulator scan k: 1000 + 10·i + k mm; find k from the first value.
  const int k = static_cast<int>(std::lround(scan.ranges_m[0] * 1000)) - 1000;
  const auto expected = Lms200Emulator::Ranges(static_cast<std::uint64_t>(k), count);
  for (std::size_t i = 0; i < count; ++i) ASSERT_NEAR(scan.ranges_m[i], expected[i] / 1000.0, 1e-6) << i;
}

TEST(Lms200LinkTest, SwitchesBaudAndVariantAndStreamsScans) {
  Lms200Emulator sensor;
  Lms200Link link({sensor.port(), 38400, 180, 50});
  EXPECT_EQ(sensor.baud(), 38400);
  for (int i = 0; i < 3; ++i) {
    const auto scan = link.NextScan(1s);
    ASSERT_TRUE(scan);
    ExpectScan(*scan, 361);  // 180° at 0.5°
  }
  EXPECT_EQ(link.crc_errors(), 0u);
}

TEST(Lms200LinkTest, OtherVariantsGiveTheirNumberOfValues) {
  Lms200Emulator sensor;
  Lms200Link link({sensor.port(), 500000, 100, 25});
  EXPECT_EQ(sensor.baud(), 500000);
  const auto scan = link.NextScan(1s);
  ASSERT_TRUE(scan);
  ExpectScan(*scan, 401);
  EXPECT_THROW(Lms200Link({sensor.port(), 38400, 180, 25}), std::invalid_argument) << "0.25° only over 100°";
  EXPECT_THROW(Lms200Link({sensor.port(), 115200, 180, 50}), std::invalid_argument);
}

TEST(Lms200LinkTest, CorruptedAndTruncatedTelegramsAreDroppedAndTheStreamGoesOn) {
  Lms200Emulator sensor;
  Lms200Link link({sensor.port(), 38400, 180, 100});
  ASSERT_TRUE(link.NextScan(1s));
  sensor.CorruptNextCrc();
  const auto after_crc = link.NextScan(1s);
  ASSERT_TRUE(after_crc);
  ExpectScan(*after_crc, 181);
  EXPECT_EQ(link.crc_errors(), 1u);
  sensor.TruncateNext();
  for (int i = 0; i < 3; ++i) {
    const auto scan = link.NextScan(1s);
    ASSERT_TRUE(scan) << "no scan after a truncated telegram";
    ExpectScan(*scan, 181);
  }
  // The truncated telegram's first bytes merge with the next one's: dropped by its CRC.
  EXPECT_GE(link.crc_errors(), 2u);
}

TEST(Lms200LinkTest, ASilentSensorIsReportedNotWaitedForForever) {
  Lms200Emulator sensor;
  sensor.SetSilent(true);
  try {
    Lms200Link link({sensor.port(), 38400, 180, 50, 200ms});
    FAIL() << "a silent sensor must not be accepted";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("no answer from the sensor within 200 ms while switching the baud rate"),
              std::string::npos)
        << e.what();
  }
  sensor.SetSilent(false);
  Lms200Link link({sensor.port(), 38400, 180, 50, 500ms});
  ASSERT_TRUE(link.NextScan(1s));
  sensor.SetSilent(true);
  (void)link.NextScan(100ms);  // what was already on its way
  EXPECT_FALSE(link.NextScan(300ms)) << "a sensor that stops sending gives no scan, and no hang";
}

TEST(Lms200LinkTest, AMissingPortIsAClearError) {
  try {
    Lms200Link link({"/dev/ttyNOPE9", 38400, 180, 50});
    FAIL();
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/ttyNOPE9: cannot open"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pilesafe::drivers
