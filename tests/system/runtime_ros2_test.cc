/// The ROS 2-shaped topics of --ros2 (docs/ros2.md) against a second DDS vendor: ros2_peer, a
/// ROS 2 peer written in C against Eclipse Cyclone DDS from otaform's own ROS 2 IDL, logs what a
/// `otaform run` over udp_loopback publishes and plays the robot of an agent on
/// --ros2-odometry; every message it received and sent is checked against the run's agents.csv,
/// to the last bit. Without the option no ROS 2 topic is on the domain and the run equals the
/// simulator. And on the wire, against ROS 2's own definitions rather than otaform's IDL: every
/// sample as ros2_raw took its bytes, decoded by Foxglove's rosmsg2-serialization
/// (tests/ros2wire), and a robot's Odometry encoded by it. Domains 217, 218 and 231; the cases
/// run one after the other (one ctest entry).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "process_harness.h"

namespace {

using namespace otaform::system_test;  // NOLINT(google-build-using-namespace)

const std::string kBin = OTAFORM_BIN_DIR;
const std::string kPeer = ROS2_PEER_PATH;
const std::string kScenario = std::string(RUNTIME_SCENARIO_DIR) + "/runtime_ros2.json";
const std::string kShort = std::string(RUNTIME_SCENARIO_DIR) + "/runtime_short.json";
constexpr int kAgents = 3;
constexpr double kPeriod = 0.1;  // runtime_ros2.json: T
constexpr double kGain = 1.5;    // runtime_ros2.json: agent 1's single integrator, k
const std::string kNamespace = "otaform_test/swarm";
const std::string kRaw = ROS2_RAW_PATH;
const fs::path kWireSource = ROS2_WIRE_SOURCE_DIR;
const fs::path kWire = ROS2_WIRE_DIR;

/// t_k as a ROS 2 stamp, computed here on its own: llround(t * 1e9) nanoseconds.
struct Stamp {
  long long sec = 0;
  long long nanosec = 0;
  bool operator==(const Stamp& o) const { return sec == o.sec && nanosec == o.nanosec; }
  bool operator<(const Stamp& o) const {
    return sec < o.sec || (sec == o.sec && nanosec < o.nanosec);
  }
};
Stamp stamp_of(double t) {
  const long long ns = std::llround(t * 1e9);
  return {ns / 1'000'000'000, ns % 1'000'000'000};
}
std::ostream& operator<<(std::ostream& out, const Stamp& s) {
  return out << s.sec << " s " << s.nanosec << " ns";
}

double number(const std::string& text) { return std::strtod(text.c_str(), nullptr); }

/// A row of agents.csv.
struct AgentRow {
  int k = 0;
  double t = 0, x = 0, y = 0, heading = 0, ref_x = 0, ref_y = 0;
};

/// agents.csv by agent, then instant.
std::map<int, std::vector<AgentRow>> read_agents(const fs::path& csv) {
  std::map<int, std::vector<AgentRow>> rows;
  const auto cells = read_csv(csv);
  for (std::size_t r = 1; r < cells.size(); ++r) {
    const auto& c = cells[r];
    AgentRow row{std::stoi(c[0]), number(c[1]), number(c[3]), number(c[4]),
                 number(c[5]),    number(c[6]), number(c[7])};
    rows[std::stoi(c[2])].push_back(row);
  }
  return rows;
}

/// A geometry_msgs/Pose as the peer logged it.
struct Pose {
  double x, y, z, qx, qy, qz, qw;
};
/// A stamped pose (PoseStamped, or one entry of a PoseArray).
struct StampedPose {
  Stamp stamp;
  std::string frame;
  Pose pose;
};
struct Odometry {
  Stamp stamp;
  double x, y, yaw;
};
struct Command {
  long long index;
  double lx, ly, lz, ax, ay, az;
};
struct Formation {
  Stamp stamp;
  std::string frame;
  std::vector<Pose> poses;
};
struct Endpoint {
  std::string kind, participant, topic, type;
};

/// Everything ros2_peer logged.
struct PeerLog {
  std::string self;
  std::vector<std::string> participants;  ///< user data of the others
  std::vector<Endpoint> endpoints;        ///< of the others
  std::map<int, std::vector<StampedPose>> poses, references;
  std::vector<Formation> formations;
  std::vector<Odometry> odometry;
  std::vector<Command> commands;
  std::vector<std::string> hostile;
};

/// The log; doubles are read with strtod (the peer writes %.17g: the same bits come back).
PeerLog read_peer_log(const fs::path& path) {
  PeerLog log;
  for (const std::string& line : text_lines(read_text(path))) {
    std::istringstream in(line);
    std::string kind;
    in >> kind;
    const auto pose_of = [&in]() {
      std::string x[7];
      for (auto& v : x) in >> v;
      return Pose{number(x[0]), number(x[1]), number(x[2]), number(x[3]),
                  number(x[4]), number(x[5]), number(x[6])};
    };
    if (kind == "self") {
      in >> log.self;
    } else if (kind == "participant") {
      std::string guid, data;
      in >> guid;
      std::getline(in, data);
      if (guid != log.self) log.participants.push_back(data);
    } else if (kind == "endpoint") {
      Endpoint e;
      in >> e.kind >> e.participant >> e.topic >> e.type;
      if (e.participant != log.self) log.endpoints.push_back(e);
    } else if (kind == "pose" || kind == "reference") {
      int agent = 0;
      StampedPose p;
      in >> agent >> p.stamp.sec >> p.stamp.nanosec >> p.frame;
      p.pose = pose_of();
      (kind == "pose" ? log.poses : log.references)[agent].push_back(p);
    } else if (kind == "formation") {
      Formation f;
      std::size_t count = 0;
      in >> f.stamp.sec >> f.stamp.nanosec >> f.frame >> count;
      for (std::size_t i = 0; i < count; ++i) f.poses.push_back(pose_of());
      log.formations.push_back(f);
    } else if (kind == "odom") {
      int agent = 0;
      Odometry o{};
      std::string x, y, yaw;
      in >> agent >> o.stamp.sec >> o.stamp.nanosec >> x >> y >> yaw;
      o.x = number(x), o.y = number(y), o.yaw = number(yaw);
      log.odometry.push_back(o);
    } else if (kind == "cmd") {
      int agent = 0;
      Command c{};
      std::string v[6];
      in >> agent >> c.index;
      for (auto& s : v) in >> s;
      c.lx = number(v[0]), c.ly = number(v[1]), c.lz = number(v[2]);
      c.ax = number(v[3]), c.ay = number(v[4]), c.az = number(v[5]);
      log.commands.push_back(c);
    } else if (kind == "hostile") {
      int agent = 0;
      Stamp s;
      std::string what;
      in >> agent >> s.sec >> s.nanosec >> what;
      log.hostile.push_back(what);
    }
  }
  return log;
}

/// The position at `heading` as otaform publishes it: (x, y, 0), rotation about z.
Pose planar(double x, double y, double heading) {
  return {x, y, 0.0, 0.0, 0.0, std::sin(heading / 2.0), std::cos(heading / 2.0)};
}

void expect_pose(const Pose& got, const Pose& want, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(got.x, want.x);
  EXPECT_EQ(got.y, want.y);
  EXPECT_EQ(got.z, want.z);
  EXPECT_EQ(got.qx, want.qx);
  EXPECT_EQ(got.qy, want.qy);
  EXPECT_EQ(got.qz, want.qz);
  EXPECT_EQ(got.qw, want.qw);
}

/// Every agent's pose (p_i,k, heading, stamped t_k) and reference (r_i,k+, stamped t_k, k < K),
/// and the formation (every agent's pose at t_k), once per instant, in order, equal to
/// agents.csv to the last bit.
void expect_messages_equal_agents_csv(const PeerLog& log,
                                      const std::map<int, std::vector<AgentRow>>& agents) {
  ASSERT_EQ(agents.size(), static_cast<std::size_t>(kAgents));
  const std::size_t instants = agents.at(0).size();
  ASSERT_GT(instants, 10u);
  for (const auto& [i, rows] : agents) {
    SCOPED_TRACE("agent " + std::to_string(i));
    ASSERT_EQ(log.poses.count(i), 1u) << "no pose of agent " << i << " reached the peer";
    const auto& poses = log.poses.at(i);
    ASSERT_EQ(poses.size(), rows.size()) << "pose messages, expected one per instant";
    ASSERT_EQ(log.references.count(i), 1u) << "no reference of agent " << i;
    const auto& refs = log.references.at(i);
    ASSERT_EQ(refs.size(), rows.size() - 1) << "reference messages, expected one per jump";
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const AgentRow& row = rows[k];
      const std::string at = "instant " + std::to_string(k);
      EXPECT_EQ(poses[k].stamp, stamp_of(row.t)) << at;
      EXPECT_EQ(poses[k].frame, "world") << at;
      expect_pose(poses[k].pose, planar(row.x, row.y, row.heading), "pose at " + at);
      if (k + 1 == rows.size()) continue;
      EXPECT_EQ(refs[k].stamp, stamp_of(row.t)) << at;
      EXPECT_EQ(refs[k].frame, "world") << at;
      expect_pose(refs[k].pose, planar(row.ref_x, row.ref_y, 0.0), "reference at " + at);
    }
  }
  ASSERT_EQ(log.formations.size(), instants) << "formation messages, expected one per instant";
  for (std::size_t k = 0; k < instants; ++k) {
    const Formation& f = log.formations[k];
    EXPECT_EQ(f.stamp, stamp_of(agents.at(0)[k].t)) << "formation " << k;
    EXPECT_EQ(f.frame, "world");
    ASSERT_EQ(f.poses.size(), static_cast<std::size_t>(kAgents)) << "formation " << k;
    for (int i = 0; i < kAgents; ++i) {
      const AgentRow& row = agents.at(i)[k];
      expect_pose(f.poses[static_cast<std::size_t>(i)], planar(row.x, row.y, row.heading),
                  "formation " + std::to_string(k) + ", agent " + std::to_string(i));
    }
  }
}

