#include "drivers/sick_lms200/lms2xx_protocol.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace pilesafe::drivers::lms2xx {

std::optional<std::uint8_t> BaudMode(int baud) {
  switch (baud) {
    case 9600: return kMode9600;
    case 19200: return kMode19200;
    case 38400: return kMode38400;
    case 500000: return kMode500k;
    default: return std::nullopt;
  }
}

bool IsVariant(int angle_deg, int resolution_cdeg) {
  return (angle_deg == 180 && (resolution_cdeg == 50 || resolution_cdeg == 100)) ||
         (angle_deg == 100 && (resolution_cdeg == 25 || resolution_cdeg == 50 || resolution_cdeg == 100));
}

std::uint16_t Crc(std::span<const std::uint8_t> bytes) {
  constexpr std::uint16_t kGenerator = 0x8005;
  std::uint16_t crc = 0;
  std::uint8_t current = 0, previous = 0;
  for (std::uint8_t byte : bytes) {
    previous = current;
    current = byte;
    crc = (crc & 0x8000) ? static_cast<std::uint16_t>(((crc & 0x7fff) << 1) ^ kGenerator)
                         : static_cast<std::uint16_t>(crc << 1);
    crc ^= static_cast<std::uint16_t>(current | (previous << 8));
  }
  return crc;
}

std::vector<std::uint8_t> Encode(const Telegram& telegram) {
  const std::size_t length = 1 + telegram.data.size();
  std::vector<std::uint8_t> out;
  out.reserve(length + 6);
  for (std::uint8_t b : {kStx, telegram.address, static_cast<std::uint8_t>(length & 0xff),
                         static_cast<std::uint8_t>(length >> 8), telegram.command}) {
    out.push_back(b);
  }
  for (std::uint8_t b : telegram.data) out.push_back(b);
  const std::uint16_t crc = Crc(out);
  out.push_back(static_cast<std::uint8_t>(crc & 0xff));
  out.push_back(static_cast<std::uint8_t>(crc >> 8));
  return out;
}

void Parser::Feed(std::span<const std::uint8_t> bytes) { buffer_.insert(buffer_.end(), bytes.begin(), bytes.end()); }

std::optional<Telegram> Parser::Next() {
  while (true) {
    const auto stx = std::find(buffer_.begin(), buffer_.end(), kStx);
    buffer_.erase(buffer_.begin(), stx);
    if (buffer_.size() < 4) return std::nullopt;
    const std::size_t length = buffer_[2] | (buffer_[3] << 8);
    if (length == 0 || length > kMaxLength) {
      ++length_errors_;
      buffer_.erase(buffer_.begin());
      continue;
    }
    const std::size_t total = 4 + length + 2;
    if (buffer_.size() < total) return std::nullopt;  // truncated so far: wait for the rest
    const std::uint16_t expected = buffer_[total - 2] | (buffer_[total - 1] << 8);
    if (Crc(std::span(buffer_.data(), total - 2)) != expected) {
      ++crc_errors_;
      buffer_.erase(buffer_.begin());
      continue;
    }
    Telegram t{buffer_[1], buffer_[4], std::vector<std::uint8_t>(buffer_.begin() + 5, buffer_.begin() + total - 2)};
    buffer_.erase(buffer_.begin(), buffer_.begin() + total);
    return t;
  }
}

Scan DecodeMeasuredValues(std::span<const std::uint8_t> data) {
  if (data.size() < 3) throw std::invalid_argument(fmt::format("measured values: {} bytes", data.size()));
  const std::uint16_t word = data[0] | (data[1] << 8);
  const std::size_t count = word & 0x3ff;
  const double unit = ((word >> 14) & 0x3) == 1 ? 0.001 : 0.01;
  if (data.size() != 2 + 2 * count + 1) {
    throw std::invalid_argument(
        fmt::format("measured values: {} values announced, {} bytes of data", count, data.size()));
  }
  Scan scan;
  scan.ranges_m.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint16_t value = data[2 + 2 * i] | (data[3 + 2 * i] << 8);
    scan.ranges_m.push_back((value & 0xe000) != 0 ? std::numeric_limits<float>::quiet_NaN()
                                                  : static_cast<float>((value & 0x1fff) * unit));
  }
  scan.status = data.back();
  return scan;
}

std::vector<std::uint8_t> EncodeMeasuredValues(std::span<const std::uint16_t> ranges_mm, std::uint8_t status) {
  const std::uint16_t word = static_cast<std::uint16_t>(ranges_mm.size() | (1u << 14));  // millimetres
  std::vector<std::uint8_t> out = {static_cast<std::uint8_t>(word & 0xff), static_cast<std::uint8_t>(word >> 8)};
  for (std::uint16_t mm : ranges_mm) {
    const std::uint16_t v = std::min<std::uint16_t>(mm, 0x1fff);
    out.push_back(static_cast<std::uint8_t>(v & 0xff));
    out.push_back(static_cast<std::uint8_t>(v >> 8));
  }
  out.push_back(status);
  return out;
}

}  // namespace pilesafe::drivers::lms2xx
