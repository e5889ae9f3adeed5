#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace pilesafe::drivers {

/// An LMS-200 on a pseudo-terminal that speaks the LMS2xx telegram protocol: it answers
/// baud-rate changes, variant switches and mode changes (ACK, then the answer telegram) and,
/// in continuous mode, sends a measured-values telegram every `period`. Faults can be
/// injected: a wrong CRC or a truncated telegram on the next scan, or silence.
/// For tests and for trying the driver without the sensor.
class Lms200Emulator {
 public:
  explicit Lms200Emulator(std::chrono::milliseconds period = std::chrono::milliseconds(20));
  ~Lms200Emulator();
  Lms200Emulator(const Lms200Emulator&) = delete;
  Lms200Emulator& operator=(const Lms200Emulator&) = delete;

  /// The pseudo-terminal's device path for the driver to open.
  const std::string& port() const { return port_; }

  /// The ranges (mm) of scan `k` for `count` values: 1000 + 10·i + k, so tests can check them.
  static std::vector<std::uint16_t> Ranges(std::uint64_t k, std::size_t count);

  void CorruptNextCrc() { corrupt_next_ = true; }
  void TruncateNext() { truncate_next_ = true; }
  void SetSilent(bool silent) { silent_ = silent; }

  int baud() const { return baud_; }
  std::uint64_t scans_sent() const { return scans_; }

 private:
  void Run(std::stop_token stop);
  void Write(const std::vector<std::uint8_t>& bytes);

  int master_ = -1;
  std::string port_;
  std::chrono::milliseconds period_;
  std::atomic<bool> corrupt_next_{false}, truncate_next_{false}, silent_{false};
  std::atomic<int> baud_{9600};
  std::atomic<std::uint64_t> scans_{0};
  int angle_deg_ = 180, resolution_cdeg_ = 50;
  bool continuous_ = false;
  std::jthread thread_;
};

}  // namespace pilesafe::drivers
