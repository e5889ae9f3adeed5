#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "drivers/common/frame_source.h"
#include "drivers/sick_lms200/lms2xx_protocol.h"

namespace pilesafe::drivers {

struct Lms200Options {
  std::string port;          ///< serial device, e.g. /dev/ttyUSB0
  int baud = 38400;          ///< 9600, 19200, 38400 or 500000 (the sensor starts at 9600)
  int angle_deg = 180;       ///< 100 or 180
  int resolution_cdeg = 50;  ///< 25, 50 or 100 hundredths of a degree (25 only with 100°)
  std::chrono::milliseconds answer_timeout{1000};
};

/// An LMS-200 on a serial line: opens it at 9600 baud, switches to `baud`, sets the angular
/// variant, starts continuous output of all measured values, and hands out scans.
class Lms200Link {
 public:
  /// @throws DeviceError when the port cannot be opened or the sensor does not answer or
  /// refuses (naming the port and the step); std::invalid_argument for impossible options.
  explicit Lms200Link(const Lms200Options& options);
  ~Lms200Link();  ///< stops the output and closes the port
  Lms200Link(const Lms200Link&) = delete;
  Lms200Link& operator=(const Lms200Link&) = delete;

  /// The next scan, or std::nullopt when none came within `timeout`.
  std::optional<lms2xx::Scan> NextScan(std::chrono::milliseconds timeout);
  std::uint64_t crc_errors() const { return parser_.crc_errors(); }

 private:
  void SetBaud(int baud);
  void Send(const lms2xx::Telegram& telegram);
  std::optional<lms2xx::Telegram> Receive(std::uint8_t command, std::chrono::milliseconds timeout);
  lms2xx::Telegram Request(const lms2xx::Telegram& request, std::uint8_t answer, const char* what);

  Lms200Options options_;
  int fd_ = -1;
  lms2xx::Parser parser_;
};

}  // namespace pilesafe::drivers
