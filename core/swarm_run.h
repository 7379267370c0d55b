#pragma once
/// One run of the swarm in one process, round by round: the reference simulator's loop
/// (sim/simulator.cc records around it; the tests that step a run use it too). Round k:
///   exchange(k): the timeline's restores of round k (a rejoined agent resumes before it
///                broadcasts), every agent's broadcast, the channel round (core/channel_round.h),
///                every agent's jump r_i,k+ = d_i + zeta_i,k;
///   flow(k):     every agent tracks its reference over (t_k, t_{k+1}].
/// The distributed runtime runs the same objects, one round per message exchange.

#include <utility>
#include <vector>

#include "core/channel_round.h"
#include "core/formation_agent.h"
#include "core/scenario.h"
#include "core/schedule.h"

namespace otaform::core {

class SwarmRun {
 public:
  /// The agents of `run` (core::run_agent), its schedule and its channel round. Throws
  /// std::invalid_argument for a timeline restore of an agent outside the swarm or with a state
  /// of another size than its dynamics' (config/ refuses both in a scenario).
  explicit SwarmRun(const RunSpec& run);
  SwarmRun(const SwarmRun&) = delete;  // restores_ points into timeline_
  SwarmRun& operator=(const SwarmRun&) = delete;

  const Schedule& schedule() const { return schedule_; }
  int rounds() const { return schedule_.rounds(); }
  const std::vector<FormationAgent>& agents() const { return agents_; }

  /// Round k (rounds come in increasing order): restores, broadcasts, the channel round, jumps.
  /// The outcome stays valid until the next exchange.
  const RoundOutcome& exchange(int k);
  /// Every agent's flow over (t_k, t_{k+1}]: on every core for a large swarm (each agent's flow
  /// reads and writes only that agent, so the split changes no number).
  void flow(int k);

 private:
  void apply_restores(int k);

  std::vector<FormationAgent> agents_;
  Schedule schedule_;
  ChannelRound channel_;
  RoundInput input_;
  RoundOutcome outcome_;
  /// The timeline's restores in round order (stable: same-round events in timeline order).
  std::vector<std::pair<int, const StateRestore*>> restores_;
  std::size_t next_restore_ = 0;
  std::vector<ChannelEvent> timeline_;  ///< the run's timeline, which restores_ point into
};

}  // namespace otaform::core
