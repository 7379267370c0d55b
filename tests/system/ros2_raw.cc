// ros2_raw: a ROS 2 peer that knows no layout. It takes the samples of a --ros2 run's topics as
// the bytes that came over the wire (a Fast DDS type that copies the serialized payload, under
// the DDS type names ROS 2 uses), and plays a robot by publishing bytes it was given: what
// tests/ros2wire/ros2_wire.cjs decodes and encodes with Foxglove's rosmsg2-serialization and the
// official ROS 2 definitions, so that otaform's ROS 2 IDL is checked against ROS 2's own, not
// against itself (runtime_ros2_test.cc).
//
//   ros2_raw --domain D --ns NS --agents N --capture FILE [--robot I --odometry HEXFILE]
//            [--seconds S]
//
// FILE gets a line "KIND AGENT HEX" per sample taken (HEX: the serialized payload, its 4-byte
// encapsulation header included): pose and reference of agent i < N (rt/NS/agent_<i>/...),
// formation (agent -1), and with --robot I the commands on rt/NS/agent_I/cmd_vel (cmd). As the
// robot it publishes HEXFILE's line 0 on rt/NS/agent_I/odom every 50 ms until the first command,
// then after its j-th command (from 1) line j (the last line once they run out). UDP on
// 127.0.0.1 only; runs until SIGTERM or SIGINT, or S seconds (default 120).
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace ros2_raw {

// Fast DDS declares a `dds` of its own at the top level: the alias lives here.
namespace dds = eprosima::fastdds::dds;
using Bytes = std::vector<unsigned char>;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop(int) { g_stop = 1; }

/// A sample is its serialized payload, byte for byte, under `name`.
class RawType : public dds::TopicDataType {
 public:
  explicit RawType(const std::string& name) {
    setName(name.c_str());
    m_typeSize = 1 << 16;
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto* bytes = static_cast<const Bytes*>(data);
    if (bytes->size() < 4 || bytes->size() > payload->max_size) return false;
    std::copy(bytes->begin(), bytes->end(), payload->data);
    payload->length = static_cast<std::uint32_t>(bytes->size());
    payload->encapsulation = (*bytes)[1] == 1 ? CDR_LE : CDR_BE;  // the header's second byte
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    static_cast<Bytes*>(data)->assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<Bytes*>(data)->size()); };
  }
  void* createData() override { return new Bytes(); }
  void deleteData(void* data) override { delete static_cast<Bytes*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

std::string hex(const Bytes& bytes) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (unsigned char b : bytes) {
    out += digits[b >> 4];
    out += digits[b & 15];
  }
  return out;
}

Bytes unhex(const std::string& text) {
  Bytes out;
  for (std::size_t i = 0; i + 1 < text.size(); i += 2) {
    out.push_back(static_cast<unsigned char>(std::stoi(text.substr(i, 2), nullptr, 16)));
  }
  return out;
}

/// Appends every sample it takes to the capture as "KIND AGENT HEX".
class Capture : public dds::DataReaderListener {
 public:
  Capture(std::string kind, int agent, std::ofstream& out, std::mutex& lock,
          std::atomic<int>* count = nullptr)
      : kind_(std::move(kind)), agent_(agent), out_(out), lock_(lock), count_(count) {}
  void on_data_available(dds::DataReader* reader) override {
    Bytes bytes;
    dds::SampleInfo info;
    while (reader->take_next_sample(&bytes, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      {
        const std::lock_guard<std::mutex> guard(lock_);
        out_ << kind_ << ' ' << agent_ << ' ' << hex(bytes) << '\n';
        out_.flush();
      }
      if (count_ != nullptr) ++*count_;
    }
  }

 private:
  std::string kind_;
  int agent_;
  std::ofstream& out_;
  std::mutex& lock_;
  std::atomic<int>* count_;
};

}  // namespace

