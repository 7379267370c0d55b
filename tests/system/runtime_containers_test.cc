/// Deployments in containers (ctest labels `containers` and `system`; docs/deployment.md,
/// "Containers"): the image tools/image.sh builds from this build folder, `otaform compose` files
/// run by podman-compose, one container per host over transport udp on the project's own podman
/// network. The suite builds the image once and writes its own containers.conf (CONTAINERS_CONF:
/// runc, ulimits within this process's hard limits); every container, network and image it makes
/// carries its pid and goes at the end, also on failure. Without podman and podman-compose
/// (tools/setup.sh installs them) the cases fail, naming what is missing. Domains 181..189.
#include <sys/resource.h>

#include <nlohmann/json.hpp>

#include "tests/system/process_harness.h"

namespace otaform::system_test {
namespace {

using json = nlohmann::json;

const std::string kBin = OTAFORM_BIN_DIR;
const std::string kBuildDir = OTAFORM_BUILD_DIR;
const std::string kSourceDir = OTAFORM_SOURCE_DIR;
const std::string kScenarios = RUNTIME_SCENARIO_DIR;
const std::string kPid = std::to_string(::getpid());

std::string& containers_conf() {
  static std::string path;
  return path;
}

/// `sh -c script` with the suite's CONTAINERS_CONF, output into `log`: the exit code, -1 if
/// killed at the timeout.
int shell(const std::string& script, const fs::path& log, milliseconds timeout) {
  Child child({"/bin/sh", "-c", script}, log, {"CONTAINERS_CONF=" + containers_conf()});
  return child.wait(timeout);
}

/// The output of `sh -c script` (stdout and stderr), whatever its exit code.
std::string shell_output(const std::string& script, const fs::path& scratch) {
  shell(script, scratch, milliseconds(60000));
  return read_text(scratch);
}

std::string quoted(const std::string& text) { return "'" + text + "'"; }

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

json read_json(const fs::path& file) { return json::parse(read_text(file)); }

/// The simulator's output for a scenario, into `out`.
void run_sim(const std::string& scenario, const fs::path& out) {
  ASSERT_EQ(
      run_to_completion({kBin + "/otaform", "sim", scenario, "--out", out.string(), "--no-plots"},
                        out.string() + ".log", milliseconds(60000)),
      0)
      << read_text(out.string() + ".log");
}

/// The image, built once for the suite.
class Containers : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::path(::testing::TempDir()) / ("otaform_containers_" + kPid);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // runc (crun refuses cgroups in hybrid mode) and ulimits a root container may take here:
    // podman's defaults (nofile 1048576) fail where the hard limit is lower.
    rlimit files{};
    ::getrlimit(RLIMIT_NOFILE, &files);
    const auto nofile = std::to_string(std::min<rlim_t>(files.rlim_max, 1048576));
    containers_conf() = (dir_ / "containers.conf").string();
    std::ofstream(containers_conf()) << "[containers]\ndefault_ulimits = [\"nofile=" << nofile
                                     << ":" << nofile << "\", \"nproc=4096:4096\"]\n"
                                     << "[engine]\nruntime = \"runc\"\n";
    // What an earlier run killed at its timeout left (its pid is gone): containers, networks and
    // images named otaform-ctr-PID-... and otaform-test-PID.
    shell(R"(gone() { kill -0 "$1" 2>/dev/null && return 1; return 0; }
for c in $(podman ps -a --format '{{.Names}}' | sed -n 's/^otaform-ctr-\([0-9]*\)-.*/\1 &/p' |
           while read -r pid name; do gone "$pid" && echo "$name"; done); do podman rm -f "$c"; done
for n in $(podman network ls --format '{{.Name}}' | sed -n 's/^otaform-ctr-\([0-9]*\)-.*/\1 &/p' |
           while read -r pid name; do gone "$pid" && echo "$name"; done); do podman network rm -f "$n"; done
for i in $(podman images --format '{{.Repository}}:{{.Tag}}' |
           sed -n 's|^\(localhost/\)\{0,1\}otaform-test-\([0-9]*\):.*|\2 &|p' |
           while read -r pid name; do gone "$pid" && echo "$name"; done); do podman rmi -f "$i"; done)",
          dir_ / "leftovers.log", milliseconds(120000));
    const auto start = Clock::now();
    const fs::path log = dir_ / "image.log";
    image_rc_ = shell(kSourceDir + "/tools/image.sh --engine podman --build-dir " +
                          quoted(kBuildDir) + " --name " + image_name(),
                      log, milliseconds(300000));
    image_log_ = read_text(log);
    const auto lines = text_lines(image_log_);
    if (image_rc_ == 0 && !lines.empty()) image_ = lines.back();
    std::cout << "image " << image_ << " built in " << seconds_since(start) << " s\n";
  }

  static void TearDownTestSuite() {
    shell("podman rmi -f " + image_name() + ":latest " + (image_.empty() ? "" : image_),
          dir_ / "rmi.log", milliseconds(60000));
    if (kept_) {
      std::cerr << "kept for its logs: " << dir_.string() << "\n";
    } else {
      fs::remove_all(dir_);
    }
  }

  void SetUp() override {
    ASSERT_EQ(image_rc_, 0) << "tools/image.sh (podman) failed:\n" << image_log_;
    ASSERT_EQ(image_.rfind(image_name() + ":", 0), 0u) << image_log_;
  }
  void TearDown() override { kept_ = kept_ || HasFailure(); }

  static std::string image_name() { return "otaform-test-" + kPid; }

  static fs::path dir_;
  static int image_rc_;
  static std::string image_log_;
  static std::string image_;
  static bool kept_;
};

