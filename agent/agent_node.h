#pragma once
/// AgentNode: one agent of the swarm as a thin DDS adapter around core::FormationAgent, the very
/// object the simulator runs (on a robot, core::velocity_command and agent/ros2_agent.h). Its
/// process (agent/agent_host.h) hands it Ticks, Aggregates, LinkMessages and AgentRestores and
/// gives it the writers it speaks through (agent/outbox.h).
/// (protocol: docs/runtime.md#otaform-agent)

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "agent/outbox.h"
#include "agent/round_intake.h"
#include "core/formation_agent.h"
#include "core/scenario.h"
#include "core/schedule.h"
#include "core/wmac.h"
#include "idl/messages.h"
#include "idl/participant.h"
#include "idl/ros2_messages.h"
#include "runtime/lifecycle.h"
#include "runtime/ros2_options.h"

namespace otaform::agent {

class Ros2Agent;

class AgentNode {
 public:
  /// A hosted agent's odometry (on a robot): its reader knows whose it is.
  struct Odometry {
    int agent = -1;
    idl::ros2::OdometryMsg msg;
  };
  /// What the process's readers hand its agents, in the order they came.
  using Event =
      std::variant<idl::TickMsg, idl::AggregateMsg, idl::LinkMsg, idl::AgentRestoreMsg, Odometry>;

  /// Agent `id` of `scenario` (which outlives it; the id is checked by the process).
  /// rejoin: come back into a run in progress (otaform-agent --rejoin) instead of starting one.
  /// ros2: the ROS 2 topics (off by default); on_robot: take the state from a robot's odometry
  /// and drive it (--ros2-odometry; needs ros2 on, throws std::invalid_argument with the reason
  /// of runtime::odometry_error, or with rejoin).
  AgentNode(const core::Scenario& scenario, int id, bool rejoin = false,
            const runtime::Ros2Options& ros2 = {}, bool on_robot = false);
  ~AgentNode();

  /// The participant and outbox (its writers) this agent speaks through: its process's, again
  /// each time the process joins as a new participant. carries_traffic: its run-done and done
  /// Statuses carry the DDS traffic the process sent (one agent of a process does, so that the
  /// orchestrator's sum over names counts each process once). With ROS 2 on, it makes its ROS 2
  /// endpoints on `node`; its odometry goes to `push`. `lifecycle` is the process's: an agent on a
  /// robot fails it when the robot goes silent.
  void attach(idl::Participant& node, Outbox& outbox, bool carries_traffic,
              runtime::Lifecycle& lifecycle, const std::function<void(Event)>& push);
  /// Its ROS 2 endpoints go (before the participant they are on).
  void detach_ros2();
  /// With ROS 2 on: what it still waits for before its run can start (robot, subscribers), else
  /// empty.
  std::string ros2_missing() const;
  /// With ROS 2 on: stops its robot (a zero command) and logs its ROS 2 traffic.
  void stop_ros2();
  /// On a robot: fails the process (logged, naming the topic) once the awaited odometry is
  /// --ros2-odometry-timeout late; when to look again (nullopt: nothing awaited).
  std::optional<std::chrono::steady_clock::time_point> check_odometry_wait();
  /// One event of the process's inbox: while rejoining, what came before the orchestrator's
  /// answer is kept for it (ticks are not); else acted on.
  void handle(const Event& event);
  /// This agent's Status (name agent-<id>, id).
  void publish_status(const std::string& state, const std::string& detail = {});
  /// The traffic its Statuses report: the process's when it carries it, else none ({}).
  nlohmann::json traffic() const;

  int id() const { return id_; }
  /// Rejoin: the nonce of its Status "rejoining" while the orchestrator's answer is awaited.
  const std::optional<std::uint32_t>& rejoin_nonce() const { return rejoin_nonce_; }
  /// True once it takes part in a run (a rejoin the orchestrator refused never does).
  bool in_run() const { return run_.has_value(); }
  std::uint64_t rejected() const { return rejected_; }
  std::uint64_t late_aggregates() const { return late_aggregates_; }
  /// The final Tick of the run in progress is in, and so are this agent's report and broadcast
  /// of the final instant, but not yet its Status "run-done" (its process sends it:
  /// publish_run_done(), the carrier of the traffic last, once every other agent's is out).
  bool run_done_due() const;
  /// Its Status "run-done" of the run in progress is out.
  bool run_done_sent() const { return run_done_sent_; }
  void publish_run_done();

