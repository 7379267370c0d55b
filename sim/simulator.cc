#include "sim/simulator.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "core/channel_round.h"
#include "core/formation_agent.h"
#include "core/schedule.h"

namespace otaform::sim {
namespace {

output::InstantRecord sample(int k, double t, const std::vector<core::FormationAgent>& agents) {
  output::InstantRecord in;
  in.k = k;
  in.t = t;
  in.agents.reserve(agents.size());
  for (const auto& a : agents) {
    in.agents.push_back({a.position(), a.heading(), a.reference(), a.displacement()});
  }
  return in;
}

/// The timeline's restores in round order (stable: same-round events in timeline order), handed
/// out round by round: each round looks only at its own.
class RestoreQueue {
 public:
  /// Throws std::invalid_argument, before any round, for an agent outside `agents` or a state
  /// of another size than its dynamics' (config/ refuses both in a scenario).
  RestoreQueue(const std::vector<core::ChannelEvent>& timeline,
               const std::vector<core::FormationAgent>& agents) {
    for (const core::ChannelEvent& event : timeline) {
      for (const core::StateRestore& r : event.restore) {
        check(r, event.round, agents);
        restores_.emplace_back(event.round, &r);
      }
    }
    std::stable_sort(restores_.begin(), restores_.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
  }
  /// Applies the restores of round k; rounds come in increasing order.
  void apply(int k, std::vector<core::FormationAgent>& agents) {
    for (; next_ < restores_.size() && restores_[next_].first <= k; ++next_) {
      const core::StateRestore& r = *restores_[next_].second;
      agents[static_cast<std::size_t>(r.agent)].restore(r.state, r.reference);
    }
  }

 private:
  static void check(const core::StateRestore& r, int round,
                    const std::vector<core::FormationAgent>& agents) {
    const std::string where = "simulate_run: restore of round " + std::to_string(round) + ": ";
    if (r.agent < 0 || static_cast<std::size_t>(r.agent) >= agents.size()) {
      throw std::invalid_argument(where + "agent " + std::to_string(r.agent) + ", expecting 0.." +
                                  std::to_string(agents.size() - 1));
    }
    const int dim = agents[static_cast<std::size_t>(r.agent)].system().state_dim();
    if (r.state.size() != dim) {
      throw std::invalid_argument(where + "agent " + std::to_string(r.agent) +
                                  " state size mismatch, expecting " + std::to_string(dim) +
                                  " is " + std::to_string(r.state.size()));
    }
  }

  std::vector<std::pair<int, const core::StateRestore*>> restores_;
  std::size_t next_ = 0;
};

/// Agents a worker thread takes at least: below that a thread costs more than it saves.
constexpr std::size_t kAgentsPerWorker = 256;

/// Every agent's flow over [t0, t1], on every core for a large swarm. Each agent's flow reads and
/// writes only that agent, so the split changes no number.
void flow_all(std::vector<core::FormationAgent>& agents, double t0, double t1) {
  const std::size_t cores = std::max(1U, std::thread::hardware_concurrency());
  const std::size_t workers = std::min(cores, agents.size() / kAgentsPerWorker);
  const auto flow = [&agents, t0, t1](std::size_t first, std::size_t last) {
    for (std::size_t i = first; i < last; ++i) agents[i].flow(t0, t1);
  };
  if (workers <= 1) {
    flow(0, agents.size());
    return;
  }
  std::vector<std::thread> threads;
  const std::size_t share = (agents.size() + workers - 1) / workers;
  for (std::size_t w = 1; w < workers; ++w) {
    threads.emplace_back(flow, std::min(agents.size(), w * share),
                         std::min(agents.size(), (w + 1) * share));
  }
  flow(0, std::min(agents.size(), share));
  for (std::thread& t : threads) t.join();
}

}  // namespace

void simulate_run(const core::RunSpec& run, output::InstantSink& recorder,
                  const ProgressFn& progress, const RoundObserver& observer) {
  const int n = static_cast<int>(run.agents.size());
  std::vector<core::FormationAgent> agents;
  agents.reserve(n);
  for (std::size_t i = 0; i < run.agents.size(); ++i) agents.push_back(core::run_agent(run, i));

  const core::Schedule schedule(run.timing, run.seed);
  core::ChannelRound channel(run);
  core::RoundInput input;
  input.amplitudes.resize(n);
  input.positions.resize(n);
  core::RoundOutcome round;
  RestoreQueue restores(run.channel.timeline, agents);

  for (int k = 0; k < schedule.rounds(); ++k) {
    restores.apply(k, agents);  // rejoining agents resume before they broadcast
    for (int i = 0; i < n; ++i) {
      input.amplitudes[i] = agents[i].broadcast();
      input.positions[i] = agents[i].position();
    }
    channel.run(k, input, round);
    if (observer) observer(k, round);
    for (int i = 0; i < n; ++i) agents[i].receive(round.aggregates[i]);
    output::InstantRecord in = sample(k, schedule.t(k), agents);
    in.weights = round.weights;
    in.active_links = round.active_links;
    in.hull_excess = round.hull_excess;
    in.channel_events = round.channel_events;
    in.transmitters = round.transmitter_count;
    in.late = round.late_count;
    in.held = round.held_count;
    in.clipped = round.clipped_count;
    in.unnormalized = round.unnormalized_count;
    for (int i = 0; i < n; ++i) {
      in.agents[i].late = round.late[i] != 0;
      in.agents[i].held = round.held[i] != 0;
      in.agents[i].clipped = round.clipped[i];
      in.agents[i].unnormalized = round.unnormalized[i] != 0;
    }
    recorder.record(in);
    flow_all(agents, schedule.t(k), schedule.t(k + 1));
    if (progress) progress(k + 1, schedule.rounds());
  }
  recorder.record(sample(schedule.rounds(), schedule.end(), agents));
}

}  // namespace otaform::sim
