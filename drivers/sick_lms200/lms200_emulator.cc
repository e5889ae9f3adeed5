#include "drivers/sick_lms200/lms200_emulator.h"

#include <poll.h>
#include <unistd.h>

#include <cerrno>

#include "drivers/sick_lms200/lms2xx_protocol.h"
#include "drivers/sick_lms200/serial_port.h"

namespace pilesafe::drivers {

using namespace lms2xx;

Lms200Emulator::Lms200Emulator(std::chrono::milliseconds period) : period_(period) {
  master_ = OpenPseudoTerminal(&port_);
  thread_ = std::jthread([this](std::stop_token stop) { Run(stop); });
}

Lms200Emulator::~Lms200Emulator() {
  thread_.request_stop();
  if (thread_.joinable()) thread_.join();
  ::close(master_);
}

std::vector<std::uint16_t> Lms200Emulator::Ranges(std::uint64_t k, std::size_t count) {
  std::vector<std::uint16_t> mm(count);
  for (std::size_t i = 0; i < count; ++i) mm[i] = static_cast<std::uint16_t>(1000 + 10 * i + k % 100);
  return mm;
}

void Lms200Emulator::Write(const std::vector<std::uint8_t>& bytes) {
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = ::write(master_, bytes.data() + sent, bytes.size() - sent);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      continue;
    }
    // Nobody reads (the driver closed the line: EIO) or keeps up: drop the rest, as a serial line would.
    if (n < 0 && errno != EAGAIN && errno != EINTR) return;
    pollfd p{master_, POLLOUT, 0};
    if (::poll(&p, 1, 50) <= 0 || (p.revents & (POLLHUP | POLLERR))) return;
  }
}

void Lms200Emulator::Run(std::stop_token stop) {
  Parser parser;
  auto next_scan = std::chrono::steady_clock::now();
  while (!stop.stop_requested()) {
    pollfd p{master_, POLLIN, 0};
    if (::poll(&p, 1, 5) > 0 && (p.revents & POLLIN)) {
      std::uint8_t buffer[512];
      const ssize_t n = ::read(master_, buffer, sizeof buffer);
      if (n > 0) parser.Feed(std::span(buffer, static_cast<std::size_t>(n)));
    }
    while (auto t = parser.Next()) {
      if (silent_ || t->address != kHostAddress) continue;
      Telegram answer{kSensorAddress, static_cast<std::uint8_t>(t->command | 0x80), {}};
      int new_baud = 0;
      if (t->command == kChangeMode && t->data.size() == 1) {
        const std::uint8_t mode = t->data[0];
        bool ok = true;
        if (mode == kMode9600)
          new_baud = 9600;
        else if (mode == kMode19200)
          new_baud = 19200;
        else if (mode == kMode38400)
          new_baud = 38400;
        else if (mode == kMode500k)
          new_baud = 500000;
        else if (mode == kModeContinuous)
          continuous_ = true;
        else if (mode == kModeStopOutput)
          continuous_ = false;
        else
          ok = false;
        answer.data = {static_cast<std::uint8_t>(ok ? 0x00 : 0x01), 0x10};
      } else if (t->command == kSwitchVariant && t->data.size() == 4) {
        const int a = t->data[0] | (t->data[1] << 8), r = t->data[2] | (t->data[3] << 8);
        const bool ok = IsVariant(a, r);
        if (ok) angle_deg_ = a, resolution_cdeg_ = r;
        answer.data = {
            static_cast<std::uint8_t>(ok ? 0x01 : 0x00), t->data[0], t->data[1], t->data[2], t->data[3], 0x10};
      } else {
        Write({kNak});
        continue;
      }
      Write({kAck});
      Write(Encode(answer));
      if (new_baud != 0) baud_ = new_baud;
    }
    const auto now = std::chrono::steady_clock::now();
    if (continuous_ && !silent_ && now >= next_scan) {
      next_scan = now + period_;
      const std::size_t count = static_cast<std::size_t>(angle_deg_ * 100 / resolution_cdeg_ + 1);
      auto bytes = Encode({kSensorAddress, kMeasuredValues, EncodeMeasuredValues(Ranges(scans_, count), 0x10)});
      if (corrupt_next_.exchange(false)) bytes[bytes.size() - 1] ^= 0xff;
      if (truncate_next_.exchange(false)) bytes.resize(bytes.size() / 2);
      Write(bytes);
      ++scans_;
    }
  }
}

}  // namespace pilesafe::drivers