/// Agent 1's command of a period: its single integrator's law u = -k (p_k - r_k+) at the sampled
/// state (`row`), in the plane.
void expect_law_command(const Command& c, const AgentRow& row) {
  EXPECT_EQ(c.lx, -kGain * (row.x - row.ref_x));
  EXPECT_EQ(c.ly, -kGain * (row.y - row.ref_y));
  EXPECT_EQ(c.lz, 0.0);
  EXPECT_EQ(c.ax, 0.0);
  EXPECT_EQ(c.ay, 0.0);
  EXPECT_EQ(c.az, 0.0);
}

/// The (kind, topic, type) of every endpoint on a ROS 2 topic ("rt/...") but the peer's own.
std::set<std::string> ros2_endpoints(const PeerLog& log) {
  std::set<std::string> found;
  for (const Endpoint& e : log.endpoints) {
    if (e.topic.rfind("rt/", 0) == 0) found.insert(e.kind + " " + e.topic + " " + e.type);
  }
  return found;
}

std::set<std::string> pose_endpoints() {
  std::set<std::string> want;
  for (int i = 0; i < kAgents; ++i) {
    for (const char* what : {"pose", "reference"}) {
      want.insert("writer rt/" + kNamespace + "/agent_" + std::to_string(i) + "/" + what +
                  " geometry_msgs::msg::dds_::PoseStamped_");
    }
  }
  want.insert("writer rt/" + kNamespace + "/formation geometry_msgs::msg::dds_::PoseArray_");
  return want;
}

