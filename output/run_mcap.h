#pragma once
/// DIR/<slug>.mcap (`--mcap`): one run as an MCAP recording that Foxglove and other MCAP tools
/// open, written instant by instant beside the CSVs and flushed with them. JSON messages with
/// JSON schemas, logged at the instant's time t_k (in ns; the run's own clock, so a recording of
/// `otaform run` equals that of `otaform sim` byte for byte):
///   /agent_<i>/pose       foxglove.PoseInFrame   p_i,k with heading th_i,k (frame "world")
///   /agent_<i>/reference  foxglove.PoseInFrame   r_i,k+ (held over (t_k, t_k+1])
///   /agent_<i>/shifted    foxglove.PoseInFrame   p_i,k - d_i, the value the channel mixes
///   /formation            foxglove.PosesInFrame  every agent's pose
///   /round                otaform.Round          the row of rounds.csv (no wall-clock latency)
///   /channel/weights      otaform.Weights        the realised H_k (rounds only)
/// Values are the CSVs' doubles, written shortest-round-trip: a reader gets them exactly.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/metrics.h"
#include "core/scenario.h"
#include "output/mcap_writer.h"
#include "output/run_record.h"

namespace otaform::output {

/// What the /round message carries besides the instant's own fields.
struct RoundFigures {
  double mse = 0.0;
  double disagreement = 0.0;
  core::TransmissionCount round;  ///< this round's transmissions
  core::TransmissionCount total;  ///< so far
};

class RunMcap {
 public:
  /// Creates `path` with the schemas and the channels of `run`'s agents. Throws WriteError.
  RunMcap(const std::filesystem::path& path, const core::RunSpec& run);
  /// The instant's messages (not flushed: flush()).
  void record(const InstantRecord& instant, const std::vector<core::Vec2>& shifted,
              const RoundFigures& figures);
  void flush() { writer_.flush(); }
  void close() { writer_.close(); }

 private:
  struct AgentChannels {
    std::uint16_t pose, reference, shifted;
  };
  McapWriter writer_;
  std::vector<AgentChannels> agents_;
  std::uint16_t formation_ = 0;
  std::uint16_t round_ = 0;
  std::uint16_t weights_ = 0;
};

}  // namespace otaform::output
