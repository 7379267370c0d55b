// A user's Fast DDS XML profile ($FASTRTPS_DEFAULT_PROFILES_FILE) is the base of otaform's QoS:
// what otaform does not set comes from it, what otaform requires (docs/runtime.md, "Fast DDS
// profiles") it cannot change. One real participant on domain 177, in this process.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "idl/participant.h"

namespace otaform::idl {
namespace {

namespace dds = eprosima::fastdds::dds;

constexpr const char* kProfile = R"(<?xml version="1.0" encoding="UTF-8" ?>
<profiles xmlns="http://www.eprosima.com/ns/fastdds/profiles">
  <participant profile_name="user_participant" is_default_profile="true">
    <rtps>
      <name>user-name</name>
      <participantID>5</participantID>
      <builtin>
        <discovery_config>
          <leaseDuration><sec>7</sec></leaseDuration>
          <leaseAnnouncement><sec>2</sec></leaseAnnouncement>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>
  <publisher profile_name="user_publisher" is_default_profile="true">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
    </topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
      <partition><names><name>intruder</name></names></partition>
    </qos>
  </publisher>
</profiles>
)";

TEST(ParticipantProfile, SettingsOtaformLeavesAloneComeFromTheProfileTheRequiredOnesDoNot) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("otaform_profile_" + std::to_string(::getpid()) + ".xml");
  std::ofstream(file) << kProfile;
  // Before the first participant of this process: Fast DDS reads the profiles once.
  ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", file.c_str(), 1);
  ParticipantOptions options;
  options.name = "agent-0";
  options.role = kRoleAgent;
  options.id = 0;
  options.swarm_size = 4;
  options.domain = 177;
  options.transport = Transport::kUdpLoopback;
  {
    Participant node(options);
    auto& writer = node.create_writer<StatusMsg>();
    dds::DomainParticipant* participant =
        dds::DomainParticipantFactory::get_instance()->lookup_participant(177);
    ASSERT_NE(participant, nullptr);
    const dds::DomainParticipantQos qos = participant->get_qos();
    // The profile's: lease and announcement period.
    EXPECT_EQ(qos.wire_protocol().builtin.discovery_config.leaseDuration.seconds, 7);
    EXPECT_EQ(qos.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod.seconds,
              2);
    // otaform's: the name, Fast DDS's choice of participant id (one profile serves every
    // process), the transports of udp_loopback.
    EXPECT_EQ(qos.wire_protocol().participant_id, -1);
    EXPECT_EQ(std::string(qos.name().c_str()), "agent-0");
    EXPECT_FALSE(qos.transport().use_builtin_transports);
    ASSERT_EQ(qos.transport().user_transports.size(), 1u);

    const dds::DataWriter* dw = writer.dds_writer();
    const dds::DataWriterQos wq = dw->get_qos();
    EXPECT_EQ(wq.publish_mode().kind, dds::ASYNCHRONOUS_PUBLISH_MODE);  // the profile's
    EXPECT_EQ(wq.reliability().kind, dds::RELIABLE_RELIABILITY_QOS);    // otaform's
    EXPECT_EQ(wq.durability().kind, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
    EXPECT_GT(wq.history().depth, 1);
    // The deployment's partition only: the profile's would match other deployments.
    const auto& partitions = dw->get_publisher()->get_qos().partition();
    ASSERT_EQ(partitions.size(), 1u);
    EXPECT_NE(std::string(partitions.names().front()), "intruder");
  }
  ::unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace otaform::idl
