#include "runtime/process_options.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>

#include "config/json_file.h"
#include "config/scenario_error.h"
#include "config/scenario_loader.h"
#include "idl/profiles_file.h"
#include "idl/topics.h"
#include "runtime/dds_options.h"
#include "runtime/exit_codes.h"

namespace otaform::runtime {
namespace {
std::atomic<bool> g_stop{false};
std::atomic<bool> g_teardown_armed{false};

extern "C" void on_process_signal(int /*sig*/) {
  if (!g_stop.exchange(true)) ::alarm(kStopDeadlineSeconds);  // the first one starts the deadline
}

/// Async-signal-safe: a line on stderr, then _exit(code).
template <std::size_t N>
[[noreturn]] void say_and_exit(const char (&line)[N], int code) {
  [[maybe_unused]] const auto written = ::write(STDERR_FILENO, line, N - 1);
  ::_exit(code);
}

extern "C" void on_stop_deadline(int /*sig*/) {
  static_assert(kStopDeadlineSeconds == 2, "the message below says 2 s");
  static const char kMessage[] =
      "still leaving the DDS domain 2 s after SIGINT / SIGTERM (a send is blocked, e.g. on the "
      "shared-memory port of a process killed while it held the port's lock): exiting without "
      "the rest of the teardown\n";
  say_and_exit(kMessage, kExitStopDeadline);
}

[[noreturn]] void on_terminate() {
  std::string what = "std::terminate without an exception";
  if (const std::exception_ptr current = std::current_exception()) {
    what = "an exception of unknown type left a thread";
    try {
      std::rethrow_exception(current);
    } catch (const std::exception& e) {
      what = std::string("an exception left a thread: '") + e.what() + "'";
    } catch (...) {
    }
  }
  const bool teardown = g_teardown_armed.load();
  // boost.interprocess's message, thrown by Fast DDS 2.9's shared-memory transport
  const bool shm_lock = what.find("Interprocess mutex timeout") != std::string::npos;
  spdlog::error("{}{}; exiting with code {}{}", what,
                teardown ? ", while leaving the DDS domain after the run was complete" : "",
                teardown ? kExitTeardownAbort : kExitFailed,
                shm_lock ? " (Fast DDS's shared-memory transport: a process of the deployment "
                           "died holding the lock of a port; its end is the cause)"
                         : "");
  spdlog::default_logger()->flush();
  std::fflush(nullptr);
  ::_exit(teardown ? kExitTeardownAbort : kExitFailed);
}
}  // namespace

void ProcessOptions::add_to(CLI::App& app) {
  app.add_option("--scenario", scenario, "Scenario file (every process reads the same one)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--seed", seed, "Override the scenario's seed")
      ->check(CLI::Validator([](std::string& s) { return config::seed_option_error(s); }, "SEED"));
  add_domain_option(app, domain, "default: $OTAFORM_DOMAIN, else 0");
  add_transport_option(
      app, transport, {idl::kTransports.begin(), idl::kTransports.end()},
      "default | udp_loopback | shm | udp (default: $OTAFORM_TRANSPORT, else default)");
  add_peers_option(app, peers,
                   "Transport udp: unicast discovery peers, the IPv4 addresses or host names of "
                   "the other hosts, comma-separated (default: $OTAFORM_PEERS, else multicast "
                   "discovery)");
  add_discovery_server_option(
      app, discovery_servers,
      "Discover through these discovery servers instead of multicast: ADDR:PORT, "
      "comma-separated, entry i being server id i (default: $ROS_DISCOVERY_SERVER "
      "when set, else multicast or --peers); transports udp, udp_loopback, default");
  app.add_option("--security", security,
                 "DDS Security directory of `otaform security init` (default: "
                 "$OTAFORM_SECURITY_DIR, else none); the process authenticates as its name")
      ->check(CLI::ExistingDirectory);
  add_deployment_id_option(
      app, deployment_id,
      "The deployment this process belongs to, 1 to 16 hex digits: it sees only the samples of "
      "processes of the same deployment (default: derived from the scenario hash and the domain, "
      "what every hand-started process of the scenario agrees on)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.parse_complete_callback([this] {
    domain = resolve_domain(domain);
    check_profiles_file();
  });
}

