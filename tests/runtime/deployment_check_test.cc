/// runtime/deployment_check.h: who steps back and who refuses when deployments or names collide
/// on a DDS domain (pure: identities in, verdicts out).
#include "runtime/deployment_check.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "idl/messages.h"

namespace {

using otaform::idl::PeerIdentity;
using otaform::runtime::agent_processes;
using otaform::runtime::namesakes_elsewhere;
using otaform::runtime::older_namesake;
using otaform::runtime::orchestrator_refusal;
using otaform::runtime::other_deployments;
using otaform::runtime::processes_holding;
using otaform::runtime::step_back_reason;

constexpr otaform::idl::DeploymentId kOurs = 0xa, kTheirs = 0xb;

/// A participant of `deployment` that joined at `joined` (ns), with a guid of its own.
PeerIdentity peer(otaform::idl::DeploymentId deployment, const std::string& name, long joined,
                  std::uint32_t pid) {
  PeerIdentity p;
  p.deployment = deployment;
  p.name = name;
  p.role = name.rfind("agent-", 0) == 0 ? "agent" : name;
  p.pid = pid;
  p.host = "lab";
  p.scenario_hash = "hash";
  p.joined_ns = joined;
  p.guid = std::to_string(pid);
  return p;
}

TEST(OlderNamesake, TheLaterOfTwoClaimantsStepsBack) {
  const PeerIdentity first = peer(kOurs, "agent-1", 100, 11);
  const PeerIdentity stray = peer(kOurs, "agent-1", 200, 22);
  EXPECT_FALSE(older_namesake(first, {stray}).has_value());
  ASSERT_TRUE(older_namesake(stray, {first}).has_value());
  EXPECT_EQ(older_namesake(stray, {first})->pid, 11u);
  const auto why = step_back_reason(stray, {first}, 7);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("as agent-1: agent-1 (pid 11 on host lab, deployment 000000000000000a) "
                      "joined first"),
            std::string::npos)
      << *why;
  EXPECT_NE(why->find("DDS domain 7"), std::string::npos) << *why;
}

TEST(OlderNamesake, AnEarlierParticipantOfTheSameProcessIsNoClaim) {
  // A secured process that joins again (runtime/secured_join.h) may still hear of the
  // participant it left: same name, same pid and host, earlier. It is not a stray.
  const PeerIdentity earlier = peer(kOurs, "agent-1", 100, 22);
  PeerIdentity again = peer(kOurs, "agent-1", 200, 22);
  again.guid = "22-again";
  EXPECT_FALSE(older_namesake(again, {earlier}).has_value());
  EXPECT_FALSE(step_back_reason(again, {earlier}, 7).has_value());
  // The same pid on another host is another process.
  PeerIdentity elsewhere = earlier;
  elsewhere.host = "lab-2";
  EXPECT_TRUE(older_namesake(again, {elsewhere}).has_value());
}

TEST(OlderNamesake, OtherNamesAndOtherDeploymentsAreNoClaim) {
  const PeerIdentity self = peer(kOurs, "agent-1", 200, 22);
  EXPECT_FALSE(
      older_namesake(self, {peer(kOurs, "agent-2", 100, 11), peer(kTheirs, "agent-1", 100, 12)})
          .has_value());
  EXPECT_FALSE(step_back_reason(self, {}, 7).has_value());
}

TEST(OrchestratorRefusal, AnotherDeploymentsOrchestratorThatCameFirstIsNamed) {
  const PeerIdentity self = peer(kOurs, "orchestrator", 200, 22);
  const auto r = orchestrator_refusal(self, {peer(kTheirs, "orchestrator", 100, 11)}, 7, false);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->abort_deployment);  // our own processes go home
  EXPECT_NE(r->reason.find("DDS domain 7 is in use by another deployment: its orchestrator (pid "
                           "11 on host lab, deployment 000000000000000b"),
            std::string::npos)
      << r->reason;
  EXPECT_NE(r->reason.find("Pick another --domain"), std::string::npos) << r->reason;
}

TEST(OrchestratorRefusal, TheFirstOrchestratorStartsAndTheLaterOneRefuses) {
  const PeerIdentity first = peer(kOurs, "orchestrator", 100, 11);
  const PeerIdentity later = peer(kTheirs, "orchestrator", 200, 22);
  EXPECT_FALSE(orchestrator_refusal(first, {later}, 7, false).has_value());
  EXPECT_TRUE(orchestrator_refusal(later, {first}, 7, false).has_value());
}

TEST(OrchestratorRefusal, SharingTheDomainOnPurposeStartsBesideTheOther) {
  const PeerIdentity self = peer(kOurs, "orchestrator", 200, 22);
  EXPECT_FALSE(
      orchestrator_refusal(self, {peer(kTheirs, "orchestrator", 100, 11)}, 7, true).has_value());
}