/// The peer, started before a run and stopped after it.
class Peer {
 public:
  Peer(const fs::path& dir, int domain, std::vector<std::string> robot = {})
      : log_(dir / "peer.log"),
        child_(arguments(domain, std::move(robot), dir / "peer.log"), dir / "peer.out") {
    // Its readers exist before it writes the line that says who it is.
    const auto deadline = Clock::now() + milliseconds(10000);
    while (read_text(log_).find("self ") == std::string::npos && Clock::now() < deadline) {
      std::this_thread::sleep_for(milliseconds(10));
    }
  }
  /// Stops it (SIGTERM, it flushes its log) and reads what it logged.
  PeerLog finish() {
    EXPECT_EQ(child_.stop(milliseconds(10000)), 0) << child_.output();
    return read_peer_log(log_);
  }

 private:
  std::vector<std::string> arguments(int domain, std::vector<std::string> robot,
                                     const fs::path& log) {
    std::vector<std::string> args = {kPeer,       "--domain", std::to_string(domain),  "--ns",
                                     kNamespace,  "--agents", std::to_string(kAgents), "--log",
                                     log.string()};
    args.insert(args.end(), robot.begin(), robot.end());
    return args;
  }
  fs::path log_;
  Child child_;
};

/// `otaform ARGS`, environment `env` added, to completion: its exit code, its output in `log`.
int otaform(std::vector<std::string> args, const fs::path& log,
            const std::vector<std::string>& env = {}, milliseconds timeout = milliseconds(90000)) {
  args.insert(args.begin(), kBin + "/otaform");
  Child child(std::move(args), log, env);
  return child.wait(timeout);
}

