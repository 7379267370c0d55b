/// System tests of the wire layer (idl/): real processes (dds_echo) over real Fast DDS, each test
/// on its own domain (170..179 are reserved for dds_* tests) so that ctest -j can run them side
/// by side. Shows content filtering, more than 10 keyed instances, the transient-local start-up
/// and the Status handshake naming who is missing.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "process_harness.h"

namespace {

using std::chrono::milliseconds;

/// A dds_echo process on a domain and transport, with its output in a file.
class Child {
 public:
  Child(const std::vector<std::string>& args, int domain, const std::string& transport)
      : out_path_(::testing::TempDir() + "dds_echo_" + std::to_string(::getpid()) + "_" +
                  std::to_string(count_++) + ".out"),
        process_(with_echo(args), out_path_,
                 {"OTAFORM_DOMAIN=" + std::to_string(domain), "OTAFORM_TRANSPORT=" + transport}) {}
  ~Child() { std::remove(out_path_.c_str()); }

  /// The exit code, or -1 if it had to be killed at the deadline.
  int wait(milliseconds timeout) { return process_.wait(timeout); }
  std::string output() const { return process_.output(); }

  /// Every value of `key=value` lines in the output.
  std::vector<std::string> values(const std::string& key) const {
    std::vector<std::string> found;
    std::istringstream lines(output());
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind(key + "=", 0) == 0) found.push_back(line.substr(key.size() + 1));
    }
    return found;
  }

  int value(const std::string& key) const {
    const auto found = values(key);
    return found.empty() ? -1 : std::stoi(found.front());
  }

 private:
  static std::vector<std::string> with_echo(const std::vector<std::string>& args) {
    std::vector<std::string> all = {DDS_ECHO_PATH};
    all.insert(all.end(), args.begin(), args.end());
    return all;
  }
  static inline int count_ = 0;
  std::string out_path_;
  otaform::system_test::Child process_;
};

struct Transport {
  const char* name;
  int domain;
};

void PrintTo(const Transport& transport, std::ostream* out) { *out << transport.name; }

class DdsWireTest : public ::testing::TestWithParam<Transport> {};

TEST_P(DdsWireTest, FilteredReaderGetsOnlyItsReceiverAndAllTwelveInstancesArrive) {
  constexpr int kAgents = 12;  // > 10: the Fast DDS default instance limit would drop 2
  constexpr int kRounds = 3;
  const Transport transport = GetParam();

  Child channel({"channel", "--n", std::to_string(kAgents)}, transport.domain, transport.name);
  Child agents({"agents", "--n", std::to_string(kAgents), "--receiver", "2", "--rounds",
                std::to_string(kRounds)},
               transport.domain, transport.name);

  const int agents_rc = agents.wait(milliseconds(60000));
  const int channel_rc = channel.wait(milliseconds(10000));

  ASSERT_EQ(agents_rc, 0) << agents.output();
  ASSERT_EQ(channel_rc, 0) << channel.output();
  EXPECT_EQ(agents.value("filtered_samples"), kRounds) << agents.output();
  EXPECT_EQ(agents.values("filtered_receiver"), std::vector<std::string>{"2"}) << agents.output();
  EXPECT_EQ(agents.value("all_samples"), kAgents * kRounds) << agents.output();
  EXPECT_EQ(agents.value("all_receivers"), kAgents) << agents.output();
  EXPECT_EQ(channel.value("echoed"), kAgents * kRounds) << channel.output();
}

INSTANTIATE_TEST_SUITE_P(Transports, DdsWireTest,
                         ::testing::Values(Transport{"default", 171}, Transport{"shm", 172},
                                           Transport{"udp_loopback", 173}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(DdsWireHandshake, MissingPeerIsNamedWithinTheTimeout) {
  Child agents({"agents", "--peer", "nobody", "--wait-ms", "1500"}, 174, "shm");

  const auto start = std::chrono::steady_clock::now();
  const int rc = agents.wait(milliseconds(20000));
  const auto took = std::chrono::steady_clock::now() - start;

  EXPECT_EQ(rc, 2) << agents.output();
  EXPECT_EQ(agents.values("missing"), std::vector<std::string>{"nobody"}) << agents.output();
  EXPECT_LT(took, std::chrono::seconds(10));
}

}  // namespace
