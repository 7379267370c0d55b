#pragma once
/// What one communication instant of a run looks like to the metrics, whoever produced it
/// (the in-process simulator or the orchestrator of a distributed run).

#include <nlohmann/json.hpp>
#include <vector>

#include "core/metrics.h"
#include "core/types.h"

namespace otaform::output {

struct AgentSample {
  core::Vec2 position = core::Vec2::Zero();   ///< p_i,k
  double heading = 0.0;                       ///< th_i,k
  core::Vec2 reference = core::Vec2::Zero();  ///< r_i,k+ (held over (t_k, t_{k+1}])
  core::Vec2 displacement = core::Vec2::Zero();
  bool late = false;  ///< its broadcast of round k missed the slot
  bool held = false;  ///< it held its reference in round k (its aggregate came too late)
  int clipped = 0;    ///< component slots of its round-k broadcast its radio's budget clipped
  bool unnormalized = false;  ///< its round-k normalization sum was not positive: it held
  core::Vec2 shifted() const { return position - displacement; }
};

/// Instant k. `weights` is the round's realised H_k (empty at the final instant t_K, where no
/// round takes place).
struct InstantRecord {
  int k = 0;
  double t = 0.0;
  std::vector<AgentSample> agents;
  core::SparseMatrix weights;
  int active_links = 0;
  /// core::hull_excess of the round's aggregates (0 under TDMA without noise).
  double hull_excess = 0.0;
  /// Timeline events (scheduled or injected) that took effect in this round.
  int channel_events = 0;
  int transmitters = 0;      ///< transmitters in the round's sums
  int late = 0;              ///< broadcasts that missed the slot
  int held = 0;              ///< receivers that held their reference
  int clipped = 0;           ///< component transmissions the radio's budget clipped
  int unnormalized = 0;      ///< receivers in the run whose nu' was not positive
  double latency_ms = -1.0;  ///< wall-clock round latency (distributed runs); < 0 = not measured
  /// The injections (otaform inject) and the channel's departures and returns of agents that took
  /// effect in this round, as summary.json lists them (distributed runs; the live view's /events).
  std::vector<nlohmann::json> injections;
};

}  // namespace otaform::output