TEST(RuntimeRos2, ACycloneSubscriberGetsEveryPoseReferenceAndFormationAsAgentsCsvHasThem) {
  TempDir dir("ros2_poses");
  const fs::path sim = dir.path() / "sim", run = dir.path() / "run";
  ASSERT_EQ(
      otaform({"sim", kScenario, "--out", sim.string(), "--no-plots"}, dir.path() / "sim.log"), 0)
      << read_text(dir.path() / "sim.log");
  Peer peer(dir.path(), 217);
  // The domain from ROS_DOMAIN_ID: under --ros2 the otaform domain is the ROS 2 domain. The run
  // is over in milliseconds: it starts once the peer subscribes to every topic.
  ASSERT_EQ(otaform({"run", kScenario, "--out", run.string(), "--no-plots", "--transport",
                     "udp_loopback", "--ros2", "/" + kNamespace, "--ros2-wait-subscribers"},
                    dir.path() / "run.log", {"ROS_DOMAIN_ID=217"}),
            0)
      << read_text(dir.path() / "run.log");
  const PeerLog log = peer.finish();
  EXPECT_NE(
      read_text(dir.path() / "run.log")
          .find("ros2: topics under rt/" + kNamespace + "/ on DDS domain 217 ($ROS_DOMAIN_ID)"),
      std::string::npos)
      << read_text(dir.path() / "run.log");
  EXPECT_NE(read_text(run / "deployment.json").find("\"domain\": 217"), std::string::npos);

  expect_messages_equal_agents_csv(log, read_agents(run / "run" / "agents.csv"));
  EXPECT_EQ(ros2_endpoints(log), pose_endpoints());
  // Publishing is all the option does: the run is the simulator's, byte for byte.
  expect_same_run(sim, run, {"run"});
}

TEST(RuntimeRos2, AnAgentOnACycloneRobotTakesItsOdometryAndSendsItItsLawsCommands) {
  TempDir dir("ros2_robot");
  const fs::path run = dir.path() / "run";
  // Agent 1 (a single integrator, p_1(0) = (3, 1) in the scenario) is on a robot that stands at
  // (4, -2), and that publishes invalid odometry around every valid one.
  Peer peer(
      dir.path(), 218,
      {"--robot", "1", "--period", "0.1", "--x", "4", "--y", "-2", "--yaw", "0", "--hostile"});
  ASSERT_EQ(otaform({"run", kScenario, "--out", run.string(), "--no-plots", "--domain", "218",
                     "--transport", "udp_loopback", "--ros2", kNamespace, "--ros2-odometry", "1",
                     "--ros2-wait-subscribers"},
                    dir.path() / "run.log"),
            0)
      << read_text(dir.path() / "run.log");
  const PeerLog log = peer.finish();
  const auto agents = read_agents(run / "run" / "agents.csv");
  const std::vector<AgentRow>& rows = agents.at(1);
  const std::size_t instants = rows.size();
  ASSERT_EQ(instants, 21u);

  // The robot's odometry is the agent's state, instant by instant (and one more: the robot's
  // answer to the final stop command).
  ASSERT_EQ(log.odometry.size(), instants + 1) << "odometry the robot sent";
  EXPECT_EQ(rows[0].x, 4.0);
  EXPECT_EQ(rows[0].y, -2.0);
  for (std::size_t k = 0; k < instants; ++k) {
    SCOPED_TRACE("instant " + std::to_string(k));
    EXPECT_EQ(log.odometry[k].stamp, stamp_of(rows[k].t));
    EXPECT_EQ(rows[k].x, log.odometry[k].x);
    EXPECT_EQ(rows[k].y, log.odometry[k].y);
  }
  // One command per period: the law u = -k (p_k - r_k+) at the sampled state, held over the
  // period; then a zero command when the run is over.
  ASSERT_EQ(log.commands.size(), instants) << "commands the robot got";
  for (std::size_t k = 0; k + 1 < instants; ++k) {
    SCOPED_TRACE("period " + std::to_string(k));
    const Command& c = log.commands[k];
    EXPECT_EQ(c.index, static_cast<long long>(k));
    expect_law_command(c, rows[k]);
    // What the robot made of it: p_{k+1} = p_k + T u_k exactly (its heading stays 0).
    EXPECT_EQ(log.odometry[k + 1].x, log.odometry[k].x + kPeriod * c.lx);
    EXPECT_EQ(log.odometry[k + 1].y, log.odometry[k].y + kPeriod * c.ly);
  }
  const Command& stop = log.commands.back();
  EXPECT_EQ(stop.lx, 0.0);
  EXPECT_EQ(stop.ly, 0.0);
  EXPECT_EQ(stop.az, 0.0);

  // The hostile samples were all refused, with their reasons; none reached the aggregates (the
  // positions above are the valid odometry, every one, and every other agent reported).
  EXPECT_EQ(log.hostile.size(), 8 * (instants + 1));
  const std::string agent_log = read_text(run / "logs" / "agent-1.log");
  for (const char* reason :
       {"Odometry.pose.pose.position.y = inf, expected a finite number",
        "Odometry.header.frame_id = 'odom', expected 'world'",
        "Odometry.child_frame_id = 'agent_99', expected 'agent_1'",
        "Odometry.pose.pose.orientation has norm 2, expected a unit quaternion",
        "Odometry.header.stamp.nanosec = 1000000000, expected 0 <= header.stamp.nanosec",
        "Odometry.pose.pose.position.x = 1e+12, expected within +-1e+09",
        "with another pose (kept the first)"}) {
    EXPECT_NE(agent_log.find(reason), std::string::npos) << reason << "\n" << agent_log;
  }
  EXPECT_NE(agent_log.find("Odometry.pose.pose.position.x = nan"), std::string::npos) << agent_log;
  // Its ROS 2 endpoints: the poses as ever, and the robot's odometry and commands.
  std::set<std::string> want = pose_endpoints();
  want.insert("reader rt/" + kNamespace + "/agent_1/odom nav_msgs::msg::dds_::Odometry_");
  want.insert("writer rt/" + kNamespace + "/agent_1/cmd_vel geometry_msgs::msg::dds_::Twist_");
  EXPECT_EQ(ros2_endpoints(log), want);
  expect_messages_equal_agents_csv(log, agents);
}

