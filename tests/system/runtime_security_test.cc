/// System tests of DDS Security (`otaform security init`, `--security DIR`): real processes over
/// Fast DDS with PKI-DH authentication and per-role access control. A secured deployment runs
/// byte-identical to the simulator; a participant without an identity of the deployment's CA
/// sees nothing of it (an unsecured rogue saw no tick, an unsecured inject finds no channel); an
/// identity may only use its role's topics (an agent's identity cannot send channel commands)
/// and speaks only for itself (agent-1's certificate cannot broadcast as agent 2).
/// Domains 130..139.

#include <gtest/gtest.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "process_harness.h"

namespace {

using namespace otaform::system_test;  // NOLINT(google-build-using-namespace)

const std::string kBin = OTAFORM_BIN_DIR;
const std::string kScenarios = RUNTIME_SCENARIO_DIR;
/// The deployment of the secured runs, given to the rogues too: an id is no secret (every
/// participant announces its own), so what keeps them out must be DDS Security.
const std::string kDeployment = "5ec0005ec0005ec0";

/// A security directory for the 4-agent test scenarios.
fs::path make_security(const TempDir& dir) {
  const fs::path sec = dir.path() / "security";
  EXPECT_EQ(run_to_completion({kBin + "/otaform", "security", "init", sec.string(), "--scenario",
                               kScenarios + "/runtime_short.json"},
                              dir.path() / "init.log", milliseconds(60000)),
            0)
      << read_text(dir.path() / "init.log");
  return sec;
}

int sim(const std::string& file, const fs::path& out) {
  return run_to_completion({kBin + "/otaform", "sim", file, "--out", out.string(), "--no-plots"},
                           out.string() + ".log", milliseconds(30000));
}

TEST(RuntimeSecurity, InitWritesTheCaIdentitiesAndSignedPolicies) {
  TempDir dir("security_init");
  const fs::path sec = make_security(dir);
  for (const char* f : {"ca.pem", "governance.p7s", "permissions.p7s"}) {
    EXPECT_TRUE(fs::is_regular_file(sec / f)) << f;
  }
  for (const char* id : {"orchestrator", "channel", "inject", "agent-0", "agent-3"}) {
    EXPECT_TRUE(fs::is_regular_file(sec / "identities" / (std::string(id) + ".pem"))) << id;
    EXPECT_TRUE(fs::is_regular_file(sec / "identities" / (std::string(id) + ".key"))) << id;
  }
  EXPECT_FALSE(fs::exists(sec / "identities" / "agent-4.pem"));  // n = 4
  // Private keys are the owner's only.
  const auto perms = fs::status(sec / "identities" / "agent-0.key").permissions();
  EXPECT_EQ(perms & (fs::perms::group_all | fs::perms::others_all), fs::perms::none);
  // Each role's grant lists its topics only: an agent may not publish ticks or aggregates.
  const std::string permissions = read_text(sec / "permissions.xml");
  const auto agent = permissions.find("<grant name=\"agent-0\">");
  ASSERT_NE(agent, std::string::npos);
  const std::string grant = permissions.substr(agent, permissions.find("</grant>", agent) - agent);
  const std::string publish =
      grant.substr(grant.find("<publish>"), grant.find("</publish>") - grant.find("<publish>"));
  EXPECT_NE(publish.find("otaform/broadcast"), std::string::npos) << grant;
  EXPECT_EQ(publish.find("otaform/tick"), std::string::npos) << grant;
  EXPECT_EQ(publish.find("otaform/aggregate"), std::string::npos) << grant;
  EXPECT_EQ(publish.find("otaform/channel_command"), std::string::npos) << grant;
}

TEST(RuntimeSecurity, ASecuredDeploymentMatchesTheSimulatorAndShutsOutstrangers) {
  constexpr int kDomain = 130;
  TempDir dir("security_run");
  const fs::path sec = make_security(dir);
  const std::string scenario = kScenarios + "/runtime_short.json";
  ASSERT_EQ(sim(scenario, dir.path() / "sim"), 0);
  // An unauthenticated rogue floods the domain during the whole run, in the deployment's own
  // partitions (the deployment id is no secret): only DDS Security keeps it out. It floods until
  // the run is over (Child::stop), however long a loaded machine makes the secured handshake.
  Child rogue({kBin + "/rogue_publisher", "--domain", std::to_string(kDomain), "--agents", "4",
               "--seconds", "300", "--transport", "shm", "--deployment-id", kDeployment},
              dir.path() / "rogue.log");
  const fs::path out = dir.path() / "run";
  ASSERT_EQ(
      run_to_completion({kBin + "/otaform", "run", scenario, "--out", out.string(), "--no-plots",
                         "--domain", std::to_string(kDomain), "--security", sec.string(),
                         "--discovery-timeout", "60", "--deployment-id", kDeployment},
                        dir.path() / "run.log", milliseconds(90000)),
      0)
      << read_text(dir.path() / "run.log");
  expect_same_agents(dir.path() / "sim", out, {"fixed", "random"});
  EXPECT_EQ(rogue.stop(milliseconds(20000)), 0) << rogue.output();
  // It sent plenty, and never even saw the deployment's clock.
  EXPECT_NE(rogue.output().find("hostile samples and saw 0 ticks"), std::string::npos)
      << rogue.output();
}

TEST(RuntimeSecurity, AnAuthenticatedAgentCannotSpeakForAnother) {
  constexpr int kDomain = 132;
  TempDir dir("security_impostor");
  const fs::path sec = make_security(dir);
  const std::string scenario = kScenarios + "/runtime_short.json";
  ASSERT_EQ(sim(scenario, dir.path() / "sim"), 0);
  const fs::path out = dir.path() / "run";
  // The deployment first, paced (20 s per run) so that the insider has time to join it: started
  // together, the insider's handshakes and those of the real agent-1 (the same certificate) raced,
  // and Fast DDS 2.9's PKI-DH then stalled one of them for good (agent-1 not discovered, or the
  // insider never heard) in about 1 of 3 runs on 2 loaded cores. At 10 s per run, beside a CPU
  // hog, the insider's three attempts of 8 s all ended before its keys were exchanged ("No key
  // material yet", OTAFORM_DDS_LOG=warning): its windows now grow, and the runs last longer.
  Child run({kBin + "/otaform", "run", scenario, "--out", out.string(), "--no-plots", "--domain",
             std::to_string(kDomain), "--security", sec.string(), "--discovery-timeout", "60",
             "--deployment-id", kDeployment, "--real-time-factor", "0.1"},
            dir.path() / "run.log");
  ASSERT_TRUE(wait_for_rows(out / "fixed" / "rounds.csv", 1, run, milliseconds(70000)))
      << run.output();
  // An insider with agent-1's certificate writes well-formed Broadcasts of agent 2 until
  // Child::stop.
  Child rogue({kBin + "/rogue_publisher", "--domain", std::to_string(kDomain), "--agents", "4",
               "--seconds", "300", "--transport", "shm", "--security", sec.string(), "--identity",
               "agent-1", "--impersonate", "2", "--deployment-id", kDeployment},
              dir.path() / "rogue.log");
  ASSERT_EQ(run.wait(milliseconds(90000)), 0) << run.output();
  EXPECT_EQ(rogue.stop(milliseconds(20000)), 0) << rogue.output();
  // It was heard (it followed the clock and the channel got its samples) ...
  EXPECT_EQ(rogue.output().find("saw 0 ticks"), std::string::npos) << rogue.output();
  EXPECT_NE(read_text(out / "logs" / "channel.log")
                .find("rejected otaform/broadcast of agent 2 written by identity agent-1"),
            std::string::npos);
  // ... and changed nothing.
  expect_same_agents(dir.path() / "sim", out, {"fixed", "random"});
}

TEST(RuntimeSecurity, CommandsNeedTheInjectIdentity) {
  constexpr int kDomain = 131;
  TempDir dir("security_inject");
  const fs::path sec = make_security(dir);
  const fs::path out = dir.path() / "run";
  Child run({kBin + "/otaform", "run", kScenarios + "/runtime_inject.json", "--out", out.string(),
             "--domain", std::to_string(kDomain), "--no-plots", "--real-time-factor", "0.5",
             "--security", sec.string(), "--discovery-timeout", "60"},
            dir.path() / "run.log");
  const auto deadline = Clock::now() + milliseconds(70000);
  while (Clock::now() < deadline && run.running() &&
         text_lines(read_text(out / "default" / "rounds.csv")).size() < 5) {
    std::this_thread::sleep_for(milliseconds(20));
  }
  ASSERT_TRUE(run.running()) << run.output();

  // The accepted command first and alone (a secured inject that joins beside others has more
  // handshakes to race; it rejoins with a new participant when one stalls), then the two refused
  // ones at once. The paced run lasts 40 s, room for a few of those attempts.
  struct Pending {
    fs::path log;
    std::unique_ptr<Child> child;
    std::pair<int, std::string> finish() {
      const int code = child->wait(milliseconds(45000));
      return {code, read_text(log)};
    }
  };
  auto inject = [&](std::vector<std::string> extra, const std::string& name,
                    const std::string& timeout) {
    std::vector<std::string> args = {kBin + "/otaform", "inject", R"({"leave": [2]})", "--timeout",
                                     timeout};
    args.insert(args.end(), extra.begin(), extra.end());
    const fs::path log = dir.path() / (name + ".log");
    return Pending{log, std::make_unique<Child>(args, log)};
  };
  // The deployment record names the security directory; the default identity is "inject".
  Pending pending_ok = inject({"--deployment", out.string()}, "ok", "25");
  const auto ok = pending_ok.finish();
  // Without an identity the channel service is not even discovered (5 s of trying suffice).
  Pending pending_stranger = inject({"--domain", std::to_string(kDomain)}, "stranger", "5");
  // An agent's identity may not take part in channel commands.
  Pending pending_agent =
      inject({"--deployment", out.string(), "--identity", "agent-0"}, "agent", "25");
  EXPECT_EQ(ok.first, 0) << ok.second;
  EXPECT_NE(ok.second.find("accepted: takes effect in run 0 from round"), std::string::npos)
      << ok.second;
  const auto stranger = pending_stranger.finish();
  EXPECT_EQ(stranger.first, 3) << stranger.second;
  const auto agent = pending_agent.finish();
  EXPECT_EQ(agent.first, 1) << agent.second;
  EXPECT_NE(agent.second.find("DDS Security: is the topic in the grant of 'agent-0'"),
            std::string::npos)
      << agent.second;

  ASSERT_EQ(run.wait(milliseconds(60000)), 0) << run.output();
  const auto summary = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(summary["runs"][0]["injections"].size(), 1u) << summary["runs"][0]["injections"];
}

}  // namespace