void ProcessOptions::add_serve_option(CLI::App& app) {
  app.add_option("--serve-discovery", serve_discovery,
                 "Be the deployment's discovery server (id 0), listening on ADDR:PORT (0.0.0.0: "
                 "every address of the transport); the others use --discovery-server")
      ->check(CLI::Validator(
          [](std::string& v) { return discovery_server_error(v, "--serve-discovery"); },
          "ADDR:PORT"));
}

std::string discovery_server_error(const std::string& text, const std::string& option) {
  try {
    idl::parse_discovery_servers(text, option);
    return "";
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
}

std::string deployment_id_error(const std::string& text) {
  try {
    idl::parse_deployment_id(text, "--deployment-id");
    return "";
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
}

void add_deployment_id_option(CLI::App& app, std::optional<idl::DeploymentId>& id,
                              const std::string& help) {
  app.add_option_function<std::string>(
         "--deployment-id",
         [&id](const std::string& text) { id = idl::parse_deployment_id(text, "--deployment-id"); },
         help)
      ->type_name("HEX")
      ->check(CLI::Validator([](std::string& v) { return deployment_id_error(v); }, "HEX"));
}

std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return usage_exit_code(app, e);
  }
  return std::nullopt;
}

int usage_exit_code(const CLI::App& app, const CLI::ParseError& e) {
  const int cli11 = app.exit(e);
  // CLI::Success and the help / version requests are 0; CLI::RuntimeError carries its own code.
  if (cli11 == 0) return kExitOk;
  return e.get_name() == "RuntimeError" ? cli11 : kExitUsage;
}

std::optional<int> resolve_domain(const std::optional<int>& domain) {
  if (domain) return domain;
  try {
    return idl::domain_from_env();
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError(e.what());
  }
}

core::Scenario ProcessOptions::load() const { return config::load_scenario(scenario, seed); }

idl::ParticipantOptions ProcessOptions::participant(const core::Scenario& s, std::string name,
                                                    std::string role, int id) const {
  idl::ParticipantOptions p;
  p.name = std::move(name);
  p.role = std::move(role);
  p.id = id;
  p.scenario_hash = s.hash;
  p.swarm_size = std::max(1, core::max_agents(s));
  p.domain = domain;
  if (!transport.empty()) p.transport = idl::parse_transport(transport);
  if (!security.empty()) p.security_dir = security;
  if (!peers.empty()) p.peers = peers;
  if (!discovery_servers.empty()) p.discovery_servers = discovery_servers;
  p.serve_discovery = serve_discovery;
  p.deployment = deployment_id;
  return p;
}

void setup_logging(const std::string& process_name, const std::string& level) {
  spdlog::set_level(spdlog::level::from_str(level));
  spdlog::set_pattern("[%H:%M:%S.%e] [" + process_name + "] [%^%l%$] %v");
}

void check_profiles_file() {
  const char* text = std::getenv(idl::kProfilesFileVariable);
  if (text == nullptr || *text == '\0') return;
  const std::string path(text);
  std::string why = config::regular_file_error(path, config::kMaxProfilesBytes);
  if (why.empty()) why = idl::profiles_xml_error(path);
  if (why.empty()) return;
  throw CLI::ValidationError(idl::kProfilesFileVariable,
                             std::string(idl::kProfilesFileVariable) + " = '" + path +
                                 "', expected a Fast DDS XML profiles file (" + why + ")");
}

void install_signal_handlers() {
  std::signal(SIGALRM, on_stop_deadline);
  std::signal(SIGINT, on_process_signal);
  std::signal(SIGTERM, on_process_signal);
  install_terminate_handler();
}

void install_terminate_handler() { std::set_terminate(on_terminate); }

bool stop_requested() { return g_stop.load(); }

namespace {

/// The whole of `text` as a finite number, or nullopt.
std::optional<double> number(const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front())) != 0 || *end != '\0' ||
      errno == ERANGE || !std::isfinite(x)) {
    return std::nullopt;
  }
  return x;
}

}  // namespace

std::string seconds_error(const std::string& option, const std::string& text) {
  const auto s = number(text);
  if (s && *s >= ClockOptions::kMinSeconds && *s <= ClockOptions::kMaxSeconds) return "";
  return option + " = " + text + ", expected a number of seconds in [0.1, 86400]";
}

