#include "deploy/compose_file.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace otaform::deploy {
namespace {

/// The message parse_compose_hosts() throws for `spec` and n agents, or "" when it does not.
std::string hosts_error(const std::string& spec, std::size_t n) {
  try {
    parse_compose_hosts(spec, n);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ComposeHosts, OneServicePerRoleSetNamedAfterItsRoles) {
  const auto hosts = parse_compose_hosts("orchestrator,channel;agents=0-1;agents=2,3", 4);
  ASSERT_EQ(hosts.size(), 3u);
  EXPECT_EQ(hosts[0].service, "orchestrator-channel");
  EXPECT_TRUE(hosts[0].roles.orchestrator());
  EXPECT_EQ(hosts[1].service, "agents-0-1");
  EXPECT_EQ(hosts[2].service, "agents-2-3");
  EXPECT_EQ(hosts[2].roles.agent_ids(4), (std::vector<int>{2, 3}));
}

TEST(ComposeHosts, EveryRoleOnExactlyOneHost) {
  EXPECT_EQ(hosts_error("orchestrator,channel;agents=0-1;agents=1-3", 4),
            "--hosts = 'orchestrator,channel;agents=0-1;agents=1-3': hosts[2] = 'agents=1-3': "
            "agent 1 is also on hosts[1], expected it on one host");
  EXPECT_EQ(
      hosts_error("orchestrator;channel,orchestrator;agents", 2),
      "--hosts = 'orchestrator;channel,orchestrator;agents': hosts[1] = "
      "'channel,orchestrator': the orchestrator is also on hosts[0], expected it on one host");
  EXPECT_EQ(hosts_error("orchestrator;agents", 2),
            "--hosts = 'orchestrator;agents': no host runs the channel service, expected one");
  EXPECT_EQ(hosts_error("orchestrator,channel;agents=0-1", 4),
            "--hosts = 'orchestrator,channel;agents=0-1': no host runs agent 2, expected every "
            "agent 0..3 of the scenario on one host");
}

TEST(ComposeHosts, BadRoleSetsNameTheHost) {
  EXPECT_EQ(hosts_error("orchestrater,channel;agents", 2),
            "--hosts = 'orchestrater,channel;agents': hosts[0] = 'orchestrater,channel': "
            "'orchestrater' is not a role, expected orchestrator, channel, agents or agents=IDS "
            "(ids and ranges, e.g. agents=0-2,5)");
  EXPECT_EQ(hosts_error("orchestrator,channel;agents=0-5", 4),
            "--hosts = 'orchestrator,channel;agents=0-5': hosts[1] = 'agents=0-5': agent 4 is out "
            "of range, expected 0 <= id < 4 (the scenario has 4 agents)");
  EXPECT_NE(hosts_error("orchestrator,channel;;agents", 2).find("hosts[1] = ''"),
            std::string::npos);
  EXPECT_NE(hosts_error("orchestrator,channel;agents;", 2).find("ends with ';'"),
            std::string::npos);
  EXPECT_NE(hosts_error("", 2).find("no host"), std::string::npos);
}

TEST(ComposeYaml, EachServiceRunsOtaformHostWithItsRolesAndMounts) {
  ComposeOptions options;
  options.image = "otaform:0.1.0-gabc";
  options.scenario = "/data/scenarios/paper.json";
  options.out = "/data/out";
  options.domain = 42;
  options.host_args = {"--clock", "deadline"};
  const std::string yaml =
      compose_yaml(parse_compose_hosts("orchestrator,channel;agents", 6), options);
  EXPECT_NE(yaml.find("  \"agents\":\n    image: \"otaform:0.1.0-gabc\"\n    command: [\"host\", "
                      "\"/scenario/paper.json\", \"--roles\", \"agents\", \"--domain\", \"42\", "
                      "\"--transport\", \"udp\", \"--out\", \"/out/agents\", \"--clock\", "
                      "\"deadline\"]\n"),
            std::string::npos)
      << yaml;
  EXPECT_NE(yaml.find("      - \"/data/scenarios:/scenario:ro\"\n      - \"/data/out:/out\"\n"),
            std::string::npos)
      << yaml;
  EXPECT_NE(yaml.find("  \"orchestrator-channel\":\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("networks:\n  otaform:\n    driver: bridge\n"), std::string::npos) << yaml;
}

TEST(ComposeYaml, WithADiscoveryServerTheOrchestratorsServiceServesAndTheOthersAreClients) {
  ComposeOptions options;
  options.scenario = "/data/scenarios/paper.json";
  options.out = "/data/out";
  options.discovery_server_port = 11811;
  const std::string yaml =
      compose_yaml(parse_compose_hosts("agents=0-2;orchestrator,channel;agents=3-5", 6), options);
  EXPECT_NE(
      yaml.find(R"("--out", "/out/orchestrator-channel", "--discovery-server", "0.0.0.0:11811"])"),
      std::string::npos)
      << yaml;
  for (const char* agents : {"agents-0-2", "agents-3-5"}) {
    EXPECT_NE(yaml.find(R"("--out", "/out/)" + std::string(agents) +
                        R"(", "--discovery-server", "orchestrator-channel:11811"])"),
              std::string::npos)
        << yaml;
  }
  // Without the port: multicast, no server anywhere.
  options.discovery_server_port = 0;
  EXPECT_EQ(compose_yaml(parse_compose_hosts("orchestrator,channel;agents", 6), options)
                .find("--discovery-server"),
            std::string::npos);
}

TEST(ComposeYaml, RefusesPathsThatCannotBeBindMounts) {
  ComposeOptions options;
  options.scenario = "/data/a:b/paper.json";
  options.out = "/data/out";
  const auto hosts = parse_compose_hosts("orchestrator,channel,agents", 1);
  EXPECT_THROW(compose_yaml(hosts, options), std::invalid_argument);
  options.scenario = "/data/paper.json";
  options.out = "out";
  try {
    compose_yaml(hosts, options);
    FAIL() << "a relative --out was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "--out = 'out': expected an absolute path without ':' (a bind mount source)");
  }
}

}  // namespace
}  // namespace otaform::deploy