TEST(OrchestratorRefusal, ASecondOrchestratorOfOneDeploymentLeavesTheFirstOnesProcessesAlone) {
  const PeerIdentity self = peer(kOurs, "orchestrator", 200, 22);
  for (const bool share : {false, true}) {
    const auto r = orchestrator_refusal(self, {peer(kOurs, "orchestrator", 100, 11)}, 7, share);
    ASSERT_TRUE(r.has_value());
    EXPECT_FALSE(r->abort_deployment);  // an abort would reach the first one's processes
    EXPECT_NE(r->reason.find("another orchestrator of deployment 000000000000000a (pid 11 on "
                             "host lab) joined DDS domain 7 first"),
              std::string::npos)
        << r->reason;
  }
}

TEST(OrchestratorRefusal, TwoProcessesClaimingOneNameAreBothNamedFirstComeFirst) {
  const PeerIdentity self = peer(kOurs, "orchestrator", 50, 1);
  const auto r =
      orchestrator_refusal(self,
                           {peer(kOurs, "agent-1", 300, 33), peer(kOurs, "agent-1", 100, 11),
                            peer(kOurs, "agent-2", 100, 12), peer(kTheirs, "agent-2", 90, 13)},
                           7, false);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->abort_deployment);
  EXPECT_NE(r->reason.find("2 processes claim agent-1: pid 11 on host lab (joined first) and pid "
                           "33 on host lab"),
            std::string::npos)
      << r->reason;
  EXPECT_EQ(r->reason.find("agent-2"), std::string::npos) << r->reason;  // another deployment's
}

TEST(OrchestratorRefusal, ALaterOrchestratorOfTheDeploymentIsNotADuplicateToRefuse) {
  // It steps back itself (the check above, on its side).
  const PeerIdentity self = peer(kOurs, "orchestrator", 100, 11);
  EXPECT_FALSE(
      orchestrator_refusal(self, {peer(kOurs, "orchestrator", 200, 22)}, 7, false).has_value());
}

TEST(OrchestratorRefusal, NoOneElseNoRefusal) {
  const PeerIdentity self = peer(kOurs, "orchestrator", 100, 11);
  EXPECT_FALSE(
      orchestrator_refusal(self,
                           {peer(kOurs, "agent-0", 150, 12), peer(kOurs, "channel", 160, 13),
                            peer(kTheirs, "agent-0", 50, 14)},
                           7, false)
          .has_value());
}

/// A process of this deployment hosting agents `ids`.
PeerIdentity host_of(const std::vector<int>& ids, long joined, std::uint32_t pid) {
  PeerIdentity p =
      peer(kOurs, "agents-" + std::to_string(ids.front()) + "-" + std::to_string(ids.back()),
           joined, pid);
  p.role = "agent";
  p.agents = ids;
  return p;
}

TEST(OrchestratorRefusal, AStrayAgentInsideAProcessOfSeveralIsNamedAsAClaimOnItsName) {
  const PeerIdentity self = peer(kOurs, "orchestrator", 50, 1);
  const auto r = orchestrator_refusal(
      self, {host_of({0, 1, 2}, 100, 11), peer(kOurs, "agent-1", 200, 22)}, 7, false);
  ASSERT_TRUE(r.has_value());
  EXPECT_NE(r->reason.find("2 processes claim agent-1: pid 11 on host lab (joined first) and pid "
                           "22 on host lab"),
            std::string::npos)
      << r->reason;
  EXPECT_EQ(r->reason.find("agent-0"), std::string::npos) << r->reason;
  EXPECT_FALSE(
      orchestrator_refusal(self, {host_of({0, 1}, 100, 11), host_of({2, 3}, 110, 12)}, 7, false)
          .has_value());
}

TEST(OlderNamesake, AProcessOfSeveralAgentsStepsBackForAnyOfItsNames) {
  const PeerIdentity first = peer(kOurs, "agent-2", 100, 11);
  const PeerIdentity later = host_of({0, 1, 2, 3}, 200, 22);
  ASSERT_TRUE(older_namesake(later, {first}).has_value());
  const auto why = step_back_reason(later, {first}, 7);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("as agents-0-3: agent-2 (pid 11"), std::string::npos) << *why;
  EXPECT_FALSE(older_namesake(first, {later}).has_value());
}

