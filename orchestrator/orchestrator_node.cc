#include "orchestrator/orchestrator_node.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <optional>
#include <set>
#include <thread>
#include <variant>

#include "analysis/finish_output.h"
#include "analysis/scenario_record.h"
#include "config/channel_command.h"
#include "core/backoff.h"
#include "core/overloaded.h"
#include "idl/agent_ids.h"
#include "idl/topics.h"
#include "idl/validate.h"
#include "orchestrator/handshake.h"
#include "orchestrator/instant_assembler.h"
#include "orchestrator/rejoin_answers.h"
#include "orchestrator/run_summary.h"
#include "orchestrator/stall_watch.h"
#include "orchestrator/tick_clock.h"
#include "output/progress.h"
#include "runtime/agent_readers.h"
#include "runtime/exit_codes.h"

namespace otaform::orchestrator {
namespace {

double ms_between(std::chrono::steady_clock::time_point a,
                  std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

const char* clock_name(runtime::ClockMode mode) {
  switch (mode) {
    case runtime::ClockMode::kPaced:
      return "paced";
    case runtime::ClockMode::kDeadline:
      return "deadline";
    case runtime::ClockMode::kLockstep:
      break;
  }
  return "lockstep";
}

}  // namespace

OrchestratorNode::OrchestratorNode(const runtime::ProcessOptions& process,
                                   OrchestratorOptions options)
    : process_(process), options_(std::move(options)), scenario_(process.load()), ran_(scenario_) {
  node_ = std::make_unique<idl::Participant>(
      process_.participant(scenario_, "orchestrator", idl::kRoleOrchestrator, -1));
  joined_ = Clock::now();
  tick_writer_ = &node_->create_writer<idl::TickMsg>();
  control_writer_ = &node_->create_writer<idl::ControlMsg>();
  restore_writer_ = &node_->create_writer<idl::AgentRestoreMsg>();
  channel_restore_writer_ = &node_->create_writer<idl::ChannelRestoreMsg>();
  // A sample of several agents' reports (one agent process's) is taken apart here.
  runtime::read_agents<idl::AgentReportMsg>(
      *node_, core::max_agents(scenario_),
      [this](const idl::AgentReportMsg& m) { inbox_.push_all(idl::entries_of(m)); }, impostors_);
  node_->create_reader<idl::ChannelReportMsg>(
      [this](const idl::ChannelReportMsg& m) { inbox_.push(m); });
  if (!options_.ros2_namespace.empty()) {
    ros2_ = std::make_unique<idl::Ros2Node>(*node_, options_.ros2_namespace);
    formation_writer_ = &ros2_->create_writer<idl::ros2::PoseArrayMsg>(idl::ros2::kFormationName);
    spdlog::info("ros2: the formation on {} on domain {} (the ROS 2 domain)",
                 formation_writer_->topic(), node_->domain());
  }
}

void OrchestratorNode::publish_formation(const output::InstantRecord& instant) {
  if (formation_writer_ == nullptr) return;
  idl::ros2::PoseArrayMsg msg;
  msg.header.stamp = idl::ros2::stamp_of(instant.t);
  msg.header.frame_id = idl::ros2::kWorldFrame;
  for (const output::AgentSample& a : instant.agents) {
    msg.poses.push_back(idl::ros2::planar_pose(a.position, a.heading));
  }
  formation_writer_->write(msg);
}

std::vector<std::string> OrchestratorNode::discover(const std::vector<std::string>& names,
                                                    std::optional<runtime::Refusal>& conflict) {
  // Participants already on the domain announce themselves within a few ms of our joining; give
  // them that before concluding that no one else is here (it costs nothing while the processes
  // of this deployment start).
  constexpr auto kSettle = std::chrono::milliseconds(250);
  const idl::PeerIdentity& self = node_->identity();
  const auto deadline = Clock::now() + options_.discovery_timeout;
  std::set<std::string> told;  // namesakes elsewhere already logged
  for (;;) {
    std::vector<std::string> missing =
        node_->wait_for_statuses(names, std::chrono::milliseconds(50));
    const auto peers = node_->peers();
    conflict = runtime::orchestrator_refusal(self, peers, node_->domain(), options_.share_domain);
    if (conflict) return missing;
    for (const std::string& name : names) {  // a Status, and the participant's identity too
      const bool here = std::any_of(peers.begin(), peers.end(), [&](const idl::PeerIdentity& p) {
        return p.deployment == self.deployment && idl::claims(p, name);
      });
      if (!here && std::find(missing.begin(), missing.end(), name) == missing.end()) {
        missing.push_back(name);
      }
    }
    if (missing.empty() && Clock::now() - joined_ >= kSettle) return missing;
    if (Clock::now() >= deadline || runtime::stop_requested()) return missing;
    if (!options_.share_domain) {
      for (const idl::PeerIdentity& p : runtime::namesakes_elsewhere(self, peers, missing)) {
        if (!told.insert(p.name).second) continue;
        spdlog::warn(
            "{} is on the domain in another deployment (scenario hash {}): started with "
            "another scenario or --deployment-id? Waiting for this deployment's {}",
            idl::describe(p), p.scenario_hash, p.name);
      }
    }
    if (missing.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::optional<runtime::Refusal> OrchestratorNode::handshake() {
  const auto names = expected_names(core::max_agents(scenario_));
  const idl::PeerIdentity& self = node_->identity();
  spdlog::info("waiting for {} processes (timeout {} s) on domain {}, deployment {}", names.size(),
               options_.discovery_timeout.count() / 1000.0, node_->domain(),
               idl::deployment_id_hex(self.deployment));
  const auto refused = [](const std::string& why, bool abort = true) {
    return runtime::Refusal{"refusing to start: " + why, abort};
  };
  std::optional<runtime::Refusal> conflict;
  const auto missing = discover(names, conflict);
  if (conflict) return refused(conflict->reason, conflict->abort_deployment);
  if (runtime::stop_requested()) {  // e.g. the launcher stops it: a process stepped back
    return refused("interrupted during the start-up handshake (" + std::to_string(missing.size()) +
                   " process(es) not ready yet)");
  }
  Discovered found{names, missing, node_->statuses(), {}};
  // Missing here but on the domain in another deployment: started with another scenario file
  // (its hash derives another deployment id) or another --deployment-id. (Not when the domain is
  // shared on purpose: the other deployment has namesakes of its own.)
  if (!options_.share_domain) {
    found.elsewhere = runtime::namesakes_elsewhere(self, node_->peers(), missing);
  }
  if (const std::string why =
          handshake_refusal(found, scenario_.hash, process_.scenario, self.deployment,
                            options_.discovery_timeout.count() / 1000.0);
      !why.empty()) {
    return refused(why);
  }
  const auto not_ready =
      node_->wait_for_statuses(names, options_.discovery_timeout,
                               [](const idl::StatusMsg& s) { return s.state == "ready"; });
  if (!not_ready.empty()) {
    return refused(fmt::format("not ready within {} s: {}",
                               options_.discovery_timeout.count() / 1000.0, names_text(not_ready)));
  }
  // One Tick reader per process, however many agents it hosts.
  const auto processes = static_cast<int>(runtime::processes_holding(self, node_->peers(), names));
  if (!tick_writer_->wait_for_readers(processes, options_.discovery_timeout)) {
    return refused(fmt::format("the tick topic matched {} of {} readers",
                               tick_writer_->matched_readers(), processes));
  }
  // And this side's readers know every writer (idl::Participant::matched_writers says why): an
  // AgentReport(0) sent before would wait for a lost EDP announcement's repair (seconds under
  // packet loss) and could stall round 0 past the round timeout.
  const auto agent_processes = static_cast<int>(runtime::agent_processes(self, node_->peers()));
  const auto readers_matched = [&] {
    return node_->matched_writers(idl::Topic::kAgentReport) >= agent_processes &&
           node_->matched_writers(idl::Topic::kChannelReport) >= 1;
  };
  const auto deadline = Clock::now() + options_.discovery_timeout;
  for (core::Backoff backoff; !readers_matched(); backoff.pause()) {
    if (Clock::now() > deadline) {
      return refused(fmt::format(
          "the reports' readers matched {} of {} agent processes and {} channel service",
          node_->matched_writers(idl::Topic::kAgentReport), agent_processes,
          node_->matched_writers(idl::Topic::kChannelReport)));
    }
  }
  if (formation_writer_ != nullptr && options_.ros2_wait_subscribers &&
      !formation_writer_->wait_for_readers(1, options_.discovery_timeout)) {
    return refused(fmt::format("no ROS 2 subscriber of {} within {} s (--ros2-wait-subscribers)",
                               formation_writer_->topic(),
                               options_.discovery_timeout.count() / 1000.0));
  }
  // Whoever joined while this deployment got ready (the check above ran before).
  if (auto late = runtime::orchestrator_refusal(self, node_->peers(), node_->domain(),
                                                options_.share_domain)) {
    return refused(late->reason, late->abort_deployment);
  }
  for (const idl::PeerIdentity& other : runtime::other_deployments(self, node_->peers())) {
    spdlog::warn("sharing DDS domain {} with deployment {} ({}): neither sees the other's samples",
                 node_->domain(), idl::deployment_id_hex(other.deployment), idl::describe(other));
  }
  spdlog::info("all {} processes ready{}, scenario hash {}", processes,
               processes == static_cast<int>(names.size())
                   ? std::string()
                   : fmt::format(" ({} agents and the channel service)", names.size() - 1),
               scenario_.hash);
  return std::nullopt;
}

int OrchestratorNode::run() {
  const auto deployment = [this] {  // the others seen so far included
    return deployment_json(node_->deployment(), node_->domain(), node_->foreign_deployments(),
                           node_->foreign_participants());
  };
  node_->publish_status("ready");
  if (const auto refusal = handshake()) {
    spdlog::error("{}", refusal->reason);
    // Whoever of this deployment did come up goes home; but not when the deployment belongs to
    // an orchestrator that came first: its processes are running its run.
    if (refusal->abort_deployment) {
      node_->publish_status("failed", refusal->reason);
      send_control("abort");
      try {  // the output directory says so too
        output::OutputDirectory refused(options_.out_dir, scenario_, "run");
        refused.fail("refused", {{"reason", refusal->reason}, {"process", "orchestrator"}});
      } catch (const std::exception& e) {
        spdlog::error("could not record the refusal in {}: {}", options_.out_dir.string(),
                      e.what());
      }
    }
    return runtime::kExitRefused;
  }
  const auto start = Clock::now();
  output::OutputDirectory out(options_.out_dir, scenario_, "run");
  out.record_mcap(options_.mcap);
  out.stream_to(options_.live);
  out.summary().set("deployment", deployment());
  // From joining the domain to every process ready and matched: the deployment's discovery time.
  out.summary().set("discovery_ms", ms_between(joined_, start));
  analysis::write_scenario_record(options_.out_dir, scenario_);  // what runs, before it runs
  std::string error;
  for (std::uint32_t r = 0; r < scenario_.runs.size() && error.empty(); ++r) {
    try {
      error = run_one(r, out);
    } catch (const std::exception& e) {
      error = fmt::format("run {} failed: {}", scenario_.runs[r].slug, e.what());
    }
  }
  const double wall_ms = ms_between(start, Clock::now());
  // Each of these rewrites summary.json: on a full disk they fail as the run did. A run that failed
  // is recorded first (its own error, not summary.json's), then gets them if it can.
  const auto finish_summary = [&] {
    out.summary().set("wall_ms", wall_ms);
    out.summary().set("deployment", deployment());  // the others seen while it ran too
  };
  if (error.empty()) {
    try {
      finish_summary();
      analysis::finish_output(out, ran_, options_.plots);
      // Nothing is left to record, and the teardown below may end this process before `out` is
      // destroyed (the teardown guard, an abort inside Fast DDS): the reserve goes now.
      output::release_reserve(out.dir());
    } catch (const std::exception& e) {  // a file that cannot be written: the deployment failed
      error = fmt::format("the end of the deployment failed: {}", e.what());
    }
  }
  if (!error.empty()) {
    // On disk first: a send may block now (over shm, a second per attempt to the port of a
    // process killed while it held the port's lock), and SIGTERM's deadline may end this process.
    spdlog::error("{}", error);
    analysis::record_failure(out, ran_, interrupted_ ? "interrupted" : "failed",
                             {{"reason", error}, {"process", "orchestrator"}});
    try {
      finish_summary();
    } catch (const std::exception& e) {
      spdlog::error("could not add wall_ms and the deployment to {}: {}",
                    out.summary().path().string(), e.what());
    }
    send_control("abort");
    node_->publish_status("failed", error);
    return interrupted_ ? runtime::kExitInterrupted : runtime::kExitFailed;
  }
  // Shutdown goes out last, once everything is on disk: a process that fails in its own
  // teardown cannot cost the run its results (the launcher then only warns).
  send_control("shutdown");
  runtime::arm_teardown_guard();
  node_->publish_status("done");
  // Leave the domain last, once the others have: Fast DDS 2.9 (Debian builds it with assertions)
  // aborted this process in its own teardown while it was still removing a hundred departing
  // participants ("GUID_t::unknown() != remote_participant->m_guid", PDP.cpp). Agents leave a
  // few ms apart; their tick readers unmatching says they are gone.
  const auto deadline = Clock::now() + std::chrono::seconds(10);
  while (tick_writer_->matched_readers() > 0 && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  return runtime::kExitOk;
}

void OrchestratorNode::send_control(const std::string& command) {
  idl::ControlMsg control;
  control.seq = ++control_seq_;
  control.command = command;
  if (!control_writer_->write(control)) spdlog::warn("control '{}' could not be written", command);
  // Reliable and transient-local; give the sample a moment to leave before this process goes.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
}

double OrchestratorNode::slot_deadline(const core::Schedule& schedule, int k) const {
  if (options_.clock != runtime::ClockMode::kDeadline) return 0.0;
  if (options_.slot_deadline_s > 0.0) return options_.slot_deadline_s;
  return half_period(schedule, k, options_.real_time_factor,
                     runtime::ClockOptions::kMinSlotDeadline);
}

void OrchestratorNode::answer_rejoins(std::uint32_t run, const core::Schedule& schedule,
                                      const InstantAssembler& assembler,
                                      const std::vector<LastReport>& last, ProcessPlaces& places,
                                      PendingRestarts& restarts) {
  const bool deadline = options_.clock == runtime::ClockMode::kDeadline;
  const auto now = Clock::now();
  const auto send = core::Overloaded{
      [this](const idl::AgentRestoreMsg& m) { return restore_writer_->write(m); },
      [this](const idl::ChannelRestoreMsg& m) { return channel_restore_writer_->write(m); }};
  for (const auto& [name, status] : node_->statuses()) {
    const auto nonce = rejoin_nonce(status);
    if (!nonce) continue;
    const RejoinKey key{name, *nonce};
    if (rejoins_.answered(key)) {
      if (const auto* again = rejoins_.resend_due(key, now)) {
        std::visit(send, *again);
        spdlog::info("{} still rejoining: its answer again", name);
      }
      continue;
    }
    const bool channel = status.role == idl::kRoleChannel;
    if (!channel && status.role != idl::kRoleAgent) continue;
    const int i = status.id;
    const bool known = !channel && i >= 0 && i < static_cast<int>(last.size());
    if (known) places.set_departed(i, assembler.departed(i));
    const Place place = channel ? Place::of_channel() : Place::of_agent(i);
    const RejoinDecision decision = places.ask(place, key, now);
    if (decision.verdict == RejoinVerdict::kWait) {
      if (rejoins_.first_wait(key)) spdlog::info("{} asks to rejoin: {}", name, decision.reason);
      continue;
    }
    RejoinAnswers::Answer answer;
    if (channel) {
      const auto m = channel_restore_answer(
          run, *nonce, decision, assembler.first_unreported_round(), assembler.reported_events());
      if (m.accepted) {
        restarts.accepted(place, restart_record(m, schedule));
        spdlog::warn("a channel service (pid {}) takes over run {} at round {}", status.pid,
                     scenario_.runs[run].slug, m.round);
      } else {
        spdlog::warn("refused the rejoin of the channel service (pid {}): {}", status.pid,
                     m.reason);
      }
      answer = m;
    } else {
      const LastReport none;
      const LastReport& from = known ? last[static_cast<std::size_t>(i)] : none;
      const auto m =
          agent_restore_answer(run, *nonce, i, decision, from ? &*from : nullptr, deadline);
      if (m.accepted) {
        if (auto record = restart_record(m)) restarts.accepted(place, *record);
        spdlog::warn("agent {} rejoins run {} from its report of round {} (t = {}){}", i,
                     scenario_.runs[run].slug, m.round, m.t, deadline ? ", at the next tick" : "");
      } else {
        spdlog::warn("refused the rejoin of {} (pid {}): {}", name, status.pid, m.reason);
      }
      answer = m;
    }
    if (!std::visit(send, answer)) spdlog::error("the answer to {}'s rejoin failed", name);
    rejoins_.sent(key, std::move(answer), now);
  }
}

void OrchestratorNode::publish_tick(std::uint32_t run, const core::Schedule& schedule, int k) {
  idl::TickMsg tick =
      idl::scheduled_tick(run, static_cast<std::uint32_t>(k), schedule, slot_deadline(schedule, k));
  tick.agent_lease = tick.slot_deadline > 0.0 ? options_.agent_lease_s : 0.0;
  if (!tick_writer_->write(tick)) spdlog::error("tick {} of run {} could not be written", k, run);
}

std::string OrchestratorNode::run_one(std::uint32_t index, output::OutputDirectory& out) {
  const core::RunSpec& spec = scenario_.runs[index];
  const int n = static_cast<int>(spec.agents.size());
  const core::Schedule schedule(spec.timing, spec.seed);
  output::RunRecorder& recorder = out.begin_run(spec);
  output::Progress progress(spec.slug, schedule.rounds(), false);
  if (!options_.progress) progress.finish();
  InstantAssembler assembler(spec, index, schedule);
  const bool deadline = options_.clock == runtime::ClockMode::kDeadline;
  TickClock clock(schedule, options_.real_time_factor, deadline);
  std::vector<double> jitter_ms;  // tick sent - tick due (paced and deadline clocks)
  jitter_ms.reserve(static_cast<std::size_t>(schedule.rounds()) + 1);

  const auto run_start = Clock::now();
  clock.start(run_start);
  // Lockstep and paced clocks, --on-fault continue: a lost agent may come back.
  StallWatch watch(options_.round_timeout,
                   options_.continue_on_fault && !deadline
                       ? std::optional<StallWatch::Duration>(options_.rejoin_timeout)
                       : std::nullopt,
                   run_start);
  std::vector<LastReport> last(static_cast<std::size_t>(n));
  // Who holds each place of the run (the channel, every agent): the fault policy's state.
  ProcessPlaces places(n, {options_.continue_on_fault, options_.agent_lease_s, deadline},
                       run_start);
  PendingRestarts restarts;  // lockstep and paced rejoins that took their place
  auto last_rejoin_check = run_start;
  auto send_due_ticks = [&] {
    while (const auto k = clock.take_due(Clock::now())) {
      publish_tick(index, schedule, *k);
      const auto sent = Clock::now();
      if (!deadline) watch.progress(sent);  // a deadline clock ticks whatever comes back
      assembler.tick_sent(*k, sent);
      if (options_.real_time_factor > 0.0) jitter_ms.push_back(ms_between(clock.due_at(*k), sent));
    }
  };
  // A run that fails part-way still leaves in DIR/scenario.json what it recorded (injections,
  // departures, missed slots up to the instants on disk), so the simulator replays those.
  const auto failed = [&](std::string why) {
    add_to_record(index, assembler.injections(), assembler.observed());
    return why;
  };
  // Until every instant is recorded and the last tick (a paced one may wait for its time) is out.
  while (!assembler.done() || !clock.all_sent()) {
    if (runtime::stop_requested()) {
      interrupted_ = true;
      return failed("run " + spec.slug + " interrupted (SIGINT or SIGTERM) at instant " +
                    std::to_string(assembler.next_instant()));
    }
    send_due_ticks();
    auto wait = std::chrono::duration_cast<Clock::duration>(std::chrono::milliseconds(50));
    if (const auto due = clock.next_due()) wait = std::clamp(*due - Clock::now(), {}, wait);
    const auto event = inbox_.pop_for(wait);  // to the microsecond: a fast clock does not spin
    const auto now = Clock::now();
    // Every rejoin gets an answer, a refusal under --on-fault abort included.
    if (now - last_rejoin_check >= std::chrono::milliseconds(100)) {
      last_rejoin_check = now;
      answer_rejoins(index, schedule, assembler, last, places, restarts);
    }
    if (!event) {
      const StallWatch::Verdict verdict = watch.silent(now, !deadline && clock.next_due());
      if (verdict == StallWatch::Verdict::kAwaitingRejoinNow) {
        spdlog::warn(
            "run {} waits at instant {} ({}): up to {} s for a lost agent or channel "
            "service to rejoin (otaform host --roles agents=I or channel --rejoin, "
            "with this deployment's options)",
            spec.slug, assembler.next_instant(), assembler.missing(),
            options_.rejoin_timeout.count() / 1000.0);
      }
      if (verdict != StallWatch::Verdict::kStalled) continue;
      return failed(fmt::format(
          "run {} stalled at instant {}: nothing for {} s; {}", spec.slug, assembler.next_instant(),
          std::chrono::duration<double>(watch.stall_after()).count(), assembler.missing()));
    }
    watch.progress(now);
    if (const auto* report = std::get_if<idl::AgentReportMsg>(&*event);
        report != nullptr && report->run == index && report->agent >= 0 && report->agent < n &&
        !idl::reject_reason(*report, {n, {}, -1})) {
      LastReport& latest = last[static_cast<std::size_t>(report->agent)];
      if (!latest || latest->round < report->round) latest = *report;
      if (places.reported(Place::of_agent(report->agent), now)) {
        restarts.took_place(Place::of_agent(report->agent));
      }
    }
    if (std::holds_alternative<idl::ChannelReportMsg>(*event) &&
        places.reported(Place::of_channel(), now)) {
      restarts.took_place(Place::of_channel());
    }
    const idl::ReceiveContext context{
        n, {index, static_cast<std::uint32_t>(assembler.next_instant())}, -1};
    const ReportIntake intake =
        std::visit([&](const auto& m) { return take_report(m, assembler, context, now); }, *event);
    if (intake.rejected) spdlog::warn("rejected {}", *intake.rejected);
    if (intake.completes) {
      clock.round_complete(*intake.completes);
      send_due_ticks();  // Tick(k+1) first: the agents integrate while instant k is written
    }
    while (const auto ready = assembler.pop_ready()) {
      for (const LogLine& line : injection_lines(*ready)) {
        if (line.warning) {
          spdlog::warn("{}", line.text);
        } else {
          spdlog::info("{}", line.text);
        }
      }
      recorder.record(ready->record);
      publish_formation(ready->record);
      progress.update(std::min(assembler.next_instant(), schedule.rounds()));
    }
  }
  progress.finish();
  const ClockRecord clocked{clock_name(options_.clock), options_.real_time_factor,
                            std::move(jitter_ms), deadline, options_.slot_deadline_s};
  const double wall_ms = ms_between(run_start, Clock::now());  // before the traffic reports
  const nlohmann::json extra =
      run_extra(assembler, wall_ms, collect_traffic(index, departed_names(assembler, n)),
                restarts.restarts(), clocked);
  const nlohmann::json summary = out.end_run(extra);
  add_to_record(index, assembler.injections(), assembler.observed());
  analysis::log_run_summary(summary);
  return "";
}

void OrchestratorNode::add_to_record(std::uint32_t run, const nlohmann::json& injections,
                                     const std::vector<core::ChannelEvent>& observed) {
  for (const std::string& why :
       add_recorded_events(ran_.runs[run], injections, observed,
                           std::filesystem::path(process_.scenario).parent_path())) {
    spdlog::warn("{}", why);
  }
}

nlohmann::json OrchestratorNode::collect_traffic(std::uint32_t run,
                                                 const std::vector<std::string>& gone) {
  const auto names = reporting(expected_names(core::max_agents(scenario_)), gone);
  // 5 s, or 2 ms an agent: a 10 000-agent deployment's 40 processes on two cores take longer.
  const auto patience =
      std::chrono::milliseconds(std::max<long long>(5000, 2LL * core::max_agents(scenario_)));
  const auto missing = node_->wait_for_statuses(names, patience, [run](const idl::StatusMsg& s) {
    return run_done_traffic(s, run).has_value();
  });
  if (!missing.empty())
    spdlog::warn("no traffic report of run {} from {}", run, names_text(missing));
  std::map<std::string, nlohmann::json> now;
  for (const auto& [name, status] : node_->statuses()) {
    if (auto traffic = run_done_traffic(status, run)) now[name] = std::move(*traffic);
  }
  now["orchestrator"] = runtime::sent_traffic_json(node_->traffic());
  nlohmann::json traffic = traffic_.run(now);
  traffic["complete"] = missing.empty();
  return traffic;
}

}  // namespace otaform::orchestrator
