#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

/// The SICK LMS2xx serial telegram protocol (LMS200/211/221/291 telegram listing):
///   STX (0x02) · ADR · LEN (2 bytes, little-endian: command + data [+ status]) · CMD · DATA ·
///   [STATUS, in answers] · CRC (2 bytes, little-endian, over everything from STX on).
/// Host telegrams go to ADR 0x00; the sensor answers from ADR 0x80 with CMD | 0x80, after an
/// ACK byte (0x06) or a NAK (0x15).
namespace pilesafe::drivers::lms2xx {

inline constexpr std::uint8_t kStx = 0x02;
inline constexpr std::uint8_t kAck = 0x06;
inline constexpr std::uint8_t kNak = 0x15;
inline constexpr std::uint8_t kHostAddress = 0x00;
inline constexpr std::uint8_t kSensorAddress = 0x80;
inline constexpr std::size_t kMaxLength = 812;  ///< the longest telegram body the LMS2xx sends

// Commands (host → sensor) and the answers' codes (sensor → host).
inline constexpr std::uint8_t kChangeMode = 0x20;           ///< data: one mode byte
inline constexpr std::uint8_t kChangeModeAnswer = 0xA0;     ///< data: 0x00 accepted, else refused
inline constexpr std::uint8_t kSwitchVariant = 0x3B;        ///< data: angle (u16, °), resolution (u16, 1/100 °)
inline constexpr std::uint8_t kSwitchVariantAnswer = 0xBB;  ///< data: 0x01 accepted, angle, resolution
inline constexpr std::uint8_t kMeasuredValues = 0xB0;       ///< continuous output: count word, values

// Operating modes (data of kChangeMode).
inline constexpr std::uint8_t kModeContinuous = 0x24;  ///< continuous output of all measured values
inline constexpr std::uint8_t kModeStopOutput = 0x25;
inline constexpr std::uint8_t kMode38400 = 0x40;
inline constexpr std::uint8_t kMode19200 = 0x41;
inline constexpr std::uint8_t kMode9600 = 0x42;
inline constexpr std::uint8_t kMode500k = 0x48;

/// The mode byte that switches to `baud` (9600, 19200, 38400, 500000), or std::nullopt.
std::optional<std::uint8_t> BaudMode(int baud);

/// Whether the LMS-200 has the angular variant: 180° at 0.5° or 1°, 100° at 0.25°, 0.5° or 1°
/// (`resolution_cdeg` in hundredths of a degree).
bool IsVariant(int angle_deg, int resolution_cdeg);

/// CRC-16 of the telegram listing (generator 0x8005, each step XORing the current and
/// previous byte as one little-endian word).
std::uint16_t Crc(std::span<const std::uint8_t> bytes);

struct Telegram {
  std::uint8_t address = 0;
  std::uint8_t command = 0;
  std::vector<std::uint8_t> data;  ///< after the command byte, status included for answers
  bool operator==(const Telegram&) const = default;
};

/// STX, ADR, LEN, CMD, DATA, CRC.
std::vector<std::uint8_t> Encode(const Telegram& telegram);

/// Splits a byte stream into telegrams: skips bytes before an STX (ACK, NAK, noise), waits
/// for the rest of a truncated telegram, and drops one whose CRC is wrong or whose length is
/// impossible, looking for the next STX after its first byte.
class Parser {
 public:
  void Feed(std::span<const std::uint8_t> bytes);
  /// The next complete, valid telegram, if any.
  std::optional<Telegram> Next();
  std::uint64_t crc_errors() const { return crc_errors_; }
  std::uint64_t length_errors() const { return length_errors_; }

 private:
  std::vector<std::uint8_t> buffer_;
  std::uint64_t crc_errors_ = 0;
  std::uint64_t length_errors_ = 0;
};

/// One scan of continuous output: ranges in metres, from the right end of the angular range
/// to the left (as the LMS2xx sends them); flagged (dazzled) values are NaN.
struct Scan {
  std::vector<float> ranges_m;
  std::uint8_t status = 0;
};

/// Decodes the data of a kMeasuredValues telegram (count word: bits 0–9 values, bits 14–15
/// unit 00 cm / 01 mm; each value: bits 0–12 distance, bits 13–15 flags; then the status).
/// @throws std::invalid_argument when the data and the count disagree.
Scan DecodeMeasuredValues(std::span<const std::uint8_t> data);

/// The data of a kMeasuredValues telegram for ranges in millimetres (the emulator's side).
std::vector<std::uint8_t> EncodeMeasuredValues(std::span<const std::uint16_t> ranges_mm, std::uint8_t status);

}  // namespace pilesafe::drivers::lms2xx
