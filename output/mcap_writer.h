#pragma once
/// A minimal MCAP writer (https://mcap.dev/spec, major version 0): the leading magic and Header,
/// then Schema, Channel and Message records appended one by one and flushed by the caller, and on
/// close() the Data End record (with the CRC-32 of the data section), a Footer without summary
/// and the trailing magic. No chunks, no indexes: a streaming reader (e.g. @mcap/core's
/// McapStreamReader) reads the file front to back, and a file cut short by a crash is readable up
/// to its last complete record (what flush() has put on disk), it only lacks the end.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "output/file_io.h"

namespace otaform::output {

class McapWriter {
 public:
  /// Bytes of a Message record beside its data: opcode 1, length 8, channel 2, sequence 4,
  /// log and publish time 8 each.
  static constexpr std::size_t kMessageOverhead = 31;
  /// Creates `path` and writes the magic and the Header (profile "", library `library`). Throws
  /// WriteError naming the file when it cannot be created or written.
  McapWriter(const std::filesystem::path& path, const std::string& library);

  /// A Schema record (id 1, 2, ...): `encoding` e.g. "jsonschema", `data` the schema text.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding,
                           const std::string& data);
  /// A Channel record (id 0, 1, ...) on `topic` with messages in `message_encoding` ("json").
  std::uint16_t add_channel(std::uint16_t schema, const std::string& topic,
                            const std::string& message_encoding);
  /// A Message record on `channel` logged (and published) at `time_ns`; its sequence number is
  /// the channel's count of messages so far.
  void write_message(std::uint16_t channel, std::uint64_t time_ns, const std::string& data);
  /// What has been written so far onto the disk (checked).
  void flush();
  /// Data End, Footer, magic; flushed and closed (checked). Idempotent.
  void close();

  const std::filesystem::path& path() const { return file_.path(); }

 private:
  /// Writes one record: opcode, content length, content; adds it to the data section's CRC.
  void record(std::uint8_t opcode, const std::string& content, bool in_data_section = true);

  OutputFile file_;
  std::uint32_t crc_;              ///< running zlib crc32 of the data section so far
  std::uint16_t next_schema_ = 1;  ///< schema id 0 means "no schema"
  std::uint16_t next_channel_ = 0;
  std::vector<std::uint32_t> sequence_;  ///< per channel: messages written
  bool closed_ = false;
};

}  // namespace otaform::output
