/// idl/agent_ids.h: the agents a process hosts, as ids and ranges (otaform-agent --ids, a
/// participant's identity) and the names that follow from them. No DDS domain needed.
#include "idl/agent_ids.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace otaform::idl {
namespace {

std::string ids_error(const std::string& text) {
  try {
    parse_agent_ids(text, "--ids");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(AgentIds, IdsAndRangesInAnyOrderComeOutAscending) {
  EXPECT_EQ(parse_agent_ids("0-49", "--ids").size(), 50u);
  EXPECT_EQ(parse_agent_ids("30-32,20,0-2", "--ids"), (std::vector<int>{0, 1, 2, 20, 30, 31, 32}));
  EXPECT_EQ(parse_agent_ids("7", "--ids"), std::vector<int>{7});
  EXPECT_EQ(parse_agent_ids("65534", "--ids"), std::vector<int>{kMaxAgentId});
}

TEST(AgentIds, RefusalNamesTheOptionTheTextAndTheExpectation) {
  EXPECT_EQ(ids_error("3-1"),
            "--ids = '3-1': range '3-1' is empty, expected FIRST-LAST with "
            "FIRST <= LAST");
  EXPECT_EQ(ids_error(""),
            "--ids = '': an empty list, expected agent ids and ranges such as "
            "0-9,20,30-39");
  EXPECT_EQ(ids_error("0,,2"),
            "--ids = '0,,2': an empty entry, expected agent ids and ranges "
            "such as 0-9,20,30-39");
  EXPECT_EQ(ids_error("0-2,2"), "--ids = '0-2,2': agent 2 given twice, expected each agent once");
  EXPECT_EQ(ids_error("70000"),
            "--ids = '70000': agent id 70000 is too large, expected 0 <= id <= 65534");
  for (const std::string text : {"x", "-1", "1-", "-", "1-2-3", " 1", "1,", "a-b", "0x1"}) {
    EXPECT_NE(ids_error(text), "") << "'" << text << "' accepted";
  }
}

TEST(AgentIds, TextIsTheShortestThatParsesBack) {
  EXPECT_EQ(agent_ids_text({0, 1, 2, 3, 5}), "0-3,5");
  EXPECT_EQ(agent_ids_text({4}), "4");
  EXPECT_EQ(agent_ids_text({0, 2, 4}), "0,2,4");
  EXPECT_EQ(agent_ids_text({}), "");
  for (const std::string text : {"0-9,20,30-39", "1,3-4", "0-99"}) {
    EXPECT_EQ(agent_ids_text(parse_agent_ids(text, "--ids")), text);
  }
}

TEST(AgentIds, RangesAreTheContiguousRuns) {
  using Ranges = std::vector<std::pair<int, int>>;
  EXPECT_EQ(id_ranges({0, 1, 2, 5}), (Ranges{{0, 2}, {5, 5}}));
  EXPECT_EQ(id_ranges({3}), (Ranges{{3, 3}}));
  EXPECT_EQ(id_ranges({}), Ranges{});
  EXPECT_EQ(id_ranges(parse_agent_ids("0-9,20,30-39", "--ids")),
            (Ranges{{0, 9}, {20, 20}, {30, 39}}));
}

TEST(AgentIds, OneAgentsProcessIsNamedAfterItsAgentSeveralAfterTheirIds) {
  EXPECT_EQ(agents_process_name({3}), "agent-3");
  EXPECT_EQ(agents_process_name({0, 1, 2, 3, 4}), "agents-0-4");
  EXPECT_EQ(agents_process_name({0, 1, 20}), "agents-0-1,20");
  EXPECT_EQ(agent_name(12), "agent-12");
}

}  // namespace
}  // namespace otaform::idl
