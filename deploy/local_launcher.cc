#include "deploy/local_launcher.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "deploy/shm_cleanup.h"
#include "idl/agent_ids.h"
#include "idl/deployment.h"
#include "idl/participant_options.h"
#include "idl/sparse_weights.h"
#include "output/directory_lock.h"
#include "output/file_io.h"
#include "output/output_directory.h"
#include "output/run_recorder.h"
#include "runtime/exit_codes.h"
#include "runtime/interrupt.h"
#include "runtime/process_options.h"

namespace otaform::deploy {
namespace {

struct Child {
  std::string name;
  pid_t pid = -1;
  std::filesystem::path log;  ///< empty: inherits the terminal
  bool exited = false;
  int code = 0;
  int signal = 0;     ///< the signal that ended it, 0 if it exited
  bool left = false;  ///< an agent lost under --on-fault continue: the run goes on without it
  std::vector<int> agents{};  ///< the agents of an agent process
  long max_rss_kb = 0;        ///< its peak resident set (wait4's ru_maxrss), once exited
  double cpu_s = 0.0;         ///< the CPU time it used, user and system (wait4), once exited
};

/// This host's agents, `per_process` to a process (the last group may be smaller).
std::vector<std::vector<int>> agent_groups(const std::vector<int>& agents, int per_process) {
  std::vector<std::vector<int>> groups;
  for (std::size_t i = 0; i < agents.size(); i += static_cast<std::size_t>(per_process)) {
    const auto end = std::min(agents.size(), i + static_cast<std::size_t>(per_process));
    groups.emplace_back(agents.begin() + static_cast<long>(i),
                        agents.begin() + static_cast<long>(end));
  }
  return groups;
}

/// How `otaform host` brings back the agents of a lost process: "--roles agents=0-4
/// --agents-per-process 5".
std::string rejoin_roles(const Child& c) {
  if (c.agents.empty()) return "--roles channel";
  std::string roles = "--roles agents=" + idl::agent_ids_text(c.agents);
  if (c.agents.size() > 1) roles += " --agents-per-process " + std::to_string(c.agents.size());
  return roles;
}

/// What ended a deployment that failed, as the launcher saw it (for DIR/summary.json).
struct Failure {
  std::string process;
  std::string reason;
};

/// "exited with code 3", "was killed by signal 9 (Killed)".
std::string how_it_ended(const Child& c) {
  if (c.signal != 0) {
    return "was killed by signal " + std::to_string(c.signal) + " (" + strsignal(c.signal) + ")";
  }
  return "exited with code " + std::to_string(c.code);
}

std::filesystem::path self_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::current_path() : exe.parent_path();
}

/// fork + exec; the child dies with the launcher and writes to `log` unless it is empty.
pid_t spawn(const std::vector<std::string>& argv, const std::filesystem::path& log,
            const char* tag) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid > 0) return pid;
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent)
    _exit(runtime::kExitCannotStart);  // the launcher died before prctl took effect
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  if (!log.empty()) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
  }
  execv(args[0], args.data());
  std::fprintf(stderr, "otaform %s: cannot start %s: %s\n", tag, args[0], std::strerror(errno));
  _exit(runtime::kExitCannotStart);
}

std::string tail_of(const std::filesystem::path& log, int lines) {
  std::ifstream f(log);
  std::vector<std::string> all;
  for (std::string line; std::getline(f, line);) all.push_back(line);
  std::string out;
  for (std::size_t i = all.size() > static_cast<std::size_t>(lines) ? all.size() - lines : 0;
       i < all.size(); ++i) {
    out += "    " + all[i] + "\n";
  }
  return out;
}

/// Reaps exited children without blocking.
void reap(std::vector<Child>& children) {
  for (;;) {
    int status = 0;
    rusage usage{};
    const pid_t pid = wait4(-1, &status, WNOHANG, &usage);
    if (pid <= 0) return;
    for (auto& c : children) {
      if (c.pid != pid) continue;
      c.exited = true;
      c.max_rss_kb = usage.ru_maxrss;
      c.cpu_s = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) * 1e-6;
      c.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      c.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    }
  }
}