 private:
  /// An instant's end: its report and broadcast, once its state is known (on a robot: from the
  /// robot's odometry).
  struct Instant {
    std::uint32_t round = 0;
    double t = 0.0;
    int steps = 0;
    double flow_us = 0.0;
    bool held = false;
    std::optional<core::Vec2> held_over;  ///< report()'s held_over
    bool report_first = false;            ///< the start of a run: report, then broadcast
  };

  void on_tick(const idl::TickMsg& tick);
  void on_aggregate(const idl::AggregateMsg& msg);
  void on_link(const idl::LinkMsg& msg);
  /// The orchestrator's answer to this agent's rejoin (--rejoin).
  void on_restore(const idl::AgentRestoreMsg& msg);
  /// Run `run` is this agent's from now on: its schedule and this agent's timeline restores.
  void begin_run(std::uint32_t run);
  /// The timeline's restores of this agent at `round` of the run in progress (core::StateRestore).
  void apply_timeline_restore(std::uint32_t round);
  /// Jump with zeta (when valid; nullptr: hold, the aggregate came too late), flow over
  /// (t, t_next], broadcast round + 1.
  void step(std::uint32_t round, double t, double t_next, const core::Aggregate* aggregate);
  void broadcast(std::uint32_t round);
  /// The instant's report and broadcast (and its ROS 2 pose): at once, or on a robot once its
  /// odometry is in (awaiting_).
  void finish(const Instant& instant);
  void complete(const Instant& instant);
  /// On a robot: completes the awaited instant if its odometry is in.
  void try_complete();
  void on_odometry(const idl::ros2::OdometryMsg& msg);
  /// End-of-interval report of instant `round` at time t.
  /// held_over: the reference held over the flow, when the agent's reference has changed since
  /// (a timeline restore at `round`); else its reference.
  void report(std::uint32_t round, double t, int steps, double flow_us, bool held = false,
              const core::Vec2* held_over = nullptr);
  /// Valid (idl/validate.h) and of the awaited round (agent/round_intake.h decides); logs and
  /// counts what it drops.
  template <class Msg>
  bool accept(const Msg& msg, const char* what);

  int id_;
  std::string name_;  ///< agent-<id>: its Status key
  const core::Scenario& scenario_;
  std::optional<std::uint32_t> run_;  ///< run in progress
  std::uint32_t next_round_ = 0;      ///< round whose aggregate is awaited
  std::unique_ptr<core::FormationAgent> agent_;
  std::unique_ptr<core::Schedule> schedule_;  ///< t_k of the run in progress
  /// The timeline restores of this agent in the run in progress, with their rounds.
  std::vector<std::pair<int, const core::StateRestore*>> restores_;
  std::uint64_t late_aggregates_ = 0;  ///< aggregates that came after the agent held
  LinkCollector links_;                ///< node-to-node messages of next_round_
  std::uint64_t rejected_ = 0;
  std::uint64_t rejected_odometry_ = 0;
  /// Rejoin: the nonce of this agent's Status "rejoining"; awaiting the restore while set.
  std::optional<std::uint32_t> rejoin_nonce_;
  /// Rejoin: what came before the restore (the channel's history of this receiver's samples).
  std::vector<Event> before_restore_;
  /// Deadline-clock rejoin: resume at the round of the first tick after this one.
  std::optional<std::uint32_t> resume_after_;
  runtime::Ros2Options ros2_options_;
  bool on_robot_ = false;
  std::optional<Instant> awaiting_;  ///< on a robot: the instant that waits for its odometry
  std::chrono::steady_clock::time_point awaiting_since_;
  std::optional<std::uint32_t> ticked_;  ///< the latest Tick round of the run in progress
  bool final_ticked_ = false;            ///< the final Tick of the run in progress is in
  bool run_done_sent_ = false;           ///< its Status "run-done" of that run is out
  // The process's, set by attach().
  idl::Participant* node_ = nullptr;
  Outbox* outbox_ = nullptr;
  runtime::Lifecycle* lifecycle_ = nullptr;
  bool carries_traffic_ = true;
  std::unique_ptr<Ros2Agent> ros2_;  ///< on *node_: detach_ros2() before the participant goes
};

}  // namespace otaform::agent
