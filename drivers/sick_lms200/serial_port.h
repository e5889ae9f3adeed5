#pragma once

#include <string>

namespace pilesafe::drivers {

/// Opens a serial line raw (8 data bits, no parity, 1 stop bit, no flow control), non-blocking.
/// @throws DeviceError naming the port when it cannot be opened or is not a serial line;
/// std::invalid_argument for a baud rate termios does not have.
int OpenSerialPort(const std::string& port, int baud);

/// Sets the line's baud rate (9600 … 500000). @throws as OpenSerialPort.
void SetSerialBaud(int fd, const std::string& port, int baud);

/// The master side of a new pseudo-terminal, raw and non-blocking; `slave_path` is where a
/// driver opens it as it would a serial port. For device emulators.
/// @throws std::runtime_error when the system has none left.
int OpenPseudoTerminal(std::string* slave_path);

}  // namespace pilesafe::drivers
