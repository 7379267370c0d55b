#pragma once
/// DIR/<slug>.mcap (`--mcap`): one run as an MCAP recording that Foxglove and other MCAP tools
/// open, written instant by instant beside the CSVs and flushed with them: the recorded channels
/// of output/run_topics.h and their messages (JSON, with JSON schemas), logged at the instant's
/// time t_k in ns of the run's own clock, so a recording of `otaform run` equals that of
/// `otaform sim` byte for byte.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "output/mcap_writer.h"
#include "output/run_topics.h"

namespace otaform::output {

class RunMcap {
 public:
  /// Creates `path` with the schemas and channels of `topics` that are recorded. Throws
  /// WriteError.
  RunMcap(const std::filesystem::path& path, const RunTopics& topics);
  /// The messages of recorded channels among `messages` (not flushed: flush()).
  void record(const std::vector<TopicMessage>& messages);
  void flush() { writer_.flush(); }
  void close() { writer_.close(); }
  /// The recording's size and what it would be with no chunk compressed (McapWriter).
  std::uint64_t size() const { return writer_.size(); }
  std::uint64_t uncompressed_size() const { return writer_.uncompressed_size(); }

 private:
  McapWriter writer_;
  /// Per channel of RunTopics: its MCAP channel id, none when it is not recorded.
  std::vector<std::optional<std::uint16_t>> channel_ids_;
};

}  // namespace otaform::output
