#include "orchestrator/orchestrator_node.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <sstream>
#include <thread>

#include "analysis/analyze.h"
#include "config/channel_command.h"
#include "core/overloaded.h"
#include "idl/topics.h"
#include "idl/validate.h"
#include "output/progress.h"
#include "runtime/agent_readers.h"

namespace otaform::orchestrator {
namespace {

double ms_between(std::chrono::steady_clock::time_point a,
                  std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

/// What the orchestrator holds of one instant until it can record it.
struct InstantData {
  std::vector<std::optional<idl::AgentReportMsg>> reports;  ///< AgentReport(k) per agent
  int received = 0;
  std::optional<idl::ChannelReportMsg> report;
  std::chrono::steady_clock::time_point tick_sent{};
  double latency_ms = -1.0;
};

/// Appends the injections a ChannelReport carries (JSON array text, empty for none) to `out`,
/// each with the round and time at which it took effect.
void record_injections(const std::string& injected, int k, double t, nlohmann::json& out) {
  if (injected.empty()) return;
  const auto list = nlohmann::json::parse(injected, nullptr, false);
  if (!list.is_array()) {
    spdlog::warn("round {}: unreadable injection record from the channel: {}", k, injected);
    return;
  }
  for (nlohmann::json entry : list) {
    if (!entry.is_object()) continue;
    entry["applied_round"] = k;
    entry["applied_t"] = t;
    spdlog::info("round {} (t = {}): injection {} #{} took effect: {}", k, t,
                 entry.value("issuer", std::string("?")), entry.value("seq", 0),
                 entry.value("event", nlohmann::json()).dump());
    out.push_back(std::move(entry));
  }
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

}  // namespace

OrchestratorNode::OrchestratorNode(const runtime::ProcessOptions& process,
                                   OrchestratorOptions options)
    : process_(process), options_(std::move(options)), scenario_(process.load()), ran_(scenario_) {
  node_ = std::make_unique<idl::Participant>(
      process_.participant(scenario_, "orchestrator", idl::kRoleOrchestrator, -1));
  tick_writer_ = &node_->create_writer<idl::TickMsg>();
  control_writer_ = &node_->create_writer<idl::ControlMsg>();
  runtime::read_agents<idl::AgentReportMsg>(
      *node_, core::max_agents(scenario_), [this](const idl::AgentReportMsg& m) { inbox_.push(m); },
      impostors_);
  node_->create_reader<idl::ChannelReportMsg>(
      [this](const idl::ChannelReportMsg& m) { inbox_.push(m); });
}

std::vector<std::string> OrchestratorNode::expected_names() const {
  const int n = core::max_agents(scenario_);
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back("agent-" + std::to_string(i));
  names.push_back("channel");
  return names;
}

std::string OrchestratorNode::handshake() {
  const auto names = expected_names();
  spdlog::info("waiting for {} processes (timeout {} s) on domain {}", names.size(),
               options_.discovery_timeout.count() / 1000.0, node_->domain());
  const auto missing = node_->wait_for_statuses(names, options_.discovery_timeout);
  auto statuses = node_->statuses();
  std::vector<std::string> mismatched;
  for (const auto& name : names) {
    auto it = statuses.find(name);
    if (it != statuses.end() && it->second.scenario_hash != scenario_.hash) {
      mismatched.push_back(fmt::format("{} (pid {}) has scenario hash {}", name, it->second.pid,
                                       it->second.scenario_hash));
    }
  }
  std::vector<std::string> problems;
  if (!mismatched.empty()) {
    problems.push_back(fmt::format("scenario hash mismatch, expected {} ({}): {}", scenario_.hash,
                                   process_.scenario, join(mismatched)));
  }
  if (!missing.empty()) {
    problems.push_back(fmt::format("{} of {} processes not discovered within {} s: {}",
                                   missing.size(), names.size(),
                                   options_.discovery_timeout.count() / 1000.0, join(missing)));
  }
  if (!problems.empty()) return "refusing to start: " + join(problems);
  const auto not_ready =
      node_->wait_for_statuses(names, options_.discovery_timeout,
                               [](const idl::StatusMsg& s) { return s.state == "ready"; });
  if (!not_ready.empty()) {
    return fmt::format("refusing to start: not ready within {} s: {}",
                       options_.discovery_timeout.count() / 1000.0, join(not_ready));
  }
  if (!tick_writer_->wait_for_readers(static_cast<int>(names.size()), options_.discovery_timeout)) {
    return fmt::format("refusing to start: the tick topic matched {} of {} readers",
                       tick_writer_->matched_readers(), names.size());
  }
  spdlog::info("all {} processes ready, scenario hash {}", names.size(), scenario_.hash);
  return "";
}

int OrchestratorNode::run() {
  node_->publish_status("ready");
  if (const std::string err = handshake(); !err.empty()) {
    spdlog::error("{}", err);
    node_->publish_status("failed", err);
    send_control("abort");  // whoever did come up goes home
    return kHandshakeFailed;
  }
  const auto start = Clock::now();
  output::OutputDirectory out(options_.out_dir, scenario_, "run");
  std::string error;
  for (std::uint32_t r = 0; r < scenario_.runs.size() && error.empty(); ++r) {
    try {
      error = run_one(r, out);
    } catch (const std::exception& e) {
      error = fmt::format("run {} failed: {}", scenario_.runs[r].slug, e.what());
    }
  }
  out.summary().set("wall_ms", ms_between(start, Clock::now()));
  if (!error.empty()) {
    send_control("abort");
    spdlog::error("{}", error);
    node_->publish_status("failed", error);
    return kRunFailed;
  }
  {
    std::istringstream lines(out.finish(options_.plots));
    for (std::string line; std::getline(lines, line);) {
      if (!line.empty()) spdlog::warn("plots: {}", line);
    }
  }
  try {  // the theory is an addition: its failure must not fail a finished run
    const auto analyzed = analysis::finish_analysis(options_.out_dir, ran_, options_.plots);
    for (const auto& run : analyzed.summary["runs"]) {
      spdlog::info("theory: {}", analysis::theory_line(run));
    }
  } catch (const std::exception& e) {
    spdlog::warn("analysis of {} failed: {}", options_.out_dir.string(), e.what());
  }
  // Shutdown goes out last, once everything is on disk: a process that fails in its own
  // teardown cannot cost the run its results (the launcher then only warns).
  send_control("shutdown");
  runtime::arm_teardown_guard();
  node_->publish_status("done");
  spdlog::info("wrote {}", out.summary().path().string());
  // Leave the domain last, once the others have: Fast DDS 2.9 (Debian builds it with assertions)
  // aborted this process in its own teardown while it was still removing a hundred departing
  // participants ("GUID_t::unknown() != remote_participant->m_guid", PDP.cpp). Agents leave a
  // few ms apart; their tick readers unmatching says they are gone.
  const auto deadline = Clock::now() + std::chrono::seconds(10);
  while (tick_writer_->matched_readers() > 0 && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  return kOk;
}

void OrchestratorNode::send_control(const std::string& command) {
  idl::ControlMsg control;
  control.seq = ++control_seq_;
  control.command = command;
  if (!control_writer_->write(control)) spdlog::warn("control '{}' could not be written", command);
  // Reliable and transient-local; give the sample a moment to leave before this process goes.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
}

void OrchestratorNode::publish_tick(std::uint32_t run, const core::Schedule& schedule, int k) {
  idl::TickMsg tick;
  tick.run = run;
  tick.round = static_cast<std::uint32_t>(k);
  tick.t = schedule.t(k);
  tick.final = k == schedule.rounds();
  tick.t_next = tick.final ? tick.t : schedule.t(k + 1);
  if (!tick_writer_->write(tick)) spdlog::error("tick {} of run {} could not be written", k, run);
}

std::string OrchestratorNode::run_one(std::uint32_t index, output::OutputDirectory& out) {
  const core::RunSpec& spec = scenario_.runs[index];
  const int n = static_cast<int>(spec.agents.size());
  const core::Schedule schedule(spec.timing, spec.seed);
  const int rounds = schedule.rounds();
  output::RunRecorder& recorder = out.begin_run(spec);
  output::Progress progress(spec.slug, rounds, false);
  nlohmann::json injections = nlohmann::json::array();
  if (!options_.progress) progress.finish();

  std::map<int, InstantData> instants;
  auto instant = [&](int k) -> InstantData& {
    auto [it, fresh] = instants.try_emplace(k);
    if (fresh) it->second.reports.resize(static_cast<std::size_t>(n));
    return it->second;
  };
  int next_record = 0;
  const auto run_start = Clock::now();
  auto last_progress = run_start;
  // Tick(k) of a paced run waits for start + t_k / factor (lockstep: it goes out at once).
  int due_tick = -1;  ///< a paced tick waiting for its time, -1 = none
  auto due_at = [&](int k) {
    return run_start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                           (schedule.t(k) - schedule.t(0)) / options_.real_time_factor));
  };
  auto send_tick = [&](int k) {
    instant(k).tick_sent = Clock::now();
    publish_tick(index, schedule, k);
    last_progress = instant(k).tick_sent;
  };
  send_tick(0);

  auto complete = [&](int k) {
    auto it = instants.find(k);
    return it != instants.end() && it->second.received == n;
  };
  auto record_ready = [&]() {
    while (next_record <= rounds) {
      const int k = next_record;
      const bool last = k == rounds;
      if (!complete(k) || (!last && (!complete(k + 1) || !instants[k].report))) return;
      InstantData& d = instants[k];
      const InstantData* next = last ? &d : &instants[k + 1];
      output::InstantRecord rec;
      rec.k = k;
      rec.t = schedule.t(k);
      for (int i = 0; i < n; ++i) {
        const idl::AgentReportMsg& b = *d.reports[i];
        rec.agents.push_back({b.position, b.heading, next->reports[i]->reference,
                              spec.agents[static_cast<std::size_t>(i)].displacement});
      }
      if (!last) {
        rec.weights = d.report->h;
        rec.active_links = static_cast<int>(d.report->active_links);
        rec.hull_excess = d.report->hull_excess;
        rec.channel_events = static_cast<int>(d.report->events);
        rec.latency_ms = d.latency_ms;
        record_injections(d.report->injected, k, rec.t, injections);
      }
      recorder.record(rec);
      instants.erase(k);
      ++next_record;
      progress.update(std::min(next_record, rounds));
    }
  };

  while (next_record <= rounds) {
    if (runtime::stop_requested()) return "interrupted";
    auto wait = std::chrono::duration_cast<Clock::duration>(std::chrono::milliseconds(50));
    if (due_tick >= 0) {
      const auto until = due_at(due_tick) - Clock::now();
      if (until <= Clock::duration::zero()) {
        send_tick(due_tick);
        due_tick = -1;
      } else {
        wait = std::min(wait, until);
      }
    }
    auto event = inbox_.pop_for(std::chrono::duration_cast<std::chrono::milliseconds>(wait));
    const auto now = Clock::now();
    if (!event) {
      if (due_tick >= 0) continue;  // pacing, not a stall
      if (now - last_progress < options_.round_timeout) continue;
      std::vector<std::string> missing;
      auto it = instants.find(next_record);
      for (int i = 0; i < n; ++i) {
        if (it == instants.end() || !it->second.reports[i])
          missing.push_back("agent-" + std::to_string(i));
      }
      return fmt::format("run {} stalled at instant {}: nothing for {} s; no report from [{}]{}",
                         spec.slug, next_record, options_.round_timeout.count() / 1000.0,
                         join(missing), missing.empty() ? " (channel report missing)" : "");
    }
    last_progress = now;
    std::visit(core::Overloaded{
                   [&](const idl::AgentReportMsg& m) {
                     if (auto why = idl::reject_reason(
                             m, {n, {index, static_cast<std::uint32_t>(next_record)}, -1})) {
                       spdlog::warn("rejected agent report: {}", *why);
                       return;
                     }
                     if (m.run != index || static_cast<int>(m.round) > rounds) return;
                     InstantData& d = instant(static_cast<int>(m.round));
                     if (d.reports[m.agent]) return;  // duplicate
                     d.reports[m.agent] = m;
                     ++d.received;
                   },
                   [&](const idl::ChannelReportMsg& m) {
                     if (auto why = idl::reject_reason(
                             m, {n, {index, static_cast<std::uint32_t>(next_record)}, -1})) {
                       spdlog::warn("rejected channel report: {}", *why);
                       return;
                     }
                     if (m.run != index || static_cast<int>(m.round) >= rounds) return;
                     const int k = static_cast<int>(m.round);
                     InstantData& d = instant(k);
                     if (d.report) return;
                     d.report = m;
                     d.latency_ms = ms_between(d.tick_sent, now);
                     if (options_.real_time_factor > 0.0 && due_at(k + 1) > now) {
                       due_tick = k + 1;
                     } else {
                       send_tick(k + 1);
                     }
                   },
               },
               *event);
    record_ready();
  }
  // The last instant is recorded from the agents' reports; a paced final tick may still wait.
  if (due_tick >= 0) {
    std::this_thread::sleep_until(due_at(due_tick));
    send_tick(due_tick);
  }
  progress.finish();
  const double wall_ms = ms_between(run_start, Clock::now());
  nlohmann::json extra = {
      {"wall_ms", wall_ms}, {"dds_traffic", collect_traffic(index)}, {"injections", injections}};
  if (options_.real_time_factor > 0.0) extra["real_time_factor"] = options_.real_time_factor;
  const nlohmann::json summary = out.end_run(extra);
  add_to_record(index, injections);
  spdlog::info("{}: {} (MSE {:.3e} -> {:.3e}), {} rounds in {:.0f} ms, OTA {} vs node-to-node {}",
               spec.slug, summary["outcome"].get<std::string>(),
               summary["mse_initial"].get<double>(), summary["mse_final"].get<double>(), rounds,
               wall_ms, summary["transmissions"]["ota"].get<long long>(),
               summary["transmissions"]["node_to_node"].get<long long>());
  return "";
}

void OrchestratorNode::add_to_record(std::uint32_t run, const nlohmann::json& injections) {
  core::RunSpec& spec = ran_.runs[run];
  const std::filesystem::path base_dir = std::filesystem::path(process_.scenario).parent_path();
  for (const nlohmann::json& injection : injections) {
    try {  // the channel resolved it already; this only turns the document back into an event
      spec.channel.timeline.push_back(
          config::parse_channel_command(injection.at("event").dump(), spec, 0, base_dir));
    } catch (const std::exception& e) {
      spdlog::warn("{}: injection {} left out of scenario.json: {}", spec.slug, injection.dump(),
                   e.what());
    }
  }
  std::stable_sort(spec.channel.timeline.begin(), spec.channel.timeline.end(),
                   [](const auto& a, const auto& b) { return a.round < b.round; });
}

nlohmann::json OrchestratorNode::collect_traffic(std::uint32_t run) {
  const auto names = expected_names();
  const auto missing = node_->wait_for_statuses(
      names, std::chrono::milliseconds(5000), [run](const idl::StatusMsg& s) {
        if (s.state != "run-done") return false;
        const auto d = nlohmann::json::parse(s.detail, nullptr, false);
        return d.is_object() && d.value("run", -1) == static_cast<int>(run);
      });
  if (!missing.empty()) spdlog::warn("no traffic report of run {} from {}", run, join(missing));
  std::map<std::string, nlohmann::json> now;
  for (const auto& [name, status] : node_->statuses()) {
    if (status.state != "run-done") continue;
    const auto d = nlohmann::json::parse(status.detail, nullptr, false);
    if (d.is_object() && d.value("run", -1) == static_cast<int>(run)) now[name] = d["traffic"];
  }
  now["orchestrator"] = runtime::sent_traffic_json(node_->traffic());
  nlohmann::json by_topic = nlohmann::json::object();
  std::uint64_t samples = 0, bytes = 0;
  for (const auto& [name, traffic] : now) {
    const nlohmann::json before =
        last_traffic_.count(name) ? last_traffic_[name] : nlohmann::json::object();
    for (const auto& [topic, t] : traffic.items()) {
      const std::uint64_t s =
          t["samples"].get<std::uint64_t>() -
          before.value(topic, nlohmann::json::object()).value("samples", std::uint64_t{0});
      const std::uint64_t b =
          t["bytes"].get<std::uint64_t>() -
          before.value(topic, nlohmann::json::object()).value("bytes", std::uint64_t{0});
      auto& slot = by_topic[topic];
      if (slot.is_null()) slot = {{"samples", 0}, {"bytes", 0}};
      slot["samples"] = slot.value("samples", std::uint64_t{0}) + s;
      slot["bytes"] = slot.value("bytes", std::uint64_t{0}) + b;
      samples += s;
      bytes += b;
    }
    last_traffic_[name] = traffic;
  }
  return {{"by_topic", by_topic},
          {"samples", samples},
          {"bytes", bytes},
          {"complete", missing.empty()}};
}

}  // namespace otaform::orchestrator