TEST(ProcessesHolding, EachProcessOnceHoweverManyNamesItHolds) {
  const PeerIdentity self = peer(kOurs, "orchestrator", 50, 1);
  const std::vector<std::string> names = {"agent-0", "agent-1", "agent-2", "agent-3", "channel"};
  PeerIdentity again = host_of({2, 3}, 120, 12);  // a participant its process left behind
  again.guid = "12-again";
  EXPECT_EQ(processes_holding(self,
                              {host_of({0, 1}, 100, 11), host_of({2, 3}, 110, 12), again,
                               peer(kOurs, "channel", 90, 13), peer(kTheirs, "agent-0", 80, 14)},
                              names),
            3u);
  EXPECT_EQ(processes_holding(self,
                              {peer(kOurs, "agent-0", 100, 11), peer(kOurs, "agent-1", 100, 12),
                               peer(kOurs, "channel", 100, 13)},
                              names),
            3u);
}

TEST(AgentProcesses, EachAgentProcessOfThisDeploymentOnce) {
  const PeerIdentity self = peer(kOurs, "orchestrator", 50, 1);
  PeerIdentity again = host_of({2, 3}, 120, 12);  // a participant its process left behind
  again.guid = "12-again";
  EXPECT_EQ(agent_processes(self, {host_of({0, 1}, 100, 11), host_of({2, 3}, 110, 12), again,
                                   peer(kOurs, "channel", 90, 13), peer(kTheirs, "agent-0", 80, 14),
                                   peer(kOurs, "agent-4", 95, 15)}),
            3u);
  EXPECT_EQ(agent_processes(self, {peer(kOurs, "channel", 90, 13)}), 0u);
}

TEST(ReceiverReaders, OnePerRangeOfEachProcessOnceEveryAgentHasOne) {
  using otaform::runtime::receiver_readers;
  const PeerIdentity self = peer(kOurs, "channel", 50, 1);
  // One-agent processes: n readers, as soon as every agent's process is there.
  EXPECT_EQ(receiver_readers(self,
                             {peer(kOurs, "agent-0", 100, 11), peer(kOurs, "agent-1", 100, 12),
                              peer(kOurs, "orchestrator", 100, 13)},
                             2),
            2);
  EXPECT_FALSE(receiver_readers(self, {peer(kOurs, "agent-0", 100, 11)}, 2).has_value());
  // Processes of several agents: one reader per contiguous range; another deployment's agents
  // and a participant its process left behind are not counted.
  PeerIdentity split = host_of({2, 3, 5}, 110, 12);
  PeerIdentity earlier = host_of({0, 1}, 90, 11);
  earlier.guid = "11-before";
  const auto readers =
      receiver_readers(self,
                       {host_of({0, 1}, 100, 11), earlier, split, peer(kOurs, "agent-4", 100, 14),
                        peer(kTheirs, "agent-6", 100, 15)},
                       6);
  EXPECT_EQ(readers, 4);  // [0, 1]; [2, 3], [5, 5]; [4, 4]
  EXPECT_FALSE(receiver_readers(self, {host_of({0, 1}, 100, 11)}, 6).has_value());
}

TEST(ReceiverReaders, TheirRangesCutTheReceiversIntoTheChannelsAggregateGroups) {
  using otaform::runtime::aggregate_groups;
  using otaform::runtime::receiver_ranges;
  const PeerIdentity self = peer(kOurs, "channel", 50, 1);
  auto ranges = receiver_ranges(
      self,
      {host_of({0, 1}, 100, 11), host_of({2, 3, 5}, 110, 12), peer(kOurs, "agent-4", 100, 14)}, 6);
  ASSERT_TRUE(ranges.has_value());
  std::sort(ranges->begin(), ranges->end());
  using Groups = std::vector<std::pair<int, int>>;
  EXPECT_EQ(*ranges, (Groups{{0, 1}, {2, 3}, {4, 4}, {5, 5}}));
  EXPECT_EQ(aggregate_groups(*ranges, 6), (Groups{{0, 1}, {2, 3}, {4, 4}, {5, 5}}));
  EXPECT_FALSE(receiver_ranges(self, {host_of({0, 1}, 100, 11)}, 6).has_value());
  // Four processes of 25 at n = 100: four samples a round instead of 100.
  EXPECT_EQ(aggregate_groups({{0, 24}, {25, 49}, {50, 74}, {75, 99}}, 100),
            (Groups{{0, 24}, {25, 49}, {50, 74}, {75, 99}}));
  // One agent a process (or nothing known): one group per receiver.
  EXPECT_EQ(aggregate_groups({{0, 0}, {1, 1}, {2, 2}}, 3), (Groups{{0, 0}, {1, 1}, {2, 2}}));
  EXPECT_EQ(aggregate_groups({}, 3), (Groups{{0, 2}}));
  // Ranges that overlap (a process left a participant behind that hosted others) are cut at
  // every end, so that no group straddles the edge of a range; ends beyond n are ignored.
  EXPECT_EQ(aggregate_groups({{0, 5}, {3, 9}, {8, 40}}, 10),
            (Groups{{0, 2}, {3, 5}, {6, 7}, {8, 9}}));
  EXPECT_TRUE(aggregate_groups({{0, 0}}, 0).empty());
}