TEST(RuntimeRos2, APacedAgentOnARobotOnItsOwnClockTakesItsLatestOdometryAtEveryTick) {
  TempDir dir("ros2_free_robot");
  const fs::path run = dir.path() / "run";
  // The robot streams odometry every 20 ms of wall time, stamped with its own clock; the run is
  // paced at real time (ticks 100 ms apart), and agent 1 takes the latest odometry at each tick.
  Peer peer(dir.path(), 218,
            {"--robot", "1", "--period", "0.1", "--x", "4", "--y", "-2", "--free-run"});
  ASSERT_EQ(otaform({"run",
                     kScenario,
                     "--out",
                     run.string(),
                     "--no-plots",
                     "--domain",
                     "218",
                     "--transport",
                     "udp_loopback",
                     "--clock",
                     "paced",
                     "--real-time-factor",
                     "1",
                     "--ros2",
                     kNamespace,
                     "--ros2-odometry",
                     "1",
                     "--ros2-odometry-sync",
                     "latest",
                     "--ros2-wait-subscribers"},
                    dir.path() / "run.log"),
            0)
      << read_text(dir.path() / "run.log");
  const PeerLog log = peer.finish();
  const std::vector<AgentRow> rows = read_agents(run / "run" / "agents.csv").at(1);
  ASSERT_EQ(rows.size(), 21u);
  // Every instant's position is one the robot sent, in the order it sent them.
  ASSERT_GT(log.odometry.size(), 50u) << "2 s of odometry every 20 ms";
  std::size_t j = 0;
  std::vector<std::size_t> used;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    while (j < log.odometry.size() &&
           !(log.odometry[j].x == rows[k].x && log.odometry[j].y == rows[k].y)) {
      ++j;
    }
    ASSERT_LT(j, log.odometry.size())
        << "instant " << k << ": (" << rows[k].x << ", " << rows[k].y
        << ") is no odometry the robot sent after the previous instant's";
    used.push_back(j);
  }
  EXPECT_EQ(rows[0].x, 4.0);
  EXPECT_EQ(rows[0].y, -2.0);
  EXPECT_GT(used.back(), used.front() + 40) << "the instants span the run's 2 s of odometry";
  EXPECT_NE(rows.back().x, rows.front().x) << "the robot moved";
  // The commands: the law at each sampled position, then the stop.
  ASSERT_EQ(log.commands.size(), rows.size());
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
    EXPECT_EQ(log.commands[k].lx, -kGain * (rows[k].x - rows[k].ref_x)) << "period " << k;
    EXPECT_EQ(log.commands[k].ly, -kGain * (rows[k].y - rows[k].ref_y)) << "period " << k;
  }
  EXPECT_EQ(log.commands.back().lx, 0.0);
  EXPECT_EQ(log.commands.back().ly, 0.0);
}

