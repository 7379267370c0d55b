#include "sim/simulator.h"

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

}  // namespace

void simulate_run(const core::RunSpec& run, output::RunRecorder& recorder,
                  const ProgressFn& progress) {
  const int n = static_cast<int>(run.agents.size());
  std::vector<core::FormationAgent> agents;
  agents.reserve(n);
  for (const auto& spec : run.agents) agents.emplace_back(spec, run.integrator);

  const core::Schedule schedule(run.timing, run.seed);
  core::ChannelRound channel(run);
  core::RoundInput input;
  input.amplitudes.resize(n);
  input.positions.resize(n);
  core::RoundOutcome round;

  for (int k = 0; k < schedule.rounds(); ++k) {
    for (int i = 0; i < n; ++i) {
      input.amplitudes[i] = agents[i].broadcast();
      input.positions[i] = agents[i].position();
    }
    channel.run(k, input, round);
    for (int i = 0; i < n; ++i) agents[i].receive(round.aggregates[i]);
    output::InstantRecord in = sample(k, schedule.t(k), agents);
    in.weights = round.weights;
    in.active_links = round.active_links;
    in.hull_excess = round.hull_excess;
    in.channel_events = round.channel_events;
    in.transmitters = round.transmitter_count;
    in.late = round.late_count;
    in.held = round.held_count;
    for (int i = 0; i < n; ++i) {
      in.agents[i].late = round.late[i] != 0;
      in.agents[i].held = round.held[i] != 0;
    }
    recorder.record(in);
    for (auto& a : agents) a.flow(schedule.t(k), schedule.t(k + 1));
    if (progress) progress(k + 1, schedule.rounds());
  }
  recorder.record(sample(schedule.rounds(), schedule.end(), agents));
}

}  // namespace otaform::sim