TEST(ReceiverReaders, WithoutEveryAgentTheRangesAreThoseOfTheProcessesThereAre) {
  // A rejoining channel service goes on without an agent killed while no channel ran.
  using otaform::runtime::receiver_ranges;
  const PeerIdentity self = peer(kOurs, "channel", 50, 1);
  const std::vector<PeerIdentity> peers = {host_of({0, 1}, 100, 11),
                                           peer(kOurs, "agent-3", 100, 14)};
  EXPECT_FALSE(receiver_ranges(self, peers, 4).has_value()) << "agent 2 has no process";
  const auto partial = receiver_ranges(self, peers, 4, /*every_agent=*/false);
  ASSERT_TRUE(partial.has_value());
  auto sorted = *partial;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (std::vector<std::pair<int, int>>{{0, 1}, {3, 3}}));
}

TEST(ReceiverReaders, FewEnoughReadersTakeOneSampleOfEveryReceiversAggregate) {
  using otaform::runtime::aggregate_samples;
  using otaform::runtime::kOneAggregateSampleEntries;
  using Groups = std::vector<std::pair<int, int>>;
  const auto one_each = [](int n) {
    Groups ranges;
    for (int i = 0; i < n; ++i) ranges.emplace_back(i, i);
    return ranges;
  };
  // 100 one-agent processes: 100 x 100 aggregates taken a round, one sample.
  EXPECT_EQ(aggregate_samples(one_each(100), 100), (Groups{{0, 99}}));
  EXPECT_EQ(aggregate_samples({{0, 24}, {25, 49}, {50, 74}, {75, 99}}, 100), (Groups{{0, 99}}));
  // At the bound, still one; beyond it, the groups the readers' ranges cut.
  EXPECT_EQ(aggregate_samples(one_each(128), 128), (Groups{{0, 127}}));
  ASSERT_EQ(128L * 128L, kOneAggregateSampleEntries);
  const Groups cut = aggregate_samples(one_each(129), 129);
  ASSERT_EQ(cut.size(), 129U);
  EXPECT_EQ(cut.front(), std::make_pair(0, 0));
  EXPECT_EQ(cut.back(), std::make_pair(128, 128));
  // 1000 agents in 40 processes of 25: 40 000 would be taken, so 40 samples of 25.
  Groups forty;
  for (int j = 0; j < 40; ++j) forty.emplace_back(25 * j, 25 * j + 24);
  EXPECT_EQ(aggregate_samples(forty, 1000), forty);
  EXPECT_TRUE(aggregate_samples({}, 0).empty());
}

TEST(NamesakesElsewhere, MissingProcessesOfOtherDeploymentsInJoinOrder) {
  const PeerIdentity self = peer(kOurs, "orchestrator", 100, 1);
  PeerIdentity inject = peer(kTheirs, "agent-1", 10, 9);
  inject.role = "inject";
  const auto found = namesakes_elsewhere(
      self,
      {peer(kTheirs, "agent-2", 300, 3), peer(kTheirs, "agent-1", 200, 2),
       peer(kOurs, "agent-1", 150, 4), peer(kTheirs, "agent-0", 100, 5), inject},
      {"agent-1", "agent-2"});
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].pid, 2u);
  EXPECT_EQ(found[1].pid, 3u);
}

TEST(OtherDeployments, AnInjectScoutIsNoDeployment) {
  // `otaform inject` without a deployment id looks around under an id of its own.
  const PeerIdentity self = peer(kOurs, "orchestrator", 100, 1);
  PeerIdentity scout = peer(0x5c07, "vm/inject-42", 120, 6);
  scout.role = otaform::idl::kRoleInject;
  EXPECT_TRUE(other_deployments(self, {scout, peer(kOurs, "agent-0", 70, 4)}).empty());
}

TEST(OtherDeployments, EachOnceByItsOrchestratorWhenItHasOne) {
  const PeerIdentity self = peer(kOurs, "orchestrator", 100, 1);
  const auto others = other_deployments(
      self, {peer(kTheirs, "agent-0", 50, 2), peer(kTheirs, "orchestrator", 60, 3),
             peer(kOurs, "agent-0", 70, 4), peer(0xc, "agent-3", 80, 5)});
  ASSERT_EQ(others.size(), 2u);
  EXPECT_EQ(others[0].deployment, kTheirs);
  EXPECT_EQ(others[0].name, "orchestrator");
  EXPECT_EQ(others[1].deployment, 0xcu);
  EXPECT_EQ(others[1].name, "agent-3");
}

}  // namespace
