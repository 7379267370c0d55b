#include "orchestrator/instant_assembler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <random>
#include <variant>
#include <vector>

#include "core/schedule.h"

namespace otaform::orchestrator {
namespace {

using Added = InstantAssembler::Added;
using Clock = InstantAssembler::Clock;
using Report = std::variant<idl::AgentReportMsg, idl::ChannelReportMsg>;

constexpr std::uint32_t kRun = 1;
constexpr int kAgents = 3;

class InstantAssemblerTest : public ::testing::Test {
 protected:
  InstantAssemblerTest() : schedule_(timing(), 1) {
    spec_.slug = "r";
    for (int i = 0; i < kAgents; ++i) {
      core::AgentSpec agent;
      agent.id = i;
      agent.displacement = core::Vec2(100.0 + i, -100.0 - i);
      spec_.agents.push_back(agent);
    }
  }

  static core::TimingSpec timing() {  // t_k = 0.1 k, K = 4
    core::TimingSpec t;
    t.T_min = t.T_max = 0.1;
    t.horizon = 0.4;
    return t;
  }

  /// Agent i at instant k: p = (i, k), th = 0.1 i + k, and the reference it held up to t_k,
  /// r = (10 i, 10 k) (r_{k-1}+ in the paper's terms).
  static idl::AgentReportMsg agent(int i, int k, std::uint32_t run = kRun) {
    idl::AgentReportMsg m;
    m.agent = i;
    m.run = run;
    m.round = static_cast<std::uint32_t>(k);
    m.t = 0.1 * k;
    m.position = core::Vec2(i, k);
    m.heading = 0.1 * i + k;
    m.reference = core::Vec2(10.0 * i, 10.0 * k);
    return m;
  }

  static idl::ChannelReportMsg channel(int k, std::string injected = "", std::uint32_t run = kRun) {
    idl::ChannelReportMsg m;
    m.run = run;
    m.round = static_cast<std::uint32_t>(k);
    m.active_links = static_cast<std::uint32_t>(k + 2);
    m.hull_excess = 0.5 * k;
    m.events = injected.empty() ? 0 : 1;
    m.injected = std::move(injected);
    m.h = idl::sparse_weights(weights(k));
    return m;
  }

  /// The H_k that channel(k) carries.
  static core::Matrix weights(int k) {
    core::Matrix h = core::Matrix::Identity(kAgents, kAgents);
    h(0, 0) = 0.5;
    h(0, 1 + k % (kAgents - 1)) = 0.5;  // tell the rounds apart
    return h;
  }

  /// Every report of the run, in the order a lockstep run produces them.
  std::vector<Report> all_reports() const {
    std::vector<Report> reports;
    for (int k = 0; k <= schedule_.rounds(); ++k) {
      for (int i = 0; i < kAgents; ++i) reports.emplace_back(agent(i, k));
      if (k < schedule_.rounds()) reports.emplace_back(channel(k));
    }
    return reports;
  }

  static void add(InstantAssembler& a, const Report& r) {
    if (const auto* m = std::get_if<idl::AgentReportMsg>(&r)) {
      a.add(*m);
    } else {
      a.add(std::get<idl::ChannelReportMsg>(r), kT0);
    }
  }

  static std::vector<AssembledInstant> drain(InstantAssembler& a) {
    std::vector<AssembledInstant> out;
    while (auto ready = a.pop_ready()) out.push_back(std::move(*ready));
    return out;
  }

