#include "orchestrator/traffic_ledger.h"

#include <gtest/gtest.h>

namespace otaform::orchestrator {
namespace {

using nlohmann::json;

json counts(std::uint64_t tick_samples, std::uint64_t tick_bytes, std::uint64_t status_samples) {
  return {{"otaform/tick", {{"samples", tick_samples}, {"bytes", tick_bytes}}},
          {"otaform/status", {{"samples", status_samples}, {"bytes", 10 * status_samples}}}};
}

TEST(TrafficLedger, ARunCountsWhatEveryProcessSentSinceTheRunBefore) {
  TrafficLedger ledger;
  const json first =
      ledger.run({{"orchestrator", counts(11, 1100, 2)}, {"agent-0", counts(0, 0, 3)}});
  EXPECT_EQ(first.at("samples"), 16);
  EXPECT_EQ(first.at("bytes"), 1100 + 20 + 30);
  EXPECT_EQ(first.at("by_topic").at("otaform/tick").at("samples"), 11);
  EXPECT_EQ(first.at("by_topic").at("otaform/status").at("samples"), 5);

  const json second =
      ledger.run({{"orchestrator", counts(22, 2200, 3)}, {"agent-0", counts(0, 0, 5)}});
  EXPECT_EQ(second.at("by_topic").at("otaform/tick").at("samples"), 11);
  EXPECT_EQ(second.at("by_topic").at("otaform/tick").at("bytes"), 1100);
  EXPECT_EQ(second.at("by_topic").at("otaform/status").at("samples"), 1 + 2);
  EXPECT_EQ(second.at("samples"), 14);
}

TEST(TrafficLedger, ACounterThatWentDownIsANewProcessCountedFromItsStart) {
  TrafficLedger ledger;
  ledger.run({{"agent-3", counts(0, 0, 40)}});
  // agent-3 rejoined: its new process has sent 4 statuses.
  const json next = ledger.run({{"agent-3", counts(0, 0, 4)}});
  EXPECT_EQ(next.at("by_topic").at("otaform/status").at("samples"), 4);
  EXPECT_EQ(next.at("by_topic").at("otaform/status").at("bytes"), 40);
}

TEST(TrafficLedger, AProcessWithoutAReportCountsNothingAndKeepsItsCountsForTheNextRun) {
  TrafficLedger ledger;
  ledger.run({{"agent-1", counts(0, 0, 6)}, {"channel", counts(0, 0, 2)}});
  const json without = ledger.run({{"channel", counts(0, 0, 3)}});
  EXPECT_EQ(without.at("samples"), 1);
  const json back = ledger.run({{"agent-1", counts(0, 0, 9)}, {"channel", counts(0, 0, 3)}});
  EXPECT_EQ(back.at("samples"), 3);  // agent-1 since its report of the first run
  EXPECT_EQ(ledger.run({}).at("samples"), 0);
  EXPECT_TRUE(ledger.run({}).at("by_topic").empty());
}

TEST(RunDoneTraffic, IsTheTrafficOfARunDoneStatusOfThatRunOnly) {
  idl::StatusMsg s;
  s.name = "agent-1";
  s.state = "run-done";
  s.detail = R"({"run": 2, "traffic": {"broadcast": {"samples": 3, "bytes": 300}}})";

  const auto traffic = run_done_traffic(s, 2);

  ASSERT_TRUE(traffic);
  EXPECT_EQ((*traffic)["broadcast"]["samples"], 3);
  EXPECT_FALSE(run_done_traffic(s, 1));
  s.state = "done";
  EXPECT_FALSE(run_done_traffic(s, 2));
  s.state = "run-done";
  s.detail = "not json";
  EXPECT_FALSE(run_done_traffic(s, 2));
  s.detail = R"({"run": 2})";  // of the run, without counts: it reported, with none
  ASSERT_TRUE(run_done_traffic(s, 2));
  EXPECT_TRUE(run_done_traffic(s, 2)->is_null());
}

TEST(Reporting, IsTheExpectedProcessesLessThoseGoneInOrder) {
  EXPECT_EQ(reporting({"agent-0", "agent-1", "agent-2", "channel"}, {"agent-1"}),
            (std::vector<std::string>{"agent-0", "agent-2", "channel"}));
  EXPECT_EQ(reporting({"agent-0", "channel"}, {}),
            (std::vector<std::string>{"agent-0", "channel"}));
  EXPECT_TRUE(reporting({"agent-0"}, {"agent-0", "agent-9"}).empty());
}

}  // namespace
}  // namespace otaform::orchestrator
