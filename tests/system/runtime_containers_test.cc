/// Deployments in containers (ctest labels `containers` and `system`; docs/deployment.md,
/// "Containers"): the image tools/image.sh builds from this build folder, `otaform compose` files
/// run one container per host over transport udp on the project's own network, by podman-compose
/// under podman and by docker-compose under a docker daemon the suite starts itself (DockerDaemon:
/// there is no systemd). The podman suite builds the image once and writes its own
/// containers.conf (CONTAINERS_CONF: runc, ulimits within this process's hard limits); every
/// container, network, image, nftables table and docker daemon root it makes carries its pid and
/// goes at the end, also on failure, and what an earlier run killed at its timeout left goes at
/// the start. Without podman, podman-compose, dockerd, docker-compose or nft (tools/setup.sh
/// installs them), or when dockerd does not start, the cases fail, saying why. Domains 181..189.
#include <sys/mount.h>
#include <sys/resource.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <regex>

#include "tests/system/process_harness.h"

namespace otaform::system_test {
namespace {

using json = nlohmann::json;

const std::string kBin = OTAFORM_BIN_DIR;
const std::string kBuildDir = OTAFORM_BUILD_DIR;
const std::string kSourceDir = OTAFORM_SOURCE_DIR;
const std::string kScenarios = RUNTIME_SCENARIO_DIR;
const std::string kPid = std::to_string(::getpid());

/// `sh -c script` with `env` ("NAME=value") added, output into `log`: the exit code, -1 if killed
/// at the timeout.
int shell(const std::string& script, const fs::path& log, milliseconds timeout,
          const std::vector<std::string>& env) {
  Child child({"/bin/sh", "-c", script}, log, env);
  return child.wait(timeout);
}

std::string quoted(const std::string& text) { return "'" + text + "'"; }

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// Whether process `pid` runs (exists and is no zombie: this machine's init reaps late).
bool process_runs(pid_t pid) {
  const std::string stat = read_text("/proc/" + std::to_string(pid) + "/stat");
  const auto close = stat.rfind(')');
  return close != std::string::npos && close + 2 < stat.size() && stat[close + 2] != 'Z';
}

/// A container engine as the cases drive it: its command, its compose tool, the label that tool
/// puts on a project's containers and networks, how it removes running containers at once, and
/// the environment they need.
struct Engine {
  std::string cli;
  std::string compose;
  std::string project_label;
  std::string remove_at_once;  // `docker rm -f` kills; `podman rm -f` first waits the stop timeout
  std::vector<std::string> env;

  int run(const std::string& script, const fs::path& log, milliseconds timeout) const {
    return shell(script, log, timeout, env);
  }
  /// The output of `sh -c script` (stdout and stderr), whatever its exit code.
  std::string output(const std::string& script, const fs::path& scratch) const {
    run(script, scratch, milliseconds(60000));
    return read_text(scratch);
  }
};

/// Podman, with the suite's containers.conf once Containers has written it.
Engine& podman() {
  static Engine engine{
      "podman", "podman-compose", "io.podman.compose.project", "podman rm -f -t 0", {}};
  return engine;
}

/// The simulator's output for a scenario, into `out`.
void run_sim(const std::string& scenario, const fs::path& out) {
  ASSERT_EQ(
      run_to_completion({kBin + "/otaform", "sim", scenario, "--out", out.string(), "--no-plots"},
                        out.string() + ".log", milliseconds(60000)),
      0)
      << read_text(out.string() + ".log");
}

/// An image built by tools/image.sh from the build folder under test.
struct BuiltImage {
  int rc = -3;
  std::string log;
  std::string tag;  // NAME:VERSION-gCOMMIT, the script's last line

  /// tools/image.sh --engine `engine_arg` into `engine`, its output into `log_file`.
  static BuiltImage build(const Engine& engine, const std::string& engine_arg,
                          const std::string& name, const fs::path& log_file) {
    const auto start = Clock::now();
    BuiltImage image;
    image.rc = engine.run(kSourceDir + "/tools/image.sh --engine " + engine_arg + " --build-dir " +
                              quoted(kBuildDir) + " --name " + name,
                          log_file, milliseconds(300000));
    image.log = read_text(log_file);
    const auto lines = text_lines(image.log);
    if (image.rc == 0 && !lines.empty()) image.tag = lines.back();
    std::cout << "image " << image.tag << " built with " << engine_arg << " in "
              << seconds_since(start) << " s\n";
    return image;
  }
  void expect_built(const std::string& name) const {
    ASSERT_EQ(rc, 0) << "tools/image.sh failed:\n" << log;
    ASSERT_EQ(tag.rfind(name + ":", 0), 0u) << log;
  }
};

/// A suite's scratch folder, TMPDIR/otaform_TAG_PID: removed at the end unless a case failed,
/// then kept for its logs, and named.
struct SuiteDir {
  fs::path path;
  bool keep = false;

