#include "orchestrator/handshake.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace otaform::orchestrator {
namespace {

idl::StatusMsg status(const std::string& name, const std::string& hash, std::uint32_t pid) {
  idl::StatusMsg s;
  s.name = name;
  s.scenario_hash = hash;
  s.pid = pid;
  s.state = "ready";
  return s;
}

idl::PeerIdentity peer(const std::string& name, const std::string& hash,
                       idl::DeploymentId deployment) {
  idl::PeerIdentity p;
  p.name = name;
  p.scenario_hash = hash;
  p.deployment = deployment;
  p.pid = 42;
  p.host = "h2";
  return p;
}

const std::vector<std::string> kNames = {"agent-0", "agent-1", "agent-2", "channel"};

TEST(HandshakeRefusal, NothingToRefuseWhenEveryoneIsHereWithTheScenario) {
  Discovered found{kNames, {}, {}, {}};
  for (const auto& name : kNames) found.statuses[name] = status(name, "abc", 7);
  EXPECT_EQ(handshake_refusal(found, "abc", "s.json", 0x1f, 30.0), "");
}

TEST(HandshakeRefusal, AnotherScenarioHashIsNamedWithBothHashes) {
  Discovered found{kNames, {}, {}, {}};
  for (const auto& name : kNames) found.statuses[name] = status(name, "abc", 7);
  found.statuses["agent-1"] = status("agent-1", "fff", 99);
  EXPECT_EQ(handshake_refusal(found, "abc", "s.json", 0x1f, 30.0),
            "scenario hash mismatch, expected abc (s.json): agent-1 (pid 99) has scenario hash "
            "fff");
}

TEST(HandshakeRefusal, MissingProcessesAreNotDiscoveredOrElsewhere) {
  Discovered found{kNames, {"agent-0", "agent-1", "agent-2"}, {}, {}};
  found.statuses["agent-2"] = status("agent-2", "abc", 5);  // its Status, not its identity
  found.elsewhere = {peer("agent-0", "abc", 0x2a), peer("agent-1", "ddd", 0x2b)};

  EXPECT_EQ(handshake_refusal(found, "abc", "s.json", 0x1f, 12.5),
            "scenario hash mismatch, expected abc (s.json): agent-1 (pid 42 on host h2, "
            "deployment 000000000000002b) has scenario hash ddd (so it is in deployment "
            "000000000000002b), "
            "in another deployment than 000000000000001f: agent-0 (pid 42 on host h2, deployment "
            "000000000000002a) (give every process of a deployment the same --deployment-id), "
            "1 of 4 processes not discovered within 12.5 s: agent-2 (its Status came, its "
            "participant's identity not)");
}

TEST(NamesText, UpToEightAgentsAsTheyAreMoreAsCountAndIdRanges) {
  EXPECT_EQ(names_text({"agent-3", "channel"}), "agent-3, channel");
  std::vector<std::string> many;
  for (int i = 0; i < 12; ++i) many.push_back("agent-" + std::to_string(i < 6 ? i : 90 + i));
  many.push_back("channel");
  EXPECT_EQ(names_text(many), "12 agents (ids 0-5,96-101), channel");
  std::vector<std::string> swarm;
  for (int i = 0; i < 3000; i += 2) swarm.push_back("agent-" + std::to_string(i));
  const std::string text = names_text(swarm);
  EXPECT_EQ(text.rfind("1500 agents (ids 0,2,4,", 0), 0U) << text;
  EXPECT_LT(text.size(), 340U);
  EXPECT_NE(text.find(",...)"), std::string::npos) << text;
}

TEST(ExpectedNames, EveryAgentThenTheChannel) {
  EXPECT_EQ(expected_names(3),
            (std::vector<std::string>{"agent-0", "agent-1", "agent-2", "channel"}));
  EXPECT_EQ(expected_names(0), (std::vector<std::string>{"channel"}));
}

}  // namespace
}  // namespace otaform::orchestrator
