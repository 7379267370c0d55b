#pragma once
/// An MCAP writer (https://mcap.dev/spec, major version 0) whose files a reader can seek in: the
/// leading magic and Header, the Schema and Channel records, then the messages in Chunks, one per
/// flush() (a run's instant), each followed by its Message Index records; on close() the Data
/// End record (with the CRC-32 of the data section), a Summary section (the Schemas and Channels
/// again, Statistics, a Chunk Index per chunk), a Summary Offset section, the Footer and the
/// trailing magic. An indexed reader (e.g. @mcap/core's McapIndexedReader) reads the summary and
/// seeks to a time through the chunk indexes; a streaming one reads front to back, and a file cut
/// short by a crash is readable up to its last whole chunk (what flush() put on disk), it only
/// lacks the end. A chunk of kCompressFrom bytes or more is compressed with zstd (level
/// kZstdLevel, Debian's libzstd: the compressor every MCAP reader has) where that makes it
/// smaller; deterministic, so that a deployment's recording still equals the simulator's.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "output/file_io.h"

struct ZSTD_CCtx_s;  // <zstd.h>'s ZSTD_CCtx

namespace otaform::output {

class McapWriter {
 public:
  /// Bytes a message costs beside its data: its Message record (opcode 1, length 8, channel 2,
  /// sequence 4, log and publish time 8 each) and its Message Index entry (time and offset, 16).
  static constexpr std::size_t kMessageOverhead = 31 + 16;
  /// Bytes a chunk costs for each channel with messages in it: the channel's Message Index record
  /// (opcode 1, length 8, channel 2, entries' length 4) and its entry in the Chunk Index's offsets
  /// (channel 2, offset 8).
  static constexpr std::size_t kChannelInChunkOverhead = 15 + 10;
  /// Bytes a chunk costs besides: its Chunk record (opcode, length, start and end time, sizes,
  /// CRC, empty compression, records' length: 49) and its Chunk Index record (opcode, length,
  /// times, offset, length, offsets' length, index length, empty compression, sizes: 73).
  static constexpr std::size_t kChunkOverhead = 49 + 73;
  /// Chunks at least this large are compressed (when zstd makes them smaller).
  static constexpr std::size_t kCompressFrom = 512;
  static constexpr int kZstdLevel = 3;

  /// Creates `path` and writes the magic and the Header (profile "", library `library`). Throws
  /// WriteError naming the file when it cannot be created or written.
  McapWriter(const std::filesystem::path& path, const std::string& library);

  /// A Schema record (id 1, 2, ...): `encoding` e.g. "jsonschema", `data` the schema text.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding,
                           const std::string& data);
  /// A Channel record (id 0, 1, ...) on `topic` with messages in `message_encoding` ("json").
  std::uint16_t add_channel(std::uint16_t schema, const std::string& topic,
                            const std::string& message_encoding);
  /// A Message record on `channel` logged (and published) at `time_ns`, into the open chunk; its
  /// sequence number is the channel's count of messages so far.
  void write_message(std::uint16_t channel, std::uint64_t time_ns, const std::string& data);
  /// Closes the open chunk (if it has messages) with its message indexes, and puts what has been
  /// written so far onto the disk (checked).
  void flush();
  /// The last chunk, Data End, the summary, Footer, magic; flushed and closed (checked).
  /// Idempotent.
  void close();

  const std::filesystem::path& path() const { return file_.path(); }
  /// Bytes written so far (the file's size once closed).
  std::uint64_t size() const { return offset_; }
  /// What size() would be had no chunk been compressed: what output/output_estimate.h predicts,
  /// an upper bound of the recording.
  std::uint64_t uncompressed_size() const { return offset_ + saved_; }

 private:
  /// Writes one record: opcode, content length, content; adds it to the data section's CRC.
  void record(std::uint8_t opcode, const std::string& content, bool in_data_section = true);
  void write_raw(const std::string& bytes);
  void close_chunk();
  /// `records` compressed with zstd, or empty when they are under kCompressFrom bytes or zstd
  /// does not make the chunk smaller.
  std::string compressed(const std::string& records);

  struct ChunkIndex {
    std::uint64_t start_time = 0;
    std::uint64_t end_time = 0;
    std::uint64_t offset = 0;  ///< of the Chunk record in the file
    std::uint64_t length = 0;  ///< of the Chunk record
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length = 0;
    std::uint64_t records_size = 0;  ///< uncompressed
    std::uint64_t stored_size = 0;   ///< as stored (compressed or not)
    std::string compression;         ///< "zstd" or "" (none)
  };

  /// One zstd compression context for every chunk (ZSTD_compress would make one per chunk).
  struct ZstdContextFree {
    void operator()(ZSTD_CCtx_s* context) const;
  };
  std::unique_ptr<ZSTD_CCtx_s, ZstdContextFree> zstd_;
  OutputFile file_;
  std::uint64_t offset_ = 0;       ///< bytes written so far
  std::uint32_t crc_;              ///< running zlib crc32 of the data section so far
  std::uint16_t next_schema_ = 1;  ///< schema id 0 means "no schema"
  std::uint16_t next_channel_ = 0;
  std::vector<std::uint32_t> sequence_;  ///< per channel: messages written
  std::string summary_schemas_;          ///< the Schema records, again for the summary
  std::string summary_channels_;         ///< the Channel records, again
  // The open chunk: its records, times and per channel (time, offset) of its messages.
  std::string chunk_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::vector<ChunkIndex> chunks_;
  std::uint64_t saved_ = 0;  ///< bytes compression saved, over the chunks so far
  std::uint64_t messages_ = 0;
  std::uint64_t first_time_ = 0, last_time_ = 0;
  bool closed_ = false;
};

}  // namespace otaform::output
