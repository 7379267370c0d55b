#include "analysis/report.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "config/temp_dir.h"

namespace otaform::analysis {
namespace {

TEST(Base64, MatchesRfc4648Vectors) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foob"), "Zm9vYg==");
  EXPECT_EQ(base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\x00\x10", 3)), "/wAQ");
}

TEST(Report, IsSelfContainedAndWordsResultsHonestly) {
  config::testing::TempDir tmp;
  tmp.write("mse.png", "\x89PNG fake");
  const nlohmann::json summary = nlohmann::json::parse(R"({
    "scenario": "s", "mode": "sim", "seed": 1, "scenario_hash": "h",
    "runs": [{"label": "a <run>", "slug": "a", "outcome": "diverging", "mse_initial": 1,
              "mse_final": 1e30, "decay_rate": 2, "rounds": 3,
              "transmissions": {"ota": 9, "node_to_node": 12},
              "theory": {"theorem1": {"status": "not certified", "T_star": null, "T_min": 0.1,
                                      "L": 1, "mu": 0, "reason": "no window mixes"},
                         "theorem2": {"status": "not certified", "min_margin": -1,
                                      "rounds_holding": 0, "rounds": 3, "sigma_min": 0.5,
                                      "L": 1, "bound": 0, "agent_max_sigma_beta": [1]},
                         "mixing": {"curve": []},
                         "tracking": {"agents": [{"agent": 0, "C": 1, "lambda": 1,
                                                  "source": "closed_form"}]}}}]})");
  write_report(tmp.path(), summary);
  std::ifstream f(tmp.path() / "report.html");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string html = ss.str();
  EXPECT_NE(html.find("data:image/png;base64," + base64("\x89PNG fake")), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos);  // nothing fetched from anywhere
  EXPECT_NE(html.find("a &lt;run&gt;"), std::string::npos);
  EXPECT_NE(html.find("not certified"), std::string::npos);
  EXPECT_EQ(html.find("diverges"), std::string::npos);  // a failed bound is never "diverges"
}

/// The report of one analyzed run with `extra` fields merged into its summary entry.
std::string report_with(const nlohmann::json& extra) {
  config::testing::TempDir tmp;
  nlohmann::json run = nlohmann::json::parse(R"({
    "label": "r", "slug": "r", "outcome": "converging", "mse_initial": 1, "mse_final": 0.1,
    "decay_rate": -1, "rounds": 3, "transmissions": {"ota": 9, "node_to_node": 12},
    "theory": {"theorem1": {"status": "not certified", "T_star": null, "T_min": 0.1, "L": 1,
                            "mu": 0, "reason": "no window mixes"},
               "theorem2": {"status": "not certified", "min_margin": -1, "rounds_holding": 0,
                            "rounds": 3, "sigma_min": 0.5, "L": 1, "bound": 0,
                            "agent_max_sigma_beta": [1]},
               "mixing": {"curve": []},
               "tracking": {"agents": [{"agent": 0, "C": 1, "lambda": 1,
                                        "source": "closed_form"}]}}})");
  run.update(extra);
  write_report(tmp.path(), {{"scenario", "s"}, {"mode", "run"}, {"runs", {run}}});
  std::ifstream f(tmp.path() / "report.html");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(Report, SaysWhetherAggregatesStayedInTheConvexHull) {
  EXPECT_NE(report_with({{"hull_excess_max", 1.1e-15}})
                .find("Every aggregate was a convex "
                      "combination"),
            std::string::npos);
  const std::string broken = report_with({{"hull_excess_max", 0.87}});
  EXPECT_NE(broken.find("Aggregates left the convex hull</b> of what their receivers heard, by up "
                        "to 0.87 m"),
            std::string::npos);
  EXPECT_EQ(broken.find("Every aggregate"), std::string::npos);
}

TEST(Report, ListsTheInjectionsWithTheRoundsTheyTookEffect) {
  const std::string html = report_with(nlohmann::json::parse(R"({
    "channel_events": 2,
    "injections": [{"issuer": "vm/inject-7", "seq": 1, "applied_round": 131, "applied_t": 13.1,
                    "event": {"round": 131, "leave": [3]}}]})"));
  EXPECT_NE(html.find("2 channel events took effect (1 injected while it ran)"), std::string::npos);
  EXPECT_NE(html.find("round 131 (t = 13.1 s)"), std::string::npos);
  EXPECT_NE(html.find("vm/inject-7"), std::string::npos);
  EXPECT_EQ(report_with(nlohmann::json::object()).find("channel event"),
            std::string::npos);  // older summaries
}

TEST(Report, SaysWhatTheRadioClippedAndCouldNotDecode) {
  const std::string html = report_with(nlohmann::json::parse(
      R"({"clipped_transmissions": 14, "unnormalized_receptions": 1, "duplex_groups": 2})"));
  EXPECT_NE(html.find("Over the radio: 14 component transmissions clipped by the power budget, 1 "
                      "reception with a normalization power too low to decode (held); half "
                      "duplex in 2 groups, 6 slots a round"),
            std::string::npos)
      << html;
  EXPECT_EQ(report_with(nlohmann::json::parse(R"({"unnormalized_receptions": 0})"))
                .find("Over the radio"),
            std::string::npos);
}

TEST(Report, ShowsTheClockItsJitterAndWhatMissedItsSlot) {
  const std::string html = report_with(nlohmann::json::parse(R"({
    "clock": "deadline", "real_time_factor": 10,
    "tick_jitter_ms": {"p50": 0.25, "p90": 0.5, "p99": 1.5, "max": 2.75, "samples": 301},
    "late_broadcasts": 12, "held_references": 1, "deadline_miss_rate": 0.0067,
    "agents": [{"agent": 0, "slots_missed": 12, "references_held": 0},
               {"agent": 1, "slots_missed": 0, "references_held": 1}]})"));
  EXPECT_NE(html.find("Clock <b>deadline</b> at 10 &times; real time: ticks went out 0.25 ms "
                      "(p50), 1.5 ms (p99), 2.75 ms (max) after they were due."),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("<b>12 broadcasts missed their slot</b> (deadline-miss rate 0.0067) and 1 "
                      "reference was held"),
            std::string::npos);
  EXPECT_NE(html.find("<tr><td>0</td><td class=n>12</td><td class=n>0</td></tr>"),
            std::string::npos);
  const std::string clean = report_with(nlohmann::json::parse(
      R"({"clock": "deadline", "late_broadcasts": 0, "held_references": 0})"));
  EXPECT_NE(clean.find("Every broadcast made its slot"), std::string::npos);
  const std::string lockstep = report_with(nlohmann::json::object());
  EXPECT_EQ(lockstep.find("made its slot"), std::string::npos);
  EXPECT_EQ(lockstep.find("missed their slot"), std::string::npos);
  EXPECT_EQ(lockstep.find("Clock <b>"), std::string::npos);
}

}  // namespace
}  // namespace otaform::analysis