  void create(const std::string& tag) {
    path = fs::path(::testing::TempDir()) / ("otaform_" + tag + "_" + kPid);
    fs::remove_all(path);
    fs::create_directories(path);
  }
  void remove() const {
    if (keep) {
      std::cerr << "kept for its logs: " << path.string() << "\n";
    } else {
      fs::remove_all(path);
    }
  }
};

/// The podman cases: the image, built once for the suite.
class Containers : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    suite_.create("containers");
    const fs::path& dir = suite_.path;
    // runc (crun refuses cgroups in hybrid mode) and ulimits a root container may take here:
    // podman's defaults (nofile 1048576) fail where the hard limit is lower.
    rlimit files{};
    ::getrlimit(RLIMIT_NOFILE, &files);
    const auto nofile = std::to_string(std::min<rlim_t>(files.rlim_max, 1048576));
    const std::string conf = (dir / "containers.conf").string();
    std::ofstream(conf) << "[containers]\ndefault_ulimits = [\"nofile=" << nofile << ":" << nofile
                        << "\", \"nproc=4096:4096\"]\n"
                        << "[engine]\nruntime = \"runc\"\n";
    podman().env = {"CONTAINERS_CONF=" + conf};
    // What an earlier run killed at its timeout left (its pid is gone): containers, networks and
    // images named otaform-ctr-PID-... and otaform-test-PID, nftables tables otaform_ctr_PID_....
    podman().run(
        R"(gone() { kill -0 "$1" 2>/dev/null && return 1; return 0; }
for c in $(podman ps -a --format '{{.Names}}' | sed -n 's/^otaform-ctr-\([0-9]*\)-.*/\1 &/p' |
           while read -r pid name; do gone "$pid" && echo "$name"; done); do podman rm -f "$c"; done
for n in $(podman network ls --format '{{.Name}}' | sed -n 's/^otaform-ctr-\([0-9]*\)-.*/\1 &/p' |
           while read -r pid name; do gone "$pid" && echo "$name"; done); do podman network rm -f "$n"; done
for i in $(podman images --format '{{.Repository}}:{{.Tag}}' |
           sed -n 's|^\(localhost/\)\{0,1\}otaform-test-\([0-9]*\):.*|\2 &|p' |
           while read -r pid name; do gone "$pid" && echo "$name"; done); do podman rmi -f "$i"; done
for t in $(nft list tables bridge | sed -n 's/^table bridge \(otaform_ctr_\([0-9]*\)_.*\)/\2 \1/p' |
           while read -r pid name; do gone "$pid" && echo "$name"; done); do nft delete table bridge "$t"; done)",
        dir / "leftovers.log", milliseconds(120000));
    image_ = BuiltImage::build(podman(), "podman", image_name(), dir / "image.log");
  }

  static void TearDownTestSuite() {
    podman().run("podman rmi -f " + image_name() + ":latest " + image_.tag, suite_.path / "rmi.log",
                 milliseconds(60000));
    suite_.remove();
  }

  void SetUp() override { ASSERT_NO_FATAL_FAILURE(image_.expect_built(image_name())); }
  void TearDown() override { suite_.keep = suite_.keep || HasFailure(); }

  static std::string image_name() { return "otaform-test-" + kPid; }

  static SuiteDir suite_;
  static BuiltImage image_;
  const fs::path& dir_ = suite_.path;
};

SuiteDir Containers::suite_;
BuiltImage Containers::image_;

/// A compose project: its containers and networks (by the project's label) go when it does, also
/// when a case fails midway.
class ComposeProject {
 public:
  ComposeProject(const Engine& engine, const std::string& tag, const fs::path& dir)
      : engine_(engine), name_("otaform-ctr-" + kPid + "-" + tag), dir_(dir) {}
  ComposeProject(const ComposeProject&) = delete;
  ComposeProject& operator=(const ComposeProject&) = delete;
  ~ComposeProject() {
    const std::string& cli = engine_.cli;
    const std::string label = "label=" + engine_.project_label + "=" + name_;
    engine_.run(cli + " ps -aq --filter " + label + " | xargs -r " + engine_.remove_at_once + "; " +
                    cli + " network ls -q --filter " + label + " | xargs -r " + cli + " network rm",
                dir_ / (name_ + ".down.log"), milliseconds(60000));
  }

