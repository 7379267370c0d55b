/// idl/deployment.h: deployment ids (text, random, derived) and the identity a participant
/// carries in its user_data. No DDS domain needed.
#include "idl/deployment.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace otaform::idl {
namespace {

std::string id_error(const std::string& text) {
  try {
    parse_deployment_id(text, "--deployment-id");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(DeploymentId, HexRoundTripsWithSixteenDigits) {
  for (const DeploymentId id :
       {DeploymentId{0}, DeploymentId{1}, DeploymentId{0x00c0ffee00c0ffee}, ~DeploymentId{0}}) {
    const std::string text = deployment_id_hex(id);
    EXPECT_EQ(text.size(), 16u) << text;
    EXPECT_EQ(parse_deployment_id(text, "x"), id) << text;
  }
  EXPECT_EQ(deployment_id_hex(0xabc), "0000000000000abc");
  EXPECT_EQ(parse_deployment_id("ABC", "x"), 0xabcu);
  EXPECT_EQ(parse_deployment_id("7", "x"), 7u);
}

TEST(DeploymentId, RefusalNamesTheSourceTheTextAndTheExpectation) {
  EXPECT_EQ(id_error("xyz"), "--deployment-id = 'xyz', expected 1 to 16 hexadecimal digits");
  for (const std::string text : {"", "0x12", "12345678901234567", " 1", "1 ", "-1", "g"}) {
    EXPECT_NE(id_error(text), "") << "'" << text << "' accepted";
  }
}

TEST(DeploymentId, DerivedIdsAgreeForOneScenarioAndDomainOnly) {
  const DeploymentId a = derived_deployment_id("f8f2b439062452ef", 42);
  EXPECT_EQ(a, derived_deployment_id("f8f2b439062452ef", 42));  // every host computes the same
  EXPECT_NE(a, derived_deployment_id("f8f2b439062452ef", 43));
  EXPECT_NE(a, derived_deployment_id("ba7aaf703bca6745", 42));
  // The two parts cannot trade digits: "1"/23 and "12"/3 are different deployments.
  EXPECT_NE(derived_deployment_id("1", 23), derived_deployment_id("12", 3));
}

TEST(DeploymentId, RandomIdsDiffer) {
  std::set<DeploymentId> ids;
  for (int i = 0; i < 100; ++i) ids.insert(random_deployment_id());
  EXPECT_EQ(ids.size(), 100u);
}

TEST(DeploymentPartition, NamesTheDeploymentAndUnderSecurityTheIdentity) {
  EXPECT_EQ(deployment_partition(0xabc), "otaform/0000000000000abc");
  EXPECT_EQ(deployment_partition(0xabc, "agent-3"), "otaform/0000000000000abc/agent-3");
  // The grant `otaform security init` writes covers that partition of every deployment.
  EXPECT_EQ(std::string(kSecurePublishPartitionPrefix) + "agent-3", "otaform/*/agent-3");
}

PeerIdentity sample_identity() {
  PeerIdentity p;
  p.deployment = 0x00c0ffee00c0ffee;
  p.name = "agent-3";
  p.role = "agent";
  p.pid = 4242;
  p.host = "lab-\"3\"";  // quoted in the JSON
  p.scenario_hash = "f8f2b439062452ef";
  p.joined_ns = 1765000000123456789;
  return p;
}

TEST(PeerIdentityUserData, RoundTripsEveryField) {
  const PeerIdentity p = sample_identity();
  const auto decoded = decode_identity(encode_identity(p));
  ASSERT_TRUE(decoded.has_value());
  EXPECT_EQ(decoded->deployment, p.deployment);
  EXPECT_EQ(decoded->name, p.name);
  EXPECT_EQ(decoded->role, p.role);
  EXPECT_EQ(decoded->pid, p.pid);
  EXPECT_EQ(decoded->host, p.host);
  EXPECT_EQ(decoded->scenario_hash, p.scenario_hash);
  EXPECT_EQ(decoded->joined_ns, p.joined_ns);
  EXPECT_EQ(decoded->guid, "");  // discovery's to fill in
}

TEST(PeerIdentityUserData, WhatIsNotOtaformsIsNoIdentity) {
  const auto bytes = [](const std::string& text) {
    return std::vector<std::uint8_t>(text.begin(), text.end());
  };
  EXPECT_FALSE(decode_identity({}).has_value());  // another DDS application, no user_data
  EXPECT_FALSE(decode_identity(bytes("hello")).has_value());
  EXPECT_FALSE(decode_identity(bytes(R"({"otaform": 2, "deployment": "1"})")).has_value());
  const auto encoded = encode_identity(sample_identity());
  const std::string text(encoded.begin(), encoded.end());
  EXPECT_TRUE(decode_identity(bytes(text)).has_value());
  // A field of another type, or missing.
  std::string bad = text;
  const auto pid = bad.find("\"pid\":4242");
  ASSERT_NE(pid, std::string::npos) << text;
  bad.replace(pid, 10, "\"pid\":\"x\"");
  EXPECT_FALSE(decode_identity(bytes(bad)).has_value()) << bad;
  std::string missing = text;
  missing.replace(missing.find("\"pid\":4242"), 11, "");
  EXPECT_FALSE(decode_identity(bytes(missing)).has_value()) << missing;
}

TEST(PeerIdentityUserData, AProcessOfSeveralAgentsCarriesTheirIdsOneAgentNone) {
  PeerIdentity p = sample_identity();
  const auto one = encode_identity(p);
  EXPECT_EQ(std::string(one.begin(), one.end()).find("agents"), std::string::npos);
  EXPECT_TRUE(decode_identity(one)->agents.empty());
  p.name = "agents-0-3,7";
  p.agents = {0, 1, 2, 3, 7};
  const auto several = encode_identity(p);
  EXPECT_NE(std::string(several.begin(), several.end()).find(R"("agents":"0-3,7")"),
            std::string::npos);
  EXPECT_EQ(decode_identity(several)->agents, p.agents);
  // Ids that do not parse: no identity (as for any other malformed field).
  std::string bad(several.begin(), several.end());
  bad.replace(bad.find("0-3,7"), 5, "3-0,x");
  EXPECT_FALSE(decode_identity(std::vector<std::uint8_t>(bad.begin(), bad.end())).has_value());
}

TEST(PeerIdentityNames, AProcessOfSeveralAgentsHoldsEachAgentsName) {
  PeerIdentity host = sample_identity();
  host.name = "agents-0-2";
  host.agents = {0, 1, 2};
  EXPECT_EQ(claimed_names(host),
            (std::vector<std::string>{"agents-0-2", "agent-0", "agent-1", "agent-2"}));
  EXPECT_TRUE(claims(host, "agent-1"));
  EXPECT_TRUE(claims(host, "agents-0-2"));
  EXPECT_FALSE(claims(host, "agent-3"));
  EXPECT_EQ(claimed_names(sample_identity()), std::vector<std::string>{"agent-3"});
  // A stray agent-1 (another process) claims one of its places; agent-3 none.
  PeerIdentity stray = sample_identity();
  stray.name = "agent-1";
  stray.pid = 777;
  EXPECT_TRUE(namesake_of(stray, host));
  EXPECT_TRUE(namesake_of(host, stray));
  stray.name = "agent-3";
  EXPECT_FALSE(namesake_of(stray, host));
  // Two hosts whose ranges overlap claim each other's places.
  PeerIdentity other = host;
  other.name = "agents-2-4";
  other.agents = {2, 3, 4};
  other.pid = 778;
  EXPECT_TRUE(namesake_of(other, host));
  other.agents = {3, 4};
  other.name = "agents-3-4";
  EXPECT_FALSE(namesake_of(other, host));
}

TEST(PeerIdentityNames, TheAgentsAParticipantHostsByItsNameOrItsIds) {
  PeerIdentity p = sample_identity();
  EXPECT_EQ(hosted_agents(p), std::vector<int>{3});
  p.name = "agents-0-1";
  p.agents = {0, 1};
  EXPECT_EQ(hosted_agents(p), (std::vector<int>{0, 1}));
  p.agents.clear();
  EXPECT_TRUE(hosted_agents(p).empty());  // not agent-<i>
  for (const std::string name : {"agent-", "agent-x", "agent-99999999", "agent-1-2"}) {
    p.name = name;
    EXPECT_TRUE(hosted_agents(p).empty()) << name;
  }
  p.name = "channel";
  p.role = "channel";
  EXPECT_TRUE(hosted_agents(p).empty());
}

TEST(PeerIdentityOrder, EarlierJoinFirstThenGuid) {
  PeerIdentity a = sample_identity(), b = sample_identity();
  b.joined_ns = a.joined_ns + 1;
  EXPECT_TRUE(joined_before(a, b));
  EXPECT_FALSE(joined_before(b, a));
  b.joined_ns = a.joined_ns;
  a.guid = "01";
  b.guid = "02";
  EXPECT_TRUE(joined_before(a, b));
  EXPECT_FALSE(joined_before(b, a));
  EXPECT_FALSE(joined_before(a, a));
}

TEST(PeerIdentityText, NamesPidHostAndDeployment) {
  EXPECT_EQ(describe(sample_identity()),
            "agent-3 (pid 4242 on host lab-\"3\", deployment 00c0ffee00c0ffee)");
}

}  // namespace
}  // namespace otaform::idl
