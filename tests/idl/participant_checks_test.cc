/// The start-up checks of ParticipantOptions: Participant throws naming the offending option
/// before it joins a domain, and the transport and peer lists parse with their reasons.

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "idl/participant.h"

namespace idl = otaform::idl;

namespace {

/// Valid options but for what a test changes; shared memory only, so nothing leaves this host.
idl::ParticipantOptions test_options(const std::string& name) {
  idl::ParticipantOptions opt;
  opt.name = name;
  opt.role = idl::kRoleOrchestrator;
  opt.scenario_hash = "abc123";
  opt.swarm_size = 4;
  opt.domain = 176;
  opt.transport = idl::Transport::kSharedMemory;
  return opt;
}

TEST(DdsParticipantOptions, SwarmSizeOutOfRangeNamesTheOption) {
  idl::ParticipantOptions opt = test_options("bad");
  opt.swarm_size = 0;
  try {
    idl::Participant node(opt);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "ParticipantOptions.swarm_size = 0, expected 1 <= n <= 65535");
  }
}

TEST(DdsParticipantOptions, DomainOutOfRangeIsRefused) {
  idl::ParticipantOptions opt = test_options("bad");
  opt.domain = 233;
  EXPECT_THROW(idl::Participant node(opt), std::invalid_argument);
}

TEST(DdsParticipantOptions, UnknownTransportNameIsRefused) {
  EXPECT_EQ(idl::parse_transport("shm"), idl::Transport::kSharedMemory);
  EXPECT_EQ(idl::parse_transport("udp"), idl::Transport::kUdp);
  EXPECT_STREQ(idl::transport_name(idl::Transport::kUdp), "udp");
  EXPECT_THROW(idl::parse_transport("carrier-pigeon"), std::invalid_argument);
}

TEST(DdsParticipantOptions, PeersAreCommaSeparatedAndTrimmed) {
  EXPECT_EQ(idl::parse_peers(" 10.0.0.1, host-b "),
            (std::vector<std::string>{"10.0.0.1", "host-b"}));
  EXPECT_TRUE(idl::parse_peers("").empty());
  for (const std::string list : {"a,,b", "a, ,b", "a,"}) {
    SCOPED_TRACE(list);
    try {
      idl::parse_peers(list);
      FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("peers = '" + list + "'"), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("expected IPv4 addresses or host names"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(DdsParticipantOptions, PeersResolveToIPv4Addresses) {
  // localhost comes from /etc/hosts: no name server is asked.
  EXPECT_EQ(idl::resolve_peers({"10.1.2.3", "localhost"}),
            (std::vector<std::string>{"10.1.2.3", "127.0.0.1"}));
}

TEST(DdsParticipantOptions, PeersNeedTransportUdp) {
  idl::ParticipantOptions opt = test_options("peers");
  opt.transport = idl::Transport::kSharedMemory;
  opt.peers = std::vector<std::string>{"10.1.2.3"};
  try {
    idl::Participant node(opt);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "peers given with transport = 'shm', expected transport udp (the only one that "
                 "discovers unicast peers)");
  }
}

}  // namespace