  /// `COMPOSE -p NAME -f FILE up -d`: every service started.
  int up(const fs::path& compose_file) {
    return engine_.run(
        engine_.compose + " -p " + name_ + " -f " + quoted(compose_file.string()) + " up -d",
        dir_ / (name_ + ".up.log"), milliseconds(120000));
  }
  std::string up_log() const { return read_text(dir_ / (name_ + ".up.log")); }

  /// podman-compose and docker-compose 1.x name them alike.
  std::string container(const std::string& service) const { return name_ + "_" + service + "_1"; }
  std::string network() const { return name_ + "_otaform"; }
  const std::string& name() const { return name_; }
  const Engine& engine() const { return engine_; }

  /// The exit code of a service's container once it has exited; -1 after `timeout`.
  int wait(const std::string& service, milliseconds timeout) {
    const fs::path log = dir_ / (name_ + "." + service + ".wait.log");
    if (engine_.run(engine_.cli + " wait " + container(service), log, timeout) != 0) return -1;
    const auto lines = text_lines(read_text(log));
    return lines.empty() ? -1 : std::stoi(lines.back());
  }

  /// What the service's `otaform host` printed, for failure messages.
  std::string logs(const std::string& service) const {
    return service + ":\n" +
           engine_.output(engine_.cli + " logs " + container(service),
                          dir_ / (name_ + ".logs.log"));
  }

 private:
  const Engine& engine_;
  std::string name_;
  fs::path dir_;
};

/// A podman compose project's network made before podman-compose would make it (it then takes it
/// as it is), with UDP multicast from the network's subnet dropped where the bridge forwards
/// frames between its containers: an nftables table of the bridge family (no br_netfilter
/// needed) of its own, named after the project (otaform_ctr_PID_TAG), which goes with the object
/// (the network goes with the project). The rule's counter tells how many multicast datagrams one
/// container sent towards the others. Multicast within one container (its loopback) is untouched.
class MulticastBlockedNetwork {
 public:
  MulticastBlockedNetwork(const ComposeProject& project, const fs::path& dir)
      : table_(nft_name(project.name())), dir_(dir) {
    const std::string network = project.network();
    const fs::path log = dir_ / (table_ + ".log");
    if (podman().run("podman network create --label " + podman().project_label + "=" +
                         project.name() + " " + network,
                     log, milliseconds(30000)) != 0) {
      error_ = "podman network create " + network + " failed: " + read_text(log);
      return;
    }
    subnet_ = podman().output(
        "podman network inspect --format "
        "'{{range .Subnets}}{{.Subnet}}{{end}}' " +
            network,
        dir_ / (table_ + ".subnet.log"));
    while (!subnet_.empty() && std::isspace(static_cast<unsigned char>(subnet_.back()))) {
      subnet_.pop_back();
    }
    if (!std::regex_match(subnet_, std::regex(R"(\d+\.\d+\.\d+\.\d+/\d+)"))) {
      error_ = "no IPv4 subnet for " + network + ": '" + subnet_ + "'";
      return;
    }
    const fs::path rules = dir_ / (table_ + ".nft");
    std::ofstream(rules) << "table bridge " << table_ << " {\n"
                         << "  chain forward {\n"
                         << "    type filter hook forward priority 0; policy accept;\n"
                         << "    ip saddr " << subnet_
                         << " ip daddr 224.0.0.0/4 meta l4proto udp counter drop\n"
                         << "  }\n"
                         << "}\n";
    if (shell("nft -f " + rules.string(), log, milliseconds(30000), {}) != 0) {
      error_ = "nft -f " + rules.string() +
               " failed (tools/setup.sh installs nftables): " + read_text(log);
      return;
    }
    made_ = true;
  }
  MulticastBlockedNetwork(const MulticastBlockedNetwork&) = delete;
  MulticastBlockedNetwork& operator=(const MulticastBlockedNetwork&) = delete;
  ~MulticastBlockedNetwork() {
    if (made_) {
      shell("nft delete table bridge " + table_, dir_ / (table_ + ".delete.log"),
            milliseconds(30000), {});
    }
  }

  /// "" once the network and its rule are in place, else what failed.
  const std::string& error() const { return error_; }
  const std::string& subnet() const { return subnet_; }

  /// The multicast datagrams dropped so far; -1 if the counter cannot be read.
  long dropped() const {
    const fs::path list = dir_ / (table_ + ".list.log");
    shell("nft list table bridge " + table_, list, milliseconds(30000), {});
    std::smatch match;
    const std::string text = read_text(list);
    if (!std::regex_search(text, match, std::regex(R"(counter packets (\d+))"))) return -1;
    return std::stol(match[1]);
  }

