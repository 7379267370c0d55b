#include "output/mcap_writer.h"

#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <string_view>
#include <tuple>

namespace otaform::output {
namespace {

/// 0x89 "MCAP" '0' "\r\n": the major version 0 magic, at both ends of the file.
constexpr std::string_view kMagic("\x89MCAP0\r\n", 8);

constexpr std::uint8_t kHeader = 0x01;
constexpr std::uint8_t kFooter = 0x02;
constexpr std::uint8_t kSchema = 0x03;
constexpr std::uint8_t kChannel = 0x04;
constexpr std::uint8_t kMessage = 0x05;
constexpr std::uint8_t kChunk = 0x06;
constexpr std::uint8_t kMessageIndex = 0x07;
constexpr std::uint8_t kChunkIndex = 0x08;
constexpr std::uint8_t kStatistics = 0x0B;
constexpr std::uint8_t kSummaryOffset = 0x0E;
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

/// opcode, uint64 content length, content.
std::string framed(std::uint8_t opcode, const std::string& content) {
  std::string out;
  put(out, opcode);
  put(out, static_cast<std::uint64_t>(content.size()));
  out.append(content);
  return out;
}

std::uint32_t crc_update(std::uint32_t crc, std::string_view bytes) {
  return static_cast<std::uint32_t>(
      crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

}  // namespace

McapWriter::McapWriter(const std::filesystem::path& path, const std::string& library)
    : file_(path), crc_(static_cast<std::uint32_t>(crc32(0L, Z_NULL, 0))) {
  file_.write(kMagic);
  offset_ = kMagic.size();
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
  summary_schemas_ += framed(kSchema, content);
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
  summary_channels_ += framed(kChannel, content);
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
  if (chunk_.empty()) chunk_start_ = chunk_end_ = time_ns;
  chunk_start_ = std::min(chunk_start_, time_ns);
  chunk_end_ = std::max(chunk_end_, time_ns);
  chunk_index_[channel].emplace_back(time_ns, chunk_.size());
  chunk_ += framed(kMessage, content);
  if (messages_ == 0) first_time_ = last_time_ = time_ns;
  first_time_ = std::min(first_time_, time_ns);
  last_time_ = std::max(last_time_, time_ns);
  ++messages_;
}

void McapWriter::ZstdContextFree::operator()(ZSTD_CCtx_s* context) const { ZSTD_freeCCtx(context); }

std::string McapWriter::compressed(const std::string& records) {
  if (records.size() < kCompressFrom) return {};
  if (!zstd_) zstd_.reset(ZSTD_createCCtx());
  if (!zstd_) return {};  // no memory for a context: stored plain
  std::string out(ZSTD_compressBound(records.size()), '\0');
  const std::size_t size = ZSTD_compressCCtx(zstd_.get(), out.data(), out.size(), records.data(),
                                             records.size(), kZstdLevel);
  if (ZSTD_isError(size) != 0U || size + 2 * 4 >= records.size()) return {};  // no help
  out.resize(size);
  return out;
}

void McapWriter::close_chunk() {
  if (chunk_.empty()) return;
  ChunkIndex index;
  index.start_time = chunk_start_;
  index.end_time = chunk_end_;
  index.offset = offset_;
  index.records_size = chunk_.size();
  const std::string zstd = compressed(chunk_);
  const std::string& stored = zstd.empty() ? chunk_ : zstd;
  index.compression = zstd.empty() ? "" : "zstd";
  index.stored_size = stored.size();
  std::string content;
  put(content, chunk_start_);
  put(content, chunk_end_);
  put(content, static_cast<std::uint64_t>(chunk_.size()));  // uncompressed_size
  put(content, crc_update(static_cast<std::uint32_t>(crc32(0L, Z_NULL, 0)), chunk_));
  put_string(content, index.compression);
  put(content, static_cast<std::uint64_t>(stored.size()));  // records: uint64 length prefix
  content.append(stored);
  record(kChunk, content);
  // Stored plain, the chunk and its index would hold the records whole and no compression name.
  if (!zstd.empty()) saved_ += chunk_.size() - zstd.size() - 2 * index.compression.size();
  index.length = offset_ - index.offset;
  const std::uint64_t indexes_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    index.message_index_offsets[channel] = offset_;
    std::string m;
    put(m, channel);
    put(m, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [time, at] : entries) {
      put(m, time);
      put(m, at);
    }
    record(kMessageIndex, m);
  }
  index.message_index_length = offset_ - indexes_start;
  chunks_.push_back(std::move(index));
  chunk_.clear();
  chunk_index_.clear();
}

void McapWriter::flush() {
  close_chunk();
  file_.flush();
}

void McapWriter::close() {
  if (closed_) return;
  closed_ = true;
  close_chunk();
  std::string data_end;
  put(data_end, crc_);  // covers the magic, the Header and every record before Data End
  record(kDataEnd, data_end, false);

  // Summary: each group's records, then one Summary Offset per group.
  const std::uint64_t summary_start = offset_;
  std::string summary;
  std::vector<std::tuple<std::uint8_t, std::uint64_t, std::uint64_t>> groups;
  const auto group = [&](std::uint8_t opcode, const std::string& records) {
    if (records.empty()) return;
    groups.emplace_back(opcode, summary_start + summary.size(), records.size());
    summary += records;
  };
  group(kSchema, summary_schemas_);
  group(kChannel, summary_channels_);
  std::string statistics;
  put(statistics, messages_);
  put(statistics, static_cast<std::uint16_t>(next_schema_ - 1));
  put(statistics, static_cast<std::uint32_t>(next_channel_));
  put(statistics, std::uint32_t{0});  // attachments
  put(statistics, std::uint32_t{0});  // metadata
  put(statistics, static_cast<std::uint32_t>(chunks_.size()));
  put(statistics, first_time_);
  put(statistics, last_time_);
  put(statistics, static_cast<std::uint32_t>(sequence_.size() * 10));
  for (std::uint16_t c = 0; c < sequence_.size(); ++c) {
    put(statistics, c);
    put(statistics, static_cast<std::uint64_t>(sequence_[c]));
  }
  group(kStatistics, framed(kStatistics, statistics));
  std::string chunk_indexes;
  for (const ChunkIndex& c : chunks_) {
    std::string content;
    put(content, c.start_time);
    put(content, c.end_time);
    put(content, c.offset);
    put(content, c.length);
    put(content, static_cast<std::uint32_t>(c.message_index_offsets.size() * 10));
    for (const auto& [channel, at] : c.message_index_offsets) {
      put(content, channel);
      put(content, at);
    }
    put(content, c.message_index_length);
    put_string(content, c.compression);
    put(content, c.stored_size);   // compressed_size
    put(content, c.records_size);  // uncompressed_size
    chunk_indexes += framed(kChunkIndex, content);
  }
  group(kChunkIndex, chunk_indexes);
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& [opcode, start, length] : groups) {
    std::string content;
    put(content, opcode);
    put(content, start);
    put(content, length);
    summary += framed(kSummaryOffset, content);
  }
  // Footer: the summary CRC covers the summary, the offsets and the footer up to itself.
  std::string footer;
  put(footer, kFooter);
  put(footer, std::uint64_t{8 + 8 + 4});
  put(footer, summary_start);
  put(footer, summary_offset_start);
  const std::uint32_t summary_crc =
      crc_update(crc_update(static_cast<std::uint32_t>(crc32(0L, Z_NULL, 0)), summary), footer);
  put(footer, summary_crc);
  write_raw(summary);
  write_raw(footer);
  write_raw(std::string(kMagic));
  file_.close();
}

void McapWriter::write_raw(const std::string& bytes) {
  file_.write(bytes);
  offset_ += bytes.size();
}

void McapWriter::record(std::uint8_t opcode, const std::string& content, bool in_data_section) {
  const std::string bytes = framed(opcode, content);
  write_raw(bytes);
  if (in_data_section) crc_ = crc_update(crc_, bytes);
}

}  // namespace otaform::output
