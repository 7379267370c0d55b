#pragma once
/// `otaform run`: the whole deployment on this machine. Starts the orchestrator, the channel
/// service and one agent process per agent, waits for the orchestrator, and cleans up every child
/// on success, failure and Ctrl-C (children also die with the launcher: PR_SET_PDEATHSIG).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "core/scenario.h"

namespace otaform::deploy {

struct LaunchOptions {
  std::filesystem::path scenario;
  std::filesystem::path out_dir;
  std::optional<std::uint64_t> seed;
  std::optional<int> domain;      ///< unset: $OTAFORM_DOMAIN, else one derived from the pid
  std::string transport = "shm";  ///< this host only: shm or udp_loopback
  std::string log_level = "info";
  double discovery_timeout_s = 30;
  double round_timeout_s = 10;
  double real_time_factor = 0;  ///< > 0: paced clock (orchestrator --real-time-factor)
  std::filesystem::path security_dir;  ///< DDS Security (otaform security init); empty: none
  bool plots = true;
  std::filesystem::path bin_dir;  ///< where otaform-agent & co live (default: beside otaform)
};

/// Runs the deployment of `scenario`, already loaded (and so validated: a bad scenario costs no
/// process) from options.scenario with options.seed; returns the exit code (the orchestrator's,
/// or 1 when a process failed, 130 on SIGINT / SIGTERM). Process logs go to DIR/logs/<name>.log;
/// DIR/deployment.json says where the deployment runs ({"domain", "transport", "scenario",
/// "launcher_pid", "host"}), so that `otaform inject --deployment DIR` finds it.
int launch_local(const LaunchOptions& options, const core::Scenario& scenario);

}  // namespace otaform::deploy