 private:
  /// otaform-ctr-PID-TAG -> otaform_ctr_PID_TAG: nft names take no '-'.
  static std::string nft_name(std::string name) {
    std::replace(name.begin(), name.end(), '-', '_');
    return name;
  }

  std::string table_;
  fs::path dir_;
  std::string subnet_;
  std::string error_;
  bool made_ = false;
};

const std::string kHosts = "orchestrator,channel;agents=0-1;agents=2-3";
const std::vector<std::string> kServices = {"orchestrator-channel", "agents-0-1", "agents-2-3"};

/// `otaform compose` of `scenario` over the three hosts into `out` (with `compose_args`, e.g.
/// --discovery-server-port): the compose file.
fs::path write_compose(const std::string& scenario, const fs::path& out, const std::string& image,
                       int domain, const std::vector<std::string>& host_args,
                       const std::vector<std::string>& compose_args = {}) {
  std::vector<std::string> args = {kBin + "/otaform",
                                   "compose",
                                   scenario,
                                   "--hosts",
                                   kHosts,
                                   "--image",
                                   image,
                                   "--domain",
                                   std::to_string(domain),
                                   "--out",
                                   out.string(),
                                   "--no-plots"};
  args.insert(args.end(), compose_args.begin(), compose_args.end());
  if (!host_args.empty()) {
    args.push_back("--");
    args.insert(args.end(), host_args.begin(), host_args.end());
  }
  const fs::path log = out.string() + ".compose.log";
  EXPECT_EQ(run_to_completion(args, log, milliseconds(30000)), 0) << read_text(log);
  return out / "compose.yaml";
}

/// Waits until `rounds` has `rows` data rows: whether it got there within `timeout`.
bool wait_for_file_rows(const fs::path& rounds, std::size_t rows, milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (text_lines(read_text(rounds)).size() >= rows + 1) return true;
    std::this_thread::sleep_for(milliseconds(50));
  }
  return false;
}

/// Unmounts (lazily) whatever is mounted at or below `root`, deepest first: a dockerd started on
/// the root of a killed one has left its data root bind-mounted on itself (seen here), and a
/// killed one leaves its containers' mounts.
void unmount_under(const fs::path& root) {
  const std::string top = root.string();
  std::vector<std::string> points;
  for (const std::string& line : text_lines(read_text("/proc/self/mounts"))) {
    std::istringstream fields(line);
    std::string device;
    std::string point;
    fields >> device >> point;
    if (point == top || point.rfind(top + "/", 0) == 0) points.push_back(point);
  }
  std::sort(points.rbegin(), points.rend());  // a mount below another sorts after it
  for (const std::string& point : points) ::umount2(point.c_str(), MNT_DETACH);
}

/// A docker daemon of the suite's own, started by hand (there is no systemd): dockerd with its
/// own socket, data root, exec root and pidfile in ROOT, adding no iptables rules, leaving IP
/// forwarding alone and making no default bridge, so that the host's firewall and routing stay
/// as they are; a compose project's own bridge network, which multicast crosses, is all the cases
/// need. ROOT is TMPDIR/otaform-dockerd-PID, with the test process's pid, so that a later run
/// removes what one killed at its timeout left (remove_leftovers). stop(), also at destruction,
/// removes the daemon's containers and networks, stops it and removes ROOT.
class DockerDaemon {
 public:
  static constexpr const char* kDockerd = "/usr/sbin/dockerd";
  /// Debian's client, by path: another docker may come first in PATH.
  static constexpr const char* kDocker = "/usr/bin/docker";
  static constexpr const char* kCompose = "/usr/bin/docker-compose";

  DockerDaemon(fs::path root, fs::path log)
      : root_(std::move(root)),
        log_(std::move(log)),
        engine_{kDocker,
                kCompose,
                "com.docker.compose.project",
                std::string(kDocker) + " rm -f",
                {"DOCKER_HOST=unix://" + (root_ / "docker.sock").string()}} {}
  DockerDaemon(const DockerDaemon&) = delete;
  DockerDaemon& operator=(const DockerDaemon&) = delete;
  ~DockerDaemon() { stop(); }

  /// docker and docker-compose, talking to this daemon.
  const Engine& engine() const { return engine_; }

