#pragma once
/// --ros2 and the options of agents driven by a ROS 2 robot (docs/ros2.md), as `otaform run`,
/// `otaform host`, otaform-agent and otaform-orchestrator take them, each checked in one place.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "runtime/process_options.h"

namespace otaform::runtime {

/// How an agent on a robot's odometry takes its position at instant k.
enum class OdometrySync {
  kStamp,   ///< the odometry stamped t_k, waited for: the robot runs in lockstep with the run
  kLatest,  ///< the newest odometry when Tick(k) arrives: a real robot on its own clock (paced)
};

struct Ros2Options {
  /// --ros2 NAMESPACE, without a leading '/' (idl::ros2::parse_namespace); empty: off.
  std::string ns;
  std::string odometry_sync = "stamp";  ///< --ros2-odometry-sync: stamp or latest
  double odometry_timeout_s = 5;        ///< --ros2-odometry-timeout: [0.1, 86400] s
  /// --ros2-wait-subscribers: a run starts only once every ROS 2 topic otaform publishes has a
  /// subscriber (agents: before they are ready; the orchestrator: before the first tick).
  bool wait_subscribers = false;

  bool on() const { return !ns.empty(); }
  OdometrySync sync() const;

  /// Adds --ros2 (its namespace checked) and --ros2-wait-subscribers; returns --ros2, for
  /// options that need it.
  CLI::Option* add_to(CLI::App& app);
  /// Adds --ros2-odometry-sync and --ros2-odometry-timeout, each needing `ros2`.
  void add_odometry_to(CLI::App& app, CLI::Option* ros2);

  /// With --ros2 on: the DDS domain is the ROS 2 domain. `domain` (--domain, else
  /// $OTAFORM_DOMAIN) when given, else $ROS_DOMAIN_ID, else 0 (ROS 2's default). Throws
  /// CLI::ValidationError when $ROS_DOMAIN_ID is not a domain, differs from `domain`, or DDS
  /// Security is asked for (`security`, else $OTAFORM_SECURITY_DIR): ROS 2 topics are not
  /// secured. Off: `domain` as it is ($ROS_DOMAIN_ID is not read).
  std::optional<int> resolve(const std::optional<int>& domain, const std::string& security) const;

  /// The options as a child process takes them: --ros2 NS (and --ros2-wait-subscribers) for every
  /// one with them on, and the odometry options for an agent on a robot.
  std::vector<std::string> args(bool odometry) const;
};

/// For a process's main once its command line is parsed: options.domain = ros2.resolve(...).
/// nullopt to go on, else the usage exit code (kExitUsage) once the error is printed.
std::optional<int> resolve_ros2(const CLI::App& app, const Ros2Options& ros2,
                                ProcessOptions& options);

/// Empty when the agents `ids` can be driven by robots' odometry in `scenario` under `clock`
/// (lockstep, paced or deadline: runtime::ClockMode's names), else why not, naming the option:
/// an id not in every run, a platform not commanded by velocities (core::velocity_commanded),
/// sync stamp with several runs (a robot's clock starts at t_0 = 0 once) or with the deadline
/// clock (which does not wait), the deadline clock at all (an agent on a robot takes part in
/// every round).
std::string odometry_error(const core::Scenario& scenario, const std::vector<int>& ids,
                           const Ros2Options& options, bool deadline_clock);

}  // namespace otaform::runtime
