#pragma once
/// What the system tests share to drive real processes: a child process with its output in a
/// file (SIGKILLed if a test leaves it running), a scratch directory, whole-file reads, the
/// process table.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace otaform::system_test {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

inline std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The JSON document in `path` (when it is not: a failure of the test, and an empty object).
inline nlohmann::json read_json(const fs::path& path) {
  try {
    return nlohmann::json::parse(read_text(path));
  } catch (const nlohmann::json::exception& e) {
    ADD_FAILURE() << path << ": " << e.what();
    return nlohmann::json::object();
  }
}

/// The lines of a text, without their line ends.
inline std::vector<std::string> text_lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

/// The cells of one CSV line (no quoting in otaform's files); an empty last cell is kept.
inline std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

/// A CSV file as rows of cells, header first.
inline std::vector<std::vector<std::string>> read_csv(const fs::path& path) {
  std::vector<std::vector<std::string>> rows;
  for (const std::string& line : text_lines(read_text(path))) rows.push_back(csv_cells(line));
  return rows;
}

/// rounds.csv without its latency_ms column (wall clock: only distributed runs have it), for
/// comparing a distributed run with the simulator cell by cell.
/// The rows of OUT/<slug>/agents.csv kept by keep(k, agent), the header always, each with its
/// newline: what two runs' agents must agree on where only some agents or rounds count (a
/// deadline run's replay, a returned agent from its return).
inline std::string agent_rows_where(const fs::path& out, const std::function<bool(int, int)>& keep,
                                    const std::string& slug = "default") {
  std::string kept;
  for (const std::string& line : text_lines(read_text(out / slug / "agents.csv"))) {
    const auto cells = csv_cells(line);
    if (cells.size() < 3 || cells[0] == "k" || keep(std::stoi(cells[0]), std::stoi(cells[2]))) {
      kept += line + "\n";
    }
  }
  return kept;
}

inline std::vector<std::vector<std::string>> read_rounds_without_latency(const fs::path& path) {
  auto rows = read_csv(path);
  if (rows.empty()) return rows;
  const auto& header = rows.front();
  const auto latency = std::find(header.begin(), header.end(), "latency_ms") - header.begin();
  for (auto& row : rows) {
    if (latency < static_cast<long>(row.size())) row.erase(row.begin() + latency);
  }
  return rows;
}

/// For every run slug: DIR/<slug>/agents.csv of `actual` is byte-identical to `expected`'s
/// (and not empty): a distributed run reproduced the simulator.
inline void expect_same_agents(const fs::path& expected, const fs::path& actual,
                               const std::vector<std::string>& slugs) {
  for (const auto& slug : slugs) {
    SCOPED_TRACE(slug);
    const std::string want = read_text(expected / slug / "agents.csv");
    ASSERT_FALSE(want.empty()) << expected / slug / "agents.csv";
    EXPECT_TRUE(want == read_text(actual / slug / "agents.csv")) << "agents.csv differs";
  }
}

/// The same, and rounds.csv identical but for the wall-clock latency (read_rounds_without_latency).
inline void expect_same_run(const fs::path& expected, const fs::path& actual,
                            const std::vector<std::string>& slugs) {
  expect_same_agents(expected, actual, slugs);
  for (const auto& slug : slugs) {
    EXPECT_EQ(read_rounds_without_latency(expected / slug / "rounds.csv"),
              read_rounds_without_latency(actual / slug / "rounds.csv"))
        << slug;
  }
}

/// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  explicit TempDir(const std::string& tag)
      : path_(fs::path(::testing::TempDir()) /
              ("otaform_system_" + tag + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  /// Removed at the end, unless the test failed: then it is kept, for its logs, and named.
  ~TempDir() {
    if (::testing::Test::HasFailure()) {
      std::cerr << "kept for its logs: " << path_.string() << "\n";
      return;
    }
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

/// Where a Child runs. kOwn: in a process group of its own, for a deployment whose processes a
/// test SIGSTOPs. A stopped process in an orphaned process group (ctest's, say, once whatever
/// started ctest in the background has exited) gets SIGHUP and SIGCONT from the kernel at the next
/// exit that touches the group: the "stopped" agent was then "killed by signal 1" (seen once, under
/// ctest -j2 started that way). Its own group stays connected through the test process.
enum class ProcessGroup { kShared, kOwn };

/// A child process, stdout and stderr into one file; SIGKILLed if still running at destruction.
class Child {
 public:
  /// Starts args[0] with OTAFORM_DOMAIN / OTAFORM_TRANSPORT / OTAFORM_PEERS, ROS_DISCOVERY_SERVER,
  /// ROS_DOMAIN_ID and FASTRTPS_DEFAULT_PROFILES_FILE removed from the environment (tests pass
  /// them explicitly) and `extra_env` ("NAME=value") added.
  Child(std::vector<std::string> args, const fs::path& log,
        const std::vector<std::string>& extra_env = {}, ProcessGroup group = ProcessGroup::kShared)
      : log_(log) {
    std::vector<std::string> env_text;
    for (char** e = environ; *e != nullptr; ++e) {
      const std::string entry(*e);
      if (entry.rfind("OTAFORM_DOMAIN=", 0) != 0 && entry.rfind("OTAFORM_TRANSPORT=", 0) != 0 &&
          entry.rfind("OTAFORM_PEERS=", 0) != 0 && entry.rfind("ROS_DISCOVERY_SERVER=", 0) != 0 &&
          entry.rfind("ROS_DOMAIN_ID=", 0) != 0 &&
          entry.rfind("FASTRTPS_DEFAULT_PROFILES_FILE=", 0) != 0) {
        env_text.push_back(entry);
      }
    }
    env_text.insert(env_text.end(), extra_env.begin(), extra_env.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<char*> envp;
    for (auto& e : env_text) envp.push_back(e.data());
    envp.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    // Nothing else of this process: a daemon it starts (dockerd) must not hold, say, the lock
    // file a wrapper such as flock(1) passed down after this process is gone.
    posix_spawn_file_actions_addclosefrom_np(&actions, STDERR_FILENO + 1);
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    if (group == ProcessGroup::kOwn) {
      posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
      posix_spawnattr_setpgroup(&attributes, 0);
    }
    spawned_ = posix_spawn(&pid_, argv[0], &actions, &attributes, argv.data(), envp.data()) == 0;
    posix_spawnattr_destroy(&attributes);
    posix_spawn_file_actions_destroy(&actions);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  ~Child() {
    if (spawned_ && !reaped_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }

  pid_t pid() const { return pid_; }
  bool running() {
    if (!spawned_ || reaped_) return false;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      reaped_ = true;
      code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return false;
    }
    return true;
  }

  /// The exit code (128 + signal if killed by one), or -1 if it had to be killed at the deadline.
  int wait(milliseconds timeout) {
    if (!spawned_) return -2;
    const auto deadline = Clock::now() + timeout;
    while (running()) {
      if (Clock::now() > deadline) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, nullptr, 0);
        reaped_ = true;
        return -1;
      }
      std::this_thread::sleep_for(milliseconds(10));
    }
    return code_;
  }

  /// SIGTERM (if it still runs), then wait(timeout): for a process that runs until told to stop.
  int stop(milliseconds timeout) {
    if (running()) ::kill(pid_, SIGTERM);
    return wait(timeout);
  }

  std::string output() const { return read_text(log_); }

 private:
  fs::path log_;
  pid_t pid_ = 0;
  bool spawned_ = false;
  bool reaped_ = false;
  int code_ = -3;
};

/// One entry of the process table.
struct ProcInfo {
  pid_t pid;
  pid_t ppid;
  char state;
  std::vector<std::string> argv;
};

inline std::vector<ProcInfo> list_processes() {
  std::vector<ProcInfo> found;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/proc", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = read_text(entry.path() / "stat");
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 1));
    ProcInfo info{std::stoi(name), 0, '?', {}};
    rest >> info.state >> info.ppid;
    const std::string cmdline = read_text(entry.path() / "cmdline");
    std::string arg;
    for (char c : cmdline) {
      if (c == '\0') {
        info.argv.push_back(arg);
        arg.clear();
      } else {
        arg += c;
      }
    }
    found.push_back(std::move(info));
  }
  return found;
}

