#pragma once
/// Where each round's channel comes from: topology plus fading coefficients, or a replayed trace.

#include <cstdint>
#include <memory>
#include <vector>

#include "core/scenario.h"
#include "core/wmac.h"

namespace otaform::core {

class ChannelModel {
 public:
  virtual ~ChannelModel() = default;
  /// Round k's realisation for agents at the given positions (geometric models use them).
  /// Deterministic in (seed, k, positions). May throw only for modelling errors (e.g. a trace
  /// too short), which configuration checks are meant to rule out before a run.
  virtual void realise(int round, const std::vector<Vec2>& positions,
                       ChannelRealisation& out) const = 0;
};

/// Topology per round from the spec, coefficients xi_ij ~ U(xi_min, 1] i.i.d. per link and round
/// (streams keyed by (round, i, j)), equal in all slots.
class RandomGraphChannel final : public ChannelModel {
 public:
  RandomGraphChannel(const ChannelSpec& spec, int n, std::uint64_t seed);
  void realise(int round, const std::vector<Vec2>& positions,
               ChannelRealisation& out) const override;

 private:
  ChannelSpec spec_;
  int n_;
  std::uint64_t seed_;
};

/// Replays recorded coefficients: round k uses trace.rounds[k] in every slot.
class TraceChannel final : public ChannelModel {
 public:
  explicit TraceChannel(std::shared_ptr<const CoefficientTrace> trace);
  void realise(int round, const std::vector<Vec2>& positions,
               ChannelRealisation& out) const override;

 private:
  std::shared_ptr<const CoefficientTrace> trace_;
};

std::unique_ptr<ChannelModel> make_channel_model(const ChannelSpec& spec, int n,
                                                 std::uint64_t seed);

}  // namespace otaform::core
