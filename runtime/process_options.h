#pragma once
/// Command-line options every otaform process shares, and its start-up (logging, signals).

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "idl/participant_options.h"
#include "idl/traffic_counter.h"

namespace otaform::runtime {

struct ProcessOptions {
  std::string scenario;
  std::optional<std::uint64_t> seed;
  std::optional<int> domain;
  std::string transport;           ///< empty: $OTAFORM_TRANSPORT or Fast DDS's default
  std::vector<std::string> peers;  ///< empty: $OTAFORM_PEERS (transport udp), else multicast
  /// --discovery-server: discovery-server client of these ADDR:PORT (entry i is server id i);
  /// empty: $ROS_DISCOVERY_SERVER when set, else multicast or peers.
  std::vector<std::string> discovery_servers;
  /// --serve-discovery ADDR:PORT (otaform-orchestrator only): this process's participant is the
  /// deployment's discovery server (id 0).
  std::string serve_discovery;
  std::string security;  ///< DDS Security directory; empty: $OTAFORM_SECURITY_DIR, else none
  /// --deployment-id: the deployment this process joins. Unset: derived from the scenario hash
  /// and the domain (idl::derived_deployment_id), what every hand-started process agrees on.
  std::optional<idl::DeploymentId> deployment_id;
  std::string log_level = "info";

  /// Adds the options to `app` and, once it has parsed them, takes the domain from
  /// $OTAFORM_DOMAIN when --domain is not given (resolve_domain: a bad value is a usage error).
  void add_to(CLI::App& app);
  /// Adds --serve-discovery (the orchestrator's).
  void add_serve_option(CLI::App& app);
  /// Loads and validates the scenario (throws config::ScenarioError).
  core::Scenario load() const;
  /// Participant options for this process; swarm size and hash from the scenario.
  idl::ParticipantOptions participant(const core::Scenario& s, std::string name, std::string role,
                                      int id) const;
};

/// Parses the command line of an otaform executable: nullopt to go on, else the exit code once
/// CLI11 has printed what it had to (usage_exit_code).
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv);
/// Prints a CLI11 parse error (CLI::App::exit) and returns the exit code: kExitOk after --help
/// and --version, kExitUsage for a bad option or environment variable (runtime/exit_codes.h).
int usage_exit_code(const CLI::App& app, const CLI::ParseError& e);

/// `domain` (a --domain option) when given, else $OTAFORM_DOMAIN (idl::domain_from_env), else
/// nullopt. Throws CLI::ValidationError (a usage error) when $OTAFORM_DOMAIN is not 0..232:
/// "OTAFORM_DOMAIN = 'abc', expected an integer 0 <= domain <= 232".
std::optional<int> resolve_domain(const std::optional<int>& domain);

/// Checks $FASTRTPS_DEFAULT_PROFILES_FILE, when set, before any participant reads it: a regular
/// file of at most config::kMaxProfilesBytes (config/json_file.h) that Fast DDS takes as XML
/// profiles (idl::profiles_xml_error). Throws CLI::ValidationError (a usage error, exit 64) naming
/// the variable, the value and why: "FASTRTPS_DEFAULT_PROFILES_FILE = 'p.xml', expected a Fast DDS
/// XML profiles file (line 3: ...)". Every command that joins a DDS domain calls it first.
void check_profiles_file();

/// Checks a --deployment-id: empty when it is 1 to 16 hex digits, else
/// "--deployment-id = 'xyz', expected 1 to 16 hexadecimal digits".
std::string deployment_id_error(const std::string& text);
/// Adds `--deployment-id HEX` to `app`, parsed into `id` (CLI11 checks it before anything runs).
void add_deployment_id_option(CLI::App& app, std::optional<idl::DeploymentId>& id,
                              const std::string& help);

/// How the sampling clock of a deployment runs (docs/runtime.md, "Clocks").
enum class ClockMode {
  kLockstep,  ///< Tick(k+1) once round k is complete, as fast as rounds complete
  kPaced,     ///< lockstep, and Tick(k) no earlier than start + t_k / factor
  kDeadline,  ///< Tick(k) at start + t_k / factor whatever came in; slots close at a deadline
};

