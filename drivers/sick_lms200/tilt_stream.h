#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <thread>

namespace pilesafe::drivers {

/// The tilt actuator's angle stream on a serial line: one ASCII line per reading, the angle in
/// degrees as a decimal number ("-12.25\r\n"; '\r' optional; positive tilts the scanner nose
/// down), as servo controllers and encoder boards commonly print it. Lines that are not a
/// number are counted and skipped.
class TiltStream {
 public:
  /// @throws DeviceError when the port cannot be opened.
  TiltStream(const std::string& port, int baud);
  ~TiltStream();
  TiltStream(const TiltStream&) = delete;
  TiltStream& operator=(const TiltStream&) = delete;

  /// Reads what has arrived, waiting at most `timeout` for something.
  /// @throws DeviceError when the line closes.
  void Poll(std::chrono::milliseconds timeout);
  /// The latest angle in radians, if any came.
  std::optional<double> angle() const { return angle_; }
  /// When the latest angle came.
  std::chrono::steady_clock::time_point updated() const { return updated_; }
  std::uint64_t bad_lines() const { return bad_lines_; }
  const std::string& port() const { return port_; }

 private:
  std::string port_;
  int fd_ = -1;
  std::string line_;
  std::optional<double> angle_;
  std::chrono::steady_clock::time_point updated_;
  std::uint64_t bad_lines_ = 0;
};

/// A tilt actuator on a pseudo-terminal: prints its angle every `period`, sweeping from
/// `min_deg` to `max_deg` and back in `sweep` (a triangle wave). For tests and for trying
/// the driver without the hardware.
class TiltEmulator {
 public:
  TiltEmulator(double min_deg, double max_deg, std::chrono::milliseconds sweep,
               std::chrono::milliseconds period = std::chrono::milliseconds(5));
  ~TiltEmulator();
  TiltEmulator(const TiltEmulator&) = delete;
  TiltEmulator& operator=(const TiltEmulator&) = delete;

  const std::string& port() const { return port_; }
  void SetSilent(bool silent) { silent_ = silent; }
  /// Prints one line that is not a number next.
  void SendGarbage() { garbage_ = true; }

 private:
  void Run(std::stop_token stop);

  double min_deg_, max_deg_;
  std::chrono::milliseconds sweep_, period_;
  int master_ = -1;
  std::string port_;
  std::atomic<bool> silent_{false}, garbage_{false};
  std::jthread thread_;
};

}  // namespace pilesafe::drivers
