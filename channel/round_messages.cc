#include "channel/round_messages.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "idl/sparse_weights.h"

namespace otaform::channel {
core::RoundInput round_input(const std::vector<std::optional<idl::BroadcastMsg>>& broadcasts) {
  const auto n = broadcasts.size();
  core::RoundInput input;
  input.amplitudes.assign(n, core::SlotVector::Zero());
  input.positions.assign(n, core::Vec2::Zero());
  input.present.assign(n, 1);
  for (std::size_t j = 0; j < n; ++j) {
    if (!broadcasts[j]) {
      input.present[j] = 0;
      continue;
    }
    input.amplitudes[j] = broadcasts[j]->slots;
    input.positions[j] = broadcasts[j]->position;
  }
  return input;
}

std::vector<idl::LinkMsg> link_messages(const idl::TickMsg& tick, const core::RoundOutcome& outcome,
                                        int n) {
  std::vector<idl::LinkMsg> messages;
  for (int i = 0; i < n; ++i) {
    std::vector<core::DecodedLink> links = outcome.links[static_cast<std::size_t>(i)];
    if (links.empty()) links.push_back({i, core::SlotVector(0.0, 0.0, 1.0), 0.0});
    for (const auto& l : links) {
      idl::LinkMsg m = idl::addressed<idl::LinkMsg>(i, tick);
      m.transmitter = l.transmitter;
      m.value = l.amplitude.head<2>();
      m.weight = l.weight;
      m.link_count = static_cast<int>(links.size());
      messages.push_back(m);
    }
  }
  return messages;
}

std::vector<idl::AggregateMsg> aggregate_samples(const idl::TickMsg& tick,
                                                 const core::RoundOutcome& outcome,
                                                 const std::vector<std::pair<int, int>>& groups,
                                                 int n) {
  const auto header = idl::addressed<idl::AggregateMsg>(0, tick);
  std::vector<idl::AggregateMsg> samples;
  std::vector<idl::AggregateValue> values;
  for (const auto& [first, group_last] : groups) {
    const int last = std::min(group_last, n - 1);
    if (first > last) continue;
    values.clear();
    for (int i = first; i <= last; ++i) {
      const core::Aggregate& a = outcome.aggregates[static_cast<std::size_t>(i)];
      values.push_back({a.nu, a.zeta, a.contributors, a.valid});
    }
    samples.push_back(idl::aggregates_for(first, values, header));
  }
  return samples;
}

idl::ChannelReportMsg channel_report(const idl::TickMsg& tick, const core::RoundOutcome& outcome,
                                     int n, const std::vector<Injection>& injections) {
  idl::ChannelReportMsg report;
  report.run = tick.run;
  report.round = tick.round;
  report.active_links = static_cast<std::uint32_t>(outcome.active_links);
  report.slot_uses = static_cast<std::uint32_t>(outcome.slot_uses);
  report.contributors_total = static_cast<std::uint32_t>(outcome.contributors);
  report.h = idl::sparse_weights(outcome.weights);
  report.hull_excess = outcome.hull_excess;
  report.events = static_cast<std::uint32_t>(outcome.channel_events);
  report.transmitters = static_cast<std::uint32_t>(outcome.transmitter_count);
  for (int j = 0; j < n; ++j) {
    const auto u = static_cast<std::size_t>(j);
    if (outcome.late[u]) report.late.push_back(j);  // an agent out of the run is never late
    if (outcome.held[u]) report.held.push_back(j);
    if (outcome.unnormalized[u]) report.unnormalized.push_back(j);
  }
  if (outcome.clipped_count > 0) report.clipped = outcome.clipped;
  nlohmann::json injected = nlohmann::json::array();
  for (const Injection& injection : injections) {
    if (injection.event.round == static_cast<int>(tick.round)) injected.push_back(injection.record);
  }
  // The issuer is whatever a command's sender wrote: bytes that are not UTF-8 are replaced.
  if (!injected.empty()) {
    report.injected = injected.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  return report;
}

}  // namespace otaform::channel