int run(int argc, char** argv) {
  CLI::App app{"ros2_raw: a ROS 2 peer of raw samples for runtime_ros2_test.cc"};
  int domain = 0, agents = 1, robot = -1;
  double seconds = 120;
  std::string ns, capture_file, odometry_file;
  app.add_option("--domain", domain)->required();
  app.add_option("--ns", ns)->required();
  app.add_option("--agents", agents)->required();
  app.add_option("--capture", capture_file)->required();
  app.add_option("--robot", robot);
  app.add_option("--odometry", odometry_file);
  app.add_option("--seconds", seconds);
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGTERM, on_stop);
  std::signal(SIGINT, on_stop);
  std::vector<Bytes> odometry;
  if (robot >= 0) {
    std::ifstream in(odometry_file);
    for (std::string line; std::getline(in, line);) {
      if (!line.empty()) odometry.push_back(unhex(line));
    }
    if (odometry.empty()) {
      std::fprintf(stderr, "ros2_raw: no odometry in '%s'\n", odometry_file.c_str());
      return 2;
    }
  }

  dds::DomainParticipantQos pqos;
  pqos.name("ros2_raw");
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  pqos.transport().use_builtin_transports = false;
  pqos.transport().user_transports.push_back(udp);
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipant* participant = factory->create_participant(domain, pqos);
  if (participant == nullptr) {
    std::fprintf(stderr, "ros2_raw: no participant on domain %d\n", domain);
    return 1;
  }
  std::map<std::string, dds::TypeSupport> types;
  for (const char* name :
       {"geometry_msgs::msg::dds_::PoseStamped_", "geometry_msgs::msg::dds_::PoseArray_",
        "geometry_msgs::msg::dds_::Twist_", "nav_msgs::msg::dds_::Odometry_"}) {
    types.emplace(name, dds::TypeSupport(new RawType(name)));
    types.at(name).register_type(participant);
  }
  const auto topic = [&](const std::string& name, const char* type) {
    return participant->create_topic("rt/" + ns + "/" + name, type, dds::TOPIC_QOS_DEFAULT);
  };
  std::ofstream out(capture_file);
  std::mutex lock;
  std::atomic<int> commands{0};
  std::vector<std::unique_ptr<Capture>> listeners;
  dds::Subscriber* subscriber = participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  dds::DataReaderQos rqos = dds::DATAREADER_QOS_DEFAULT;
  rqos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  rqos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  rqos.history().kind = dds::KEEP_ALL_HISTORY_QOS;
  const auto read = [&](const std::string& name, const char* type, const std::string& kind,
                        int agent, std::atomic<int>* count) {
    listeners.push_back(std::make_unique<Capture>(kind, agent, out, lock, count));
    subscriber->create_datareader(topic(name, type), rqos, listeners.back().get());
  };
  for (int i = 0; i < agents; ++i) {
    const std::string agent = "agent_" + std::to_string(i);
    read(agent + "/pose", "geometry_msgs::msg::dds_::PoseStamped_", "pose", i, nullptr);
    read(agent + "/reference", "geometry_msgs::msg::dds_::PoseStamped_", "reference", i, nullptr);
  }
  read("formation", "geometry_msgs::msg::dds_::PoseArray_", "formation", -1, nullptr);
  dds::DataWriter* odom = nullptr;
  if (robot >= 0) {
    const std::string agent = "agent_" + std::to_string(robot);
    read(agent + "/cmd_vel", "geometry_msgs::msg::dds_::Twist_", "cmd", robot, &commands);
    dds::DataWriterQos wqos = dds::DATAWRITER_QOS_DEFAULT;  // ROS 2's: reliable, keep-last 10
    wqos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
    wqos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
    wqos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    wqos.history().depth = 10;
    dds::Publisher* publisher = participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    odom = publisher->create_datawriter(topic(agent + "/odom", "nav_msgs::msg::dds_::Odometry_"),
                                        wqos);
  }

  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int sent = -1;
  auto next_repeat = std::chrono::steady_clock::now();
  while (g_stop == 0 && std::chrono::steady_clock::now() < end) {
    if (odom != nullptr) {
      const int due = std::min<int>(commands.load(), static_cast<int>(odometry.size()) - 1);
      const auto now = std::chrono::steady_clock::now();
      if (due != sent || now >= next_repeat) {
        odom->write(&odometry[static_cast<std::size_t>(due)]);
        sent = due;
        next_repeat = now + std::chrono::milliseconds(50);
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  std::printf("ros2_raw: %d commands taken, odometry line %d sent last\n", commands.load(), sent);
  return 0;
}

}  // namespace ros2_raw

int main(int argc, char** argv) { return ros2_raw::run(argc, argv); }
