#pragma once
/// The topics of one run, as the MCAP recording (output/run_mcap.h) and the live view
/// (output/live_server.h) carry them: one encoder for both, so that a viewer sees the same
/// channels and the same messages either way. JSON messages with JSON schemas, logged at the
/// instant's time t_k in ns of the run's own clock:
///   /agent_<i>/pose       foxglove.PoseInFrame   p_i,k with heading th_i,k (frame "world")
///   /agent_<i>/reference  foxglove.PoseInFrame   r_i,k+ (held over (t_k, t_k+1])
///   /agent_<i>/shifted    foxglove.PoseInFrame   p_i,k - d_i, the value the channel mixes
///   /formation            foxglove.PosesInFrame  every agent's pose
///   /round                otaform.Round          the row of rounds.csv (no wall-clock latency)
///   /channel/weights      otaform.Weights        the realised H_k (rounds only)
///   /events               otaform.Event          live only: each injection (otaform inject) and
///                                                departure or return of an agent, as it takes
///                                                effect
/// Values are the CSVs' doubles, written shortest-round-trip: a reader gets them exactly.
/// /events is not recorded: a recording of `otaform run` equals the simulator's replay of
/// DIR/scenario.json byte for byte, and the simulator sees timeline events, not injections.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/metrics.h"
#include "core/scenario.h"
#include "output/run_record.h"

namespace otaform::output {

/// What the /round message carries besides the instant's own fields.
struct RoundFigures {
  double mse = 0.0;
  double disagreement = 0.0;
  core::TransmissionCount round;  ///< this round's transmissions
  core::TransmissionCount total;  ///< so far
};

/// A JSON Schema ("jsonschema" encoding) of the messages of one or more channels.
struct TopicSchema {
  std::string name;  ///< e.g. "foxglove.PoseInFrame"
  std::string data;  ///< the JSON Schema text
};

struct TopicChannel {
  std::string topic;
  std::size_t schema = 0;  ///< index into RunTopics::schemas()
  bool recorded = true;    ///< in the MCAP recording too (false: the live view only)
};

/// One message: JSON text on channel `channel` (an index into RunTopics::channels()).
struct TopicMessage {
  std::size_t channel = 0;
  std::uint64_t log_time_ns = 0;
  std::string data;
};

/// Agents up to which a run's topics are recorded (--mcap) and served (--live): an instant carries
/// H_k whole (n^2 numbers on /channel/weights) and three topics an agent.
inline constexpr int kMaxTopicAgents = 2048;

/// The messages' encoding and their schemas' encoding.
inline constexpr const char* kMessageEncoding = "json";
inline constexpr const char* kSchemaEncoding = "jsonschema";

/// t in seconds -> ns on the run's clock (rounded to the nearest ns).
std::uint64_t log_time_ns(double t);

class RunTopics {
 public:
  /// The channels of `n_agents` agents.
  explicit RunTopics(std::size_t n_agents);

  const std::vector<TopicSchema>& schemas() const { return schemas_; }
  const std::vector<TopicChannel>& channels() const { return channels_; }

  /// Instant k's messages, in channel order (agent 0's pose, reference, shifted, agent 1's, ...,
  /// /formation, /round, /channel/weights unless it is the final instant, then one /events
  /// message per injection). `shifted[i]` = p_i,k - d_i, one per agent of `instant`.
  std::vector<TopicMessage> encode(const InstantRecord& instant,
                                   const std::vector<core::Vec2>& shifted,
                                   const RoundFigures& figures) const;

 private:
  struct AgentChannels {
    std::size_t pose, reference, shifted;
  };
  std::vector<TopicSchema> schemas_;
  std::vector<TopicChannel> channels_;
  std::vector<AgentChannels> agents_;
  std::size_t formation_ = 0;
  std::size_t round_ = 0;
  std::size_t weights_ = 0;
  std::size_t events_ = 0;
};

}  // namespace otaform::output
