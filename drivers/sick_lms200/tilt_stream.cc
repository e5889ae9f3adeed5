#include "drivers/sick_lms200/tilt_stream.h"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "drivers/common/frame_source.h"
#include "drivers/sick_lms200/serial_port.h"

namespace pilesafe::drivers {

TiltStream::TiltStream(const std::string& port, int baud) : port_(port), fd_(OpenSerialPort(port, baud)) {}

TiltStream::~TiltStream() { ::close(fd_); }

void TiltStream::Poll(std::chrono::milliseconds timeout) {
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return;
  char buffer[512];
  const ssize_t n = ::read(fd_, buffer, sizeof buffer);
  if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR))
    throw DeviceError(fmt::format("{}: the line closed", port_));
  for (ssize_t i = 0; i < n; ++i) {
    const char c = buffer[i];
    if (c == '\r') continue;
    if (c != '\n') {
      if (line_.size() < 64) line_ += c;  // longer is noise: it will not parse
      continue;
    }
    double degrees = 0.0;
    const auto [end, error] = std::from_chars(line_.data(), line_.data() + line_.size(), degrees);
    if (error == std::errc() && end == line_.data() + line_.size() && !line_.empty() && std::isfinite(degrees) &&
        std::abs(degrees) <= 360.0) {
      angle_ = degrees * std::numbers::pi / 180.0;
      updated_ = std::chrono::steady_clock::now();
    } else {
      ++bad_lines_;
    }
    line_.clear();
  }
}

TiltEmulator::TiltEmulator(double min_deg, double max_deg, std::chrono::milliseconds sweep,
                           std::chrono::milliseconds period)
    : min_deg_(min_deg), max_deg_(max_deg), sweep_(sweep), period_(period) {
  master_ = OpenPseudoTerminal(&port_);
  thread_ = std::jthread([this](std::stop_token stop) { Run(stop); });
}

TiltEmulator::~TiltEmulator() {
  thread_.request_stop();
  if (thread_.joinable()) thread_.join();
  ::close(master_);
}

void TiltEmulator::Run(std::stop_token stop) {
  const auto start = std::chrono::steady_clock::now();
  while (!stop.stop_requested()) {
    std::this_thread::sleep_for(period_);
    if (silent_) continue;
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double phase = std::fmod(t / std::chrono::duration<double>(sweep_).count(), 2.0);  // 0..2: down, then up
    const double angle = min_deg_ + (max_deg_ - min_deg_) * (phase < 1.0 ? phase : 2.0 - phase);
    const std::string line = garbage_.exchange(false) ? std::string("ERR 7\r\n") : fmt::format("{:.3f}\r\n", angle);
    // A reader that is gone or slow loses lines, as on a serial line.
    [[maybe_unused]] const ssize_t n = ::write(master_, line.data(), line.size());
  }
}

}  // namespace pilesafe::drivers
