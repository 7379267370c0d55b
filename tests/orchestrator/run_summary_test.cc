#include "orchestrator/run_summary.h"

#include <gtest/gtest.h>

#include <string>

#include "output/run_recorder.h"

namespace otaform::orchestrator {
namespace {

/// Three agents, t_k = 0.1 k, K = 4.
struct SmallRun {
  SmallRun() : schedule(timing(), 1) {
    spec.slug = "r";
    for (int i = 0; i < 3; ++i) {
      core::AgentSpec agent;
      agent.id = i;
      spec.agents.push_back(agent);
    }
  }
  static core::TimingSpec timing() {
    core::TimingSpec t;
    t.T_min = t.T_max = 0.1;
    t.horizon = 0.4;
    return t;
  }
  core::Schedule schedule;
  core::RunSpec spec;
};

TEST(InjectionLines, SaysWhatTookEffectWhoLeftAndWhatCouldNotBeRead) {
  AssembledInstant ready;
  ready.record.k = 3;
  ready.record.t = 0.3;
  ready.unreadable_injections = "not an array";
  ready.injections = nlohmann::json::parse(R"([
      {"issuer": "inject@host", "seq": 2, "event": {"round": 3, "drop": [1]}},
      {"agent": 1, "cause": "lease ran out", "event": {"round": 3, "leave": [1]}},
      {"agent": 1, "cause": "rejoined", "event": {"round": 3, "join": [1]}}])");

  const std::vector<LogLine> lines = injection_lines(ready);

  ASSERT_EQ(lines.size(), 4u);
  EXPECT_TRUE(lines[0].warning);
  EXPECT_EQ(lines[0].text, "round 3: unreadable injection record from the channel: not an array");
  EXPECT_FALSE(lines[1].warning);
  EXPECT_EQ(lines[1].text,
            R"(round 3 (t = 0.3): injection inject@host #2 took effect: {"drop":[1],"round":3})");
  EXPECT_TRUE(lines[2].warning);
  EXPECT_EQ(lines[2].text, "round 3 (t = 0.3): agent 1 left the run: lease ran out");
  EXPECT_EQ(lines[3].text, "round 3 (t = 0.3): agent 1 is back in the run: rejoined");
  EXPECT_TRUE(injection_lines(AssembledInstant{}).empty());
}

TEST(RunExtra, RecordsTheClockAsItRan) {
  const SmallRun run;
  const InstantAssembler assembler(run.spec, 0, run.schedule);
  const nlohmann::json traffic = {{"complete", true}};

  const nlohmann::json lockstep = run_extra(assembler, 12.5, traffic, nlohmann::json::array(),
                                            {"lockstep", 0.0, {}, false, 0.0});
  EXPECT_EQ(lockstep, (nlohmann::json{{"wall_ms", 12.5},
                                      {"dds_traffic", traffic},
                                      {"injections", nlohmann::json::array()},
                                      {"clock", "lockstep"}}));
  EXPECT_TRUE(departed_names(assembler, 3).empty());

  const nlohmann::json restarts = {{{"agent", 1}, {"round", 2}, {"t", 0.2}}};
  const nlohmann::json paced =
      run_extra(assembler, 1.0, traffic, restarts, {"paced", 2.0, {1.0, 3.0}, false, 0.0});
  EXPECT_EQ(paced["restarts"], restarts);
  EXPECT_EQ(paced["real_time_factor"], 2.0);
  EXPECT_EQ(paced["tick_jitter_ms"], output::percentiles_json({1.0, 3.0}));
  EXPECT_FALSE(paced.contains("slot_deadline_s"));

  EXPECT_EQ(
      run_extra(assembler, 1.0, traffic, {}, {"deadline", 1.0, {}, true, 0.0})["slot_deadline_s"],
      "half the period");
  EXPECT_EQ(
      run_extra(assembler, 1.0, traffic, {}, {"deadline", 1.0, {}, true, 0.04})["slot_deadline_s"],
      0.04);
}

TEST(AddRecordedEvents, PutsInjectionsAndObservedSlotsInRoundOrderAndSaysWhatItLeftOut) {
  SmallRun run;
  core::ChannelEvent planned;
  planned.round = 2;
  planned.late = {0};
  run.spec.channel.timeline.push_back(planned);
  core::ChannelEvent observed;
  observed.round = 1;
  observed.held = {2};
  const nlohmann::json injections = nlohmann::json::parse(R"([
      {"issuer": "a", "seq": 1, "event": {"round": 3, "leave": [1]}},
      {"issuer": "b", "seq": 2, "event": {"round": "three"}},
      {"issuer": "c", "seq": 3}])");

  const std::vector<std::string> left_out =
      add_recorded_events(run.spec, injections, {observed}, ".");

  const auto& timeline = run.spec.channel.timeline;
  ASSERT_EQ(timeline.size(), 3u);
  EXPECT_EQ(timeline[0].round, 1);
  EXPECT_EQ(timeline[0].held, (std::vector<int>{2}));
  EXPECT_EQ(timeline[1].round, 2);
  EXPECT_EQ(timeline[1].late, (std::vector<int>{0}));
  EXPECT_EQ(timeline[2].round, 3);
  EXPECT_EQ(timeline[2].leave, (std::vector<int>{1}));
  ASSERT_EQ(left_out.size(), 2u);
  EXPECT_EQ(left_out[0].rfind("r: injection {\"event\":{\"round\":\"three\"}", 0), 0u)
      << left_out[0];
  EXPECT_NE(left_out[1].find("left out of scenario.json"), std::string::npos) << left_out[1];
}

TEST(DeploymentJson, NamesTheDeploymentAndTheOthersSeen) {
  idl::PeerIdentity other;
  other.deployment = 0xabcdef;
  other.name = "agent-0";
  other.role = "agent";
  other.pid = 42;
  other.host = "h";
  other.scenario_hash = "hash";

  const nlohmann::json d = deployment_json(0x1234, 7, {other}, 3);

  EXPECT_EQ(d["id"], idl::deployment_id_hex(0x1234));
  EXPECT_EQ(d["domain"], 7);
  EXPECT_EQ(d["foreign_participants"], 3);
  ASSERT_EQ(d["other_deployments"].size(), 1u);
  EXPECT_EQ(d["other_deployments"][0],
            (nlohmann::json{{"deployment", idl::deployment_id_hex(0xabcdef)},
                            {"seen", "agent-0"},
                            {"role", "agent"},
                            {"pid", 42},
                            {"host", "h"},
                            {"scenario_hash", "hash"}}));
  EXPECT_EQ(deployment_json(1, 0, {}, 0)["other_deployments"], nlohmann::json::array());
}

}  // namespace
}  // namespace otaform::orchestrator
