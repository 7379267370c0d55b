#include "orchestrator/run_summary.h"

#include <fmt/format.h>

#include <algorithm>
#include <exception>

#include "config/channel_command.h"
#include "output/run_recorder.h"

namespace otaform::orchestrator {

std::vector<LogLine> injection_lines(const AssembledInstant& ready) {
  const output::InstantRecord& rec = ready.record;
  std::vector<LogLine> lines;
  if (!ready.unreadable_injections.empty()) {
    lines.push_back({true, fmt::format("round {}: unreadable injection record from the channel: {}",
                                       rec.k, ready.unreadable_injections)});
  }
  for (const nlohmann::json& entry : ready.injections) {
    if (entry.contains("cause")) {  // the channel took an agent out of the run, or back in
      const bool back = entry.value("event", nlohmann::json::object()).contains("join");
      lines.push_back({true, fmt::format("round {} (t = {}): agent {} {} the run: {}", rec.k, rec.t,
                                         entry.value("agent", -1), back ? "is back in" : "left",
                                         entry.value("cause", std::string()))});
      continue;
    }
    lines.push_back(
        {false, fmt::format("round {} (t = {}): injection {} #{} took effect: {}", rec.k, rec.t,
                            entry.value("issuer", std::string("?")), entry.value("seq", 0),
                            entry.value("event", nlohmann::json()).dump())});
  }
  return lines;
}

std::vector<std::string> departed_names(const InstantAssembler& assembler, int n) {
  std::vector<std::string> gone;
  for (int i = 0; i < n; ++i) {
    if (assembler.departed(i)) gone.push_back("agent-" + std::to_string(i));
  }
  return gone;
}

nlohmann::json run_extra(const InstantAssembler& assembler, double wall_ms, nlohmann::json traffic,
                         const nlohmann::json& restarts, const ClockRecord& clock) {
  nlohmann::json extra = {{"wall_ms", wall_ms},
                          {"dds_traffic", std::move(traffic)},
                          {"injections", assembler.injections()}};
  if (!assembler.departures().empty()) extra["departures"] = assembler.departures();
  if (!assembler.returns().empty()) extra["returns"] = assembler.returns();
  if (!restarts.empty()) extra["restarts"] = restarts;
  extra["clock"] = clock.name;
  if (clock.real_time_factor > 0.0) {
    extra["real_time_factor"] = clock.real_time_factor;
    extra["tick_jitter_ms"] = output::percentiles_json(clock.jitter_ms);
  }
  if (clock.deadline) {
    extra["slot_deadline_s"] = clock.slot_deadline_s > 0.0 ? nlohmann::json(clock.slot_deadline_s)
                                                           : nlohmann::json("half the period");
  }
  return extra;
}

std::vector<std::string> add_recorded_events(core::RunSpec& spec, const nlohmann::json& injections,
                                             const std::vector<core::ChannelEvent>& observed,
                                             const std::filesystem::path& base_dir) {
  std::vector<std::string> left_out;
  for (const nlohmann::json& injection : injections) {
    try {  // the channel resolved it already; this only turns the document back into an event
      spec.channel.timeline.push_back(
          config::parse_recorded_event(injection.at("event"), spec, base_dir));
    } catch (const std::exception& e) {
      left_out.push_back(fmt::format("{}: injection {} left out of scenario.json: {}", spec.slug,
                                     injection.dump(), e.what()));
    }
  }
  // What missed its slot, as the events that replay it (late and held of one round each).
  spec.channel.timeline.insert(spec.channel.timeline.end(), observed.begin(), observed.end());
  std::stable_sort(spec.channel.timeline.begin(), spec.channel.timeline.end(),
                   [](const auto& a, const auto& b) { return a.round < b.round; });
  return left_out;
}

nlohmann::json deployment_json(idl::DeploymentId id, int domain,
                               const std::vector<idl::PeerIdentity>& others,
                               std::uint64_t foreign_participants) {
  nlohmann::json seen = nlohmann::json::array();
  for (const idl::PeerIdentity& p : others) {
    seen.push_back({{"deployment", idl::deployment_id_hex(p.deployment)},
                    {"seen", p.name},
                    {"role", p.role},
                    {"pid", p.pid},
                    {"host", p.host},
                    {"scenario_hash", p.scenario_hash}});
  }
  return {{"id", idl::deployment_id_hex(id)},
          {"domain", domain},
          {"other_deployments", seen},
          {"foreign_participants", foreign_participants}};
}

}  // namespace otaform::orchestrator