  /// Starts dockerd, or takes over the one a killed run left running on ROOT, and waits until it
  /// answers: "" or why it does not, with the end of its log.
  std::string start() {
    for (const char* program : {kDockerd, kDocker, kCompose}) {
      if (::access(program, X_OK) != 0) {
        return std::string(program) +
               ": not installed, expected Debian's docker.io and docker-compose (tools/setup.sh)";
      }
    }
    fs::create_directories(root_);
    pid_ = left_running();
    if (pid_ == 0) {
      child_ = std::make_unique<Child>(
          std::vector<std::string>{kDockerd, "--host", "unix://" + (root_ / "docker.sock").string(),
                                   "--data-root", (root_ / "data").string(), "--exec-root",
                                   (root_ / "exec").string(), "--pidfile",
                                   (root_ / "dockerd.pid").string(), "--iptables=false",
                                   "--ip-forward=false", "--ip-masq=false", "--bridge=none"},
          log_);
      pid_ = child_->pid();
    }
    const auto deadline = Clock::now() + milliseconds(60000);
    while (engine_.run(std::string(kDocker) + " version --format '{{.Server.Version}}'",
                       root_ / "version.log", milliseconds(10000)) != 0) {
      if (child_ && !child_->running()) {
        return "dockerd exited with code " + std::to_string(child_->wait(milliseconds(0))) +
               " before it answered:\n" + log_tail();
      }
      if (Clock::now() > deadline) return "dockerd did not answer within 60 s:\n" + log_tail();
      std::this_thread::sleep_for(milliseconds(100));
    }
    return "";
  }

  /// Removes every container and network of the daemon, stops it (SIGTERM, SIGKILL after 60 s)
  /// and removes ROOT.
  void stop() {
    if (pid_ != 0 && process_runs(pid_)) {
      const std::string docker = kDocker;
      engine_.run(docker + " ps -aq | xargs -r " + engine_.remove_at_once + "; " + docker +
                      " network prune -f",
                  root_ / "prune.log", milliseconds(120000));
      ::kill(pid_, SIGTERM);
      if (child_) {
        child_->wait(milliseconds(60000));
      } else {
        const auto deadline = Clock::now() + milliseconds(60000);
        while (process_runs(pid_) && Clock::now() < deadline) {
          std::this_thread::sleep_for(milliseconds(50));
        }
        if (process_runs(pid_)) ::kill(pid_, SIGKILL);
      }
    }
    child_.reset();
    pid_ = 0;
    unmount_under(root_);
    std::error_code ignored;
    fs::remove_all(root_, ignored);
  }

  /// What runs killed at their timeout left in `parent`: every otaform-dockerd-PID whose PID is
  /// gone has its daemon (still running, or started again on it) stop and its root removed.
  static void remove_leftovers(const fs::path& parent, const fs::path& log_dir) {
    const std::regex pattern(R"(otaform-dockerd-(\d+))");
    std::vector<fs::path> roots;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(parent, ec)) {
      const std::string name = entry.path().filename().string();
      std::smatch match;
      if (std::regex_match(name, match, pattern) && !process_runs(std::stoi(match[1]))) {
        roots.push_back(entry.path());
      }
    }
    for (const fs::path& root : roots) {
      DockerDaemon leftover(root, log_dir / ("leftover-" + root.filename().string() + ".log"));
      const std::string error = leftover.start();
      std::cout << "removing " << root << ", left by a killed run"
                << (error.empty() ? "" : " (its daemon did not answer: " + error + ")") << "\n";
    }
  }

 private:
  /// The daemon a killed run left running on ROOT, by its pidfile; 0 if there is none.
  pid_t left_running() const {
    const std::string text = read_text(root_ / "dockerd.pid");
    if (text.empty() || text.find_first_not_of("0123456789\n") != std::string::npos) return 0;
    const pid_t pid = std::stoi(text);
    const std::string cmdline = read_text("/proc/" + std::to_string(pid) + "/cmdline");
    return process_runs(pid) && cmdline.find(root_.string()) != std::string::npos ? pid : 0;
  }
  std::string log_tail() const {
    const auto lines = text_lines(read_text(log_));
    std::string tail;
    for (std::size_t i = lines.size() > 20 ? lines.size() - 20 : 0; i < lines.size(); ++i) {
      tail += lines[i] + "\n";
    }
    return tail;
  }

  fs::path root_;
  fs::path log_;
  Engine engine_;
  std::unique_ptr<Child> child_;  // the dockerd start() started, if it did not take one over
  pid_t pid_ = 0;
};

