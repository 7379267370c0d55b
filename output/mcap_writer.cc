#include "output/mcap_writer.h"

#include <zlib.h>

#include <string_view>

namespace otaform::output {
namespace {

/// 0x89 "MCAP" '0' "\r\n": the major version 0 magic, at both ends of the file.
constexpr std::string_view kMagic("\x89MCAP0\r\n", 8);

constexpr std::uint8_t kHeader = 0x01;
constexpr std::uint8_t kFooter = 0x02;
constexpr std::uint8_t kSchema = 0x03;
constexpr std::uint8_t kChannel = 0x04;
constexpr std::uint8_t kMessage = 0x05;
constexpr std::uint8_t kDataEnd = 0x0F;

/// Little-endian fields, as the spec has them.
template <class T>
void put(std::string& out, T value) {
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    out.push_back(static_cast<char>((static_cast<std::uint64_t>(value) >> (8 * i)) & 0xFF));
  }
}

/// A String or Bytes field: uint32 length, then the bytes.
void put_string(std::string& out, std::string_view text) {
  put(out, static_cast<std::uint32_t>(text.size()));
  out.append(text);
}

std::uint32_t crc_update(std::uint32_t crc, std::string_view bytes) {
  return static_cast<std::uint32_t>(
      crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

}  // namespace

McapWriter::McapWriter(const std::filesystem::path& path, const std::string& library)
    : file_(path), crc_(static_cast<std::uint32_t>(crc32(0L, Z_NULL, 0))) {
  file_.write(kMagic);
  crc_ = crc_update(crc_, kMagic);
  std::string header;
  put_string(header, "");  // profile: none of the well-known ones (messages are JSON)
  put_string(header, library);
  record(kHeader, header);
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding,
                                     const std::string& data) {
  const std::uint16_t id = next_schema_++;
  std::string content;
  put(content, id);
  put_string(content, name);
  put_string(content, encoding);
  put_string(content, data);
  record(kSchema, content);
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema, const std::string& topic,
                                      const std::string& message_encoding) {
  const std::uint16_t id = next_channel_++;
  std::string content;
  put(content, id);
  put(content, schema);
  put_string(content, topic);
  put_string(content, message_encoding);
  put(content, std::uint32_t{0});  // metadata: an empty map
  record(kChannel, content);
  sequence_.push_back(0);
  return id;
}

void McapWriter::write_message(std::uint16_t channel, std::uint64_t time_ns,
                               const std::string& data) {
  std::string content;
  content.reserve(22 + data.size());
  put(content, channel);
  put(content, sequence_.at(channel)++);
  put(content, time_ns);  // log_time
  put(content, time_ns);  // publish_time
  content.append(data);
  record(kMessage, content);
}

void McapWriter::flush() { file_.flush(); }

void McapWriter::close() {
  if (closed_) return;
  closed_ = true;
  std::string data_end;
  put(data_end, crc_);  // covers the magic, the Header and every record before Data End
  record(kDataEnd, data_end, false);
  std::string footer;
  put(footer, std::uint64_t{0});  // summary_start: no summary section
  put(footer, std::uint64_t{0});  // summary_offset_start
  put(footer, std::uint32_t{0});  // summary_crc
  record(kFooter, footer, false);
  file_.write(kMagic);
  file_.close();
}

void McapWriter::record(std::uint8_t opcode, const std::string& content, bool in_data_section) {
  std::string head;
  put(head, opcode);
  put(head, static_cast<std::uint64_t>(content.size()));
  file_.write(head);
  file_.write(content);
  if (in_data_section) crc_ = crc_update(crc_update(crc_, head), content);
}

}  // namespace otaform::output
