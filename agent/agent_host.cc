#include "agent/agent_host.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <utility>

#include "core/backoff.h"
#include "core/overloaded.h"
#include "idl/agent_ids.h"
#include "idl/validate.h"
#include "runtime/rejoin.h"
#include "runtime/secured_join.h"

namespace otaform::agent {

AgentHost::AgentHost(const runtime::ProcessOptions& options, std::vector<int> ids, bool rejoin,
                     const std::string& option, const runtime::Ros2Options& ros2, bool on_robot)
    : ids_(std::move(ids)), scenario_(options.load()), ros2_options_(ros2), on_robot_(on_robot) {
  if (ids_.empty()) throw std::invalid_argument(option + " names no agent, expected at least one");
  for (std::size_t r = 0; r < scenario_.runs.size(); ++r) {
    const auto n = scenario_.runs[r].agents.size();
    for (const int id : ids_) {
      if (id >= 0 && static_cast<std::size_t>(id) < n) continue;
      const std::string expected = "expected 0 <= id < " + std::to_string(n) + " (agents of run '" +
                                   scenario_.runs[r].slug + "')";
      throw std::invalid_argument(ids_.size() == 1
                                      ? option + " = " + std::to_string(id) + ", " + expected
                                      : option + " = " + idl::agent_ids_text(ids_) + ": agent " +
                                            std::to_string(id) + " is out of range, " + expected);
    }
  }
  participant_options_ = options.participant(scenario_, idl::agents_process_name(ids_),
                                             idl::kRoleAgent, ids_.size() == 1 ? ids_.front() : -1);
  if (ids_.size() > 1) participant_options_.agents = ids_;
  // In place of a killed process: not its participant id, whose ports the others still hold.
  participant_options_.fresh_participant_id = rejoin;
  for (const int id : ids_) {
    agents_.push_back(std::make_unique<AgentNode>(scenario_, id, rejoin, ros2, on_robot));
  }
  join();
}

AgentHost::~AgentHost() {
  for (const auto& a : agents_) a->detach_ros2();
  node_.reset();
}

std::string AgentHost::who() const {
  return ids_.size() == 1 ? "agent " + std::to_string(ids_.front())
                          : "agents " + idl::agent_ids_text(ids_);
}

AgentNode* AgentHost::agent(int id) {
  const auto it = std::lower_bound(agents_.begin(), agents_.end(), id,
                                   [](const auto& a, int wanted) { return a->id() < wanted; });
  return it != agents_.end() && (*it)->id() == id ? it->get() : nullptr;
}

void AgentHost::attach_agents() {
  // The last agent's run-done Status counts the whole process's traffic (the others' count none,
  // so the orchestrator's sum over names counts it once): dispatch() sends it last.
  for (const auto& a : agents_) {
    a->attach(*node_, *outbox_, a == agents_.back(), lifecycle_,
              [this](AgentNode::Event e) { inbox_.push(std::move(e)); });
  }
}

std::string AgentHost::ros2_missing() const {
  std::string missing;
  for (const auto& a : agents_) {
    const std::string m = a->ros2_missing();
    if (!m.empty()) missing += (missing.empty() ? "" : "; ") + m;
  }
  return missing;
}

void AgentHost::join() {
  for (const auto& a : agents_) a->detach_ros2();  // its endpoints live on the participant
  node_.reset();  // the participant of an attempt that did not match leaves first
  node_ = std::make_unique<idl::Participant>(participant_options_);
  broadcast_writer_ = &node_->create_writer<idl::BroadcastMsg>();
  report_writer_ = &node_->create_writer<idl::AgentReportMsg>();
  outbox_ = std::make_unique<Outbox>(*broadcast_writer_, *report_writer_);
  const bool rejoining = std::any_of(agents_.begin(), agents_.end(),
                                     [](const auto& a) { return a->rejoin_nonce().has_value(); });
  // An agent that integrates its own model acts on few Ticks (a run's start and end, the deadline
  // clock's): it is not woken for the others. On a robot it takes every one (sync latest).
  idl::ReaderOptions ticks;
  ticks.agent_ticks = !on_robot_;
  runtime::follow_clock<idl::AgentRestoreMsg>(
      *node_, lifecycle_, rejoining, [this](const auto& m) { inbox_.push(m); }, ticks);
  // Each hosted receiver's aggregates (or link messages) only, filtered on the writer side.
  // One reader per contiguous range of them: at n = 50 and K = 5 or 25 rounds took 2-4x less
  // than with one reader per agent (bench/README.md, scale_bench).
  const bool node_to_node = core::any_node_to_node(scenario_);
  for (const auto& [first, last] : idl::id_ranges(ids_)) {
    idl::ReaderOptions own;
    if (first == last) {
      own.receiver = first;
    } else {
      own.receivers = std::make_pair(first, last);
    }
    node_->create_reader<idl::AggregateMsg>([this](const idl::AggregateMsg& m) { inbox_.push(m); },
                                            own);
    // Link messages only where a run is node to node: one endpoint less per process to
    // discover (the channel waits for link readers only then).
    if (node_to_node) {
      node_->create_reader<idl::LinkMsg>([this](const idl::LinkMsg& m) { inbox_.push(m); }, own);
    }
  }
  node_->create_reader<idl::ControlMsg>(
      [this](const idl::ControlMsg& m) { lifecycle_.on_control(m); });
  attach_agents();
  for (const auto& a : agents_) a->publish_status("starting");
}

void AgentHost::dispatch(const AgentNode::Event& event) {
  outbox_->hold();
  deliver(event);
  outbox_->flush();
  // Each agent's run-done once its final instant is out; the carrier of the process's traffic
  // last, once all the others' are, so that it counts every sample of the run.
  const bool others_done = std::all_of(agents_.begin(), agents_.end() - 1, [](const auto& a) {
    return a->run_done_sent() || a->run_done_due();
  });
  for (const auto& a : agents_) {
    if (a->run_done_due() && (a != agents_.back() || others_done)) a->publish_run_done();
  }
}

void AgentHost::deliver(const AgentNode::Event& event) {
  if (std::holds_alternative<idl::TickMsg>(event)) {
    for (const auto& a : agents_) a->handle(event);
    return;
  }
  if (const auto* batch = std::get_if<idl::AggregateMsg>(&event); batch && !batch->next.empty()) {
    // The aggregates of several receivers in one sample: each hosted one's goes to its agent
    // (which checks it as its own); the sample's structure is checked here, once.
    if (auto why = idl::reject_reason(*batch, {core::max_agents(scenario_), {}, -1})) {
      ++rejected_;
      spdlog::warn("{}: rejected aggregates of receivers {}..{}: {}", who(), batch->receiver,
                   batch->last(), *why);
      return;
    }
    for (const auto& a : agents_) {
      if (a->id() >= batch->receiver && a->id() <= batch->last()) {
        a->handle(idl::aggregate_of(*batch, a->id()));
      }
    }
    return;
  }
  const int id = std::visit(
      core::Overloaded{[](const idl::TickMsg&) { return -1; },
                       [](const idl::AggregateMsg& m) { return static_cast<int>(m.receiver); },
                       [](const idl::LinkMsg& m) { return static_cast<int>(m.receiver); },
                       [](const idl::AgentRestoreMsg& m) { return static_cast<int>(m.agent); },
                       [](const AgentNode::Odometry& m) { return m.agent; }},
      event);
  if (AgentNode* a = agent(id)) {
    a->handle(event);
    return;
  }
  // Every rejoining process reads every answer; otherwise the readers' filters let through only
  // the hosted receivers' samples (and an agent whose rejoin was refused is no longer hosted).
  if (std::holds_alternative<idl::AgentRestoreMsg>(event)) return;
  ++misdelivered_;
  spdlog::debug("{}: dropped a sample for agent {}, which this process does not host", who(), id);
}

std::optional<int> AgentHost::rejoin() {
  const auto awaiting = [this] {
    return std::any_of(agents_.begin(), agents_.end(),
                       [](const auto& a) { return a->rejoin_nonce().has_value(); });
  };
  const auto announce = [this] {
    for (const auto& a : agents_) {
      if (a->rejoin_nonce())
        a->publish_status("rejoining", runtime::rejoin_detail(*a->rejoin_nonce()));
    }
  };
  if (const auto code = runtime::await_rejoin_answer(
          *node_, lifecycle_, inbox_, who(), announce,
          [this](const AgentNode::Event& e) { dispatch(e); }, [&] { return !awaiting(); })) {
    return code;
  }
  // The refused ones (logged) take no part: the orchestrator holds them for another process.
  const auto before = agents_.size();
  agents_.erase(
      std::remove_if(agents_.begin(), agents_.end(), [](const auto& a) { return !a->in_run(); }),
      agents_.end());
  if (agents_.empty()) return runtime::kExitRefused;
  if (agents_.size() < before) {
    spdlog::warn("{}: {} of {} agents taken back, serving those", who(), agents_.size(), before);
  }
  attach_agents();
  return std::nullopt;
}

int AgentHost::run() {
  // Ready once the channel and the orchestrator read this process's broadcasts: a sample
  // written before its reader matched would be lost (volatile topic) and stall round 0.
  // A second process of this deployment with one of its names (a stray started by hand) steps
  // back, before it takes part if it can tell by then (the participants already on the domain
  // are usually discovered by the time the writers match), else as soon as it can
  // (Lifecycle::serve).
  // With ROS 2 on a robot, also once the robot is there: a command or odometry sent before its
  // endpoints match would be lost (ROS 2 topics are volatile) and the run would wait for it.
  // With --ros2-wait-subscribers, also once the poses and references have a subscriber.
  runtime::SecuredJoin attempts(node_->secure(), who());
  // Said after a second, then every 5 s.
  auto robot_told = std::chrono::steady_clock::now() - std::chrono::seconds(4);
  // Polled with a backoff up to 100 ms, as the channel does (core/backoff.h says why).
  // (Waiting on the broadcast writer alone spun once the channel had matched it but the
  // orchestrator not yet the report writer: at n = 100 the agents' wait for their matches kept
  // both cores busy and slowed the very discovery it waited for.)
  // Both sides of each match (idl::Participant::matched_writers says why): the channel and the
  // orchestrator read this process's writers, and its readers (Tick, Control, each range's
  // Aggregate and Link) know their writers.
  core::Backoff backoff;
  const auto ranges = static_cast<int>(idl::id_ranges(ids_).size());
  const bool node_to_node = core::any_node_to_node(scenario_);
  const auto ready = [this, ranges, node_to_node] {
    return broadcast_writer_->matched_readers() > 0 && report_writer_->matched_readers() > 0 &&
           node_->matched_writers(idl::Topic::kTick) > 0 &&
           node_->matched_writers(idl::Topic::kControl) > 0 &&
           node_->matched_writers(idl::Topic::kAggregate) >= ranges &&
           (!node_to_node || node_->matched_writers(idl::Topic::kLink) >= ranges) &&
           ros2_missing().empty();
  };
  while (!ready()) {
    if (lifecycle_.stopping()) return lifecycle_.exit_code();
    if (ros2_options_.on() &&
        std::chrono::steady_clock::now() - robot_told > std::chrono::seconds(5)) {
      if (const std::string missing = ros2_missing(); !missing.empty()) {
        spdlog::info("{}: waiting for ROS 2 peers: {}", who(), missing);
      }
      robot_told = std::chrono::steady_clock::now();
    }
    if (lifecycle_.name_taken()) return runtime::kExitRefused;
    if (attempts.due(broadcast_writer_->matched_readers() == 0 ? "the channel service"
                                                               : "the orchestrator")) {
      join();
      backoff.reset();
    }
    backoff.pause();
  }
  if (lifecycle_.name_taken()) return runtime::kExitRefused;
  if (agents_.front()->rejoin_nonce()) {
    if (const auto code = rejoin()) return *code;
  } else {
    for (const auto& a : agents_) a->publish_status("ready");
    spdlog::info("{} ready on domain {} ({} runs)", who(), node_->domain(), scenario_.runs.size());
    if (ros2_options_.on()) {
      spdlog::info("{}: ROS 2 topics under rt/{}/agent_<id>/ on domain {} (the ROS 2 domain)",
                   who(), ros2_options_.ns, node_->domain());
    }
  }
  lifecycle_.serve(
      inbox_, [this](const AgentNode::Event& e) { dispatch(e); },
      [this]() -> std::optional<std::chrono::steady_clock::time_point> {
        std::optional<std::chrono::steady_clock::time_point> next;
        for (const auto& a : agents_) {
          const auto due = a->check_odometry_wait();
          if (due && (!next || *due < *next)) next = due;
        }
        return next;
      });
  for (const auto& a : agents_) a->stop_ros2();
  // A stray says no more under the names it does not hold.
  if (lifecycle_.exit_code() == runtime::kExitRefused) return runtime::kExitRefused;
  for (const auto& a : agents_) a->publish_status("done", a->traffic().dump());
  for (const auto& a : agents_) {
    spdlog::info("agent {} exits ({} messages rejected); {} aggregates came after it held", a->id(),
                 a->rejected(), a->late_aggregates());
  }
  if (rejected_ > 0) spdlog::info("{}: {} samples of several receivers rejected", who(), rejected_);
  if (misdelivered_ > 0) {
    spdlog::info("{}: {} samples for agents it does not host dropped", who(), misdelivered_);
  }
  // After a shutdown every process would leave the domain at the same instant; Fast DDS 2.9
  // then hit an assertion in its participant-liveliness check (PDP.cpp: "GUID_t::unknown() !=
  // remote_participant->m_guid") in a 100-agent deployment. Processes leave 5 ms apart, in the
  // order of their agents (the process of agents jK .. jK + K - 1 leaves j-th).
  if (lifecycle_.exit_code() == runtime::kExitOk) {
    runtime::arm_teardown_guard();
    node_->await_acknowledgments(runtime::kLeaveAcknowledgmentBudget);
  }
  if (lifecycle_.shut_down() && lifecycle_.exit_code() != runtime::kExitOrphaned) {
    const int slot = ids_.front() / static_cast<int>(ids_.size());
    std::this_thread::sleep_for(std::chrono::milliseconds(5 * std::min(slot, 200)));
  }
  return lifecycle_.exit_code();
}

}  // namespace otaform::agent
