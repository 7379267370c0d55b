/// runtime/deployment_check.h: who steps back and who refuses when deployments or names collide
/// on a DDS domain (pure: identities in, verdicts out).
#include "runtime/deployment_check.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "idl/messages.h"

namespace {

using otaform::idl::PeerIdentity;
using otaform::runtime::namesakes_elsewhere;
using otaform::runtime::older_namesake;
using otaform::runtime::orchestrator_refusal;
using otaform::runtime::other_deployments;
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
