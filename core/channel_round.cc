#include "core/channel_round.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/metrics.h"

namespace otaform::core {

namespace {

std::vector<Vec2> initial_positions(const RunSpec& run) {
  std::vector<Vec2> positions;
  positions.reserve(run.agents.size());
  for (const AgentSpec& agent : run.agents) positions.push_back(agent.position);
  return positions;
}

}  // namespace

ChannelRound::ChannelRound(const RunSpec& run)
    : ChannelRound(run.channel, static_cast<int>(run.agents.size()), run.seed,
                   initial_positions(run)) {}

ChannelRound::ChannelRound(const ChannelSpec& spec, int n, std::uint64_t seed,
                           std::vector<Vec2> initial_positions)
    : spec_(spec),
      n_(n),
      seed_(seed),
      model_(std::make_unique<TimelineChannel>(spec, n, seed)),
      last_positions_(std::move(initial_positions)) {
  if (last_positions_.empty()) last_positions_.assign(static_cast<std::size_t>(n), Vec2::Zero());
  if (static_cast<int>(last_positions_.size()) != n) {
    throw std::invalid_argument("ChannelRound: " + std::to_string(n) +
                                " initial positions expected, got " +
                                std::to_string(last_positions_.size()));
  }
}

void ChannelRound::reset(const ChannelSpec& spec) {
  spec_ = spec;
  model_ = std::make_unique<TimelineChannel>(spec_, n_, seed_);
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
    superpose(out.realisation, input.amplitudes, out.transmitted, out.aggregates);
  }
  out.contributors = 0;
  for (const Aggregate& a : out.aggregates) out.contributors += a.contributors;
  out.weights = realised_weights(out.realisation, out.transmitted);
  out.active_links = delivered_links(out.realisation, out.transmitted);
  const TransmissionCount slots = round_transmissions(out.active_links);
  out.slot_uses = static_cast<int>(node_to_node ? slots.node_to_node : slots.ota);
  out.hull_excess = hull_excess(out.realisation, input.amplitudes, out.transmitted, out.aggregates);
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
}

}  // namespace otaform::core
