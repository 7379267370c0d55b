/// System tests of discovery through a discovery server (real processes over Fast DDS, transport
/// udp_loopback):
///  - `otaform run --discovery-server 0.0.0.0:PORT`: the orchestrator serves, every other process
///    is its client, the run equals the simulator, and DIR/deployment.json records the server;
///  - clients whose server is not there discover nobody (no fallback to multicast): the run is
///    refused at the discovery timeout;
///  - ROS_DISCOVERY_SERVER names a `fastdds discovery` server: honoured (logged) as
///    --discovery-server; with --peers it is refused.
///  - `otaform inject --deployment DIR` joins a paced deployment through the recorded server.
/// Domains 170, 177 (shared with the profile test: clients without a server reach no one),
/// 178, 179; server ports 11978..11981.

#include <gtest/gtest.h>
#include <signal.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "process_harness.h"

namespace {

using namespace otaform::system_test;  // NOLINT(google-build-using-namespace)
using nlohmann::json;

const std::string kBin = OTAFORM_BIN_DIR;
const std::string kShort = std::string(RUNTIME_SCENARIO_DIR) + "/runtime_short.json";

int simulate(const fs::path& out) {
  return run_to_completion({kBin + "/otaform", "sim", kShort, "--out", out.string(), "--no-plots"},
                           out.string() + ".log", milliseconds(60000));
}

std::vector<std::string> run_args(const fs::path& out, int domain,
                                  const std::vector<std::string>& extra) {
  std::vector<std::string> args = {
      kBin + "/otaform",      "run",       kShort, "--out", out.string(), "--domain",
      std::to_string(domain), "--no-plots"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

TEST(DiscoveryServer, TheOrchestratorServesEveryProcessIsItsClientAndTheRunEqualsTheSimulator) {
  TempDir dir("discovery_server");
  ASSERT_EQ(simulate(dir.path() / "sim"), 0);
  const fs::path out = dir.path() / "run";
  Child run(run_args(out, 178, {"--discovery-server", "0.0.0.0:11978"}), out.string() + ".log");
  ASSERT_EQ(run.wait(milliseconds(60000)), 0) << run.output();
  EXPECT_NE(run.output().find("the orchestrator is the discovery server, listening on "
                              "0.0.0.0:11978"),
            std::string::npos)
      << run.output();
  const json record = read_json(out / "deployment.json");
  EXPECT_EQ(record.value("transport", ""), "udp_loopback");
  EXPECT_EQ(record["discovery"], json({{"mode", "server"}, {"servers", {"127.0.0.1:11978"}}}));
  // The others were its clients.
  for (const std::string log : {"agent-0.log", "channel.log"}) {
    EXPECT_NE(read_text(out / "logs" / log)
                  .find("discovery: a discovery-server client of 127.0.0.1:11978"),
              std::string::npos)
        << log;
  }
  expect_same_agents(dir.path() / "sim", out, {"fixed", "random"});
}

TEST(DiscoveryServer, ClientsWhoseServerIsNotThereDiscoverNobody) {
  TempDir dir("discovery_no_server");
  const fs::path out = dir.path() / "run";
  // Everything else as in a run that works: only the server is missing (nobody on 11979).
  Child run(
      run_args(out, 179, {"--discovery-server", "127.0.0.1:11979", "--discovery-timeout", "2"}),
      out.string() + ".log");
  const int code = run.wait(milliseconds(30000));
  EXPECT_NE(code, 0) << run.output();
  EXPECT_NE(run.output().find("processes not discovered within 2 s"), std::string::npos)
      << run.output();
}

TEST(DiscoveryServer, InjectFindsThePacedDeploymentThroughTheServerInItsRecord) {
  TempDir dir("discovery_inject");
  const fs::path out = dir.path() / "run";
  const std::string scenario = std::string(RUNTIME_SCENARIO_DIR) + "/runtime_inject.json";
  Child run({kBin + "/otaform", "run", scenario, "--out", out.string(), "--domain", "179",
             "--no-plots", "--real-time-factor", "4", "--discovery-server", "0.0.0.0:11981"},
            out.string() + ".log");
  ASSERT_TRUE(wait_for_rows(out / "default" / "rounds.csv", 5, run)) << run.output();
  const fs::path log = dir.path() / "inject.log";
  const int code = run_to_completion({kBin + "/otaform", "inject", "--deployment", out.string(),
                                      "--timeout", "10", "--json", R"({"leave": [1]})"},
                                     log, milliseconds(30000));
  EXPECT_EQ(code, 0) << read_text(log);
  EXPECT_NE(read_text(log).find("\"accepted\":true"), std::string::npos) << read_text(log);
  EXPECT_EQ(run.wait(milliseconds(30000)), 0) << run.output();
}

TEST(RosDiscoveryServer, NamesAFastddsDiscoveryServerThatEveryProcessUsesLoggedOnce) {
  TempDir dir("discovery_ros_env");
  ASSERT_EQ(simulate(dir.path() / "sim"), 0);
  // The server itself (fastdds-tools), not `fastdds discovery`: that Python wrapper runs it as a
  // child, which outlives a killed wrapper.
  Child server({"/usr/bin/fast-discovery-server", "-i", "0", "-l", "127.0.0.1", "-p", "11980"},
               dir.path() / "server.log");
  const fs::path out = dir.path() / "run";
  Child run(run_args(out, 170, {}), out.string() + ".log",
            {"ROS_DISCOVERY_SERVER=127.0.0.1:11980"});
  ASSERT_EQ(run.wait(milliseconds(60000)), 0) << run.output() << server.output();
  EXPECT_NE(run.output().find("discovery: ROS_DISCOVERY_SERVER=127.0.0.1:11980 -> discovery "
                              "server client of 127.0.0.1:11980"),
            std::string::npos)
      << run.output();
  EXPECT_EQ(read_json(out / "deployment.json")["discovery"],
            json({{"mode", "server"}, {"servers", {"127.0.0.1:11980"}}}));
  expect_same_agents(dir.path() / "sim", out, {"fixed", "random"});
  // SIGINT, its Ctrl+C: it leaves and removes its shared memory (SIGTERM would leave it).
  ::kill(server.pid(), SIGINT);
  EXPECT_EQ(server.wait(milliseconds(10000)), 0) << server.output();
}

TEST(RosDiscoveryServer, AHandStartedProcessTakesItOrRefusesItWithPeers) {
  TempDir dir("discovery_ros_process");
  const std::vector<std::string> env = {"ROS_DISCOVERY_SERVER=127.0.0.1:11982"};
  // Nobody serves there: inject logs what it took, then finds no channel service.
  Child inject({kBin + "/otaform", "inject", "--domain", "170", "--transport", "udp_loopback",
                "--timeout", "1", R"({"leave": [0]})"},
               dir.path() / "inject.log", env);
  EXPECT_EQ(inject.wait(milliseconds(20000)), 3) << inject.output();
  EXPECT_NE(inject.output().find("discovery: ROS_DISCOVERY_SERVER=127.0.0.1:11982 -> discovery "
                                 "server client of 127.0.0.1:11982"),
            std::string::npos)
      << inject.output();
  Child agent({kBin + "/otaform-agent", "--scenario", kShort, "--id", "0", "--domain", "170",
               "--transport", "udp", "--peers", "10.0.0.9"},
              dir.path() / "agent.log", env);
  EXPECT_NE(agent.wait(milliseconds(20000)), 0) << agent.output();
  EXPECT_NE(agent.output().find("ROS_DISCOVERY_SERVER = '127.0.0.1:11982' with peers 10.0.0.9, "
                                "expected one discovery setting"),
            std::string::npos)
      << agent.output();
}

TEST(RosDiscoveryServer, WithPeersIsRefusedNamingBoth) {
  TempDir dir("discovery_ros_peers");
  const fs::path out = dir.path() / "host";
  Child host({kBin + "/otaform", "host", kShort, "--out", out.string(), "--domain", "170",
              "--roles", "agents", "--peers", "10.0.0.2"},
             out.string() + ".log", {"ROS_DISCOVERY_SERVER=127.0.0.1:11980"});
  EXPECT_NE(host.wait(milliseconds(20000)), 0);
  EXPECT_NE(host.output().find("ROS_DISCOVERY_SERVER = '127.0.0.1:11980' with --peers, expected "
                               "one discovery setting"),
            std::string::npos)
      << host.output();
}

}  // namespace
