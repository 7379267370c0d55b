#include "core/swarm_run.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <thread>

namespace otaform::core {
namespace {

/// Agents a worker thread takes at least: below that a thread costs more than it saves.
constexpr std::size_t kAgentsPerWorker = 256;

void flow_all(std::vector<FormationAgent>& agents, double t0, double t1) {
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

void check_restore(const StateRestore& r, int round, const std::vector<FormationAgent>& agents) {
  const std::string where = "simulate_run: restore of round " + std::to_string(round) + ": ";
  if (r.agent < 0 || static_cast<std::size_t>(r.agent) >= agents.size()) {
    throw std::invalid_argument(where + "agent " + std::to_string(r.agent) + ", expecting 0.." +
                                std::to_string(agents.size() - 1));
  }
  const int dim = agents[static_cast<std::size_t>(r.agent)].system().state_dim();
  if (r.state.size() != dim) {
    throw std::invalid_argument(where + "agent " + std::to_string(r.agent) +
                                " state size mismatch, expecting " + std::to_string(dim) + " is " +
                                std::to_string(r.state.size()));
  }
}

std::vector<FormationAgent> agents_of(const RunSpec& run) {
  std::vector<FormationAgent> agents;
  agents.reserve(run.agents.size());
  for (std::size_t i = 0; i < run.agents.size(); ++i) agents.push_back(run_agent(run, i));
  return agents;
}

}  // namespace

SwarmRun::SwarmRun(const RunSpec& run)
    : agents_(agents_of(run)),
      schedule_(run.timing, run.seed),
      channel_(run),
      timeline_(run.channel.timeline) {
  const std::size_t n = agents_.size();
  input_.amplitudes.resize(n);
  input_.positions.resize(n);
  for (const ChannelEvent& event : timeline_) {
    for (const StateRestore& r : event.restore) {
      check_restore(r, event.round, agents_);
      restores_.emplace_back(event.round, &r);
    }
  }
  std::stable_sort(restores_.begin(), restores_.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
}

void SwarmRun::apply_restores(int k) {
  for (; next_restore_ < restores_.size() && restores_[next_restore_].first <= k; ++next_restore_) {
    const StateRestore& r = *restores_[next_restore_].second;
    agents_[static_cast<std::size_t>(r.agent)].restore(r.state, r.reference);
  }
}

const RoundOutcome& SwarmRun::exchange(int k) {
  apply_restores(k);
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    input_.amplitudes[i] = agents_[i].broadcast();
    input_.positions[i] = agents_[i].position();
  }
  channel_.run(k, input_, outcome_);
  for (std::size_t i = 0; i < agents_.size(); ++i) agents_[i].receive(outcome_.aggregates[i]);
  return outcome_;
}

void SwarmRun::flow(int k) { flow_all(agents_, schedule_.t(k), schedule_.t(k + 1)); }

}  // namespace otaform::core
