#include "runtime/ros2_options.h"

#include <fmt/format.h>

#include <stdexcept>

#include "core/velocity_command.h"
#include "idl/participant_options.h"
#include "idl/ros2_messages.h"

namespace otaform::runtime {

OdometrySync Ros2Options::sync() const {
  return odometry_sync == "latest" ? OdometrySync::kLatest : OdometrySync::kStamp;
}

CLI::Option* Ros2Options::add_to(CLI::App& app) {
  CLI::Option* ros2 =
      app.add_option_function<std::string>(
             "--ros2",
             [this](const std::string& text) { ns = idl::ros2::parse_namespace(text, "--ros2"); },
             "Also speak ROS 2: every agent publishes its pose and reference on "
             "rt/NAMESPACE/agent_<i>/{pose,reference} (geometry_msgs/PoseStamped, frame world, "
             "stamped t_k) and the orchestrator the formation on rt/NAMESPACE/formation "
             "(geometry_msgs/PoseArray); the DDS domain is the ROS 2 domain (default "
             "$ROS_DOMAIN_ID, else 0; docs/ros2.md)")
          ->type_name("NAMESPACE")
          ->check(CLI::Validator(
              [](std::string& v) -> std::string {
                try {
                  idl::ros2::parse_namespace(v, "--ros2");
                  return "";
                } catch (const std::invalid_argument& e) {
                  return e.what();
                }
              },
              ""));
  app.add_flag("--ros2-wait-subscribers", wait_subscribers,
               "Start the run only once every ROS 2 topic otaform publishes has a subscriber "
               "(within --discovery-timeout): for a ROS 2 recorder or viewer started before the "
               "run that must get every instant, also of a lockstep run over in milliseconds")
      ->needs(ros2);
  return ros2;
}

void Ros2Options::add_odometry_to(CLI::App& app, CLI::Option* ros2) {
  app.add_option("--ros2-odometry-sync", odometry_sync,
                 "How an agent on a robot takes its position at t_k: stamp (default: the "
                 "odometry stamped t_k, waited for; a robot simulator in lockstep with the run) "
                 "or latest (the newest odometry when tick k arrives; a real robot, with --clock "
                 "paced)")
      ->check(CLI::IsMember({"stamp", "latest"}))
      ->needs(ros2);
  app.add_option("--ros2-odometry-timeout", odometry_timeout_s,
                 "Seconds an agent on a robot waits for the odometry of an instant before it "
                 "fails, naming the topic (default 5)")
      ->check(CLI::Validator(
          [](std::string& v) { return seconds_error("--ros2-odometry-timeout", v); }, "SECONDS"))
      ->needs(ros2);
}

std::optional<int> Ros2Options::resolve(const std::optional<int>& domain,
                                        const std::string& security) const {
  if (!on()) return domain;
  const std::string secured = security.empty() ? idl::security_dir_from_env() : security;
  if (!secured.empty()) {
    throw CLI::ValidationError(
        "--ros2", "given with DDS Security (" + secured +
                      "), expected one of them: the ROS 2 topics would be neither authenticated "
                      "nor access-controlled (SROS 2 enclaves are not supported)");
  }
  std::optional<int> ros;
  try {
    ros = idl::ros_domain_from_env();
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError(e.what());
  }
  if (domain && ros && *domain != *ros) {
    throw CLI::ValidationError(fmt::format(
        "ROS_DOMAIN_ID = '{}' with DDS domain {} (--domain or $OTAFORM_DOMAIN) under --ros2, "
        "expected one domain: the otaform domain is the ROS 2 domain; unset ROS_DOMAIN_ID or "
        "give the same domain",
        *ros, *domain));
  }
  if (domain) return domain;
  return ros.value_or(0);
}

std::vector<std::string> Ros2Options::args(bool odometry) const {
  if (!on()) return {};
  std::vector<std::string> out = {"--ros2", ns};
  if (wait_subscribers) out.push_back("--ros2-wait-subscribers");
  if (odometry) {
    out.insert(out.end(), {"--ros2-odometry", "--ros2-odometry-sync", odometry_sync,
                           "--ros2-odometry-timeout", fmt::format("{}", odometry_timeout_s)});
  }
  return out;
}

std::optional<int> resolve_ros2(const CLI::App& app, const Ros2Options& ros2,
                                ProcessOptions& options) {
  try {
    options.domain = ros2.resolve(options.domain, options.security);
  } catch (const CLI::ParseError& e) {
    return usage_exit_code(app, e);
  }
  return std::nullopt;
}

namespace {

/// "a, b": the platforms of the model table that velocity commands drive.
std::string velocity_commanded_models() {
  std::string names;
  for (const std::string_view name : core::model_names<core::DynamicsSpec>()) {
    if (!core::velocity_commanded(*core::default_model<core::DynamicsSpec>(name))) continue;
    names += (names.empty() ? "" : ", ") + std::string(name);
  }
  return names;
}

}  // namespace

std::string odometry_error(const core::Scenario& scenario, const std::vector<int>& ids,
                           const Ros2Options& options, bool deadline_clock) {
  if (ids.empty()) return "";
  if (!options.on()) return "--ros2-odometry needs --ros2 NAMESPACE";
  if (deadline_clock) {
    return "--ros2-odometry with --clock deadline, expected lockstep or paced: an agent on a "
           "robot takes its position from the robot at every instant and cannot miss a slot";
  }
  if (options.sync() == OdometrySync::kStamp && scenario.runs.size() > 1) {
    return fmt::format(
        "--ros2-odometry-sync stamp with a scenario of {} runs, expected one run (the robot's "
        "odometry is stamped from t_0 = 0 once) or --ros2-odometry-sync latest",
        scenario.runs.size());
  }
  for (const core::RunSpec& run : scenario.runs) {
    for (const int id : ids) {
      if (id < 0 || static_cast<std::size_t>(id) >= run.agents.size()) {
        return fmt::format("--ros2-odometry: agent {} is not in run '{}' ({} agents)", id, run.slug,
                           run.agents.size());
      }
      const core::DynamicsSpec& dynamics = run.agents[static_cast<std::size_t>(id)].dynamics;
      if (!core::velocity_commanded(dynamics)) {
        return fmt::format(
            "--ros2-odometry: agent {} of run '{}' is a {}, expected a platform driven by "
            "velocity commands ({})",
            id, run.slug, core::model_name(dynamics), velocity_commanded_models());
      }
    }
  }
  return "";
}

}  // namespace otaform::runtime