std::string real_time_factor_error(const std::string& text) {
  const auto f = number(text);
  if (f && (*f == 0.0 || (*f >= ClockOptions::kMinFactor && *f <= ClockOptions::kMaxFactor))) {
    return "";
  }
  return "--real-time-factor = " + text +
         ", expected 0 (lockstep) or a factor in [0.001, 1e6] (1: real time)";
}

void ClockOptions::add_to(CLI::App& app) {
  const auto seconds = [](const std::string& option) {
    return CLI::Validator([option](std::string& v) { return seconds_error(option, v); }, "SECONDS");
  };
  app.add_option("--discovery-timeout", discovery_timeout_s,
                 "Seconds to wait for every process (default 30)")
      ->check(seconds("--discovery-timeout"));
  app.add_option("--round-timeout", round_timeout_s,
                 "Seconds without progress before a run fails (default 10)")
      ->check(seconds("--round-timeout"));
  app.add_option("--real-time-factor", real_time_factor,
                 "Run the sampling clock against the wall clock: t_k at start + t_k / factor "
                 "(1 = real time). Alone it selects --clock paced (the results are those of "
                 "lockstep; pacing leaves time to watch or inject); default 1 for paced and "
                 "deadline clocks")
      ->check(CLI::Validator([](std::string& v) { return real_time_factor_error(v); }, "FACTOR"));
  app.add_option("--clock", clock,
                 "lockstep (default: every round waits for every process, exact), paced "
                 "(lockstep at --real-time-factor), or deadline (ticks on the wall clock, each "
                 "slot closes at its deadline: late broadcasts are left out, an agent without its "
                 "aggregate holds its reference; what happened goes into DIR/scenario.json)")
      ->check(CLI::IsMember({"lockstep", "paced", "deadline"}));
  app.add_option("--on-fault", on_fault,
                 "abort (the run fails when a process is lost; the default of lockstep and paced "
                 "clocks) or continue (the deadline clock's default: an agent that sends no "
                 "broadcast for --agent-lease seconds leaves the superposition, recorded, and the "
                 "run goes on; lockstep and paced: the run waits up to --rejoin-timeout for it; "
                 "either way it comes back with otaform-agent --id I --rejoin)")
      ->check(CLI::IsMember({"abort", "continue"}));
  app.add_option("--agent-lease", agent_lease_s,
                 "--on-fault continue: seconds without a broadcast (deadline clock) or a report "
                 "(lockstep, paced) after which an agent is gone (default 2)")
      ->check(CLI::Validator([](std::string& v) { return seconds_error("--agent-lease", v); },
                             "SECONDS"));
  app.add_option("--rejoin-timeout", rejoin_timeout_s,
                 "--on-fault continue under lockstep and paced clocks: seconds a stalled run "
                 "waits for a lost agent to rejoin before it fails (default 120)")
      ->check(CLI::Validator([](std::string& v) { return seconds_error("--rejoin-timeout", v); },
                             "SECONDS"));
  app.add_option("--slot-deadline", slot_deadline_s,
                 "Deadline clock: wall-clock seconds from a tick to the close of its slot "
                 "(default: half the round's period on the wall clock)")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            const auto s = number(v);
            if (s && *s >= kMinSlotDeadline && *s <= kMaxSeconds) return "";
            return "--slot-deadline = " + v + ", expected a number of seconds in [1e-05, 86400]";
          },
          "SECONDS"));
}

ClockMode ClockOptions::mode() const {
  if (clock == "deadline") return ClockMode::kDeadline;
  if (clock == "paced" || (clock.empty() && real_time_factor > 0)) return ClockMode::kPaced;
  return ClockMode::kLockstep;
}

bool ClockOptions::continue_on_fault() const {
  return on_fault == "continue" || (on_fault.empty() && mode() == ClockMode::kDeadline);
}

double ClockOptions::factor() const {
  if (mode() == ClockMode::kLockstep) return 0.0;
  return real_time_factor > 0 ? real_time_factor : 1.0;
}

