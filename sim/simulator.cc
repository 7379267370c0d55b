#include "sim/simulator.h"

#include <vector>

#include "core/swarm_run.h"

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

}  // namespace

void simulate_run(const core::RunSpec& run, output::InstantSink& recorder,
                  const ProgressFn& progress, const RoundObserver& observer) {
  const int n = static_cast<int>(run.agents.size());
  core::SwarmRun swarm(run);
  const core::Schedule& schedule = swarm.schedule();
  for (int k = 0; k < schedule.rounds(); ++k) {
    const core::RoundOutcome& round = swarm.exchange(k);
    if (observer) observer(k, round);
    output::InstantRecord in = sample(k, schedule.t(k), swarm.agents());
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
    swarm.flow(k);
    if (progress) progress(k + 1, schedule.rounds());
  }
  recorder.record(sample(schedule.rounds(), schedule.end(), swarm.agents()));
}

}  // namespace otaform::sim