fs::path Containers::dir_;
int Containers::image_rc_ = -3;
std::string Containers::image_log_;
std::string Containers::image_;
bool Containers::kept_ = false;

/// A podman-compose project: its containers and network (by the project's label) go when it
/// does, also when a case fails midway.
class ComposeProject {
 public:
  ComposeProject(const std::string& tag, const fs::path& dir)
      : name_("otaform-ctr-" + kPid + "-" + tag), dir_(dir) {}
  ComposeProject(const ComposeProject&) = delete;
  ComposeProject& operator=(const ComposeProject&) = delete;
  ~ComposeProject() {
    const std::string label = "label=io.podman.compose.project=" + name_;
    shell("podman ps -aq --filter " + label +
              " | xargs -r podman rm -f; podman network ls -q "
              "--filter " +
              label + " | xargs -r podman network rm -f",
          dir_ / (name_ + ".down.log"), milliseconds(60000));
  }

  /// `podman-compose up -d`: every service started.
  int up(const fs::path& compose_file) {
    return shell("podman-compose -p " + name_ + " -f " + quoted(compose_file.string()) + " up -d",
                 dir_ / (name_ + ".up.log"), milliseconds(120000));
  }
  std::string up_log() const { return read_text(dir_ / (name_ + ".up.log")); }

  std::string container(const std::string& service) const { return name_ + "_" + service + "_1"; }
  std::string network() const { return name_ + "_otaform"; }
  const std::string& name() const { return name_; }

  /// The exit code of a service's container once it has exited; -1 after `timeout`.
  int wait(const std::string& service, milliseconds timeout) {
    const fs::path log = dir_ / (name_ + "." + service + ".wait.log");
    if (shell("podman wait " + container(service), log, timeout) != 0) return -1;
    const auto lines = text_lines(read_text(log));
    return lines.empty() ? -1 : std::stoi(lines.back());
  }

  /// What the service's `otaform host` printed, for failure messages.
  std::string logs(const std::string& service) const {
    return service + ":\n" +
           shell_output("podman logs " + container(service), dir_ / (name_ + ".logs.log"));
  }

