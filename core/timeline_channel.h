#pragma once
/// The channel of a run with its timeline: from each event's round on, the event's topology,
/// coefficient model or impairments replace the current ones (a new SettingChannel from that
/// round: the same seed, so a model switched in at round k draws exactly what it would have drawn
/// in round k had it run from the start; Gilbert-Elliott chains restart from their stationary
/// distribution). Agents that left are out of the channel until they join: they transmit nothing
/// (transmitted = 0) and receive nothing (their rows, noise included, are 0, so their aggregate is
/// invalid and they hold their reference).

#include <memory>
#include <vector>

#include "core/channel_model.h"

namespace otaform::core {

class TimelineChannel final : public ChannelModel {
 public:
  TimelineChannel(const ChannelSpec& spec, int n, std::uint64_t seed);
  void realise(int round, const std::vector<Vec2>& positions,
               ChannelRealisation& out) const override;

  /// Agents in the channel in round k (1 = in).
  std::vector<char> present(int round) const;

 private:
  struct Segment {
    int first_round;
    std::unique_ptr<SettingChannel> model;
  };
  const SettingChannel& segment(int round) const;

  int n_;
  std::vector<Segment> segments_;       ///< ascending first_round, the first at 0
  std::vector<ChannelEvent> timeline_;  ///< sorted by round
};

}  // namespace otaform::core
