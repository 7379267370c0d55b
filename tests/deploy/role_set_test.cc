#include "deploy/role_set.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace otaform::deploy {
namespace {

/// The message parse() throws for `spec`, or "" when it does not throw.
std::string parse_error(const std::string& spec) {
  try {
    RoleSet::parse(spec);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(RoleSet, EverythingRunsEveryProcess) {
  const RoleSet all = RoleSet::everything();
  EXPECT_TRUE(all.orchestrator());
  EXPECT_TRUE(all.channel());
  EXPECT_EQ(all.agent_ids(3), (std::vector<int>{0, 1, 2}));
}

TEST(RoleSet, ParsesRolesAndAgentRanges) {
  const RoleSet roles = RoleSet::parse("orchestrator,channel,agents=0-2");
  EXPECT_TRUE(roles.orchestrator());
  EXPECT_TRUE(roles.channel());
  EXPECT_EQ(roles.agent_ids(4), (std::vector<int>{0, 1, 2}));
}

TEST(RoleSet, BareIdsAfterAgentsExtendTheList) {
  const RoleSet roles = RoleSet::parse("agents=5,0-1,3,channel");
  EXPECT_FALSE(roles.orchestrator());
  EXPECT_TRUE(roles.channel());
  EXPECT_EQ(roles.agent_ids(6), (std::vector<int>{0, 1, 3, 5}));
}

TEST(RoleSet, AgentsAloneMeansEveryAgentOfTheScenario) {
  const RoleSet roles = RoleSet::parse("agents");
  EXPECT_FALSE(roles.orchestrator());
  EXPECT_FALSE(roles.channel());
  EXPECT_EQ(roles.agent_ids(2), (std::vector<int>{0, 1}));
}

TEST(RoleSet, OrchestratorOnlyStartsNoAgent) {
  EXPECT_TRUE(RoleSet::parse("orchestrator").agent_ids(4).empty());
}

TEST(RoleSet, AgentOutOfRangeNamesIdAndSwarmSize) {
  const RoleSet roles = RoleSet::parse("agents=2-5");
  try {
    roles.agent_ids(4);
    FAIL() << "agent 4 of a 4-agent scenario accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'agents=2-5'"), std::string::npos) << what;
    EXPECT_NE(what.find("agent 4 is out of range"), std::string::npos) << what;
    EXPECT_NE(what.find("expected 0 <= id < 4"), std::string::npos) << what;
  }
  EXPECT_EQ(roles.agent_ids(6), (std::vector<int>{2, 3, 4, 5}));
}

TEST(RoleSet, BadSpecsNameTheEntryAndWhatWasExpected) {
  struct Case {
    std::string spec;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"", "no role, expected orchestrator, channel, agents or agents=IDS"},
      {"orchestrater", "'orchestrater' is not a role, expected orchestrator"},
      {"channel,", "ends with a comma"},
      {"channel,,agents", "an empty entry"},
      {"channel,3", "'3' is an agent id outside agents=..., expected agents=3"},
      {"agents=3-1", "range '3-1' is empty, expected FIRST-LAST with FIRST <= LAST"},
      {"agents=x", "'x' after agents= is not an agent id or range"},
      {"agents=-1", "'-1' after agents= is not an agent id or range"},
      {"agents=0-2,2", "agent 2 given twice"},
      {"channel,channel", "role 'channel' given twice"},
      {"agents,agents=1", "role 'agents' given twice"},
      {"agents=70000", "agent id 70000 is too large, expected 0 <= id <= 65534"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.spec);
    const std::string error = parse_error(c.spec);
    EXPECT_NE(error.find("--roles = '" + c.spec + "'"), std::string::npos) << error;
    EXPECT_NE(error.find(c.says), std::string::npos) << error;
  }
}

}  // namespace
}  // namespace otaform::deploy
