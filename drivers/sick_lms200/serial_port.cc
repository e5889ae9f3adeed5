#include "drivers/sick_lms200/serial_port.h"

#include <fcntl.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

#include "drivers/common/frame_source.h"

namespace pilesafe::drivers {

namespace {

speed_t Speed(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 500000: return B500000;
    default:
      throw std::invalid_argument(
          fmt::format("baud rate {} is not one of 9600, 19200, 38400, 57600, "
                      "115200, 230400, 500000",
                      baud));
  }
}

}  // namespace

void SetSerialBaud(int fd, const std::string& port, int baud) {
  const speed_t speed = Speed(baud);
  termios tty{};
  if (tcgetattr(fd, &tty) != 0) throw DeviceError(fmt::format("{}: not a serial line: {}", port, std::strerror(errno)));
  cfmakeraw(&tty);
  tty.c_cflag |= CLOCAL | CREAD;
  tty.c_cflag &= ~(CSTOPB | PARENB | CRTSCTS);
  cfsetispeed(&tty, speed);
  cfsetospeed(&tty, speed);
  if (tcsetattr(fd, TCSANOW, &tty) != 0) {
    throw DeviceError(fmt::format("{}: cannot set {} baud: {}", port, baud, std::strerror(errno)));
  }
}

int OpenSerialPort(const std::string& port, int baud) {
  Speed(baud);
  const int fd = ::open(port.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) throw DeviceError(fmt::format("{}: cannot open: {}", port, std::strerror(errno)));
  try {
    SetSerialBaud(fd, port, baud);
  } catch (...) {
    ::close(fd);
    throw;
  }
  return fd;
}

int OpenPseudoTerminal(std::string* slave_path) {
  const int master = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0) {
    if (master >= 0) ::close(master);
    throw std::runtime_error(fmt::format("no pseudo-terminal: {}", std::strerror(errno)));
  }
  *slave_path = ptsname(master);
  termios tty{};
  tcgetattr(master, &tty);
  cfmakeraw(&tty);
  tcsetattr(master, TCSANOW, &tty);
  return master;
}

}  // namespace pilesafe::drivers
