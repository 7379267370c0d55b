#include "orchestrator/instant_assembler.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <utility>

namespace otaform::orchestrator {

InstantAssembler::InstantAssembler(const core::RunSpec& spec, std::uint32_t run,
                                   const core::Schedule& schedule)
    : spec_(spec),
      run_(run),
      schedule_(schedule),
      n_(static_cast<int>(spec.agents.size())),
      rounds_(schedule.rounds()),
      departed_at_(static_cast<std::size_t>(n_), -1),
      back_from_(static_cast<std::size_t>(n_), -1) {
  for (const core::AgentSpec& agent : spec.agents) {
    output::AgentSample sample;
    sample.position = agent.position;
    sample.heading = agent.heading;
    sample.reference = agent.position;
    last_sample_.push_back(sample);
  }
}

int InstantAssembler::first_unreported_round() const {
  int k = next_;
  while (k < rounds_) {
    const auto it = pending_.find(k);
    if (it == pending_.end() || !it->second.channel) break;
    ++k;
  }
  return std::min(k, rounds_);
}

void InstantAssembler::note_departures(const idl::ChannelReportMsg& report) {
  if (report.injected.empty()) return;
  const auto list = nlohmann::json::parse(report.injected, nullptr, false);
  if (!list.is_array()) return;
  for (const nlohmann::json& entry : list) {
    if (entry.is_object()) reported_events_.push_back(entry);
  }
  for (const nlohmann::json& entry : list) {
    if (!entry.is_object() || entry.value("issuer", std::string()) != "channel") continue;
    const nlohmann::json event = entry.value("event", nlohmann::json::object());
    if (!event.is_object()) continue;
    const auto ids = [&](const char* key) {
      std::vector<std::size_t> out;
      if (!event.contains(key) || !event[key].is_array()) return out;
      for (const nlohmann::json& id : event[key]) {
        if (!id.is_number_integer()) continue;
        const auto i = id.get<long long>();
        if (i >= 0 && i < n_) out.push_back(static_cast<std::size_t>(i));
      }
      return out;
    };
    const auto k = static_cast<int>(report.round);
    const nlohmann::json record = {{"round", report.round},
                                   {"t", schedule_.t(k)},
                                   {"cause", entry.value("cause", std::string("lost"))}};
    for (std::size_t i : ids("leave")) {
      if (departed(static_cast<int>(i))) continue;
      departed_at_[i] = k;
      departures_.push_back(record);
      departures_.back()["agent"] = i;
    }
    for (std::size_t i : ids("join")) {
      if (!departed(static_cast<int>(i))) continue;
      back_from_[i] = k;
      returns_.push_back(record);
      returns_.back()["agent"] = i;
    }
  }
}

InstantAssembler::Pending& InstantAssembler::pending(int k) {
  auto [it, fresh] = pending_.try_emplace(k);
  if (fresh) it->second.reports.resize(static_cast<std::size_t>(n_));
  return it->second;
}

void InstantAssembler::tick_sent(int k, Clock::time_point at) {
  if (k >= next_ && k <= rounds_) pending(k).tick_sent = at;
}

InstantAssembler::Added InstantAssembler::add(const idl::AgentReportMsg& report) {
  const int k = static_cast<int>(report.round);
  if (report.run != run_ || k < next_ || k > rounds_ || report.agent < 0 || report.agent >= n_) {
    return Added::kIgnored;
  }
  Pending& p = pending(k);
  auto& slot = p.reports[static_cast<std::size_t>(report.agent)];
  if (slot) return Added::kDuplicate;
  slot = report;
  ++p.received;
  return Added::kNew;
}

InstantAssembler::Added InstantAssembler::add(const idl::ChannelReportMsg& report,
                                              Clock::time_point at) {
  const int k = static_cast<int>(report.round);
  if (report.run != run_ || k < next_ || k >= rounds_) return Added::kIgnored;
  Pending& p = pending(k);
  if (p.channel) return Added::kDuplicate;
  p.channel = report;
  note_departures(report);
  if (p.tick_sent)
    p.latency_ms = std::chrono::duration<double, std::milli>(at - *p.tick_sent).count();
  return Added::kNew;
}

bool InstantAssembler::agents_complete(int k) const {
  const auto it = pending_.find(k);
  if (it == pending_.end()) return false;
  // An agent that left the run is not waited for; what it did report is used.
  int present = it->second.received;
  for (std::size_t i = 0; i < static_cast<std::size_t>(n_); ++i) {
    if (away(i, k) && !it->second.reports[i]) ++present;
  }
  return present == n_;
}

std::optional<AssembledInstant> InstantAssembler::pop_ready() {
  if (done()) return std::nullopt;
  const int k = next_;
  const bool last = k == rounds_;
  if (!agents_complete(k)) return std::nullopt;
  if (!last && (!pending_.at(k).channel || !agents_complete(k + 1))) return std::nullopt;
  AssembledInstant ready = assemble(k);
  pending_.erase(k);
  ++next_;
  return ready;
}

void InstantAssembler::add_slot_outcomes(int k, const idl::ChannelReportMsg& channel,
                                         const Pending& next, AssembledInstant& out) {
  output::InstantRecord& rec = out.record;
  std::vector<char> scheduled_late(static_cast<std::size_t>(n_), 0);
  std::vector<char> scheduled_held(static_cast<std::size_t>(n_), 0);
  for (const core::ChannelEvent& event : spec_.channel.timeline) {
    if (event.round != k) continue;
    for (int j : event.late) scheduled_late[static_cast<std::size_t>(j)] = 1;
    for (int i : event.held) scheduled_held[static_cast<std::size_t>(i)] = 1;
  }
  core::ChannelEvent observed;
  observed.round = k;
  rec.transmitters = static_cast<int>(channel.transmitters);
  rec.late = static_cast<int>(channel.late.size());
  for (int j : channel.late) {
    rec.agents[static_cast<std::size_t>(j)].late = true;
    if (!scheduled_late[static_cast<std::size_t>(j)]) observed.late.push_back(j);
  }
  for (int i : channel.held) rec.agents[static_cast<std::size_t>(i)].held = true;
  rec.clipped = 0;
  for (std::size_t j = 0; j < channel.clipped.size(); ++j) {
    rec.agents[j].clipped = channel.clipped[j];
    rec.clipped += channel.clipped[j];
  }

  for (std::size_t i = 0; i < static_cast<std::size_t>(n_); ++i) {
    if (next.reports[i] && next.reports[i]->held) {
      rec.agents[i].held = true;
      if (!scheduled_held[i]) observed.held.push_back(static_cast<int>(i));
    }
    rec.held += rec.agents[i].held ? 1 : 0;
  }
  // A receiver held (its aggregate came too late) is not counted unnormalized, as the simulator
  // replaying the held round does not count it.
  rec.unnormalized = 0;
  for (int i : channel.unnormalized) {
    output::AgentSample& a = rec.agents[static_cast<std::size_t>(i)];
    a.unnormalized = !a.held;
    rec.unnormalized += a.unnormalized ? 1 : 0;
  }
  std::sort(observed.late.begin(), observed.late.end());
  if (observed.late.empty() && observed.held.empty()) return;
  out.observed = observed;
  observed_.push_back(std::move(observed));
}

AssembledInstant InstantAssembler::assemble(int k) {
  const bool last = k == rounds_;
  const Pending& d = pending_.at(k);
  const Pending& next = last ? d : pending_.at(k + 1);  // r_k+ comes with AgentReport(k+1)
  AssembledInstant out;
  output::InstantRecord& rec = out.record;
  rec.k = k;
  rec.t = schedule_.t(k);
  rec.agents.reserve(static_cast<std::size_t>(n_));
  for (std::size_t i = 0; i < static_cast<std::size_t>(n_); ++i) {
    // An agent that left the run (its process lost, --on-fault continue) and sends no more
    // reports keeps its last recorded sample.
    output::AgentSample sample = last_sample_[i];
    if (d.reports[i]) {
      sample.position = d.reports[i]->position;
      sample.heading = d.reports[i]->heading;
      sample.reference = d.reports[i]->reference;
    }
    if (next.reports[i]) sample.reference = next.reports[i]->reference;
    sample.displacement = spec_.agents[i].displacement;
    sample.late = sample.held = sample.unnormalized = false;
    sample.clipped = 0;
    rec.agents.push_back(sample);
    last_sample_[i] = sample;
  }
  if (last) return out;
  const idl::ChannelReportMsg& channel = *d.channel;
  rec.weights = idl::sparse_matrix(channel.h);
  rec.active_links = static_cast<int>(channel.active_links);
  rec.hull_excess = channel.hull_excess;
  rec.channel_events = static_cast<int>(channel.events);
  rec.latency_ms = d.latency_ms;
  add_slot_outcomes(k, channel, next, out);
  if (channel.injected.empty()) return out;
  const auto list = nlohmann::json::parse(channel.injected, nullptr, false);
  if (!list.is_array()) {
    out.unreadable_injections = channel.injected;
    return out;
  }
  for (nlohmann::json entry : list) {
    if (!entry.is_object()) continue;
    entry["applied_round"] = k;
    entry["applied_t"] = rec.t;
    out.injections.push_back(entry);
    rec.injections.push_back(entry);  // the live view's /events
    injections_.push_back(std::move(entry));
  }
  return out;
}

std::string InstantAssembler::agents_missing(int k) const {
  const auto it = pending_.find(k);
  std::vector<std::string> names;
  for (int i = 0; i < n_; ++i) {
    if (it == pending_.end() || !it->second.reports[static_cast<std::size_t>(i)]) {
      names.push_back("agent-" + std::to_string(i));
    }
  }
  if (n_ > 1 && static_cast<int>(names.size()) == n_) {
    return fmt::format("any of the {} agents", n_);
  }
  return fmt::format("{}", fmt::join(names, ", "));
}

std::string InstantAssembler::missing() const {
  if (done()) return "";
  const int k = next_;
  if (!agents_complete(k)) return fmt::format("no AgentReport({}) from {}", k, agents_missing(k));
  if (k == rounds_) return "";  // complete: pop_ready() has it
  if (!pending_.at(k).channel) {
    return fmt::format(
        "no ChannelReport({0}) from the channel service (every AgentReport({0}) "
        "is in)",
        k);
  }
  if (!agents_complete(k + 1)) {
    return fmt::format("no AgentReport({}) from {} (it carries the reference held after t_{})",
                       k + 1, agents_missing(k + 1), k);
  }
  return "";
}

ReportIntake take_report(const idl::AgentReportMsg& m, InstantAssembler& assembler,
                         const idl::ReceiveContext& context, InstantAssembler::Clock::time_point) {
  if (auto why = idl::reject_reason(m, context)) return {"agent report: " + *why, std::nullopt};
  assembler.add(m);
  return {};
}

ReportIntake take_report(const idl::ChannelReportMsg& m, InstantAssembler& assembler,
                         const idl::ReceiveContext& context,
                         InstantAssembler::Clock::time_point now) {
  if (auto why = idl::reject_reason(m, context)) return {"channel report: " + *why, std::nullopt};
  if (assembler.add(m, now) != InstantAssembler::Added::kNew) return {};
  return {std::nullopt, static_cast<int>(m.round)};
}

}  // namespace otaform::orchestrator
