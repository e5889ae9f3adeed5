#pragma once

#include <cstdint>
#include <map>
#include <ostream>
#include <span>
#include <string>
#include <string_view>

namespace pilesafe {

/// Writes an MCAP file (format version 0, https://mcap.dev/spec) to a stream: the magic, a
/// Header, then Schema, Channel and Message records in the order they are added (an
/// unchunked data section), and at Finish() a DataEnd, the Footer and the closing magic. No
/// summary section, no index and no CRCs (0: not computed): readers read the file from start
/// to end, as they read one whose recorder stopped before its summary.
///
/// Not thread-safe. The stream must stay open until Finish(); a stream error is the
/// caller's to check (the writer never throws for it).
class McapWriter {
 public:
  McapWriter(std::ostream& out, std::string_view profile, std::string_view library);

  /// A schema record; its id (1, 2, ...).
  std::uint16_t AddSchema(std::string_view name, std::string_view encoding, std::string_view data);
  /// A channel record of `schema` (an id AddSchema gave, or 0 for none); its id (0, 1, ...).
  std::uint16_t AddChannel(std::uint16_t schema, std::string_view topic, std::string_view message_encoding,
                           const std::map<std::string, std::string>& metadata);
  /// A message record on `channel`; times in nanoseconds since the Unix epoch.
  void AddMessage(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time_ns,
                  std::uint64_t publish_time_ns, std::span<const std::uint8_t> data);
  /// Ends the file. Nothing may be added after it.
  void Finish();

  std::uint64_t messages() const { return messages_; }

 private:
  void Record(std::uint8_t opcode, const std::string& content);

  std::ostream& out_;
  std::uint16_t schemas_ = 0, channels_ = 0;
  std::uint64_t messages_ = 0;
  bool finished_ = false;
};

}  // namespace pilesafe