/// Whether the process was started with `--domain D`.
/// The argument after `option` in a process's command line ("" if none).
inline std::string argument_of(const ProcInfo& p, const std::string& option) {
  for (std::size_t i = 0; i + 1 < p.argv.size(); ++i) {
    if (p.argv[i] == option) return p.argv[i + 1];
  }
  return "";
}

inline bool has_domain(const ProcInfo& p, int domain) {
  return argument_of(p, "--domain") == std::to_string(domain);
}

/// Processes of `domain` still alive after `grace` (SIGKILLed, so one test cannot poison the
/// next).
inline std::vector<std::string> leftovers(int domain, milliseconds grace) {
  const auto deadline = Clock::now() + grace;
  for (;;) {
    std::vector<std::string> left;
    std::vector<pid_t> pids;
    for (const auto& p : list_processes()) {
      if (p.state == 'Z' || p.pid == ::getpid() || !has_domain(p, domain)) continue;
      left.push_back(std::to_string(p.pid) + " " + (p.argv.empty() ? "" : p.argv[0]));
      pids.push_back(p.pid);
    }
    if (left.empty() || Clock::now() > deadline) {
      for (pid_t pid : pids) ::kill(pid, SIGKILL);
      return left;
    }
    std::this_thread::sleep_for(milliseconds(50));
  }
}

/// Waits until `rounds` (a run's rounds.csv) has `rows` data rows while `run` runs, for at most
/// `timeout`: whether it got there.
inline bool wait_for_rows(const fs::path& rounds, std::size_t rows, Child& run,
                          milliseconds timeout = milliseconds(30000)) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline && run.running()) {
    if (text_lines(read_text(rounds)).size() >= rows + 1) return true;
    std::this_thread::sleep_for(milliseconds(20));
  }
  return false;
}

/// Runs a command to completion, output into `log`: its exit code, -1 if killed at the timeout.
inline int run_to_completion(std::vector<std::string> args, const fs::path& log,
                             milliseconds timeout) {
  Child child(std::move(args), log);
  return child.wait(timeout);
}

/// A test-side npm package of the source tree (e.g. tests/mcap: a third-party reader pinned by its
/// package-lock.json) in `target`, a folder of the build: `files` copied from `source`, then
/// `npm ci` unless node_modules/`installed` is there already from an `npm ci` of the same
/// package-lock.json (once per build and pinned set; the registry is reachable in CI, node and
/// npm come from tools/setup.sh). Fails the test naming npm's output.
inline void npm_ci(const fs::path& source, const fs::path& target,
                   const std::vector<std::string>& files, const fs::path& installed) {
  fs::create_directories(target);
  for (const std::string& f : files) {
    fs::copy_file(source / f, target / f, fs::copy_options::overwrite_existing);
  }
  const fs::path installed_lock = target / "node_modules" / ".otaform-package-lock.json";
  if (fs::exists(target / "node_modules" / installed) &&
      read_text(installed_lock) == read_text(target / "package-lock.json")) {
    return;
  }
  ASSERT_EQ(run_to_completion({"/usr/bin/env", "npm", "ci", "--prefix", target.string(),
                               "--no-audit", "--no-fund"},
                              target / "npm.log", milliseconds(180000)),
            0)
      << read_text(target / "npm.log");
  fs::copy_file(target / "package-lock.json", installed_lock, fs::copy_options::overwrite_existing);
}

}  // namespace otaform::system_test