TEST(RuntimeRos2, WithoutTheOptionNoRos2TopicIsOnTheDomainAndTheRunEqualsTheSimulator) {
  TempDir dir("ros2_off");
  const fs::path sim = dir.path() / "sim", run = dir.path() / "run";
  ASSERT_EQ(
      otaform({"sim", kScenario, "--out", sim.string(), "--no-plots"}, dir.path() / "sim.log"), 0);
  Peer peer(dir.path(), 217);
  // ROS_DOMAIN_ID is not read without --ros2: no refusal, the domain is --domain's.
  ASSERT_EQ(otaform({"run", kScenario, "--out", run.string(), "--no-plots", "--domain", "217",
                     "--transport", "udp_loopback"},
                    dir.path() / "run.log", {"ROS_DOMAIN_ID=5"}),
            0)
      << read_text(dir.path() / "run.log");
  const PeerLog log = peer.finish();
  // The peer was on the domain with the deployment: it saw every process.
  for (const char* name : {"orchestrator", "channel", "agent-0", "agent-1", "agent-2"}) {
    const std::string field = std::string("\"name\":\"") + name + "\"";
    EXPECT_EQ(std::count_if(log.participants.begin(), log.participants.end(),
                            [&](const std::string& p) { return p.find(field) != p.npos; }),
              1)
        << name;
  }
  EXPECT_EQ(ros2_endpoints(log), std::set<std::string>{});
  EXPECT_TRUE(log.poses.empty());
  EXPECT_TRUE(log.formations.empty());
  expect_same_run(sim, run, {"run"});
}

TEST(RuntimeRos2, AnAgentWhoseRobotIsNotThereKeepsTheDeploymentFromStartingAndSaysWhy) {
  TempDir dir("ros2_no_robot");
  const fs::path run = dir.path() / "run";
  const int code = otaform(
      {"run", kScenario, "--out", run.string(), "--no-plots", "--domain", "218", "--transport",
       "udp_loopback", "--ros2", kNamespace, "--ros2-odometry", "1", "--discovery-timeout", "3"},
      dir.path() / "run.log");
  EXPECT_EQ(code, 3) << read_text(dir.path() / "run.log");
  EXPECT_NE(read_text(dir.path() / "run.log").find("not ready within 3 s: agent-1"),
            std::string::npos)
      << read_text(dir.path() / "run.log");
  const std::string agent_log = read_text(run / "logs" / "agent-1.log");
  EXPECT_NE(agent_log.find("agent 1: waiting for ROS 2 peers: no publisher of "
                           "nav_msgs/msg/Odometry on rt/" +
                           kNamespace +
                           "/agent_1/odom (its robot), no subscriber of geometry_msgs/msg/Twist "
                           "on rt/" +
                           kNamespace + "/agent_1/cmd_vel (its robot)"),
            std::string::npos)
      << agent_log;
}

TEST(RuntimeRos2, ARobotThatStopsSendingOdometryFailsTheRunNamingTheTopicAndTheStamp) {
  TempDir dir("ros2_frozen");
  const fs::path run = dir.path() / "run";
  Peer peer(dir.path(), 218,
            {"--robot", "1", "--period", "0.1", "--x", "4", "--y", "-2", "--freeze-after", "3"});
  const int code = otaform({"run", kScenario, "--out", run.string(), "--no-plots", "--domain",
                            "218", "--transport", "udp_loopback", "--ros2", kNamespace,
                            "--ros2-odometry", "1", "--ros2-odometry-timeout", "1"},
                           dir.path() / "run.log");
  const PeerLog log = peer.finish();
  EXPECT_EQ(code, 1) << read_text(dir.path() / "run.log");
  // Odometry of instants 0..3 came; the robot got command 3 and then went silent.
  EXPECT_EQ(log.odometry.size(), 4u);
  EXPECT_GE(log.commands.size(), 4u);
  const std::string agent_log = read_text(run / "logs" / "agent-1.log");
  EXPECT_NE(agent_log.find("agent 1: no odometry stamped 0.400000000 s (t_4) on rt/" + kNamespace +
                           "/agent_1/odom within 1 s (the latest kept is stamped "
                           "0.300000000 s; 0 refused)"),
            std::string::npos)
      << agent_log;
  // And the robot was told to stop when the agent gave up.
  EXPECT_EQ(log.commands.back().lx, 0.0);
  EXPECT_EQ(log.commands.back().ly, 0.0);
  EXPECT_NE(read_text(run / "summary.json").find("\"status\": \"failed\""), std::string::npos);
}