  static inline const Clock::time_point kT0 = Clock::time_point() + std::chrono::hours(1);
  core::Schedule schedule_;
  core::RunSpec spec_;
};

TEST_F(InstantAssemblerTest, InstantWaitsForTheNextAgentReportsCarryingItsReference) {
  InstantAssembler a(spec_, kRun, schedule_);
  for (int i = 0; i < kAgents; ++i) EXPECT_EQ(a.add(agent(i, 0)), Added::kNew);
  EXPECT_EQ(a.add(channel(0), kT0), Added::kNew);
  EXPECT_FALSE(a.pop_ready());  // r_0+ comes with AgentReport(1)
  a.add(agent(0, 1));
  a.add(agent(1, 1));
  EXPECT_FALSE(a.pop_ready());
  a.add(agent(2, 1));
  const auto ready = a.pop_ready();
  ASSERT_TRUE(ready);
  EXPECT_FALSE(a.pop_ready());  // instant 1 needs ChannelReport(1) and AgentReport(2)
  const output::InstantRecord& rec = ready->record;
  EXPECT_EQ(rec.k, 0);
  EXPECT_DOUBLE_EQ(rec.t, 0.0);
  ASSERT_EQ(rec.agents.size(), static_cast<std::size_t>(kAgents));
  for (int i = 0; i < kAgents; ++i) {
    const auto& s = rec.agents[static_cast<std::size_t>(i)];
    EXPECT_EQ(s.position, core::Vec2(i, 0)) << i;                  // AgentReport(0)
    EXPECT_DOUBLE_EQ(s.heading, 0.1 * i) << i;                     // AgentReport(0)
    EXPECT_EQ(s.reference, core::Vec2(10.0 * i, 10.0)) << i;       // AgentReport(1)
    EXPECT_EQ(s.displacement, spec_.agents[i].displacement) << i;  // the scenario
  }
  EXPECT_EQ(core::Matrix(rec.weights), weights(0));  // H_0, from its nonzero entries
  EXPECT_EQ(rec.active_links, 2);
  EXPECT_EQ(rec.channel_events, 0);
  EXPECT_EQ(a.next_instant(), 1);
}

TEST_F(InstantAssemblerTest, LastInstantNeedsOnlyItsAgentReports) {
  InstantAssembler a(spec_, kRun, schedule_);
  for (const Report& r : all_reports()) add(a, r);
  const auto records = drain(a);
  ASSERT_EQ(records.size(), 5u);
  const output::InstantRecord& last = records.back().record;
  EXPECT_EQ(last.k, 4);
  EXPECT_DOUBLE_EQ(last.t, schedule_.t(4));
  EXPECT_EQ(last.weights.size(), 0);  // no round at t_K
  EXPECT_EQ(last.latency_ms, -1.0);
  EXPECT_EQ(last.agents[2].reference, core::Vec2(20.0, 40.0));  // its own report's
  EXPECT_TRUE(a.done());
  EXPECT_EQ(a.missing(), "");
}

TEST_F(InstantAssemblerTest, ArrivalOrderDoesNotChangeTheRecords) {
  InstantAssembler in_order(spec_, kRun, schedule_);
  for (const Report& r : all_reports()) add(in_order, r);
  const auto expected = drain(in_order);
  ASSERT_EQ(expected.size(), 5u);
  for (unsigned seed = 0; seed < 20; ++seed) {
    auto reports = all_reports();
    std::shuffle(reports.begin(), reports.end(), std::mt19937(seed));
    InstantAssembler a(spec_, kRun, schedule_);
    std::vector<AssembledInstant> got;
    for (const Report& r : reports) {
      add(a, r);
      for (auto& ready : drain(a)) got.push_back(std::move(ready));
    }
    ASSERT_EQ(got.size(), expected.size()) << "seed " << seed;
    for (std::size_t k = 0; k < got.size(); ++k) {
      const auto& g = got[k].record;
      const auto& e = expected[k].record;
      EXPECT_EQ(g.k, static_cast<int>(k)) << "seed " << seed;
      EXPECT_EQ(core::Matrix(g.weights), core::Matrix(e.weights)) << "seed " << seed << ", k " << k;
      for (std::size_t i = 0; i < g.agents.size(); ++i) {
        EXPECT_EQ(g.agents[i].position, e.agents[i].position);
        EXPECT_EQ(g.agents[i].reference, e.agents[i].reference);
      }
    }
  }
}

TEST_F(InstantAssemblerTest, LatencyRunsFromTickToChannelReport) {
  InstantAssembler a(spec_, kRun, schedule_);
  a.tick_sent(0, kT0);
  for (int i = 0; i < kAgents; ++i) a.add(agent(i, 0));
  a.add(channel(0), kT0 + std::chrono::microseconds(2500));
  for (int i = 0; i < kAgents; ++i) a.add(agent(i, 1));
  const auto ready = a.pop_ready();
  ASSERT_TRUE(ready);
  EXPECT_DOUBLE_EQ(ready->record.latency_ms, 2.5);
}

TEST_F(InstantAssemblerTest, OtherRunsRoundsOutOfRangeAndUnknownAgentsAreIgnored) {
  InstantAssembler a(spec_, kRun, schedule_);
  EXPECT_EQ(a.add(agent(0, 0, kRun + 1)), Added::kIgnored);
  EXPECT_EQ(a.add(agent(0, 5)), Added::kIgnored);  // K = 4
  EXPECT_EQ(a.add(agent(kAgents, 0)), Added::kIgnored);
  EXPECT_EQ(a.add(agent(-1, 0)), Added::kIgnored);
  EXPECT_EQ(a.add(channel(4), kT0), Added::kIgnored);  // no round at t_K
  EXPECT_EQ(a.add(channel(0, "", kRun + 1), kT0), Added::kIgnored);
  EXPECT_EQ(a.missing(), "no AgentReport(0) from any of the 3 agents");
}

TEST_F(InstantAssemblerTest, FirstReportWinsAndRecordedRoundsAreClosed) {
  InstantAssembler a(spec_, kRun, schedule_);
  for (int i = 0; i < kAgents; ++i) a.add(agent(i, 0));
  auto twin = agent(1, 0);
  twin.position = core::Vec2(99, 99);
  EXPECT_EQ(a.add(twin), Added::kDuplicate);
  EXPECT_EQ(a.add(channel(0), kT0), Added::kNew);
  EXPECT_EQ(a.add(channel(0), kT0), Added::kDuplicate);
  for (int i = 0; i < kAgents; ++i) a.add(agent(i, 1));
  const auto ready = a.pop_ready();
  ASSERT_TRUE(ready);
  EXPECT_EQ(ready->record.agents[1].position, core::Vec2(1, 0));
  EXPECT_EQ(a.add(agent(1, 0)), Added::kIgnored);  // instant 0 is written
  EXPECT_EQ(a.add(channel(0), kT0), Added::kIgnored);
}

// --- what a stalled round waits for ------------------------------------------------------------

TEST_F(InstantAssemblerTest, MissingNamesTheAgentsWithoutAReport) {
  InstantAssembler a(spec_, kRun, schedule_);
  a.add(agent(1, 0));
  EXPECT_EQ(a.missing(), "no AgentReport(0) from agent-0, agent-2");
  a.add(channel(0), kT0);  // even with the channel's report in, the agents are what is missing
  EXPECT_EQ(a.missing(), "no AgentReport(0) from agent-0, agent-2");
}

TEST_F(InstantAssemblerTest, MissingBlamesTheChannelOnlyWhenEveryAgentReportIsIn) {
  InstantAssembler a(spec_, kRun, schedule_);
  for (int i = 0; i < kAgents; ++i) a.add(agent(i, 0));
  EXPECT_EQ(a.missing(),
            "no ChannelReport(0) from the channel service (every AgentReport(0) is in)");
}

TEST_F(InstantAssemblerTest, MissingNamesAStoppedAgentAfterTheChannelReport) {
  // An agent stopped (SIGSTOP) after its AgentReport(k) and broadcast: ChannelReport(k) came,
  // Tick(k+1) went out, and its AgentReport(k+1) never does.
  InstantAssembler a(spec_, kRun, schedule_);
  for (const Report& r : all_reports()) {
    if (const auto* m = std::get_if<idl::AgentReportMsg>(&r); m && m->agent == 1 && m->round >= 3)
      continue;
    add(a, r);
  }
  EXPECT_EQ(drain(a).size(), 2u);  // instants 0 and 1; instant 2 waits for r_2+ of agent-1
  EXPECT_EQ(a.next_instant(), 2);
  EXPECT_EQ(a.missing(),
            "no AgentReport(3) from agent-1 (it carries the reference held after t_2)");
}

TEST_F(InstantAssemblerTest, MissingAtTheLastInstantNamesItsAgents) {
  InstantAssembler a(spec_, kRun, schedule_);
  for (const Report& r : all_reports()) {
    if (const auto* m = std::get_if<idl::AgentReportMsg>(&r); m && m->agent == 2 && m->round == 4)
      continue;
    add(a, r);
  }
  EXPECT_EQ(drain(a).size(), 3u);  // 0..2; instant 3 needs AgentReport(4) too
  EXPECT_EQ(a.missing(),
            "no AgentReport(4) from agent-2 (it carries the reference held after t_3)");
  a.add(agent(2, 4));
  EXPECT_EQ(drain(a).size(), 2u);
  EXPECT_TRUE(a.done());
}

// --- injections --------------------------------------------------------------------------------

TEST_F(InstantAssemblerTest, InjectionsCarryTheRoundAndTimeTheyTookEffect) {
  InstantAssembler a(spec_, kRun, schedule_);
  for (Report r : all_reports()) {
    if (auto* m = std::get_if<idl::ChannelReportMsg>(&r); m && m->round == 2) {
      m->injected =
          R"([{"issuer": "inject@h:1", "seq": 1, "event": {"coefficients": {"kind": "rayleigh"}}},)"
          R"( 7, {"issuer": "inject@h:1", "seq": 2, "event": {"leave": [1]}}])";
      m->events = 2;
    }
    add(a, r);
  }
  const auto records = drain(a);
  ASSERT_EQ(records.size(), 5u);
  EXPECT_TRUE(records[1].injections.empty());
  const nlohmann::json& applied = records[2].injections;
  ASSERT_EQ(applied.size(), 2u);  // the entry that is not an object is left out
  EXPECT_EQ(applied[0]["seq"], 1);
  EXPECT_EQ(applied[0]["applied_round"], 2);
  EXPECT_DOUBLE_EQ(applied[0]["applied_t"].get<double>(), schedule_.t(2));
  EXPECT_EQ(applied[1]["event"]["leave"][0], 1);
  EXPECT_EQ(records[2].record.channel_events, 2);
  EXPECT_EQ(a.injections(), applied);  // the run's list: every instant's, in order
}

TEST_F(InstantAssemblerTest, UnreadableInjectionRecordIsReportedNotRecorded) {
  InstantAssembler a(spec_, kRun, schedule_);
  for (int i = 0; i < kAgents; ++i) a.add(agent(i, 0));
  a.add(channel(0, "{not json"), kT0);
  for (int i = 0; i < kAgents; ++i) a.add(agent(i, 1));
  const auto ready = a.pop_ready();
  ASSERT_TRUE(ready);
  EXPECT_EQ(ready->unreadable_injections, "{not json");
  EXPECT_TRUE(ready->injections.empty());
  EXPECT_TRUE(a.injections().empty());
}

TEST_F(InstantAssemblerTest, SlotOutcomesAreCountedAndWhatTheTimelineLacksIsObserved) {
  core::ChannelEvent scheduled;  // the scenario already has agent 0 late and 1 held in round 1
  scheduled.round = 1;
  scheduled.late = {0};
  scheduled.held = {1};
  spec_.channel.timeline = {scheduled};
  InstantAssembler a(spec_, kRun, schedule_);
  for (const Report& r : all_reports()) {
    Report report = r;
    if (auto* c = std::get_if<idl::ChannelReportMsg>(&report)) {
      c->transmitters = kAgents;
      if (c->round == 1) {  // 0 by the timeline, 2 closed out at the deadline
        c->late = {0, 2};
        c->held = {1};
        c->transmitters = 1;
      }
    } else if (auto* m = std::get_if<idl::AgentReportMsg>(&report)) {
      // AgentReport(k + 1).held: round k's aggregate came too late.
      m->held =
          (m->round == 2 && (m->agent == 1 || m->agent == 2)) || (m->round == 4 && m->agent == 0);
    }
    add(a, report);
  }
  const auto records = drain(a);
  ASSERT_EQ(records.size(), 5u);
  const output::InstantRecord& one = records[1].record;
  EXPECT_EQ(one.transmitters, 1);
  EXPECT_EQ(one.late, 2);
  EXPECT_EQ(one.held, 2);  // agent 1 (scheduled, and by its own deadline too) and agent 2
  EXPECT_TRUE(one.agents[0].late);
  EXPECT_FALSE(one.agents[1].late);
  EXPECT_TRUE(one.agents[2].late);
  EXPECT_FALSE(one.agents[0].held);
  EXPECT_TRUE(one.agents[1].held);
  EXPECT_TRUE(one.agents[2].held);
  ASSERT_TRUE(records[1].observed);
  EXPECT_EQ(records[1].observed->round, 1);
  EXPECT_EQ(records[1].observed->late, std::vector<int>{2});  // 0 is in the timeline already
  EXPECT_EQ(records[1].observed->held, std::vector<int>{2});
  EXPECT_FALSE(records[1].observed->changes_channel());
  EXPECT_FALSE(records[0].observed);
  EXPECT_EQ(records[0].record.late, 0);
  EXPECT_EQ(records[0].record.held, 0);
  EXPECT_EQ(records[0].record.transmitters, kAgents);
  ASSERT_TRUE(records[3].observed);
  EXPECT_EQ(records[3].observed->held, std::vector<int>{0});
  EXPECT_TRUE(records[3].observed->late.empty());
  ASSERT_EQ(a.observed().size(), 2u);
  EXPECT_EQ(a.observed()[0].round, 1);
  EXPECT_EQ(a.observed()[1].round, 3);
  EXPECT_FALSE(records[4].observed);  // the final instant has no round
}

TEST_F(InstantAssemblerTest, AnAgentTheChannelTookOutIsNotWaitedForAndKeepsItsLastSample) {
  InstantAssembler a(spec_, kRun, schedule_);
  // Agent 2 reports instants 0 and 1, then its process is lost; the channel names it in
  // ChannelReport(3), the round from which it is out of the run.
  const std::string departure =
      R"([{"issuer": "channel", "seq": 1, "agent": 2, "cause": "no broadcast for 2.05 s",)"
      R"( "event": {"round": 3, "leave": [2]}}])";
  for (const Report& r : all_reports()) {
    if (const auto* m = std::get_if<idl::AgentReportMsg>(&r); m && m->agent == 2 && m->round > 1) {
      continue;
    }
    if (const auto* c = std::get_if<idl::ChannelReportMsg>(&r); c && c->round == 3) {
      a.add(channel(3, departure), kT0);
      continue;
    }
    add(a, r);
  }
  const auto records = drain(a);
  ASSERT_EQ(records.size(), 5u) << a.missing();
  EXPECT_TRUE(a.done());
  EXPECT_TRUE(a.departed(2));
  EXPECT_FALSE(a.departed(0));
  // Instant 1: its own report, and the reference it last reported (no AgentReport(2) came).
  EXPECT_EQ(records[1].record.agents[2].position, core::Vec2(2, 1));
  EXPECT_EQ(records[1].record.agents[2].reference, core::Vec2(20.0, 10.0));
  for (int k = 2; k <= 4; ++k) {  // frozen from then on
    EXPECT_EQ(records[k].record.agents[2].position, core::Vec2(2, 1)) << k;
    EXPECT_EQ(records[k].record.agents[1].position, core::Vec2(1, k)) << k;  // the others go on
  }
  ASSERT_EQ(a.departures().size(), 1u);
  EXPECT_EQ(a.departures()[0]["agent"], 2);
  EXPECT_EQ(a.departures()[0]["round"], 3);
  EXPECT_EQ(a.departures()[0]["cause"], "no broadcast for 2.05 s");
  // The leave is also an injection of round 3: it goes into DIR/scenario.json like one.
  ASSERT_EQ(records[3].injections.size(), 1u);
  EXPECT_EQ(records[3].injections[0]["event"]["leave"][0], 2);
}

TEST_F(InstantAssemblerTest, AnAgentTheChannelTookBackIsWaitedForAgainFromItsReturn) {
  InstantAssembler a(spec_, kRun, schedule_);
  // Agent 2 reports instants 0 and 1 and is lost; the channel names it out from round 2
  // (ChannelReport(2)) and back from round 3 (ChannelReport(3)): a new process took its place.
  const std::string out =
      R"([{"issuer": "channel", "seq": 1, "agent": 2, "cause": "no broadcast for 1.50 s",)"
      R"( "event": {"round": 2, "leave": [2]}}])";
  const std::string back =
      R"([{"issuer": "channel", "seq": 2, "agent": 2, "cause": "back: its broadcast of round 3",)"
      R"( "event": {"round": 3, "join": [2], "restore": [{"agent": 2, "state": [2, 3],)"
      R"( "reference": [20, 30]}]}}])";
  std::optional<idl::AgentReportMsg> withheld;
  for (const Report& r : all_reports()) {
    if (const auto* m = std::get_if<idl::AgentReportMsg>(&r); m && m->agent == 2) {
      if (m->round == 2) continue;  // lost
      if (m->round == 4) {          // the new process's second report comes late
        withheld = *m;
        continue;
      }
    }
    if (const auto* c = std::get_if<idl::ChannelReportMsg>(&r);
        c && (c->round == 2 || c->round == 3)) {
      a.add(channel(c->round, c->round == 2 ? out : back), kT0);
      continue;
    }
    add(a, r);
  }
  auto records = drain(a);
  // Instants 0..2 are complete without it; instant 3 waits for its AgentReport(4).
  ASSERT_EQ(records.size(), 3u) << a.missing();
  EXPECT_FALSE(a.departed(2));
  EXPECT_NE(a.missing().find("agent-2"), std::string::npos) << a.missing();
  EXPECT_EQ(records[2].record.agents[2].position, core::Vec2(2, 1));  // its last sample
  ASSERT_TRUE(withheld);
  a.add(*withheld);
  const auto rest = drain(a);
  ASSERT_EQ(rest.size(), 2u) << a.missing();
  EXPECT_TRUE(a.done());
  EXPECT_EQ(rest[0].record.agents[2].position, core::Vec2(2, 3));  // its new process's report
  ASSERT_EQ(a.departures().size(), 1u);
  ASSERT_EQ(a.returns().size(), 1u);
  EXPECT_EQ(a.returns()[0]["agent"], 2);
  EXPECT_EQ(a.returns()[0]["round"], 3);
  EXPECT_EQ(a.returns()[0]["cause"], "back: its broadcast of round 3");
  ASSERT_EQ(rest[0].injections.size(), 1u);  // the return goes into DIR/scenario.json
  EXPECT_EQ(rest[0].injections[0]["event"]["restore"][0]["state"][1], 3);
}

TEST_F(InstantAssemblerTest, OnlyTheChannelsDeparturesCount) {
  InstantAssembler a(spec_, kRun, schedule_);
  // An injected leave (otaform inject) takes an agent out of the channel, not out of the run: its
  // process still reports, and the instants wait for it.
  for (int i = 0; i < kAgents; ++i) a.add(agent(i, 0));
  a.add(channel(0, R"([{"issuer": "inject-1", "seq": 1, "event": {"round": 0, "leave": [2]}}])"),
        kT0);
  a.add(agent(0, 1));
  a.add(agent(1, 1));
  EXPECT_FALSE(a.pop_ready());
  EXPECT_FALSE(a.departed(2));
  EXPECT_TRUE(a.departures().empty());
}

TEST_F(InstantAssemblerTest, TakeReportRejectsWhatIsInvalidAndSaysWhenARoundIsComplete) {
  InstantAssembler a(spec_, kRun, schedule_);
  const idl::ReceiveContext context{kAgents, {kRun, 0}, -1};
  idl::AgentReportMsg nan = agent(0, 0);
  nan.position.x() = std::nan("");

  const ReportIntake rejected = take_report(nan, a, context, kT0);

  ASSERT_TRUE(rejected.rejected);
  EXPECT_EQ(rejected.rejected->rfind("agent report: AgentReport.", 0), 0u) << *rejected.rejected;
  EXPECT_FALSE(rejected.completes);
  for (int i = 0; i < kAgents; ++i) {
    const ReportIntake taken = take_report(agent(i, 0), a, context, kT0);
    EXPECT_FALSE(taken.rejected) << *taken.rejected;
    EXPECT_FALSE(taken.completes);
  }
  const ReportIntake complete = take_report(channel(0), a, context, kT0);
  EXPECT_FALSE(complete.rejected);
  EXPECT_EQ(complete.completes, 0);
  EXPECT_FALSE(take_report(channel(0), a, context, kT0).completes);  // a duplicate completes none
  idl::ChannelReportMsg stray = channel(1);
  stray.round = 1000;
  const ReportIntake beyond = take_report(stray, a, context, kT0);
  EXPECT_FALSE(beyond.rejected);  // well-formed: the assembler ignores a round out of the run
  EXPECT_FALSE(beyond.completes);
  idl::ChannelReportMsg bad = channel(1);
  bad.hull_excess = std::nan("");
  const ReportIntake malformed = take_report(bad, a, context, kT0);
  ASSERT_TRUE(malformed.rejected);
  EXPECT_EQ(malformed.rejected->rfind("channel report: ", 0), 0u) << *malformed.rejected;
}

}  // namespace
}  // namespace otaform::orchestrator
