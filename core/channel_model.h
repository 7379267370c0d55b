#pragma once
/// Where each round's channel comes from (docs/channels.md): a topology, a coefficient model and
/// impairments, switched by the scenario's timeline.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "core/gilbert_elliott.h"
#include "core/scenario.h"
#include "core/wmac.h"

namespace otaform::core {

class ChannelModel {
 public:
  virtual ~ChannelModel() = default;
  /// Round k's realisation (coefficients per slot, noise, transmitted) for agents at the given
  /// positions (geometric topologies and path loss use them; n entries). Deterministic in
  /// (seed, k, positions): every draw is keyed by (round, i, j). Models with memory over rounds
  /// (Gilbert-Elliott) cache their state and are cheapest called with increasing rounds, as the
  /// simulator and the channel process do. May throw only for modelling errors (e.g. a trace
  /// too short), which configuration checks are meant to rule out before a run.
  virtual void realise(int round, const std::vector<Vec2>& positions,
                       ChannelRealisation& out) const = 0;
};

/// One setting of the channel (spec's topology, coefficients, impairments; its timeline is
/// ignored), from round first_round on. Per round: graph (or the trace's round), coefficients on
/// its links, Gilbert-Elliott outages, equal in all slots; then dropout, slot drift and receiver
/// noise.
class SettingChannel final : public ChannelModel {
 public:
  SettingChannel(const ChannelSpec& spec, int n, std::uint64_t seed, int first_round = 0);
  void realise(int round, const std::vector<Vec2>& positions,
               ChannelRealisation& out) const override;

 private:
  SparseMatrix coefficients(int round, const std::vector<Vec2>& positions) const;

  ChannelSpec spec_;
  int n_;
  std::uint64_t seed_;
  std::vector<Vec2> origin_;  ///< n zero positions for models that ignore positions
  mutable std::optional<GilbertElliott> outages_;  ///< a cache: states are functions of round
};

/// The run's channel: spec with its timeline (core/timeline_channel.h).
std::unique_ptr<ChannelModel> make_channel_model(const ChannelSpec& spec, int n,
                                                 std::uint64_t seed);

/// How many of spec's timeline events take effect in round k (the rounds.csv column
/// channel_events: where a scheduled or injected change of the channel happened). An event that
/// only records slot outcomes (late, held) is not one.
int channel_events_at(const ChannelSpec& spec, int round);

}  // namespace otaform::core