TEST(RuntimeRos2, OptionsThatCannotWorkAreRefusedBeforeAnythingStarts) {
  TempDir dir("ros2_refused");
  const fs::path out = dir.path() / "out";
  struct Case {
    std::vector<std::string> args;
    std::vector<std::string> env;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"--ros2", "lab//swarm"}, {}, "--ros2 = 'lab//swarm', expected a ROS 2 namespace"},
      {{"--ros2", "9lives"}, {}, "'9lives' starts with a digit"},
      {{"--ros2-odometry", "1"}, {}, "--ros2-odometry requires --ros2"},
      {{"--ros2", "ns", "--domain", "7"},
       {"ROS_DOMAIN_ID=5"},
       "ROS_DOMAIN_ID = '5' with DDS domain 7 (--domain or $OTAFORM_DOMAIN) under --ros2"},
      {{"--ros2", "ns"}, {"ROS_DOMAIN_ID=abc"}, "ROS_DOMAIN_ID = 'abc', expected an integer"},
      {{"--ros2", "ns", "--security", dir.path().string()}, {}, "given with DDS Security"},
      {{"--ros2", "ns", "--ros2-odometry", "1", "--clock", "deadline"},
       {},
       "--ros2-odometry with --clock deadline, expected lockstep or paced"},
      {{"--ros2", "ns", "--ros2-odometry", "5"}, {}, "--ros2-odometry = '5'"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"run", kScenario, "--out", out.string(), "--no-plots"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const fs::path log = dir.path() / "refused.log";
    EXPECT_EQ(otaform(args, log, c.env, milliseconds(30000)), 64) << c.message;
    EXPECT_NE(read_text(log).find(c.message), std::string::npos)
        << "expected '" << c.message << "' in:\n"
        << read_text(log);
  }
  // A double integrator is driven by accelerations, and a scenario of two runs restarts t.
  const auto refused = [&](const std::vector<std::string>& extra, const std::string& message) {
    std::vector<std::string> args = {"run",        kShort,   "--out", out.string(),
                                     "--no-plots", "--ros2", "ns"};
    args.insert(args.end(), extra.begin(), extra.end());
    const fs::path log = dir.path() / "refused.log";
    EXPECT_EQ(otaform(args, log, {}, milliseconds(30000)), 64) << message;
    EXPECT_NE(read_text(log).find(message), std::string::npos) << read_text(log);
  };
  refused({"--ros2-odometry", "2", "--ros2-odometry-sync", "latest"},
          "--ros2-odometry: agent 2 of run 'fixed' is a double_integrator, expected a platform "
          "driven by velocity commands");
  refused({"--ros2-odometry", "1"},
          "--ros2-odometry-sync stamp with a scenario of 2 runs, expected one run");
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

/// ros2_wire.cjs (tests/ros2wire: Foxglove's rosmsg2-serialization with the official ROS 2
/// definitions, `npm ci` into the build folder once) with `args`: its exit code, output in `log`.
int ros2_wire(const std::vector<std::string>& args, const fs::path& log) {
  npm_ci(kWireSource, kWire, {"package.json", "package-lock.json", "ros2_wire.cjs"},
         fs::path("@foxglove") / "rosmsg2-serialization" / "package.json");
  std::vector<std::string> command = {"/usr/bin/env", "node", (kWire / "ros2_wire.cjs").string()};
  command.insert(command.end(), args.begin(), args.end());
  return run_to_completion(command, log, milliseconds(60000));
}