 private:
  std::string name_;
  fs::path dir_;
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

TEST_F(Containers, ImageIsSmallHasNoCompilerAndRunsTheSimulator) {
  const fs::path dir = dir_ / "image";
  fs::create_directories(dir);
  const std::string size =
      shell_output("podman image inspect --format '{{.Size}}' " + image_, dir / "size.log");
  std::cout << "image size " << size;
  EXPECT_LT(std::stoll(size), 80'000'000LL) << size;
  EXPECT_NE(shell("podman run --rm --entrypoint /bin/sh " + image_ +
                      " -c 'command -v gcc || command -v g++ || command -v cc || command -v c++'",
                  dir / "compiler.log", milliseconds(60000)),
            0)
      << read_text(dir / "compiler.log");
  // The image runs the simulator as the host does, byte for byte.
  ASSERT_NO_FATAL_FAILURE(run_sim(kScenarios + "/runtime_short.json", dir / "sim"));
  fs::create_directories(dir / "out");
  const auto start = Clock::now();
  ASSERT_EQ(shell("podman run --rm --name otaform-ctr-" + kPid + "-sim -v " + kScenarios +
                      ":/scenario:ro -v " + quoted((dir / "out").string()) + ":/out " + image_ +
                      " sim /scenario/runtime_short.json --out /out/sim --no-plots",
                  dir / "run.log", milliseconds(60000)),
            0)
      << read_text(dir / "run.log");
  std::cout << "sim in a container: " << seconds_since(start) << " s\n";
  expect_same_agents(dir / "sim", dir / "out" / "sim", {"fixed", "random"});
}

TEST_F(Containers, ThreeContainersOfAComposeFileEqualTheSimulator) {
  const auto start = Clock::now();
  const fs::path dir = dir_ / "compose";
  fs::create_directories(dir);
  const std::string scenario = kScenarios + "/runtime_short.json";
  ASSERT_NO_FATAL_FAILURE(run_sim(scenario, dir / "sim"));
  const fs::path out = dir / "out";
  const fs::path file = write_compose(scenario, out, image_, 181, {});
  ASSERT_FALSE(HasFailure());
  ComposeProject project("compose", dir);
  ASSERT_EQ(project.up(file), 0) << project.up_log();
  for (const std::string& service : kServices) {
    EXPECT_EQ(project.wait(service, milliseconds(90000)), 0) << project.logs(service);
  }
  std::cout << "three containers of runtime_short.json: " << seconds_since(start) << " s\n";
  expect_same_agents(dir / "sim", out / "orchestrator-channel", {"fixed", "random"});
  // The agents' hosts wrote their processes' logs, and no metrics.
  EXPECT_TRUE(fs::exists(out / "agents-0-1" / "logs" / "agent-1.log"));
  EXPECT_TRUE(fs::exists(out / "agents-2-3" / "logs" / "agent-3.log"));
  EXPECT_FALSE(fs::exists(out / "agents-0-1" / "fixed"));
}

TEST_F(Containers, ContainersThatDiscoverThroughTheOrchestratorAsServerEqualTheSimulator) {
  const fs::path dir = dir_ / "server";
  fs::create_directories(dir);
  const std::string scenario = kScenarios + "/runtime_short.json";
  ASSERT_NO_FATAL_FAILURE(run_sim(scenario, dir / "sim"));
  const fs::path out = dir / "out";
  const fs::path file =
      write_compose(scenario, out, image_, 184, {}, {"--discovery-server-port", "11811"});
  ASSERT_FALSE(HasFailure());
  ComposeProject project("server", dir);
  ASSERT_EQ(project.up(file), 0) << project.up_log();
  for (const std::string& service : kServices) {
    EXPECT_EQ(project.wait(service, milliseconds(90000)), 0) << project.logs(service);
  }
  expect_same_agents(dir / "sim", out / "orchestrator-channel", {"fixed", "random"});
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
  const fs::path file = write_compose(scenario, out, image_, 182, {"--real-time-factor", "2"});
  ASSERT_FALSE(HasFailure());
  ComposeProject project("inject", dir);
  ASSERT_EQ(project.up(file), 0) << project.up_log();
  const fs::path result = out / "orchestrator-channel";
  ASSERT_TRUE(wait_for_file_rows(result / "default" / "rounds.csv", 10, milliseconds(60000)))
      << project.logs("orchestrator-channel");
  // From a container of its own on the project's network, by the orchestrator's record.
  const fs::path log = dir / "inject.log";
  EXPECT_EQ(shell("podman run --rm --name " + project.name() + "-inject --label " +
                      "io.podman.compose.project=" + project.name() + " --network " +
                      project.network() + " -v " + quoted(out.string()) + ":/out:ro " + image_ +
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
      write_compose(kScenarios + "/runtime_inject.json", out, image_, 183,
                    {"--clock", "deadline", "--on-fault", "continue", "--real-time-factor", "4"});
  ASSERT_FALSE(HasFailure());
  ComposeProject project("kill", dir);
  ASSERT_EQ(project.up(file), 0) << project.up_log();
  const fs::path result = out / "orchestrator-channel";
  ASSERT_TRUE(wait_for_file_rows(result / "default" / "rounds.csv", 20, milliseconds(60000)))
      << project.logs("orchestrator-channel");
  const fs::path log = dir / "kill.log";
  ASSERT_EQ(shell("podman kill " + project.container("agents-2-3"), log, milliseconds(30000)), 0)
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

}  // namespace
}  // namespace otaform::system_test
