#include "agent/agent_node.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <utility>

#include "agent/ros2_agent.h"
#include "core/integrator.h"
#include "core/overloaded.h"
#include "idl/agent_ids.h"
#include "idl/validate.h"
#include "runtime/process_options.h"
#include "runtime/rejoin.h"

namespace otaform::agent {
namespace {

/// What a rejoining process keeps of what came before the answer: the channel's history of its
/// samples (8 rounds of aggregates, or of link messages) fits.
constexpr std::size_t kKeptBeforeRestore = 4096;

/// Rate limit for logging refused odometry (a robot, or someone, streaming bad samples): the
/// first 10, then every 1000th.
bool worth_logging(std::uint64_t count) { return count <= 10 || count % 1000 == 0; }

}  // namespace

AgentNode::AgentNode(const core::Scenario& scenario, int id, bool rejoin,
                     const runtime::Ros2Options& ros2, bool on_robot)
    : id_(id),
      name_(idl::agent_name(id)),
      scenario_(scenario),
      ros2_options_(ros2),
      on_robot_(on_robot) {
  if (on_robot) {
    // The launchers check this before anything starts; a hand-started agent checks it here.
    const std::string why = runtime::odometry_error(scenario_, {id}, ros2, false);
    if (!why.empty()) throw std::invalid_argument(why);
    if (rejoin) {
      throw std::invalid_argument(
          "--rejoin with --ros2-odometry, expected one of them: an agent on a robot takes its "
          "state from the robot, not from its last report");
    }
  }
  // The lost process may still be on the domain (its participant lease has not run out): the
  // orchestrator, not the name, decides whether this one takes the agent's place.
  if (rejoin) rejoin_nonce_ = runtime::rejoin_nonce();
}

AgentNode::~AgentNode() = default;

void AgentNode::attach(idl::Participant& node, Outbox& outbox, bool carries_traffic,
                       runtime::Lifecycle& lifecycle, const std::function<void(Event)>& push) {
  node_ = &node;
  outbox_ = &outbox;
  carries_traffic_ = carries_traffic;
  lifecycle_ = &lifecycle;
  if (ros2_options_.on() && !ros2_) {
    const int id = id_;
    ros2_ = std::make_unique<Ros2Agent>(node, ros2_options_, id_, on_robot_,
                                        [push, id](const idl::ros2::OdometryMsg& m) {
                                          push(Odometry{id, m});
                                        });
  }
}

void AgentNode::detach_ros2() { ros2_.reset(); }

std::string AgentNode::ros2_missing() const { return ros2_ ? ros2_->missing() : std::string(); }

void AgentNode::stop_ros2() {
  if (!ros2_) return;
  ros2_->stop();  // whatever ended the run, the robot does not drive on
  spdlog::info("agent {}: ROS 2 traffic: {}", id_, ros2_->traffic());
}

void AgentNode::handle(const Event& event) {
  if (rejoin_nonce_ && !std::holds_alternative<idl::AgentRestoreMsg>(event)) {
    // Not in the run yet: what the channel sent this receiver before is kept for the restore,
    // ticks of rounds it will not take part in are not.
    if (!std::holds_alternative<idl::TickMsg>(event) &&
        before_restore_.size() < kKeptBeforeRestore) {
      before_restore_.push_back(event);
    }
    return;
  }
  std::visit(core::Overloaded{
                 [this](const idl::TickMsg& m) { on_tick(m); },
                 [this](const idl::AggregateMsg& m) { on_aggregate(m); },
                 [this](const idl::LinkMsg& m) { on_link(m); },
                 [this](const idl::AgentRestoreMsg& m) { on_restore(m); },
                 [this](const Odometry& m) { on_odometry(m.msg); },
             },
             event);
}

void AgentNode::publish_status(const std::string& state, const std::string& detail) {
  node_->publish_status_as(name_, id_, state, detail);
}

nlohmann::json AgentNode::traffic() const {
  return carries_traffic_ ? runtime::sent_traffic_json(node_->traffic()) : nlohmann::json::object();
}

void AgentNode::on_restore(const idl::AgentRestoreMsg& msg) {
  if (msg.agent != id_ || !rejoin_nonce_ || msg.nonce != *rejoin_nonce_) return;  // not ours
  rejoin_nonce_.reset();
  if (!msg.accepted) {
    spdlog::error("agent {}: the orchestrator refused the rejoin: {}", id_, msg.reason);
    return;
  }
  const int n = core::max_agents(scenario_);
  auto why = idl::reject_reason(msg, {n, {}, -1});
  if (!why && msg.run >= scenario_.runs.size()) {
    why = "AgentRestore.run = " + std::to_string(msg.run) + ", the scenario has " +
          std::to_string(scenario_.runs.size()) + " runs";
  }
  if (why) {
    spdlog::error("agent {}: rejected the orchestrator's restore: {}", id_, *why);
    return;
  }
  const core::RunSpec& spec = scenario_.runs[msg.run];
  auto agent =
      std::make_unique<core::FormationAgent>(core::run_agent(spec, static_cast<std::size_t>(id_)));
  try {
    agent->restore(msg.state, msg.reference);
  } catch (const std::invalid_argument& e) {
    spdlog::error("agent {}: rejected the orchestrator's restore: {}", id_, e.what());
    return;
  }
  agent_ = std::move(agent);
  begin_run(msg.run);
  next_round_ = msg.round;
  links_.clear();
  publish_status("ready", nlohmann::json{{"rejoined", msg.round}}.dump());
  std::vector<Event> kept;
  kept.swap(before_restore_);
  if (msg.at_next_tick) {
    resume_after_ = msg.round;
    spdlog::info("agent {} rejoins run {} with its state of round {} (t = {}) at the next tick",
                 id_, msg.run, msg.round, msg.t);
    return;
  }
  spdlog::info("agent {} rejoins run {} at round {} (t = {}), where its lost process was", id_,
               msg.run, msg.round, msg.t);
  // The channel's history may hold the aggregate the lost process was waiting for (and later
  // ones, if it had broadcast further than it reported): take them in order.
  for (const Event& event : kept) {
    std::visit(core::Overloaded{
                   [this](const idl::AggregateMsg& m) { on_aggregate(m); },
                   [this](const idl::LinkMsg& m) { on_link(m); },
                   // Never kept (handle()): ticks of rounds before the restore, the restore.
                   [](const idl::TickMsg&) {},
                   [](const idl::AgentRestoreMsg&) {},
                   // The robot's pose from before the restore: the restore's state replaces it.
                   [](const Odometry&) {},
               },
               event);
  }
  // Still waiting for that round: its broadcast may never have reached the channel.
  if (next_round_ == msg.round) broadcast(msg.round);
}

void AgentNode::begin_run(std::uint32_t run) {
  const core::RunSpec& spec = scenario_.runs[run];
  schedule_ = std::make_unique<core::Schedule>(spec.timing, spec.seed);
  run_ = run;
  restores_.clear();
  final_ticked_ = false;
  run_done_sent_ = false;
  for (const core::ChannelEvent& event : spec.channel.timeline) {
    for (const core::StateRestore& restore : event.restore) {
      if (restore.agent == id_) restores_.emplace_back(event.round, &restore);
    }
  }
}

void AgentNode::apply_timeline_restore(std::uint32_t round) {
  for (const auto& [at, restore] : restores_) {
    if (at == static_cast<int>(round)) agent_->restore(restore->state, restore->reference);
  }
}

void AgentNode::on_tick(const idl::TickMsg& tick) {
  if (auto why = idl::reject_reason(tick, {static_cast<int>(scenario_.runs.size()), {}, -1})) {
    ++rejected_;
    spdlog::warn("agent {}: rejected tick: {}", id_, *why);
    return;
  }
  if (on_robot_ && tick.slot_deadline > 0.0) {
    spdlog::error(
        "agent {}: a deadline clock's tick (slot deadline {} s), but this agent is on a robot "
        "(--ros2-odometry), which needs a lockstep or paced clock: stopping",
        id_, tick.slot_deadline);
    lifecycle_->fail();
    return;
  }
  if (tick.run >= scenario_.runs.size()) {
    ++rejected_;
    spdlog::warn("agent {}: tick of run {}, the scenario has {}", id_, tick.run,
                 scenario_.runs.size());
    return;
  }
  if (run_ && tick.run < *run_) return;  // a run over (a rejoining process gets the history)
  if (resume_after_ && *run_ == tick.run) {
    // Rejoin under the deadline clock: the agent is back at this round with its restored state
    // (at the final instant there is no round left to take part in: the run is over for it too).
    const Resumption resumption = resumption_at(*resume_after_, tick.round, tick.final);
    if (resumption == Resumption::kWait) return;
    resume_after_.reset();
    next_round_ = tick.round;
    links_.clear();
    if (resumption == Resumption::kRejoin) {
      complete({tick.round, tick.t, 0, 0.0, false, std::nullopt, true});
      return;
    }
  }
  if (tick.round == 0 && (!run_ || *run_ != tick.run)) {
    const core::RunSpec& spec = scenario_.runs[tick.run];
    agent_ = std::make_unique<core::FormationAgent>(
        core::run_agent(spec, static_cast<std::size_t>(id_)));
    begin_run(tick.run);
    next_round_ = 0;
    links_.clear();
    ticked_ = 0;
    spdlog::debug("agent {}: run {} ({}) starts", id_, tick.run, spec.slug);
    apply_timeline_restore(0);
    finish({0, tick.t, 0, 0.0, false, std::nullopt, true});
  }
  if (run_ && *run_ == tick.run && (!ticked_ || *ticked_ < tick.round)) {
    ticked_ = tick.round;
    // Sync latest: the awaited instant's tick is in, its odometry is due from now on.
    if (awaiting_ && awaiting_->round <= tick.round)
      awaiting_since_ = std::chrono::steady_clock::now();
    try_complete();
  }
  // Deadline clock: the rounds before this tick whose aggregate has not come are over.
  if (tick.slot_deadline > 0.0 && run_ && *run_ == tick.run) {
    while (next_round_ < tick.round) {
      const auto k = static_cast<int>(next_round_);
      spdlog::debug("agent {}: no aggregate of round {} by tick {}: holding", id_, k, tick.round);
      links_.clear();
      step(next_round_, schedule_->t(k), schedule_->t(k + 1), nullptr);
    }
  }
  if (tick.final && run_ && *run_ == tick.run) final_ticked_ = true;  // run-done: the host's
}

bool AgentNode::run_done_due() const {
  // The final instant is out once the round it awaits is the final one (the rejoin at the final
  // tick takes no part in it) and no odometry is awaited for it.
  return final_ticked_ && !run_done_sent_ && !awaiting_ && run_ &&
         static_cast<int>(next_round_) >= schedule_->rounds();
}

void AgentNode::publish_run_done() {
  nlohmann::json detail = {{"run", *run_}, {"traffic", traffic()}};
  publish_status("run-done", detail.dump());
  run_done_sent_ = true;
}

template <class Msg>
bool AgentNode::accept(const Msg& msg, const char* what) {
  const IntakeState state{resume_after_.has_value(),
                          awaiting_.has_value(),
                          run_,
                          next_round_,
                          static_cast<int>(scenario_.runs[run_.value_or(0)].agents.size()),
                          id_};
  const IntakeVerdict verdict = intake_of(msg, state);
  switch (verdict.intake) {
    case Intake::kTake:
      return true;
    case Intake::kResuming:
      return false;
    case Intake::kBeforeBroadcast:
      ++rejected_;
      spdlog::warn(
          "agent {}: rejected {} of round {}: it came before this agent's broadcast of "
          "round {} (awaiting its odometry)",
          id_, what, msg.round, awaiting_->round);
      return false;
    case Intake::kLate:
      ++late_aggregates_;
      spdlog::debug("agent {}: {} of round {} came after the round was over", id_, what, msg.round);
      return false;
    case Intake::kRejected:
      ++rejected_;
      spdlog::warn("agent {}: rejected {}: {}", id_, what, verdict.reason);
      return false;
    case Intake::kNotAwaited:
      spdlog::debug("agent {}: dropped {} of run {} round {} (awaiting run {} round {})", id_, what,
                    msg.run, msg.round, run_ ? static_cast<int>(*run_) : -1, next_round_);
      return false;
  }
  return false;
}

void AgentNode::on_aggregate(const idl::AggregateMsg& msg) {
  if (!accept(msg, "aggregate")) return;
  core::Aggregate a;
  a.nu = msg.nu;
  a.zeta = msg.zeta;
  a.contributors = msg.contributors;
  a.valid = msg.valid;
  step(msg.round, msg.t, msg.t_next, &a);
}

void AgentNode::on_link(const idl::LinkMsg& msg) {
  if (!accept(msg, "link message")) return;
  core::Aggregate a;
  switch (links_.add(msg, a)) {
    case LinkCollector::Added::kDuplicate:
      ++rejected_;
      spdlog::warn("agent {}: duplicate link message from {} in round {}", id_, msg.transmitter,
                   msg.round);
      return;
    case LinkCollector::Added::kWaiting:
      return;
    case LinkCollector::Added::kComplete:
      step(msg.round, msg.t, msg.t_next, &a);
      return;
  }
}

void AgentNode::step(std::uint32_t round, double t, double t_next, const core::Aggregate* a) {
  if (a != nullptr) agent_->receive(*a);
  if (ros2_) ros2_->publish_reference(t, agent_->reference());
  const auto start = std::chrono::steady_clock::now();
  if (on_robot_) {
    // The law at the sampled state, held over (t, t_next]: the robot moves, not the model.
    // odometry_error() refused a platform without velocity commands before the process started.
    ros2_->command(*core::velocity_command(
        scenario_.runs[*run_].agents[static_cast<std::size_t>(id_)].dynamics, agent_->system(),
        agent_->state(), agent_->reference()));
  } else {
    agent_->flow(t, t_next);
  }
  const double flow_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  next_round_ = round + 1;
  // The report carries the reference held over the flow, and the state the next round starts
  // from: a timeline restore of that round sets it first.
  const core::Vec2 held_over = agent_->reference();
  apply_timeline_restore(round + 1);
  const int steps =
      on_robot_ ? 0 : core::step_count(t, t_next, scenario_.runs[*run_].integrator.dt);
  finish({round + 1, t_next, steps, flow_us, a == nullptr, held_over, false});
}

void AgentNode::finish(const Instant& instant) {
  if (!on_robot_) {
    complete(instant);
    return;
  }
  awaiting_ = instant;
  awaiting_since_ = std::chrono::steady_clock::now();
  try_complete();
}

void AgentNode::complete(const Instant& instant) {
  const core::Vec2* held_over = instant.held_over ? &*instant.held_over : nullptr;
  if (instant.report_first) {
    report(instant.round, instant.t, instant.steps, instant.flow_us, instant.held, held_over);
    broadcast(instant.round);
  } else {
    // The broadcast first: it is on the round's critical path, the report is not.
    broadcast(instant.round);
    report(instant.round, instant.t, instant.steps, instant.flow_us, instant.held, held_over);
  }
  if (!ros2_) return;
  ros2_->publish_pose(instant.t, agent_->position(), agent_->heading());
  if (static_cast<int>(instant.round) == schedule_->rounds()) ros2_->stop();  // the run is over
}

void AgentNode::try_complete() {
  if (!awaiting_) return;
  const idl::ros2::OdometryMsg* odometry = nullptr;
  if (ros2_options_.sync() == runtime::OdometrySync::kStamp) {
    odometry = ros2_->at(idl::ros2::stamp_of(awaiting_->t));
  } else if (ticked_ && *ticked_ >= awaiting_->round) {
    odometry = ros2_->newest();
  }
  if (odometry == nullptr) return;
  const core::Vec2 p(odometry->pose.position.x, odometry->pose.position.y);
  const double yaw = idl::ros2::yaw_of(odometry->pose.orientation);
  agent_->restore(agent_->system().initial_state(p, yaw), agent_->reference());
  const Instant instant = *awaiting_;
  awaiting_.reset();
  complete(instant);
}

void AgentNode::on_odometry(const idl::ros2::OdometryMsg& msg) {
  if (auto why = ros2_->take(msg)) {
    if (worth_logging(++rejected_odometry_)) {
      spdlog::warn("agent {}: rejected odometry on {}: {} ({} so far)", id_,
                   ros2_->odometry_topic(), *why, rejected_odometry_);
    }
    ++rejected_;
    return;
  }
  try_complete();
}

std::optional<std::chrono::steady_clock::time_point> AgentNode::check_odometry_wait() {
  if (!awaiting_) return std::nullopt;
  const bool latest = ros2_options_.sync() == runtime::OdometrySync::kLatest;
  // Sync latest waits for the tick first, for as long as the clock takes (a paced clock's
  // period on the wall clock; the orchestrator's round timeout watches it).
  if (latest && !(ticked_ && *ticked_ >= awaiting_->round)) return std::nullopt;
  const auto due =
      awaiting_since_ +
      std::chrono::milliseconds(static_cast<long>(ros2_options_.odometry_timeout_s * 1000));
  if (std::chrono::steady_clock::now() < due) return due;
  const idl::ros2::OdometryMsg* newest = ros2_->newest();
  const std::string seen =
      newest != nullptr ? "the latest kept is stamped " + idl::ros2::describe(newest->header.stamp)
                        : "none kept so far";
  const std::string what =
      latest ? "no odometry for instant " + std::to_string(awaiting_->round) + " since its tick"
             : "no odometry stamped " + idl::ros2::describe(idl::ros2::stamp_of(awaiting_->t)) +
                   " (t_" + std::to_string(awaiting_->round) + ")";
  spdlog::error(
      "agent {}: {} on {} within {} s ({}; {} refused): is the robot running, and does it "
      "follow the protocol of docs/ros2.md? (--ros2-odometry-timeout)",
      id_, what, ros2_->odometry_topic(), ros2_options_.odometry_timeout_s, seen,
      rejected_odometry_);
  lifecycle_->fail();
  return std::nullopt;
}

void AgentNode::report(std::uint32_t round, double t, int steps, double flow_us, bool held,
                       const core::Vec2* held_over) {
  idl::AgentReportMsg m;
  m.agent = id_;
  m.run = *run_;
  m.round = round;
  m.t = t;
  m.position = agent_->position();
  m.heading = agent_->heading();
  m.reference = held_over != nullptr ? *held_over : agent_->reference();
  m.steps = static_cast<std::uint32_t>(steps);
  m.flow_us = flow_us;
  m.rejected = static_cast<std::uint32_t>(rejected_);
  m.held = held;
  m.state = agent_->state();
  outbox_->send(std::move(m));
}

void AgentNode::broadcast(std::uint32_t round) {
  idl::BroadcastMsg m;
  m.agent = id_;
  m.run = *run_;
  m.round = round;
  m.slots = agent_->broadcast();
  m.position = agent_->position();
  m.heading = agent_->heading();
  m.reference = agent_->reference();
  m.state = agent_->state();
  outbox_->send(std::move(m));
}

}  // namespace otaform::agent
