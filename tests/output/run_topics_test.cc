#include "output/run_topics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

namespace otaform::output {
namespace {

using nlohmann::json;

InstantRecord instant(int k, bool round) {
  InstantRecord in;
  in.k = k;
  in.t = 0.1 * k;
  in.agents = {{core::Vec2(1.5, -2.0), 0.75, core::Vec2(0.25, 0.5), core::Vec2(1.0, 0.0)},
               {core::Vec2(-1.0, 3.0), 0.0, core::Vec2(-0.5, 1.0), core::Vec2(-1.0, 0.0)}};
  if (round) {
    in.weights = core::sparse_of(core::Matrix::Constant(2, 2, 0.5));
    in.active_links = 2;
    in.transmitters = 2;
  }
  return in;
}

std::vector<core::Vec2> shifted_of(const InstantRecord& in) {
  std::vector<core::Vec2> s;
  for (const AgentSample& a : in.agents) s.push_back(a.shifted());
  return s;
}

/// The messages of `messages` on `topic`, parsed.
std::vector<json> on(const RunTopics& topics, const std::vector<TopicMessage>& messages,
                     const std::string& topic) {
  std::vector<json> out;
  for (const TopicMessage& m : messages) {
    if (topics.channels().at(m.channel).topic == topic) out.push_back(json::parse(m.data));
  }
  return out;
}

TEST(RunTopics, EveryAgentHasAPoseAReferenceAndAShiftedChannelThenTheRunsOwn) {
  const RunTopics topics(2);
  std::vector<std::string> names;
  for (const TopicChannel& c : topics.channels()) names.push_back(c.topic);
  EXPECT_EQ(names,
            (std::vector<std::string>{"/agent_0/pose", "/agent_0/reference", "/agent_0/shifted",
                                      "/agent_1/pose", "/agent_1/reference", "/agent_1/shifted",
                                      "/formation", "/round", "/channel/weights", "/events"}));
  const auto schema_of = [&](std::size_t c) {
    return topics.schemas()[topics.channels()[c].schema].name;
  };
  EXPECT_EQ(schema_of(0), "foxglove.PoseInFrame");
  EXPECT_EQ(schema_of(6), "foxglove.PosesInFrame");
  EXPECT_EQ(schema_of(7), "otaform.Round");
  EXPECT_EQ(schema_of(8), "otaform.Weights");
  EXPECT_EQ(schema_of(9), "otaform.Event");
  for (const TopicSchema& s : topics.schemas()) {
    EXPECT_EQ(json::parse(s.data).at("type"), "object") << s.name;
  }
}

TEST(RunTopics, OnlyTheEventsAreLeftOutOfTheRecording) {
  const RunTopics topics(3);
  for (const TopicChannel& c : topics.channels())
    EXPECT_EQ(c.recorded, c.topic != "/events") << c.topic;
}

TEST(RunTopics, APoseIsThePositionAndTheHeadingAsAQuaternionAboutZ) {
  const RunTopics topics(2);
  const InstantRecord in = instant(3, true);
  const auto messages = topics.encode(in, shifted_of(in), {});
  const json pose = on(topics, messages, "/agent_0/pose").at(0);
  EXPECT_EQ(pose["frame_id"], "world");
  EXPECT_EQ(pose["timestamp"], json({{"sec", 0}, {"nsec", 300000000}}));
  EXPECT_EQ(pose["pose"]["position"], json({{"x", 1.5}, {"y", -2.0}, {"z", 0.0}}));
  EXPECT_DOUBLE_EQ(pose["pose"]["orientation"]["z"].get<double>(), std::sin(0.375));
  EXPECT_DOUBLE_EQ(pose["pose"]["orientation"]["w"].get<double>(), std::cos(0.375));
  EXPECT_EQ(on(topics, messages, "/agent_0/reference").at(0)["pose"]["position"]["y"], 0.5);
  EXPECT_EQ(on(topics, messages, "/agent_1/shifted").at(0)["pose"]["position"]["x"], 0.0);
  const json formation = on(topics, messages, "/formation").at(0);
  ASSERT_EQ(formation["poses"].size(), 2u);
  EXPECT_EQ(formation["poses"][1], on(topics, messages, "/agent_1/pose").at(0)["pose"]);
  for (const TopicMessage& m : messages) EXPECT_EQ(m.log_time_ns, 300000000u);
}

TEST(RunTopics, TheFinalInstantHasNoWeightsAndNoRoundOnlyFields) {
  const RunTopics topics(2);
  const InstantRecord last = instant(20, false);
  const auto messages = topics.encode(last, shifted_of(last), {1.0, 2.0, {}, {60, 264}});
  EXPECT_TRUE(on(topics, messages, "/channel/weights").empty());
  const json round = on(topics, messages, "/round").at(0);
  EXPECT_EQ(round["k"], 20);
  EXPECT_EQ(round["ota_cumulative"], 60);
  EXPECT_EQ(round["node_to_node_cumulative"], 264);
  for (const char* f : {"hull_excess", "transmitters", "late", "held", "clipped", "unnormalized"}) {
    EXPECT_FALSE(round.contains(f)) << f;
  }
  const InstantRecord in = instant(4, true);
  const json h = on(topics, topics.encode(in, shifted_of(in), {}), "/channel/weights").at(0);
  EXPECT_EQ(h, json({{"k", 4}, {"t", 0.4}, {"h", {{0.5, 0.5}, {0.5, 0.5}}}}));
}

TEST(RunTopics, EachInjectionOfTheInstantIsOneEvent) {
  const RunTopics topics(2);
  InstantRecord in = instant(12, true);
  in.injections = {{{"issuer", "otaform-inject@host:1"}, {"seq", 1}, {"event", {{"leave", {1}}}}},
                   {{"agent", 0}, {"cause", "no broadcast"}}};
  const auto events = on(topics, topics.encode(in, shifted_of(in), {}), "/events");
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0]["k"], 12);
  EXPECT_DOUBLE_EQ(events[0]["t"].get<double>(), 1.2000000000000002);
  EXPECT_EQ(events[0]["injection"]["event"]["leave"][0], 1);
  EXPECT_EQ(events[1]["injection"]["cause"], "no broadcast");
  const InstantRecord quiet = instant(13, true);
  EXPECT_TRUE(on(topics, topics.encode(quiet, shifted_of(quiet), {}), "/events").empty());
}

TEST(RunTopics, LogTimesAreTheInstantsTimeRoundedToTheNanosecond) {
  EXPECT_EQ(log_time_ns(0.0), 0u);
  EXPECT_EQ(log_time_ns(0.30000000000000004), 300000000u);
  EXPECT_EQ(log_time_ns(30.0), 30000000000u);
}

}  // namespace
}  // namespace otaform::output