/// What ros2_raw captured, decoded by ros2_wire.cjs, as a PeerLog (poses, references,
/// formations, commands).
PeerLog decoded_log(const fs::path& jsonl) {
  PeerLog log;
  const auto pose_of = [](const nlohmann::json& p) {
    const auto& at = p.at("position");
    const auto& q = p.at("orientation");
    return Pose{at.at("x"), at.at("y"), at.at("z"), q.at("x"), q.at("y"), q.at("z"), q.at("w")};
  };
  const auto stamp_at = [](const nlohmann::json& header) {
    return Stamp{header.at("stamp").at("sec"), header.at("stamp").at("nanosec")};
  };
  for (const std::string& line : text_lines(read_text(jsonl))) {
    const auto j = nlohmann::json::parse(line);
    const std::string kind = j.at("kind");
    const auto& m = j.at("message");
    if (kind == "pose" || kind == "reference") {
      StampedPose p{stamp_at(m.at("header")), m.at("header").at("frame_id"), pose_of(m.at("pose"))};
      (kind == "pose" ? log.poses : log.references)[j.at("agent").get<int>()].push_back(p);
    } else if (kind == "formation") {
      Formation f{stamp_at(m.at("header")), m.at("header").at("frame_id"), {}};
      for (const auto& p : m.at("poses")) f.poses.push_back(pose_of(p));
      log.formations.push_back(f);
    } else if (kind == "cmd") {
      const auto& l = m.at("linear");
      const auto& a = m.at("angular");
      log.commands.push_back(Command{static_cast<long long>(log.commands.size()), l.at("x"),
                                     l.at("y"), l.at("z"), a.at("x"), a.at("y"), a.at("z")});
    }
  }
  return log;
}

TEST(RuntimeRos2, OnTheWireEverySampleIsRos2sOwnMessageAndARos2EncodedOdometryIsTaken) {
  // Not otaform's IDL on both sides (as ros2_peer is): the bytes on the wire, decoded by
  // Foxglove's rosmsg2-serialization with ROS 2's own definitions; agent 1's robot publishes
  // Odometry that library encoded (a robot that stands at (4, -2) whatever it is told).
  TempDir dir("ros2_wire");
  const fs::path run = dir.path() / "run", odometry = dir.path() / "odometry.hex";
  const int instants = 21;  // runtime_ros2.json: T = 0.1, horizon 2 s
  ASSERT_EQ(ros2_wire({"odometry", odometry.string(), "1", "4", "-2", "0",
                       std::to_string(instants + 1), std::to_string(kPeriod)},
                      dir.path() / "encode.log"),
            0)
      << read_text(dir.path() / "encode.log");
  const fs::path capture = dir.path() / "capture.txt";
  Child raw({kRaw, "--domain", "231", "--ns", kNamespace, "--agents", std::to_string(kAgents),
             "--capture", capture.string(), "--robot", "1", "--odometry", odometry.string()},
            dir.path() / "raw.log");
  ASSERT_EQ(otaform({"run", kScenario, "--out", run.string(), "--no-plots", "--domain", "231",
                     "--transport", "udp_loopback", "--ros2", kNamespace, "--ros2-odometry", "1",
                     "--ros2-wait-subscribers"},
                    dir.path() / "run.log"),
            0)
      << read_text(dir.path() / "run.log");
  EXPECT_EQ(raw.stop(milliseconds(10000)), 0) << raw.output();
  const fs::path decoded = dir.path() / "decoded.jsonl";
  ASSERT_EQ(ros2_wire({"decode", capture.string(), decoded.string()}, dir.path() / "decode.log"), 0)
      << read_text(dir.path() / "decode.log");
  const PeerLog log = decoded_log(decoded);
  const auto agents = read_agents(run / "run" / "agents.csv");
  ASSERT_EQ(agents.at(1).size(), static_cast<std::size_t>(instants));
  // PoseStamped and PoseArray: every field as agents.csv has it, to the last bit.
  expect_messages_equal_agents_csv(log, agents);
  // The encoded Odometry was taken: agent 1 stood where the robot said, at every instant.
  for (const AgentRow& row : agents.at(1)) {
    EXPECT_EQ(row.x, 4.0) << "instant " << row.k;
    EXPECT_EQ(row.y, -2.0) << "instant " << row.k;
  }
  // Twist: the law's command at each sampled state, then the stop.
  ASSERT_EQ(log.commands.size(), static_cast<std::size_t>(instants)) << "commands on the wire";
  const std::vector<AgentRow>& rows = agents.at(1);
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
    SCOPED_TRACE("period " + std::to_string(k));
    expect_law_command(log.commands[k], rows[k]);
  }
  EXPECT_EQ(log.commands.back().lx, 0.0);
  EXPECT_EQ(log.commands.back().ly, 0.0);
}

}  // namespace