std::string ClockOptions::conflict() const {
  if (clock == "lockstep" && real_time_factor > 0) {
    return "--real-time-factor = " + fmt::format("{}", real_time_factor) +
           " with --clock lockstep, expected --clock paced or deadline (lockstep runs as fast as "
           "rounds complete)";
  }
  if (rejoin_timeout_s != 120 && (!continue_on_fault() || mode() == ClockMode::kDeadline)) {
    return "--rejoin-timeout = " + fmt::format("{}", rejoin_timeout_s) +
           " needs --on-fault continue with --clock lockstep or paced (a deadline run goes on "
           "without a lost agent)";
  }
  if (slot_deadline_s > 0 && mode() != ClockMode::kDeadline) {
    return "--slot-deadline = " + fmt::format("{}", slot_deadline_s) +
           " needs --clock deadline (the other clocks wait for every broadcast)";
  }
  return "";
}

std::vector<std::string> ClockOptions::orchestrator_args() const {
  std::vector<std::string> args = {"--discovery-timeout", fmt::format("{}", discovery_timeout_s),
                                   "--round-timeout", fmt::format("{}", round_timeout_s)};
  if (!clock.empty()) args.insert(args.end(), {"--clock", clock});
  if (real_time_factor > 0) {
    args.insert(args.end(), {"--real-time-factor", fmt::format("{}", real_time_factor)});
  }
  if (slot_deadline_s > 0) {
    args.insert(args.end(), {"--slot-deadline", fmt::format("{}", slot_deadline_s)});
  }
  if (!on_fault.empty()) args.insert(args.end(), {"--on-fault", on_fault});
  if (agent_lease_s != 2) {
    args.insert(args.end(), {"--agent-lease", fmt::format("{}", agent_lease_s)});
  }
  if (rejoin_timeout_s != 120) {
    args.insert(args.end(), {"--rejoin-timeout", fmt::format("{}", rejoin_timeout_s)});
  }
  return args;
}

namespace {
extern "C" void on_teardown_abort(int /*sig*/) {
  static const char kMessage[] =
      "aborted while leaving the DDS domain after the run was complete (a Fast DDS assertion in "
      "participant teardown); the results stand\n";
  say_and_exit(kMessage, kExitTeardownAbort);
}

extern "C" void on_teardown_deadline(int /*sig*/) {
  static const char kMessage[] =
      "still leaving the DDS domain after the run was complete (the teardown guard's deadline): "
      "exiting without the rest of the teardown; the results stand\n";
  say_and_exit(kMessage, kExitTeardownAbort);
}
}  // namespace

void arm_teardown_guard(unsigned deadline_seconds) {
  g_teardown_armed.store(true);
  std::signal(SIGABRT, on_teardown_abort);
  // The teardown's own deadline; a later SIGINT / SIGTERM still shortens it to
  // kStopDeadlineSeconds (on_process_signal), ending the same way. A stop already requested
  // keeps its shorter deadline and its exit code (kExitStopDeadline): the launchers kill 3 s
  // after SIGTERM, so 20 s from now would come too late.
  if (g_stop.load()) return;
  std::signal(SIGALRM, on_teardown_deadline);
  const unsigned pending = ::alarm(deadline_seconds);
  if (g_stop.load()) {  // a signal came in between: its deadline stands
    std::signal(SIGALRM, on_stop_deadline);
    ::alarm(pending > 0 ? pending : 1);
  }
}

std::string host_name() {
  std::array<char, 256> host{};
  if (gethostname(host.data(), host.size() - 1) != 0) return "";
  return host.data();
}

nlohmann::json sent_traffic_json(const idl::TrafficCounter& traffic) {
  nlohmann::json j = nlohmann::json::object();
  for (idl::Topic topic : idl::kAllTopics) {
    const idl::TopicTraffic t = traffic.snapshot(topic);
    if (t.samples_sent == 0) continue;
    j[std::string(idl::topic_name(topic))] = {{"samples", t.samples_sent}, {"bytes", t.bytes_sent}};
  }
  return j;
}

int guarded_main(const std::string& process_name, const std::function<int()>& body) {
  try {
    return body();
  } catch (const config::ScenarioError& e) {
    spdlog::error("invalid scenario: {}", e.what());
    std::fprintf(stderr, "%s: invalid scenario: %s\n", process_name.c_str(), e.what());
    return kExitInvalidScenario;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitFailed;
  }
}

}  // namespace otaform::runtime
