// Discovery options: discovery-server addresses, $ROS_DISCOVERY_SERVER, the participant QoS of
// clients and servers and the lease agents announce (built, no participant created), and host
// names that resolve late.
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "idl/messages.h"
#include "idl/participant_options.h"
#include "idl/qos.h"

namespace otaform::idl {
namespace {

namespace rtps = eprosima::fastrtps::rtps;

std::string error_of(const std::function<void()>& body) {
  try {
    body();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ParseDiscoveryServer, TakesAddressOrHostNameAndPort) {
  const auto a = parse_discovery_server("10.0.0.1:11811", "x");
  EXPECT_EQ(a.host, "10.0.0.1");
  EXPECT_EQ(a.port, 11811);
  EXPECT_EQ(parse_discovery_server("host-a:1", "x").text(), "host-a:1");
  const auto list = parse_discovery_servers("10.0.0.1:11811, host-b:11812", "--discovery-server");
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[1].text(), "host-b:11812");
}

TEST(ParseDiscoveryServer, RefusalNamesTheOptionTheValueAndTheForm) {
  EXPECT_EQ(error_of([] { parse_discovery_server("10.0.0.1", "--discovery-server"); }),
            "--discovery-server = '10.0.0.1', expected ADDR:PORT (an IPv4 address or host name, "
            "a port 1..65535), e.g. 10.0.0.1:11811");
  for (const std::string bad : {":11811", "a:", "a:0", "a:65536", "a:-1", "a:12x", "a b:1"}) {
    EXPECT_NE(error_of([&] { parse_discovery_server(bad, "x"); }), "") << bad;
  }
  EXPECT_NE(error_of([] {
              parse_discovery_servers("a:1,,b:2", "--discovery-server");
            }).find("an entry is empty"),
            std::string::npos);
}

class RosDiscoveryServerEnv : public ::testing::Test {
 protected:
  void TearDown() override { ::unsetenv("ROS_DISCOVERY_SERVER"); }
};

TEST_F(RosDiscoveryServerEnv, UnsetIsNone) {
  ::unsetenv("ROS_DISCOVERY_SERVER");
  EXPECT_FALSE(ros_discovery_server_from_env());
  ::setenv("ROS_DISCOVERY_SERVER", "", 1);
  EXPECT_FALSE(ros_discovery_server_from_env());
}

TEST_F(RosDiscoveryServerEnv, SemicolonsSeparateServersAndThePortDefaultsTo11811) {
  ::setenv("ROS_DISCOVERY_SERVER", "127.0.0.1:11900;10.0.0.2", 1);
  const auto servers = ros_discovery_server_from_env();
  ASSERT_TRUE(servers);
  EXPECT_EQ(*servers, (std::vector<std::string>{"127.0.0.1:11900", "10.0.0.2:11811"}));
}

TEST_F(RosDiscoveryServerEnv, PlaceholdersAndBadEntriesAreRefused) {
  ::setenv("ROS_DISCOVERY_SERVER", ";127.0.0.1:11811", 1);
  EXPECT_NE(error_of([] { ros_discovery_server_from_env(); }).find("ROS_DISCOVERY_SERVER[0]"),
            std::string::npos);
  ::setenv("ROS_DISCOVERY_SERVER", "127.0.0.1:port", 1);
  EXPECT_NE(error_of([] { ros_discovery_server_from_env(); }).find("expected ADDR:PORT"),
            std::string::npos);
}

ParticipantOptions options_for(Transport transport) {
  ParticipantOptions o;
  o.name = "agent-0";
  o.transport = transport;
  o.resolve_timeout = std::chrono::milliseconds(0);
  return o;
}

std::string text_of(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
  std::ostringstream text;
  text << prefix;
  return text.str();
}

TEST(DiscoveryQos, AClientKnowsEachServerByItsIdAndAddress) {
  ParticipantOptions o = options_for(Transport::kUdpLoopback);
  o.discovery_servers = {"127.0.0.1:11811", "127.0.0.2:11900"};
  const auto qos = participant_qos(o);
  const auto& config = qos.wire_protocol().builtin.discovery_config;
  EXPECT_EQ(config.discoveryProtocol, rtps::DiscoveryProtocol_t::CLIENT);
  ASSERT_EQ(config.m_DiscoveryServers.size(), 2u);
  const auto& second = config.m_DiscoveryServers.back();
  EXPECT_EQ(text_of(second.guidPrefix), "44.53.01.5f.45.50.52.4f.53.49.4d.41");
  ASSERT_EQ(second.metatrafficUnicastLocatorList.size(), 1u);
  const auto& locator = *second.metatrafficUnicastLocatorList.begin();
  EXPECT_EQ(locator.port, 11900u);
  EXPECT_EQ(locator.address[15], 2);
  EXPECT_EQ(discovery_server_prefix(0), "44.53.00.5f.45.50.52.4f.53.49.4d.41");
}

TEST(DiscoveryQos, TheServerListensOnEveryAddressOfItsTransport) {
  ParticipantOptions o = options_for(Transport::kUdpLoopback);
  o.serve_discovery = "0.0.0.0:11850";
  const auto qos = participant_qos(o);
  EXPECT_EQ(qos.wire_protocol().builtin.discovery_config.discoveryProtocol,
            rtps::DiscoveryProtocol_t::SERVER);
  EXPECT_EQ(text_of(qos.wire_protocol().prefix), discovery_server_prefix(0));
  const auto& listening = qos.wire_protocol().builtin.metatrafficUnicastLocatorList;
  ASSERT_EQ(listening.size(), 1u);
  EXPECT_EQ(listening.begin()->port, 11850u);
  EXPECT_EQ(listening.begin()->address[12], 127);
}

TEST(DiscoveryQos, WithoutServersDiscoveryStaysSimple) {
  const auto qos = participant_qos(options_for(Transport::kUdpLoopback));
  EXPECT_EQ(qos.wire_protocol().builtin.discovery_config.discoveryProtocol,
            rtps::DiscoveryProtocol_t::SIMPLE);
}

TEST(LateJoinerTransport, ShmDeploymentsAreJoinedLateOverUdpLoopbackTheOthersAsTheyAre) {
  EXPECT_EQ(late_joiner_transport(Transport::kSharedMemory), Transport::kUdpLoopback);
  for (Transport t : {Transport::kDefault, Transport::kUdpLoopback, Transport::kUdp}) {
    EXPECT_EQ(late_joiner_transport(t), t) << transport_name(t);
  }
}

TEST(AnnouncementQos, AParticipantAnnouncesItselfAtItsPeriodOrFastDdssDefault) {
  const auto period = [](const eprosima::fastdds::dds::DomainParticipantQos& qos) {
    return qos.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod;
  };
  ParticipantOptions door = options_for(Transport::kUdpLoopback);
  EXPECT_EQ(period(participant_qos(door)), period(eprosima::fastdds::dds::DomainParticipantQos()));
  door.announcement_period = kDoorAnnouncement;
  const auto set = period(participant_qos(door));
  EXPECT_EQ(set.seconds, 0);
  EXPECT_EQ(set.nanosec, 250000000u);
}

std::int32_t lease_seconds(const eprosima::fastdds::dds::DomainParticipantQos& qos) {
  return qos.wire_protocol().builtin.discovery_config.leaseDuration.seconds;
}

TEST(LeaseQos, AgentsOfALargeDeploymentAnnounceAnHourTheRestFastDdssDefault) {
  const std::int32_t fast_dds_default =
      lease_seconds(eprosima::fastdds::dds::DomainParticipantQos());
  ASSERT_EQ(fast_dds_default, 20);
  ParticipantOptions agent = options_for(Transport::kUdpLoopback);
  agent.role = kRoleAgent;
  agent.swarm_size = kLongAgentLeaseProcesses;  // one process per agent: 32 processes
  EXPECT_EQ(agent_processes(agent), kLongAgentLeaseProcesses);
  EXPECT_EQ(lease_seconds(participant_qos(agent)), kAgentLeaseAtScale.count());
  agent.swarm_size = kLongAgentLeaseProcesses - 1;
  EXPECT_EQ(lease_seconds(participant_qos(agent)), fast_dds_default);
  // n = 100, 25 agents to a process: 4 agent processes.
  agent.swarm_size = 100;
  agent.agents = {0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 11, 12,
                  13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24};
  EXPECT_EQ(agent_processes(agent), 4);
  EXPECT_EQ(lease_seconds(participant_qos(agent)), fast_dds_default);
  // n = 1000 in 40 such processes.
  agent.swarm_size = 1000;
  EXPECT_EQ(agent_processes(agent), 40);
  EXPECT_EQ(lease_seconds(participant_qos(agent)), kAgentLeaseAtScale.count());
  // The hubs keep 20 s whatever n is: agents notice within it that one vanished.
  for (const char* role : {kRoleOrchestrator, kRoleChannel}) {
    ParticipantOptions hub = options_for(Transport::kUdpLoopback);
    hub.role = role;
    hub.swarm_size = 1000;
    EXPECT_EQ(lease_seconds(participant_qos(hub)), fast_dds_default) << role;
  }
}

TEST(LeaseQos, ALeaseTheUsersProfileChoseStays) {
  ParticipantOptions agent = options_for(Transport::kUdpLoopback);
  agent.role = kRoleAgent;
  agent.swarm_size = 100;
  eprosima::fastdds::dds::DomainParticipantQos profile;
  profile.wire_protocol().builtin.discovery_config.leaseDuration =
      eprosima::fastrtps::Duration_t(7, 0);
  EXPECT_EQ(lease_seconds(participant_qos(agent, profile)), 7);
}

TEST(DiscoveryQos, ContradictoryOptionsAreRefused) {
  ParticipantOptions shm = options_for(Transport::kSharedMemory);
  shm.discovery_servers = {"127.0.0.1:11811"};
  EXPECT_EQ(error_of([&] { participant_qos(shm); }),
            "discovery server given with transport = 'shm', expected transport udp_loopback, udp "
            "or default (a discovery server is reached over UDP)");
  ParticipantOptions any = options_for(Transport::kUdpLoopback);
  any.discovery_servers = {"0.0.0.0:11811"};
  EXPECT_NE(error_of([&] { participant_qos(any); }).find("0.0.0.0 is no address"),
            std::string::npos);
  ParticipantOptions unknown = options_for(Transport::kUdpLoopback);
  unknown.discovery_servers = {"no-such-host.invalid:11811"};
  EXPECT_NE(error_of([&] {
              participant_qos(unknown);
            }).find("discovery servers[0] = 'no-such-host.invalid'"),
            std::string::npos);
}

TEST(ResolveHostsWaiting, WaitsForANameThatResolvesLate) {
  int calls = 0;
  std::string told;
  const HostResolver late = [&](const std::string& host,
                                std::string& why) -> std::optional<std::string> {
    if (host == "host-b" && ++calls < 3) {
      why = "not yet";
      return std::nullopt;
    }
    return host == "host-b" ? "10.0.0.2" : host;
  };
  const auto addresses = resolve_hosts_waiting(
      {"10.0.0.1", "host-b"}, std::chrono::seconds(5), "--peers",
      [&](const std::string& what) { told = what; }, late);
  EXPECT_EQ(addresses, (std::vector<std::string>{"10.0.0.1", "10.0.0.2"}));
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(told, "waiting for the host name(s) host-b (--peers) to resolve, up to 5 s");
}

TEST(ResolveHostsWaiting, GivesUpAtTheTimeoutNamingTheHost) {
  const HostResolver never = [](const std::string&,
                                std::string& why) -> std::optional<std::string> {
    why = "Name or service not known";
    return std::nullopt;
  };
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(error_of([&] {
              resolve_hosts_waiting({"host-c"}, std::chrono::milliseconds(500), "--peers", {},
                                    never);
            }),
            "--peers[0] = 'host-c': not an IPv4 address, and no IPv4 address for that host name "
            "(Name or service not known) within 0.5 s, expected an IPv4 address or host name");
  EXPECT_GE(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(500));
}

}  // namespace
}  // namespace otaform::idl
