#include "core/io/mcap_writer.h"

#include "core/common/demand.h"

namespace pilesafe {
namespace {

constexpr std::string_view kMagic("\x89MCAP0\r\n", 8);

enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kDataEnd = 0x0F,
};

// Little-endian fields, as the specification's "Serialization" section lays them out.
template <class T>
void Put(std::string* out, T value) {
  for (size_t i = 0; i < sizeof(T); ++i) out->push_back(static_cast<char>((value >> (8 * i)) & 0xFF));
}

void PutString(std::string* out, std::string_view s) {
  Put<std::uint32_t>(out, static_cast<std::uint32_t>(s.size()));
  out->append(s);
}

std::string Framed(std::uint8_t opcode, const std::string& content) {
  std::string out(1, static_cast<char>(opcode));
  Put<std::uint64_t>(&out, content.size());
  return out + content;
}

}  // namespace

McapWriter::McapWriter(std::ostream& out, std::string_view profile, std::string_view library) : out_(out) {
  out_.write(kMagic.data(), static_cast<std::streamsize>(kMagic.size()));
  std::string header;
  PutString(&header, profile);
  PutString(&header, library);
  Record(kHeader, header);
}

void McapWriter::Record(std::uint8_t opcode, const std::string& content) {
  const std::string framed = Framed(opcode, content);
  out_.write(framed.data(), static_cast<std::streamsize>(framed.size()));
}

std::uint16_t McapWriter::AddSchema(std::string_view name, std::string_view encoding, std::string_view data) {
  PILESAFE_DEMAND(!finished_ && schemas_ < 0xFFFF, "a schema added before Finish, at most 65535");
  const std::uint16_t id = ++schemas_;
  std::string content;
  Put<std::uint16_t>(&content, id);
  PutString(&content, name);
  PutString(&content, encoding);
  PutString(&content, data);
  Record(kSchema, content);
  return id;
}

std::uint16_t McapWriter::AddChannel(std::uint16_t schema, std::string_view topic, std::string_view message_encoding,
                                     const std::map<std::string, std::string>& metadata) {
  PILESAFE_DEMAND(!finished_ && channels_ < 0xFFFF, "a channel added before Finish, at most 65535");
  PILESAFE_DEMAND(schema <= schemas_, "a schema this writer added, or 0");
  const std::uint16_t id = channels_++;
  std::string content, map;
  Put<std::uint16_t>(&content, id);
  Put<std::uint16_t>(&content, schema);
  PutString(&content, topic);
  PutString(&content, message_encoding);
  for (const auto& [key, value] : metadata) {
    PutString(&map, key);
    PutString(&map, value);
  }
  PutString(&content, map);  // a Map: its byte length, then the entries
  Record(kChannel, content);
  return id;
}

void McapWriter::AddMessage(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time_ns,
                            std::uint64_t publish_time_ns, std::span<const std::uint8_t> data) {
  PILESAFE_DEMAND(!finished_ && channel < channels_, "a channel this writer added, before Finish");
  std::string content;
  Put<std::uint16_t>(&content, channel);
  Put<std::uint32_t>(&content, sequence);
  Put<std::uint64_t>(&content, log_time_ns);
  Put<std::uint64_t>(&content, publish_time_ns);
  content.append(reinterpret_cast<const char*>(data.data()), data.size());
  Record(kMessage, content);
  ++messages_;
}

void McapWriter::Finish() {
  PILESAFE_DEMAND(!finished_, "Finish once");
  finished_ = true;
  std::string data_end;
  Put<std::uint32_t>(&data_end, 0);  // no CRC
  Record(kDataEnd, data_end);

  std::string footer;  // no summary section: summary_start and summary_offset_start 0
  Put<std::uint64_t>(&footer, 0);
  Put<std::uint64_t>(&footer, 0);
  Put<std::uint32_t>(&footer, 0);  // no CRC
  Record(kFooter, footer);
  out_.write(kMagic.data(), static_cast<std::streamsize>(kMagic.size()));
  out_.flush();
}

}  // namespace pilesafe
