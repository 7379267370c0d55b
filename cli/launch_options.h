#pragma once
/// What `otaform run` and `otaform host` share: the launcher's options and how a command's
/// options become a deploy::LaunchOptions.

#include <CLI/CLI.hpp>
#include <string>

#include "cli/common_options.h"
#include "core/scenario.h"
#include "deploy/local_launcher.h"

namespace otaform::cli {

/// --discovery-timeout, --round-timeout, --real-time-factor, --security, --discovery-server,
/// --agents-per-process, --deployment-id, --ros2 and the robot options into `launch`;
/// --ros2-odometry's IDS into `odometry_ids`, for prepare_launch.
void add_launch_options(CLI::App& cmd, deploy::LaunchOptions& launch, std::string& odometry_ids);

/// Checks the discovery options of `launch` against each other and takes $ROS_DISCOVERY_SERVER
/// as --discovery-server when it is set (logged; then unset, so Fast DDS does not apply it
/// again). Throws CLI::ValidationError: peers with servers, servers with transport shm, a
/// 0.0.0.0 entry not first or without the orchestrator here, ROS_DISCOVERY_SERVER against an
/// option. Part of prepare_launch.
void prepare_discovery(deploy::LaunchOptions& launch);

/// --live: the orchestrator must run here, and the port must be free now (the orchestrator
/// listens on it once started): a busy port refuses the launch before any process starts.
/// Throws CLI::ValidationError naming the option and the port. Part of prepare_launch.
void check_live_port(const deploy::LaunchOptions& launch);

/// Loads (and so validates) the scenario and sets what `launch` takes from the common options
/// and the global --log-level; a --deployment-id given shares the domain on purpose
/// (launch.share_domain). With --ros2 the domain is resolved with $ROS_DOMAIN_ID
/// (runtime::Ros2Options::resolve) and `odometry_ids` ("0-2,5") become launch.ros2_odometry.
/// Throws CLI::ValidationError when the clock options conflict, --agents-per-process > 1 comes
/// with DDS Security or with --ros2-odometry, for --ros2 against DDS Security or $ROS_DOMAIN_ID,
/// for robots the scenario cannot have (runtime::odometry_error), and config::ScenarioError.
core::Scenario prepare_launch(const CommonOptions& common, const std::string& log_level,
                              deploy::LaunchOptions& launch, const std::string& odometry_ids);

}  // namespace otaform::cli