/// The clock options of a deployment, shared by `otaform run`, `otaform host` and
/// otaform-orchestrator so that each is checked once, in one place (docs/limits.md).
struct ClockOptions {
  double discovery_timeout_s = 30;  ///< [0.1, 86400]
  double round_timeout_s = 10;      ///< [0.1, 86400]
  double real_time_factor = 0;      ///< 0 (the clock's default) or [1e-3, 1e6]
  /// --clock: "lockstep", "paced", "deadline"; empty: paced when a factor is given, else lockstep.
  std::string clock;
  /// --slot-deadline: wall-clock seconds from a tick to the close of its slot (deadline clock);
  /// 0: half the round's period on the wall clock, (t_{k+1} - t_k) / (2 factor).
  double slot_deadline_s = 0;
  /// --on-fault: "abort" (a lost process fails the run) or "continue" (deadline clock: an agent
  /// that stops broadcasting for --agent-lease leaves the superposition and the run goes on;
  /// lockstep and paced clocks: the run waits up to --rejoin-timeout for the lost agent to come
  /// back, otaform-agent --rejoin); empty: continue under the deadline clock, else abort.
  std::string on_fault;
  double agent_lease_s = 2;       ///< --agent-lease: [0.1, 86400] s without a broadcast
  double rejoin_timeout_s = 120;  ///< --rejoin-timeout: [0.1, 86400] s
  static constexpr double kMinSeconds = 0.1;
  static constexpr double kMaxSeconds = 86400;
  static constexpr double kMinFactor = 1e-3;
  static constexpr double kMaxFactor = 1e6;
  static constexpr double kMinSlotDeadline = 1e-5;
  /// Adds --discovery-timeout, --round-timeout, --real-time-factor, --clock and --slot-deadline
  /// with their checks; conflict() checks them against each other once they are parsed.
  void add_to(CLI::App& app);
  ClockMode mode() const;
  /// Whether a lost agent leaves the run instead of failing it (--on-fault).
  bool continue_on_fault() const;
  /// The factor the clock runs at: the one given, else 1 for a paced or deadline clock; 0 in
  /// lockstep.
  double factor() const;
  /// Empty when the options go together, else what is wrong, e.g. "--slot-deadline = 0.01 needs
  /// --clock deadline".
  std::string conflict() const;
  /// The options as otaform-orchestrator takes them (what the launcher passes on).
  std::vector<std::string> orchestrator_args() const;
};

/// Checks a --discovery-timeout / --round-timeout: empty when it is a number of seconds in
/// [0.1, 86400], else "--round-timeout = 1e-9, expected a number of seconds in [0.1, 86400]".
std::string seconds_error(const std::string& option, const std::string& text);
/// Checks a --real-time-factor: empty when it is 0 or in [0.001, 1e6], else
/// "--real-time-factor = -1, expected 0 (lockstep) or a factor in [0.001, 1e6] (1: real time)".
std::string real_time_factor_error(const std::string& text);

/// spdlog with the process name in every line, at `level`.
void setup_logging(const std::string& process_name, const std::string& level);

/// This machine's host name ("" if unknown): names command issuers and deployment records.
std::string host_name();

/// SIGINT / SIGTERM set a flag instead of killing the process, so DDS entities (and their shared
/// memory segments) are released on the way out; a process still running kStopDeadlineSeconds
/// after the first of them ends itself with kExitStopDeadline and a line on stderr (its DDS
/// teardown blocked: over shm, every send to the port of a process killed while it held the
/// port's lock waits a second and fails, Fast DDS 2.9). The launchers send SIGKILL 3 s after
/// SIGTERM: the deadline comes first, so the process's end is its own and says why.
/// Also installs the terminate handler below.
void install_signal_handlers();
bool stop_requested();
inline constexpr unsigned kStopDeadlineSeconds = 2;

/// std::terminate (an exception that left a thread, e.g. the "Interprocess mutex timeout when
/// locking" that Fast DDS 2.9's periodic heartbeat lets out of its event thread when a peer died
/// holding its shared-memory port's lock) logs the exception and ends the process with
/// kExitFailed instead of SIGABRT and a core dump, or with kExitTeardownAbort once the teardown
/// guard is armed. Installed by install_signal_handlers.
void install_terminate_handler();

/// From now on a SIGABRT (a failed assertion inside Fast DDS while this process leaves the
/// domain) ends the process with kExitTeardownAbort and a line on stderr saying so, instead of a
/// core dump: call it once the process's part of the run is complete and reported. So does a
/// teardown still running `deadline_seconds` later (seen at 10 000 agents: a 250-agent process
/// over UDP that never finished leaving the domain kept its host from exiting for minutes).
void arm_teardown_guard(unsigned deadline_seconds = 20);

/// How long a process whose part of a run is done waits for its last samples ("done" among them)
/// to be acknowledged before it leaves the domain (idl::Participant::await_acknowledgments): at
/// once where every reader is there to acknowledge, at most this where one is gone.
inline constexpr std::chrono::milliseconds kLeaveAcknowledgmentBudget{2000};

/// {"<topic>": {"samples": N, "bytes": B}, ...} of what this process sent (topics with traffic).
nlohmann::json sent_traffic_json(const idl::TrafficCounter& traffic);

/// Runs `body` and turns exceptions into a logged error and exit code: ScenarioError ->
/// kExitInvalidScenario, anything else -> kExitFailed (runtime/exit_codes.h).
int guarded_main(const std::string& process_name, const std::function<int()>& body);

}  // namespace otaform::runtime