bool all_exited(const std::vector<Child>& children) {
  return std::all_of(children.begin(), children.end(), [](const Child& c) { return c.exited; });
}

/// Waits up to `grace` for every child, then SIGTERM, then SIGKILL: nothing is left behind.
void stop_all(std::vector<Child>& children, std::chrono::milliseconds grace) {
  const auto wait_until = [&](std::chrono::steady_clock::time_point deadline) {
    while (!all_exited(children) && std::chrono::steady_clock::now() < deadline) {
      reap(children);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  };
  wait_until(std::chrono::steady_clock::now() + grace);
  for (auto& c : children) {
    if (!c.exited) kill(c.pid, SIGTERM);
  }
  wait_until(std::chrono::steady_clock::now() + std::chrono::seconds(3));
  for (auto& c : children) {
    if (!c.exited) {
      spdlog::warn("{} (pid {}) ignored SIGTERM: killing it", c.name, c.pid);
      kill(c.pid, SIGKILL);
    }
  }
  while (!all_exited(children)) {
    reap(children);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

/// Where this host's processes find the discovery servers: a 0.0.0.0 entry (this host's
/// orchestrator serving) at this host's address for the transport.
std::vector<std::string> reachable_servers(const LaunchOptions& opt) {
  std::vector<std::string> servers = opt.discovery_servers;
  for (std::string& entry : servers) {
    const auto at = idl::parse_discovery_server(entry, "--discovery-server");
    if (at.host == "0.0.0.0") {
      entry = idl::local_server_address(idl::parse_transport(opt.transport)) + ":" +
              std::to_string(at.port);
    }
  }
  return servers;
}

/// The --serve-discovery of this host's orchestrator ("" when it does not serve).
std::string served_discovery(const LaunchOptions& opt) {
  if (opt.discovery_servers.empty() || !opt.roles.orchestrator()) return "";
  const auto at = idl::parse_discovery_server(opt.discovery_servers.front(), "--discovery-server");
  return at.host == "0.0.0.0" ? at.text() : "";
}

/// DIR/deployment.json: where this deployment runs, for tools that join it (otaform inject).
void write_deployment_record(const LaunchOptions& opt, int domain, idl::DeploymentId id) {
  const std::string mode =
      !opt.discovery_servers.empty() ? "server" : (opt.peers.empty() ? "multicast" : "peers");
  const nlohmann::json record = {
      {"deployment_id", idl::deployment_id_hex(id)},
      {"domain", domain},
      {"transport", opt.transport},
      {"scenario", std::filesystem::absolute(opt.scenario).string()},
      {"launcher_pid", static_cast<long>(getpid())},
      {"host", runtime::host_name()},
      {"peers", opt.peers},
      {"discovery", {{"mode", mode}, {"servers", reachable_servers(opt)}}},
      {"security", opt.security_dir.empty()
                       ? std::string()
                       : std::filesystem::absolute(opt.security_dir).string()}};
  // otaform inject finds the deployment through it: a record that cannot be written ends the
  // launch before any process starts (WriteError names the file).
  output::write_file_atomically(opt.out_dir / "deployment.json", record.dump(2) + "\n");
}

/// DIR/processes.json (processes.rejoin.json for --rejoin): every process this launcher ran, how it
/// ended and its peak resident set (docs/runtime.md). Written after they all exited; a failure to
/// write it is a warning, since the run's own outputs are complete by then.
void write_process_record(const std::filesystem::path& out_dir, const std::string& name,
                          const std::vector<Child>& children, const char* tag) {
  nlohmann::json list = nlohmann::json::array();
  for (const Child& c : children) {
    nlohmann::json entry = {{"name", c.name},
                            {"pid", static_cast<long>(c.pid)},
                            {"exit_code", c.code},
                            {"max_rss_kb", c.max_rss_kb},
                            {"cpu_s", c.cpu_s}};
    if (c.signal != 0) entry["signal"] = c.signal;
    if (!c.agents.empty()) entry["agents"] = c.agents;
    list.push_back(std::move(entry));
  }
  try {
    output::write_file_atomically(out_dir / name,
                                  nlohmann::json{{"processes", list}}.dump(2) + "\n");
  } catch (const std::exception& e) {
    spdlog::warn("{}: {}", tag, e.what());
  }
}

/// A process other than the orchestrator that failed: any exit but 0 (told to shut down, or a
/// signal) and, while the orchestrator runs here, but kExitAborted (the orchestrator sent the
/// abort and will exit with the reason).
const Child* first_failure(std::vector<Child>& children, bool orchestrator_here,
                           bool agents_may_leave, const char* tag) {
  for (Child& c : children) {
    if (c.name == "orchestrator" || !c.exited || c.code == runtime::kExitOk || c.left) continue;
    if (agents_may_leave && (!c.agents.empty() || c.name == "channel") &&
        c.code != runtime::kExitRefused) {
      // --on-fault continue: the channel takes a lost agent out of the run once its lease runs
      // out (deadline clock), or the run waits for it to rejoin; a lost channel service stalls
      // the run until one takes its place.
      c.left = true;
      spdlog::warn(
          "{}: {} (pid {}) {}; the run goes on without {} (--on-fault continue: `otaform "
          "host {} --rejoin` brings {} back); log {}",
          tag, c.name, c.pid, how_it_ended(c), c.agents.size() > 1 ? "its agents" : "it",
          rejoin_roles(c), c.agents.size() > 1 ? "them" : "it", c.log.string());
      continue;
    }
    if (c.code == runtime::kExitTeardownAbort) continue;  // after its work: warned about later
    if (orchestrator_here && c.code == runtime::kExitAborted) continue;
    return &c;
  }
  return nullptr;
}

Failure report_failure(const Child& c, const char* tag) {
  if (c.code == runtime::kExitOrphaned) {
    spdlog::error(
        "{}: {} (pid {}) lost the orchestrator: it vanished without shutdown or abort (crashed, "
        "killed, or its host is unreachable); log {}",
        tag, c.name, c.pid, c.log.string());
  } else if (c.code == runtime::kExitAborted) {
    spdlog::error(
        "{}: {} (pid {}) was aborted by the orchestrator: the run failed (the "
        "orchestrator's output says why); log {}",
        tag, c.name, c.pid, c.log.string());
  } else {
    spdlog::error("{}: {} (pid {}) {} early; log {}:\n{}", tag, c.name, c.pid, how_it_ended(c),
                  c.log.string(), tail_of(c.log, 8));
  }
  return {c.name, c.name + " (pid " + std::to_string(c.pid) + ") " + how_it_ended(c) +
                      (c.code == runtime::kExitOrphaned ? ": it lost the orchestrator" : "")};
}

/// The orchestrator (children.front()) exited with `result`: it told everyone to shut down (or
/// abort), so give them a moment, then insist. A failed orchestrator may not have reached anyone:
/// do not wait for long.
int after_orchestrator(std::vector<Child>& children, int result, const std::filesystem::path& logs,
                       const char* tag, Failure& failure) {
  const Child& orchestrator = children.front();
  if (orchestrator.signal != 0) {
    failure = {"orchestrator", "the orchestrator (pid " + std::to_string(orchestrator.pid) + ") " +
                                   how_it_ended(orchestrator)};
    spdlog::error("{}: {}", tag, failure.reason);
    result = runtime::kExitFailed;
  }
  if (result == runtime::kExitTeardownAbort) {
    spdlog::warn(
        "{}: the orchestrator aborted while leaving the DDS domain, after writing "
        "everything: the run stands",
        tag);
    result = runtime::kExitOk;
  }
  stop_all(children, std::chrono::milliseconds(result == runtime::kExitOk ? 5000 : 1000));
  for (const auto& c : children) {
    if (c.name != "orchestrator" && c.code != runtime::kExitOk && result == runtime::kExitOk &&
        !c.left) {
      spdlog::warn("{}: {} exited with code {} after the run was complete (log {})", tag, c.name,
                   c.code, c.log.string());
    }
  }
  if (result != runtime::kExitOk) {
    spdlog::error("{}: failed (orchestrator exit code {}); process logs in {}", tag, result,
                  logs.string());
  }
  return result;
}

/// With the orchestrator here (children.front()): until it exits, its code is the result. On a
/// host without it: until every process has exited 0 (its "shutdown" reached them all). Either
/// way kExitFailed as soon as a process fails (an agent, with agents_may_leave, only warns: the
/// channel takes it out of the run), kExitInterrupted on SIGINT / SIGTERM.
int supervise(std::vector<Child>& children, bool orchestrator_here, bool agents_may_leave,
              const std::filesystem::path& logs, const char* tag, Failure& failure,
              ShmFootprint& footprint, DiscoveryPortKeeper* discovery_port) {
  auto next_look = std::chrono::steady_clock::now();
  for (;;) {
    reap(children);
    // As soon as the first process has made the domain's discovery port (shm only).
    if (discovery_port != nullptr && !discovery_port->held()) discovery_port->keep();
    if (const auto now = std::chrono::steady_clock::now(); now >= next_look) {
      // What the deployment holds in /dev/shm, to clean up after a kill or a crash.
      for (const Child& c : children) {
        if (!c.exited) footprint.observe(c.pid);
      }
      next_look = now + std::chrono::milliseconds(250);
    }
    if (const int sig = runtime::interrupt_signal(); sig != 0) {
      spdlog::warn("{}: interrupted; stopping {} processes", tag, children.size());
      failure = {std::string("otaform ") + tag,
                 runtime::interrupted_reason(std::string("otaform ") + tag, sig)};
      // Passed on at once: a SIGTERM for the launcher alone reaches nobody else (a Ctrl-C
      // reaches the whole foreground group, and a second one changes nothing).
      for (const Child& c : children) {
        if (!c.exited) kill(c.pid, sig);
      }
      stop_all(children, std::chrono::milliseconds(2000));
      return runtime::kExitInterrupted;
    }
    if (orchestrator_here && children.front().exited) {
      return after_orchestrator(children, children.front().code, logs, tag, failure);
    }
    if (const Child* failed = first_failure(children, orchestrator_here, agents_may_leave, tag)) {
      // A process that fails while the orchestrator is exiting (it sends "shutdown" last, once
      // everything is written) failed in its own teardown: the run stands, after_orchestrator
      // warns about it. Otherwise the deployment has failed. A process that stepped back
      // (kExitRefused: another process holds its name) never took part: whatever the
      // orchestrator does next runs with somebody else's process, so the launch is refused now.
      if (orchestrator_here && failed->code != runtime::kExitRefused) {
        const auto grace = std::chrono::steady_clock::now() + std::chrono::seconds(1);
        while (!children.front().exited && std::chrono::steady_clock::now() < grace) {
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
          reap(children);
        }
        if (children.front().exited && children.front().code == runtime::kExitOk) {
          return after_orchestrator(children, children.front().code, logs, tag, failure);
        }
      }
      failure = report_failure(*failed, tag);
      const int code =
          failed->code == runtime::kExitRefused ? runtime::kExitRefused : runtime::kExitFailed;
      stop_all(children, std::chrono::milliseconds(0));
      return code;
    }
    if (!orchestrator_here && all_exited(children)) {
      spdlog::info("{}: all {} processes shut down by the orchestrator", tag, children.size());
      for (const Child& c : children) {
        if (c.code == runtime::kExitTeardownAbort) {
          spdlog::warn("{}: {} aborted while leaving the DDS domain after its work (log {})", tag,
                       c.name, c.log.string());
        }
      }
      return runtime::kExitOk;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

/// What the launcher saw of a failed deployment, added to DIR/summary.json: the orchestrator may
/// have recorded the failure itself (it is told to stop when another process dies: it then says
/// "interrupted"), or have died without a word. The process that failed and how is the
/// launcher's to say. Runs the orchestrator could not enter (a kill -9) are read back from their
/// CSVs (output::recover_run), so that `otaform analyze DIR` works on what was recorded.
void record_failure(const std::filesystem::path& out_dir, const core::Scenario& scenario,
                    const Failure& failure, bool interrupted) {
  const std::filesystem::path path = out_dir / "summary.json";
  std::ifstream in(path);
  if (!in) return;  // the orchestrator never got as far as the output directory
  nlohmann::json doc = nlohmann::json::parse(in, nullptr, false);
  if (!doc.is_object() || doc.value("status", "") == "complete") return;
  // A killed orchestrator leaves the room it kept for recording a failure: this is that.
  output::release_reserve(out_dir);
  nlohmann::json record = doc.value("failure", nlohmann::json::object());
  if (record.contains("reason") && record["reason"] != failure.reason) {
    record["orchestrator_reason"] = record["reason"];
  }
  record["reason"] = failure.reason;
  record["process"] = failure.process;
  if (!doc.contains("runs") || !doc["runs"].is_array()) doc["runs"] = nlohmann::json::array();
  std::set<std::string> entered;
  for (const auto& run : doc["runs"]) {
    if (run.is_object()) entered.insert(run.value("slug", ""));
  }
  // Runs go in order, each entered as it ends: the first not entered that has a folder broke
  // off (or was being entered as its orchestrator was killed: it reached its horizon).
  for (const core::RunSpec& run : scenario.runs) {
    if (entered.count(run.slug) != 0) continue;
    if (!std::filesystem::exists(out_dir / run.slug / "rounds.csv")) break;
    try {
      const output::RecoveredRun recovered = output::recover_run(out_dir, run);
      if (recovered.finished) {
        nlohmann::json entry = recovered.summary;
        entry["status"] = "complete";
        doc["runs"].push_back(std::move(entry));
        continue;
      }
      doc["runs"].push_back(output::incomplete_run(recovered.summary, recovered.last_instant));
      if (!record.contains("run")) {
        record["run"] = run.slug;
        record["last_instant"] = recovered.last_instant;
      }
    } catch (const std::exception& e) {
      spdlog::error("could not read back run {} from {}: {}", run.slug, out_dir.string(), e.what());
      if (!record.contains("run")) record["run"] = run.slug;
    }
    break;
  }
  doc["failure"] = record;
  doc["status"] = interrupted ? "interrupted" : "failed";
  try {
    output::write_file_atomically(
        path, doc.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  } catch (const std::exception& e) {
    spdlog::error("could not record the failure in {}: {}", path.string(), e.what());
  }
}

}  // namespace

std::chrono::milliseconds start_gap(const LaunchOptions& options, std::size_t agent_processes) {
  std::chrono::milliseconds gap =
      options.start_gap_ms                    ? std::chrono::milliseconds(*options.start_gap_ms)
      : agent_processes >= kStartGapProcesses ? kStartGapAtScale
                                              : std::chrono::milliseconds(0);
  // Fast DDS 2.9's PKI-DH handshake can stall for good between two participants that discover
  // each other at the same instant (seen in 2 of 8 secured starts of 6 processes, never in 27
  // with starts 100 ms apart): secured processes start one after the other.
  if (!options.security_dir.empty()) gap = std::max(gap, kSecuredStartGap);
  return gap;
}

/// The processes a launcher of `opt` starts for these agent groups: one each, and the channel
/// service and the orchestrator by its roles.
std::size_t process_count(const LaunchOptions& opt, const std::vector<std::vector<int>>& groups) {
  return groups.size() + (opt.roles.channel() ? 1 : 0) + (opt.roles.orchestrator() ? 1 : 0);
}

std::string process_count_error(const LaunchOptions& opt, const core::Scenario& scenario) {
  if (opt.agents_per_process < 1) {
    return "otaform " + opt.command +
           ": --agents-per-process = " + std::to_string(opt.agents_per_process) +
           ", expected K >= 1";
  }
  const auto n = static_cast<std::size_t>(core::max_agents(scenario));
  if (n > idl::kMaxSide) {
    return "otaform " + opt.command + ": " + std::to_string(n) + " agents, expected at most " +
           std::to_string(idl::kMaxSide) +
           " in a deployment (a ChannelReport indexes H_k's entries i n + j in 32 bits; "
           "docs/limits.md): run larger swarms with `otaform sim`";
  }
  const std::size_t processes =
      process_count(opt, agent_groups(opt.roles.agent_ids(n), opt.agents_per_process));
  if (processes <= static_cast<std::size_t>(kMaxProcessesPerHost)) return "";
  return "otaform " + opt.command + ": " + std::to_string(processes) +
         " processes on this host, expected at most " + std::to_string(kMaxProcessesPerHost) +
         " (one Fast DDS participant each; docs/limits.md): group the agents with "
         "--agents-per-process K, or spread them over several hosts with `otaform host --roles "
         "agents=...`";
}

int launch_local(const LaunchOptions& opt, const core::Scenario& scenario) {
  const auto n = static_cast<std::size_t>(core::max_agents(scenario));
  const std::vector<int> agents = opt.roles.agent_ids(n);
  const std::filesystem::path bin = opt.bin_dir.empty() ? self_dir() : opt.bin_dir;
  // Before anything is created: a bad $OTAFORM_DOMAIN throws here (the CLI checks it earlier).
  // Unset, concurrent launches rarely collide on a domain derived from the pid.
  const int domain = opt.domain
                         ? *opt.domain
                         : idl::domain_from_env().value_or(1 + static_cast<int>(getpid() % 200));
  if (const std::string why = process_count_error(opt, scenario); !why.empty()) {
    throw std::invalid_argument(why);
  }
  const auto groups = agent_groups(agents, opt.agents_per_process);
  const std::size_t processes = process_count(opt, groups);
  const idl::DeploymentId deployment =
      opt.deployment_id.value_or(idl::derived_deployment_id(scenario.hash, domain));
  // The orchestrator's group writes the metrics: one such run per output directory (its children
  // share the lock; agent-only hosts write only their logs).
  std::optional<output::DirectoryLock> lock;
  if (opt.roles.orchestrator()) lock.emplace(opt.out_dir, "otaform " + opt.command);
  const std::filesystem::path logs = opt.out_dir / "logs";
  std::filesystem::create_directories(logs);
  const char* tag = opt.command.c_str();
  // Shared-memory files of this deployment are those written from now on (a second of slack for
  // coarse file-system clocks).
  const auto started = std::filesystem::file_time_type::clock::now() - std::chrono::seconds(1);
  // The domain's ports that a deployment killed whole left (nobody holds them): a dead discovery
  // port taken for this one's would keep its processes from hearing each other.
  if (const int stale = remove_stale_domain_ports(domain); stale > 0) {
    spdlog::info("{}: removed {} shared-memory port file(s) of DDS domain {} that no process holds",
                 tag, stale, domain);
  }

  std::vector<std::string> common = {
      "--scenario",      std::filesystem::absolute(opt.scenario).string(),
      "--domain",        std::to_string(domain),
      "--transport",     opt.transport,
      "--deployment-id", idl::deployment_id_hex(deployment),
      "--log-level",     opt.log_level};
  if (opt.seed) common.insert(common.end(), {"--seed", std::to_string(*opt.seed)});
  if (!opt.security_dir.empty()) {
    common.insert(common.end(),
                  {"--security", std::filesystem::absolute(opt.security_dir).string()});
  }
  if (!opt.peers.empty()) {
    common.insert(common.end(), {"--peers", fmt::format("{}", fmt::join(opt.peers, ","))});
  }
  if (!opt.discovery_servers.empty()) {
    common.insert(common.end(), {"--discovery-server",
                                 fmt::format("{}", fmt::join(reachable_servers(opt), ","))});
  }
  auto argv_of = [&](const std::string& exe, std::vector<std::string> extra) {
    std::vector<std::string> v{(bin / exe).string()};
    v.insert(v.end(), common.begin(), common.end());
    v.insert(v.end(), extra.begin(), extra.end());
    return v;
  };

  runtime::catch_interrupts();
  spdlog::info(
      "{}: scenario '{}' ({} runs, {} agents): starting {} processes on DDS domain {} ({}), "
      "deployment {}",
      tag, scenario.name, scenario.runs.size(), n, processes, domain, opt.transport,
      idl::deployment_id_hex(deployment));
  std::vector<Child> children;
  if (opt.roles.orchestrator()) {
    std::vector<std::string> orch_extra = {"--out", opt.out_dir.string()};
    const std::vector<std::string> clock = opt.clock.orchestrator_args();
    orch_extra.insert(orch_extra.end(), clock.begin(), clock.end());
    if (!opt.plots) orch_extra.push_back("--no-plots");
    if (opt.mcap) orch_extra.push_back("--mcap");
    if (opt.live) orch_extra.insert(orch_extra.end(), {"--live", std::to_string(*opt.live)});
    if (opt.share_domain) orch_extra.push_back("--share-domain");
    const std::vector<std::string> ros2 = opt.ros2.args(false);
    orch_extra.insert(orch_extra.end(), ros2.begin(), ros2.end());
    if (const std::string serve = served_discovery(opt); !serve.empty()) {
      orch_extra.insert(orch_extra.end(), {"--serve-discovery", serve});
      spdlog::info("{}: the orchestrator is the discovery server, listening on {}", tag, serve);
    }
    write_deployment_record(opt, domain, deployment);
    children.push_back(
        {"orchestrator", spawn(argv_of("otaform-orchestrator", orch_extra), {}, tag), {}});
  }
  const std::chrono::milliseconds stagger = start_gap(opt, groups.size());
  if (stagger.count() > 0 && groups.size() > 1) {
    spdlog::info("{}: starting the processes {} ms apart", tag, stagger.count());
  }
  if (opt.roles.channel()) {
    std::this_thread::sleep_for(stagger);
    children.push_back({"channel", -1, logs / (opt.rejoin ? "channel.rejoin.log" : "channel.log")});
    children.back().pid =
        spawn(argv_of("otaform-channel", opt.rejoin ? std::vector<std::string>{"--rejoin"}
                                                    : std::vector<std::string>{}),
              children.back().log, tag);
  }
  for (const std::vector<int>& group : groups) {
    std::this_thread::sleep_for(stagger);
    const std::string name = idl::agents_process_name(group);
    children.push_back({name, -1, logs / (name + (opt.rejoin ? ".rejoin.log" : ".log"))});
    children.back().agents = group;
    std::vector<std::string> args =
        group.size() == 1 ? std::vector<std::string>{"--id", std::to_string(group[0])}
                          : std::vector<std::string>{"--ids", idl::agent_ids_text(group)};
    if (opt.rejoin) args.push_back("--rejoin");
    // On robots: every agent of the group (the launch refuses a group of several with robots).
    const bool on_robot = std::all_of(group.begin(), group.end(), [&opt](int i) {
      return std::find(opt.ros2_odometry.begin(), opt.ros2_odometry.end(), i) !=
             opt.ros2_odometry.end();
    });
    const std::vector<std::string> ros2 = opt.ros2.args(on_robot);
    args.insert(args.end(), ros2.begin(), ros2.end());
    children.back().pid = spawn(argv_of("otaform-agent", args), children.back().log, tag);
  }
  Failure failure;
  ShmFootprint footprint(domain);
  // A killed process must not take the domain's shared-memory discovery port with it.
  std::optional<DiscoveryPortKeeper> discovery_port;
  if (idl::uses_shared_memory(idl::parse_transport(opt.transport))) discovery_port.emplace(domain);
  const int result =
      supervise(children, opt.roles.orchestrator(), opt.clock.continue_on_fault(), logs, tag,
                failure, footprint, discovery_port ? &*discovery_port : nullptr);
  if (discovery_port) discovery_port->release();  // before the leftovers: it is the launcher's
  if (result != runtime::kExitOk && opt.roles.orchestrator() && !failure.reason.empty()) {
    record_failure(opt.out_dir, scenario, failure, result == runtime::kExitInterrupted);
  }
  write_process_record(opt.out_dir, opt.rejoin ? "processes.rejoin.json" : "processes.json",
                       children, tag);
  // Every child has exited (supervise reaps them all on every path): what a killed or crashed one
  // left in /dev/shm is no one's any more (and only the deployment's own is touched).
  if (const int removed = remove_abandoned_shm_files(footprint, started); removed > 0) {
    spdlog::info("{}: removed {} shared-memory file(s) left in /dev/shm by exited processes", tag,
                 removed);
  }
  return result;
}

}  // namespace otaform::deploy
