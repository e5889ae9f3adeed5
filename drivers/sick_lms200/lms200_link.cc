#include "drivers/sick_lms200/lms200_link.h"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <fmt/format.h>

#include "drivers/sick_lms200/serial_port.h"

namespace pilesafe::drivers {

using namespace lms2xx;

Lms200Link::Lms200Link(const Lms200Options& options) : options_(options) {
  if (!BaudMode(options.baud)) {
    throw std::invalid_argument(fmt::format("baud rate {} is not 9600, 19200, 38400 or 500000", options.baud));
  }
  if (!IsVariant(options.angle_deg, options.resolution_cdeg)) {
    throw std::invalid_argument(fmt::format("variant {}° at {:.2f}° is not one the LMS-200 has", options.angle_deg,
                                            options.resolution_cdeg / 100.0));
  }
  fd_ = OpenSerialPort(options.port, 9600);
  try {
    Request({kHostAddress, kChangeMode, {*BaudMode(options.baud)}}, kChangeModeAnswer, "switching the baud rate");
    SetBaud(options.baud);
    const auto a = static_cast<std::uint16_t>(options.angle_deg),
               r = static_cast<std::uint16_t>(options.resolution_cdeg);
    const Telegram variant = Request({kHostAddress,
                                      kSwitchVariant,
                                      {static_cast<std::uint8_t>(a & 0xff), static_cast<std::uint8_t>(a >> 8),
                                       static_cast<std::uint8_t>(r & 0xff), static_cast<std::uint8_t>(r >> 8)}},
                                     kSwitchVariantAnswer, "switching the angular variant");
    if (variant.data.empty() || variant.data[0] != 0x01) {
      throw DeviceError(fmt::format("{}: the sensor refused the variant {}° at {:.2f}°", options.port, a, r / 100.0));
    }
    Request({kHostAddress, kChangeMode, {kModeContinuous}}, kChangeModeAnswer, "starting continuous output");
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

Lms200Link::~Lms200Link() {
  if (fd_ < 0) return;
  Send({kHostAddress, kChangeMode, {kModeStopOutput}});
  ::close(fd_);
}

void Lms200Link::SetBaud(int baud) { SetSerialBaud(fd_, options_.port, baud); }

void Lms200Link::Send(const Telegram& telegram) {
  const auto bytes = Encode(telegram);
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + sent, bytes.size() - sent);
    if (n < 0 && errno != EAGAIN && errno != EINTR) {
      throw DeviceError(fmt::format("{}: write failed: {}", options_.port, std::strerror(errno)));
    }
    if (n > 0) sent += static_cast<std::size_t>(n);
    if (n <= 0) {
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, 10);
    }
  }
}

std::optional<Telegram> Lms200Link::Receive(std::uint8_t command, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (true) {
    while (auto t = parser_.Next()) {
      if (t->address == kSensorAddress && t->command == command) return t;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
    if (left.count() <= 0) return std::nullopt;
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
    std::uint8_t buffer[1024];
    const ssize_t n = ::read(fd_, buffer, sizeof buffer);
    if (n > 0) parser_.Feed(std::span(buffer, static_cast<std::size_t>(n)));
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {
      throw DeviceError(fmt::format("{}: the line closed", options_.port));
    }
  }
}

Telegram Lms200Link::Request(const Telegram& request, std::uint8_t answer, const char* what) {
  Send(request);
  auto t = Receive(answer, options_.answer_timeout);
  if (!t) {
    throw DeviceError(fmt::format("{}: no answer from the sensor within {} ms while {}", options_.port,
                                  options_.answer_timeout.count(), what));
  }
  if (answer == kChangeModeAnswer && (t->data.empty() || t->data[0] != 0x00)) {
    throw DeviceError(fmt::format("{}: the sensor refused {} (answer 0x{:02X})", options_.port, what,
                                  t->data.empty() ? 0 : t->data[0]));
  }
  return *t;
}

std::optional<Scan> Lms200Link::NextScan(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
    if (left.count() <= 0) return std::nullopt;
    auto t = Receive(kMeasuredValues, left);
    if (!t) return std::nullopt;
    try {
      return DecodeMeasuredValues(t->data);
    } catch (const std::invalid_argument&) {
      continue;  // a telegram whose count and length disagree: wait for the next scan
    }
  }
}

}  // namespace pilesafe::drivers