/// The docker cases: a daemon of the suite's own (DockerDaemon) and the image built into it.
class DockerContainers : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    suite_.create("docker");
    const fs::path parent = ::testing::TempDir();
    DockerDaemon::remove_leftovers(parent, suite_.path);
    const auto start = Clock::now();
    daemon_ = std::make_unique<DockerDaemon>(parent / ("otaform-dockerd-" + kPid),
                                             suite_.path / "dockerd.log");
    error_ = daemon_->start();
    std::cout << "dockerd " << (error_.empty() ? "answered" : "failed") << " after "
              << seconds_since(start) << " s\n";
    if (error_.empty()) {
      image_ = BuiltImage::build(daemon_->engine(), DockerDaemon::kDocker, image_name(),
                                 suite_.path / "image.log");
    }
  }

  static void TearDownTestSuite() {
    const auto start = Clock::now();
    daemon_.reset();
    std::cout << "dockerd stopped and its root removed in " << seconds_since(start) << " s\n";
    suite_.remove();
  }

  void SetUp() override {
    ASSERT_TRUE(error_.empty()) << "the suite's docker daemon did not start: " << error_;
    ASSERT_NO_FATAL_FAILURE(image_.expect_built(image_name()));
  }
  void TearDown() override { suite_.keep = suite_.keep || HasFailure(); }

  static std::string image_name() { return "otaform-test-" + kPid; }

  static SuiteDir suite_;
  static std::unique_ptr<DockerDaemon> daemon_;
  static std::string error_;
  static BuiltImage image_;
};

SuiteDir DockerContainers::suite_;
std::unique_ptr<DockerDaemon> DockerContainers::daemon_;
std::string DockerContainers::error_;
BuiltImage DockerContainers::image_;

/// `otaform compose` of runtime_short.json over the three hosts, run by `engine`'s compose tool in
/// `dir`: all three services exit 0, both runs' agents.csv is byte-identical to `otaform sim`'s,
/// and the agents' services wrote their processes' logs and no metrics.
void expect_three_containers_equal_the_simulator(const Engine& engine, const std::string& image,
                                                 const fs::path& dir, int domain) {
  const auto start = Clock::now();
  fs::create_directories(dir);
  const std::string scenario = kScenarios + "/runtime_short.json";
  ASSERT_NO_FATAL_FAILURE(run_sim(scenario, dir / "sim"));
  const fs::path out = dir / "out";
  const fs::path file = write_compose(scenario, out, image, domain, {});
  ASSERT_FALSE(::testing::Test::HasFailure());
  ComposeProject project(engine, "compose", dir);
  ASSERT_EQ(project.up(file), 0) << project.up_log();
  for (const std::string& service : kServices) {
    EXPECT_EQ(project.wait(service, milliseconds(90000)), 0) << project.logs(service);
  }
  std::cout << "three containers of runtime_short.json by " << engine.compose << ": "
            << seconds_since(start) << " s\n";
  expect_same_agents(dir / "sim", out / "orchestrator-channel", {"fixed", "random"});
  EXPECT_TRUE(fs::exists(out / "agents-0-1" / "logs" / "agent-1.log"));
  EXPECT_TRUE(fs::exists(out / "agents-2-3" / "logs" / "agent-3.log"));
  EXPECT_FALSE(fs::exists(out / "agents-0-1" / "fixed"));
}

TEST_F(Containers, ImageIsSmallHasNoCompilerAndRunsTheSimulator) {
  const fs::path dir = dir_ / "image";
  fs::create_directories(dir);
  const std::string size =
      podman().output("podman image inspect --format '{{.Size}}' " + image_.tag, dir / "size.log");
  std::cout << "image size " << size;
  EXPECT_LT(std::stoll(size), 80'000'000LL) << size;
  EXPECT_NE(podman().run("podman run --rm --entrypoint /bin/sh " + image_.tag +
                             " -c 'command -v gcc || command -v g++ || command -v cc || command "
                             "-v c++'",
                         dir / "compiler.log", milliseconds(60000)),
            0)
      << read_text(dir / "compiler.log");
  // The image runs the simulator as the host does, byte for byte.
  ASSERT_NO_FATAL_FAILURE(run_sim(kScenarios + "/runtime_short.json", dir / "sim"));
  fs::create_directories(dir / "out");
  const auto start = Clock::now();
  ASSERT_EQ(
      podman().run("podman run --rm --name otaform-ctr-" + kPid + "-sim -v " + kScenarios +
                       ":/scenario:ro -v " + quoted((dir / "out").string()) + ":/out " +
                       image_.tag + " sim /scenario/runtime_short.json --out /out/sim --no-plots",
                   dir / "run.log", milliseconds(60000)),
      0)
      << read_text(dir / "run.log");
  std::cout << "sim in a container: " << seconds_since(start) << " s\n";
  expect_same_agents(dir / "sim", dir / "out" / "sim", {"fixed", "random"});
}

