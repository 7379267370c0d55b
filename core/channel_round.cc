#include "core/channel_round.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/metrics.h"

namespace otaform::core {

namespace {

template <class Member>
std::vector<Vec2> of_agents(const RunSpec& run, Member member) {
  std::vector<Vec2> values;
  values.reserve(run.agents.size());
  for (const AgentSpec& agent : run.agents) values.push_back(agent.*member);
  return values;
}

/// n entries, or n zeros when `values` is empty; throws naming `what` for another size.
std::vector<Vec2> per_agent(std::vector<Vec2> values, int n, const char* what) {
  if (values.empty()) values.assign(static_cast<std::size_t>(n), Vec2::Zero());
  if (static_cast<int>(values.size()) != n) {
    throw std::invalid_argument("ChannelRound: " + std::to_string(n) + " " + what +
                                " expected, got " + std::to_string(values.size()));
  }
  return values;
}

}  // namespace

ChannelRound::ChannelRound(const RunSpec& run)
    : ChannelRound(run.channel, static_cast<int>(run.agents.size()), run.seed,
                   of_agents(run, &AgentSpec::position), of_agents(run, &AgentSpec::displacement)) {
}

ChannelRound::ChannelRound(const ChannelSpec& spec, int n, std::uint64_t seed,
                           std::vector<Vec2> initial_positions, std::vector<Vec2> displacements)
    : spec_(spec),
      n_(n),
      seed_(seed),
      model_(std::make_unique<TimelineChannel>(spec, n, seed)),
      modulation_(spec.radio),
      last_positions_(per_agent(std::move(initial_positions), n, "initial positions")),
      displacements_(per_agent(std::move(displacements), n, "displacements")) {}

void ChannelRound::reset(const ChannelSpec& spec) {
  spec_ = spec;
  model_ = std::make_unique<TimelineChannel>(spec_, n_, seed_);
  modulation_ = Modulation(spec_.radio);
}

void ChannelRound::run(int round, const RoundInput& input, RoundOutcome& out) {
  const auto n = static_cast<std::size_t>(n_);
  if (input.amplitudes.size() != n || input.positions.size() != n ||
      (!input.present.empty() && input.present.size() != n)) {
    throw std::invalid_argument("ChannelRound::run: round " + std::to_string(round) + " needs " +
                                std::to_string(n) + " amplitudes, positions (and presences)");
  }
  // Absent: the input lacks j's broadcast, or the timeline has it late. Late: absent while in
  // the run; an agent out of the run (its leave) misses no slot.
  const std::vector<char> in_run = model_->present(round);
  absent_.assign(n, 0);
  out.held.assign(n, 0);
  for (const ChannelEvent& event : spec_.timeline) {
    if (event.round != round) continue;
    for (int j : event.late) absent_[static_cast<std::size_t>(j)] = 1;
    for (int i : event.held) out.held[static_cast<std::size_t>(i)] = 1;
  }
  out.late.assign(n, 0);
  out.present_count = 0;
  out.late_count = 0;
  for (std::size_t j = 0; j < n; ++j) {
    if (!input.present.empty() && !input.present[j]) absent_[j] = 1;
    if (absent_[j]) {
      out.late[j] = in_run[j];
      out.late_count += in_run[j];
      continue;
    }
    last_positions_[j] = input.positions[j];
    ++out.present_count;
  }
  const auto present = [&](std::size_t j) { return absent_[j] == 0; };

  model_->realise(round, last_positions_, out.realisation);
  out.transmitted = out.realisation.transmitted;
  for (std::size_t j = 0; j < n; ++j) out.transmitted[j] = out.transmitted[j] && present(j);

  const bool node_to_node = spec_.protocol == Protocol::kNodeToNode;
  out.links.clear();
  if (node_to_node) {
    out.links.resize(n);
    out.aggregates.resize(n);
    for (int i = 0; i < n_; ++i) {
      out.links[i] = decode_links(out.realisation, input.amplitudes, out.transmitted, i);
      out.aggregates[i] = combine_decoded(out.links[i]);
    }
  } else {
    superpose(out.realisation, input.amplitudes, out.transmitted, modulation_, out.aggregates);
  }
  out.contributors = 0;
  for (const Aggregate& a : out.aggregates) out.contributors += a.contributors;
  out.weights = realised_weights(out.realisation, out.transmitted);
  out.active_links = delivered_links(out.realisation, out.transmitted);
  const TransmissionCount slots = round_transmissions(out.active_links, spec_.duplex.groups);
  out.slot_uses = static_cast<int>(node_to_node ? slots.node_to_node : slots.ota);
  out.hull_excess =
      hull_excess(out.realisation, input.amplitudes, out.transmitted, modulation_, out.aggregates);
  out.clipped.assign(n, 0);
  out.clipped_count = 0;
  if (modulation_.powered()) {
    for (std::size_t j = 0; j < n; ++j) {
      if (!out.transmitted[j]) continue;
      out.clipped[j] = modulation_.clipped_components(input.positions[j] - displacements_[j]);
      out.clipped_count += out.clipped[j];
    }
  }
  out.channel_events = channel_events_at(spec_, round);
  out.transmitter_count =
      static_cast<int>(std::count(out.transmitted.begin(), out.transmitted.end(), 1));
  // Held receivers last: the metrics above are those of what the channel delivered.
  out.held_count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!out.held[i]) continue;
    ++out.held_count;
    out.aggregates[i].valid = false;
    out.aggregates[i].zeta.setZero();
    if (node_to_node) out.links[i].clear();
  }
  out.zeta_noise_variance.clear();
  const double s2 = out.realisation.noise_variance;
  if (s2 > 0.0 && !node_to_node) {
    out.zeta_noise_variance.assign(n, Vec2::Zero());
    for (std::size_t i = 0; i < n; ++i) {
      const Aggregate& a = out.aggregates[i];
      if (!a.valid) continue;
      const SlotVector clean =
          a.nu - out.realisation.noise.row(static_cast<Eigen::Index>(i)).transpose();
      const double norm = clean(kNormalizationSlot);
      if (!(norm > 0.0)) continue;
      for (int c = 0; c < kDim; ++c) {
        const double u = clean(c) / norm;
        const double span = modulation_.span(c);
        out.zeta_noise_variance[i](c) = span * span * s2 * (1.0 + u * u) / (norm * norm);
      }
    }
  }
  out.unnormalized.assign(n, 0);
  out.unnormalized_count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!in_run[i] || out.held[i] || out.aggregates[i].valid) continue;
    out.unnormalized[i] = 1;
    ++out.unnormalized_count;
  }
}

}  // namespace otaform::core
