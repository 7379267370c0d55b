#include "sim/simulator.h"

#include <vector>

#include "core/channel_model.h"
#include "core/formation_agent.h"
#include "core/metrics.h"
#include "core/schedule.h"
#include "core/wmac.h"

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
  const auto channel = core::make_channel_model(run.channel, n, run.seed);
  core::ChannelRealisation realisation;
  std::vector<core::SlotVector> amplitudes(n);
  std::vector<core::Vec2> positions(n);
  std::vector<core::Aggregate> aggregates;

  for (int k = 0; k < schedule.rounds(); ++k) {
    for (int i = 0; i < n; ++i) {
      amplitudes[i] = agents[i].broadcast();
      positions[i] = agents[i].position();
    }
    channel->realise(k, positions, realisation);
    const std::vector<char>& transmitted = realisation.transmitted;  // dropout, agents out
    if (run.channel.protocol == core::Protocol::kNodeToNode) {
      aggregates.resize(n);
      for (int i = 0; i < n; ++i) {
        aggregates[i] =
            core::combine_decoded(core::decode_links(realisation, amplitudes, transmitted, i));
      }
    } else {
      core::superpose(realisation, amplitudes, transmitted, aggregates);
    }
    for (int i = 0; i < n; ++i) {
      if (aggregates[i].valid) agents[i].jump(aggregates[i].zeta);
    }
    output::InstantRecord in = sample(k, schedule.t(k), agents);
    in.weights = core::realised_weights(realisation, transmitted);
    in.active_links = core::delivered_links(realisation);
    in.hull_excess = core::hull_excess(realisation, amplitudes, transmitted, aggregates);
    in.channel_events = core::channel_events_at(run.channel, k);
    recorder.record(in);
    for (auto& a : agents) a.flow(schedule.t(k), schedule.t(k + 1));
    if (progress) progress(k + 1, schedule.rounds());
  }
  recorder.record(sample(schedule.rounds(), schedule.end(), agents));
}

}  // namespace otaform::sim