TEST_F(Containers, ThreeContainersOfAComposeFileEqualTheSimulator) {
  expect_three_containers_equal_the_simulator(podman(), image_.tag, dir_ / "compose", 181);
}

/// "Only through the discovery server": on networks whose bridge drops UDP multicast between
/// containers (MulticastBlockedNetwork), the same three containers without a server do not find
/// each other (a negative control: the orchestrator refuses, missing exactly the agents of the
/// other containers, and the rule dropped their multicast), and with --discovery-server-port they
/// run equal to the simulator without a single multicast datagram towards another container
/// (Fast DDS 2.9's discovery-server clients announce themselves to their servers only, and its
/// builtin endpoints avoid multicast).
TEST_F(Containers, ContainersOnANetworkWithoutMulticastDiscoverThroughTheOrchestratorAsServer) {
  const auto start = Clock::now();
  const fs::path dir = dir_ / "server";
  fs::create_directories(dir);
  const std::string scenario = kScenarios + "/runtime_short.json";
  {
    const fs::path out = dir / "control";
    const fs::path file =
        write_compose(scenario, out, image_.tag, 186, {"--discovery-timeout", "3"});
    ASSERT_FALSE(HasFailure());
    ComposeProject project(podman(), "control", dir);
    MulticastBlockedNetwork network(project, dir);
    ASSERT_EQ(network.error(), "");
    ASSERT_EQ(project.up(file), 0) << project.up_log();
    EXPECT_EQ(project.wait("orchestrator-channel", milliseconds(60000)), 3)
        << project.logs("orchestrator-channel");
    EXPECT_NE(project.logs("orchestrator-channel")
                  .find("not discovered within 3 s: agent-0, agent-1, agent-2, agent-3\n"),
              std::string::npos)
        << project.logs("orchestrator-channel");
    EXPECT_GT(network.dropped(), 0) << "no multicast dropped on " << network.subnet();
  }  // the agents' containers, still waiting for an orchestrator, go with the project
  std::cout << "the control without a server: " << seconds_since(start) << " s\n";

  ASSERT_NO_FATAL_FAILURE(run_sim(scenario, dir / "sim"));
  const fs::path out = dir / "out";
  const fs::path file =
      write_compose(scenario, out, image_.tag, 184, {}, {"--discovery-server-port", "11811"});
  ASSERT_FALSE(HasFailure());
  ComposeProject project(podman(), "server", dir);
  MulticastBlockedNetwork network(project, dir);
  ASSERT_EQ(network.error(), "");
  ASSERT_EQ(project.up(file), 0) << project.up_log();
  for (const std::string& service : kServices) {
    EXPECT_EQ(project.wait(service, milliseconds(90000)), 0) << project.logs(service);
  }
  std::cout << "the control and three containers through the server: " << seconds_since(start)
            << " s\n";
  expect_same_agents(dir / "sim", out / "orchestrator-channel", {"fixed", "random"});
  EXPECT_EQ(network.dropped(), 0) << "a container sent UDP multicast to the others";
  // The orchestrator served (its log is its container's output); every other process was only
  // its client: the channel beside it by the host's own address, the agents by service name.
  EXPECT_NE(project.logs("orchestrator-channel")
                .find("discovery: the discovery server (id 0), listening on 0.0.0.0:11811"),
            std::string::npos)
      << project.logs("orchestrator-channel");
  EXPECT_NE(read_text(out / "orchestrator-channel" / "logs" / "channel.log")
                .find("discovery: a discovery-server client of "),
            std::string::npos);
  for (const fs::path& log :
       {out / "agents-0-1" / "logs" / "agent-0.log", out / "agents-2-3" / "logs" / "agent-3.log"}) {
    EXPECT_NE(
        read_text(log).find("discovery: a discovery-server client of orchestrator-channel:11811"),
        std::string::npos)
        << log << ": " << read_text(log);
  }
}

