#pragma once
/// The processes of a deployment that run on this machine: all of them (`otaform run`: the
/// orchestrator, the channel service and one process per agent) or the roles of this host
/// (`otaform host --roles`, one launcher per host). Waits for them, and cleans up every child on
/// success, failure and Ctrl-C (children also die with the launcher: PR_SET_PDEATHSIG).

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "deploy/role_set.h"
#include "runtime/process_options.h"
#include "runtime/ros2_options.h"

namespace otaform::deploy {

/// Processes one launcher starts on its host (each is a Fast DDS participant; Fast DDS finds ports
/// for about 100-120 participants per host and domain by default).
inline constexpr int kMaxProcessesPerHost = 200;

struct LaunchOptions {
  std::filesystem::path scenario;
  std::filesystem::path out_dir;
  std::optional<std::uint64_t> seed;
  std::optional<int> domain;  ///< unset: $OTAFORM_DOMAIN (idl::domain_from_env), else from the pid
  std::string transport = "shm";   ///< shm, udp_loopback (this host only), udp or default
  std::vector<std::string> peers;  ///< transport udp: unicast discovery peers (empty: multicast)
  /// Discovery servers, ADDR:PORT, entry i = server id i (empty: multicast or peers). A first
  /// entry 0.0.0.0:PORT: this host's orchestrator is server 0 on PORT, and this host's processes
  /// reach it at idl::local_server_address.
  std::vector<std::string> discovery_servers;
  RoleSet roles = RoleSet::everything();  ///< the processes this host starts
  std::string command = "run";            ///< names the launcher in its messages: run or host
  std::string log_level = "info";
  runtime::ClockOptions clock;         ///< passed to the orchestrator as they were checked
  std::filesystem::path security_dir;  ///< DDS Security (otaform security init); empty: none
  /// The deployment id passed to every process (idl/deployment.h). Unset: derived from the
  /// scenario hash and the domain, what `otaform host` on every host and hand-started processes
  /// agree on (`otaform run` draws a random one per launch instead).
  std::optional<std::uint64_t> deployment_id;
  /// The orchestrator starts beside another deployment's orchestrator on the domain instead of
  /// refusing (set when the user gave --deployment-id: sharing the domain on purpose).
  bool share_domain = false;
  bool plots = true;
  bool mcap = false;                  ///< the orchestrator records DIR/<slug>.mcap (--mcap)
  std::optional<std::uint16_t> live;  ///< the orchestrator serves the live view there (--live)
  /// The agents (and the channel service) come back into the run in progress in place of their
  /// lost processes (otaform-agent / otaform-channel --rejoin; `otaform host --roles agents=I
  /// --rejoin`). Their logs go to DIR/logs/<name>.rejoin.log, beside the lost process's.
  bool rejoin = false;
  /// Agents per agent process (otaform-agent --ids): this host's agents, ascending, in groups of
  /// K (the last may be smaller), one process each, named agents-<ids> (agents-0-4). 1: one
  /// process per agent, agent-<i> (the default). Not with security_dir (each agent authenticates
  /// as its own identity).
  int agents_per_process = 1;
  std::filesystem::path bin_dir;  ///< where otaform-agent & co live (default: beside otaform)
  /// --ros2 and the robot options (docs/ros2.md), passed to the agents and the orchestrator.
  runtime::Ros2Options ros2;
  /// --ros2-odometry: the agents that drive robots (otaform-agent --ros2-odometry).
  std::vector<int> ros2_odometry;
  /// --start-gap: milliseconds between two starts of this host's processes after the
  /// orchestrator. Unset: start_gap's default.
  std::optional<int> start_gap_ms;
};

/// Why `options` cannot launch `scenario` on this host: more than kMaxProcessesPerHost processes
/// (its agents of the largest run grouped --agents-per-process to a process, the channel and the
/// orchestrator by its roles), or an --agents-per-process below 1; "" when it can. Checked by the
/// CLI with the other options (exit 64) and again by launch_local.
std::string process_count_error(const LaunchOptions& options, const core::Scenario& scenario);

/// From this many agent processes on a host, its launcher starts them kStartGapAtScale apart
/// (50 through a discovery server: 2.6 s started at once, 3.3 s 40 ms apart).
inline constexpr std::size_t kStartGapProcesses = 64;
/// Measured (bench/README.md, "Starting the processes apart"): 100 agent processes through a
/// discovery server discovered in 8.8–12.4 s started at once and 5.7–7.8 s started 40 ms apart
/// (20 ms: 9.3 s, 60 ms: 7.4 s). A start costs 65–80 ms of CPU, about 40 ms of 2 cores: started
/// faster than that, processes only contend, and their announcements overflow the server's socket.
inline constexpr std::chrono::milliseconds kStartGapAtScale{40};
/// Secured processes start at least this far apart (Fast DDS 2.9's PKI-DH handshake race).
inline constexpr std::chrono::milliseconds kSecuredStartGap{100};

/// The pause between two process starts of a launch of `agent_processes` agent processes:
/// options.start_gap_ms when set, else kStartGapAtScale from kStartGapProcesses agent processes
/// on and none below; at least kSecuredStartGap under DDS Security.
std::chrono::milliseconds start_gap(const LaunchOptions& options, std::size_t agent_processes);

/// Runs options.roles of the deployment of `scenario`, already loaded (and so validated: a bad
/// scenario costs no process) from options.scenario with options.seed, and returns the exit code
/// (runtime/exit_codes.h). With the orchestrator: its code, or 1 when another process failed
/// first. Without it: 0 once every process has exited 0 (the orchestrator's "shutdown"), 1 as
/// soon as one failed or was aborted (the orchestrator's "abort"). 130 on SIGINT / SIGTERM.
/// Throws std::invalid_argument, before it creates or starts anything, when options.roles names an
/// agent the scenario does not have or $OTAFORM_DOMAIN is needed and not 0..232.
/// Process logs go to DIR/logs/<name>.log. With the orchestrator, DIR also gets its metrics and
/// DIR/deployment.json, where the deployment runs ({"deployment_id", "domain", "transport",
/// "scenario", "launcher_pid", "host", "security", "peers", "discovery": {"mode": "multicast" |
/// "peers" | "server", "servers": [ADDR:PORT as this host reaches them]}}), so that `otaform inject
/// --deployment DIR` finds it. A process refused at start-up (kExitRefused: e.g. an agent whose
/// name a stray process of the deployment holds) makes the launch kExitRefused too. The channel
/// and the agent processes start start_gap apart.
int launch_local(const LaunchOptions& options, const core::Scenario& scenario);

}  // namespace otaform::deploy
