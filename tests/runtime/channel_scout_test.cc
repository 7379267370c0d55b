#include "runtime/channel_scout.h"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

namespace otaform::runtime {
namespace {

using Clock = ChannelScout::Clock;
using std::chrono::milliseconds;

idl::PeerIdentity peer(idl::DeploymentId deployment, const std::string& name,
                       const std::string& role, const std::string& guid, std::int64_t joined) {
  idl::PeerIdentity p;
  p.deployment = deployment;
  p.name = name;
  p.role = role;
  p.guid = guid;
  p.joined_ns = joined;
  p.pid = 100;
  p.host = "h";
  return p;
}

TEST(ChannelScout, SettlesOnlyAfterDiscoveryHasBeenQuietWithAChannelSeen) {
  ChannelScout scout;
  const Clock::time_point t0{};
  std::vector<idl::PeerIdentity> peers = {peer(0xa, "orchestrator", "orchestrator", "g1", 1)};
  EXPECT_FALSE(scout.settled(peers, t0));
  EXPECT_FALSE(scout.settled(peers, t0 + milliseconds(5000))) << "no channel: never settled";
  peers.push_back(peer(0xa, "channel", "channel", "g2", 2));
  EXPECT_FALSE(scout.settled(peers, t0 + milliseconds(5000))) << "the channel just arrived";
  EXPECT_FALSE(scout.settled(peers, t0 + milliseconds(5200)));
  EXPECT_TRUE(scout.settled(peers, t0 + milliseconds(5250)));
  ASSERT_EQ(scout.channels().size(), 1u);
  EXPECT_EQ(scout.channels()[0].deployment, 0xau);
}

TEST(ChannelScout, AParticipantOfASecondDeploymentHoldsItUntilThatDeploymentsChannelArrives) {
  // What failed in CI: deployment b's agent was seen, its channel 300 ms after a's.
  ChannelScout scout;
  const Clock::time_point t0{};
  std::vector<idl::PeerIdentity> peers = {peer(0xa, "channel", "channel", "ga", 1),
                                          peer(0xb, "agent-1", "agent", "gb1", 2)};
  EXPECT_FALSE(scout.settled(peers, t0));
  EXPECT_FALSE(scout.settled(peers, t0 + milliseconds(300))) << "b has no channel yet";
  EXPECT_EQ(scout.without_channel(), std::vector<idl::DeploymentId>{0xb});
  peers.push_back(peer(0xb, "channel", "channel", "gb", 3));
  EXPECT_FALSE(scout.settled(peers, t0 + milliseconds(400)));
  EXPECT_FALSE(scout.settled(peers, t0 + milliseconds(650))) << "watched for less than kWatch";
  EXPECT_TRUE(scout.settled(peers, t0 + ChannelScout::kWatch));
  ASSERT_EQ(scout.channels().size(), 2u) << "ambiguous, as it should be";
  EXPECT_TRUE(scout.without_channel().empty());
}

TEST(ChannelScout, TwoChannelsSeenApartWithNothingElseAreBothWaitedForUntilTheWatchIsOver) {
  // Over shm an inject sees the channel services' doors only, each answering by itself: the
  // second one came 271 ms after the first under ctest -j2.
  ChannelScout scout;
  const Clock::time_point t0{};
  std::vector<idl::PeerIdentity> peers = {peer(0xa, "channel", "channel", "ga", 1)};
  EXPECT_FALSE(scout.settled(peers, t0 + milliseconds(20)));
  EXPECT_FALSE(scout.settled(peers, t0 + milliseconds(270))) << "quiet, but watched 250 ms";
  peers.push_back(peer(0xb, "channel", "channel", "gb", 2));
  EXPECT_FALSE(scout.settled(peers, t0 + milliseconds(291)));
  EXPECT_FALSE(scout.settled(peers, t0 + milliseconds(541))) << "quiet, but watched 521 ms";
  EXPECT_TRUE(scout.settled(peers, t0 + milliseconds(20) + ChannelScout::kWatch));
  EXPECT_EQ(scout.channels().size(), 2u);
}

TEST(ChannelScout, ADeploymentWhoseChannelIsDownHoldsItOnlyForTheOrphanWait) {
  ChannelScout scout;
  const Clock::time_point t0{};
  const std::vector<idl::PeerIdentity> peers = {peer(0xa, "channel", "channel", "ga", 1),
                                                peer(0xb, "agent-1", "agent", "gb1", 2)};
  EXPECT_FALSE(scout.settled(peers, t0));
  EXPECT_FALSE(scout.settled(peers, t0 + ChannelScout::kOrphanQuiet - milliseconds(1)));
  EXPECT_TRUE(scout.settled(peers, t0 + ChannelScout::kOrphanQuiet));
  ASSERT_EQ(scout.channels().size(), 1u);
}

TEST(ChannelScout, EveryNewParticipantRestartsTheQuietWaitAndGoneChannelsAreNotCandidates) {
  ChannelScout scout;
  const Clock::time_point t0{};
  std::vector<idl::PeerIdentity> peers = {peer(0xa, "channel", "channel", "ga", 1)};
  EXPECT_FALSE(scout.settled(peers, t0));
  peers.push_back(peer(0xa, "agent-0", "agent", "ga0", 2));
  EXPECT_FALSE(scout.settled(peers, t0 + milliseconds(200)));
  EXPECT_FALSE(scout.settled(peers, t0 + milliseconds(300))) << "quiet for 100 ms only";
  // The same participants listed again are no news; one that left is no candidate.
  peers.erase(peers.begin());
  peers.push_back(peer(0xc, "channel", "channel", "gc", 3));
  EXPECT_FALSE(scout.settled(peers, t0 + milliseconds(300)));
  EXPECT_FALSE(scout.settled(peers, t0 + milliseconds(550)))
      << "a has a participant and no channel now: the orphan wait";
  EXPECT_TRUE(scout.settled(peers, t0 + milliseconds(300) + ChannelScout::kOrphanQuiet));
  ASSERT_EQ(scout.channels().size(), 1u);
  EXPECT_EQ(scout.channels()[0].deployment, 0xcu);
}

}  // namespace
}  // namespace otaform::runtime