TEST_F(Containers, AnInjectionFromAnotherContainerShowsInTheResults) {
  const auto start = Clock::now();
  const fs::path dir = dir_ / "inject";
  fs::create_directories(dir);
  const std::string scenario = kScenarios + "/runtime_inject.json";
  const fs::path out = dir / "out";
  // 200 rounds of 0.1 s at twice real time: 10 s to send the command in.
  const fs::path file = write_compose(scenario, out, image_.tag, 182, {"--real-time-factor", "2"});
  ASSERT_FALSE(HasFailure());
  ComposeProject project(podman(), "inject", dir);
  ASSERT_EQ(project.up(file), 0) << project.up_log();
  const fs::path result = out / "orchestrator-channel";
  ASSERT_TRUE(wait_for_file_rows(result / "default" / "rounds.csv", 10, milliseconds(60000)))
      << project.logs("orchestrator-channel");
  // From a container of its own on the project's network, by the orchestrator's record.
  const fs::path log = dir / "inject.log";
  EXPECT_EQ(podman().run("podman run --rm --name " + project.name() + "-inject --label " +
                             podman().project_label + "=" + project.name() + " --network " +
                             project.network() + " -v " + quoted(out.string()) + ":/out:ro " +
                             image_.tag +
                             " inject --deployment /out/orchestrator-channel --timeout 10 "
                             "'{\"leave\": [1]}'",
                         log, milliseconds(60000)),
            0)
      << read_text(log);
  EXPECT_NE(read_text(log).find("accepted: takes effect in run"), std::string::npos)
      << read_text(log);
  for (const std::string& service : kServices) {
    EXPECT_EQ(project.wait(service, milliseconds(60000)), 0) << project.logs(service);
  }
  std::cout << "inject into three containers: " << seconds_since(start) << " s\n";
  const json summary = read_json(result / "summary.json");
  ASSERT_EQ(summary.at("runs").at(0).at("injections").size(), 1u) << summary.dump();
  // The run is the simulator's run of what the orchestrator recorded, injection included, and
  // not that of the scenario as written: agent 1 left the channel.
  ASSERT_NO_FATAL_FAILURE(run_sim((result / "scenario.json").string(), dir / "replay"));
  expect_same_agents(dir / "replay", result, {"default"});
  ASSERT_NO_FATAL_FAILURE(run_sim(scenario, dir / "sim"));
  EXPECT_NE(read_text(dir / "sim" / "default" / "agents.csv"),
            read_text(result / "default" / "agents.csv"));
}

TEST_F(Containers, AKilledAgentsContainerLeavesADeadlineRunWhichGoesOn) {
  const auto start = Clock::now();
  const fs::path dir = dir_ / "kill";
  fs::create_directories(dir);
  const fs::path out = dir / "out";
  const fs::path file =
      write_compose(kScenarios + "/runtime_inject.json", out, image_.tag, 183,
                    {"--clock", "deadline", "--on-fault", "continue", "--real-time-factor", "4"});
  ASSERT_FALSE(HasFailure());
  ComposeProject project(podman(), "kill", dir);
  ASSERT_EQ(project.up(file), 0) << project.up_log();
  const fs::path result = out / "orchestrator-channel";
  ASSERT_TRUE(wait_for_file_rows(result / "default" / "rounds.csv", 20, milliseconds(60000)))
      << project.logs("orchestrator-channel");
  const fs::path log = dir / "kill.log";
  ASSERT_EQ(
      podman().run("podman kill " + project.container("agents-2-3"), log, milliseconds(30000)), 0)
      << read_text(log);
  EXPECT_EQ(project.wait("agents-2-3", milliseconds(30000)), 137);
  EXPECT_EQ(project.wait("orchestrator-channel", milliseconds(60000)), 0)
      << project.logs("orchestrator-channel");
  EXPECT_EQ(project.wait("agents-0-1", milliseconds(30000)), 0) << project.logs("agents-0-1");
  std::cout << "a killed container in a deadline run: " << seconds_since(start) << " s\n";

  const json run = read_json(result / "summary.json").at("runs").at(0);
  EXPECT_EQ(run.at("rounds"), 200);
  ASSERT_TRUE(run.contains("departures")) << run.dump();
  std::vector<int> departed;
  for (const json& departure : run.at("departures")) {
    departed.push_back(departure.at("agent").get<int>());
    EXPECT_GT(departure.at("round").get<int>(), 20) << departure.dump();
    EXPECT_LT(departure.at("round").get<int>(), 200) << departure.dump();
  }
  std::sort(departed.begin(), departed.end());
  EXPECT_EQ(departed, std::vector<int>({2, 3})) << run.dump();
}

/// The same compose file under docker: docker-compose 1.29 (Debian's) against the suite's dockerd.
TEST_F(DockerContainers, ThreeContainersOfAComposeFileUnderDockerComposeEqualTheSimulator) {
  expect_three_containers_equal_the_simulator(daemon_->engine(), image_.tag,
                                              suite_.path / "compose", 185);
}

}  // namespace
}  // namespace otaform::system_test
