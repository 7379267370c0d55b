#include "analysis/sweep.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "analysis/scenarios.h"
#include "config/limits.h"
#include "config/scenario_error.h"
#include "config/temp_dir.h"
#include "output/csv_table.h"

namespace otaform::analysis {
namespace {

using config::testing::TempDir;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

std::filesystem::path write_sweep(const TempDir& tmp, nlohmann::json axes) {
  tmp.write_json("scenario.json", testing::straight_line_scenario());
  return tmp.write_json("sweep.json", {{"name", "tiny"},
                                       {"scenario", "scenario.json"},
                                       {"run", "straight"},
                                       {"axes", std::move(axes)},
                                       {"seeds", {1, 2}}});
}

TEST(LoadSweep, BuildsTheGridTimesSeedsWithTheFieldsSet) {
  TempDir tmp;
  const auto spec =
      load_sweep(write_sweep(tmp, {{{"path", "timing/T"}, {"values", {0.5, 1.0}}},
                                   {{"path", "agents/dynamics/k"}, {"values", {1.0, 2.0, 4.0}}}}));
  ASSERT_EQ(spec.points.size(), 12u);    // 2 x 3 x 2 seeds
  const SweepPoint& p = spec.points[7];  // T = 1 (axis 1 slowest), k = 1, seed 2
  EXPECT_EQ(p.values, (std::vector<double>{1.0, 1.0}));
  EXPECT_EQ(p.seed, 2u);
  EXPECT_EQ(p.run.timing.T_min, 1.0);
  EXPECT_EQ(std::get<core::SingleIntegratorParams>(p.run.agents[0].dynamics).k, 1.0);
}

TEST(LoadSweep, ANumberOnThePathBecomesAnObject) {
  TempDir tmp;
  nlohmann::json scenario = testing::straight_line_scenario();
  scenario["base"]["agents"]["dynamics"] = {{"model", "unicycle"}, {"gamma", 2}, {"mu", 0}};
  tmp.write_json("unicycle.json", scenario);
  const auto file = tmp.write_json(
      "sweep.json", {{"name", "u"},
                     {"scenario", "unicycle.json"},
                     {"axes", {{{"path", "agents/dynamics/mu/over_T"}, {"values", {1.0}}}}}});
  const auto spec = load_sweep(file);
  ASSERT_EQ(spec.points.size(), 1u);  // seeds default to [1]
  // mu = 0 turned into {"over_T": 1}: mu = 1 / T = 2.
  EXPECT_DOUBLE_EQ(std::get<core::UnicycleParams>(spec.points[0].run.agents[0].dynamics).law.mu,
                   2.0);
}

TEST(LoadSweep, InvalidPointIsRejectedUpFront) {
  TempDir tmp;
  EXPECT_THROW(load_sweep(write_sweep(tmp, {{{"path", "timing/T"}, {"values", {-1.0}}}})),
               config::ScenarioError);
  EXPECT_THROW(
      load_sweep(write_sweep(tmp, {{{"path", "timing/T"}, {"values", nlohmann::json::array()}}})),
      config::ScenarioError);
}

/// load_sweep's refusal of a sweep file with `change` applied to a valid one; "<no error>".
std::string sweep_error(const std::function<void(nlohmann::json&)>& change) {
  TempDir tmp;
  tmp.write_json("scenario.json", testing::straight_line_scenario());
  nlohmann::json doc = {{"name", "tiny"},
                        {"scenario", "scenario.json"},
                        {"run", "straight"},
                        {"axes", {{{"path", "timing/T"}, {"values", {0.5, 1.0}}}}},
                        {"seeds", {1, 2}}};
  change(doc);
  try {
    load_sweep(tmp.write_json("sweep.json", doc));
  } catch (const config::ScenarioError& e) {
    return e.what();
  }
  return "<no error>";
}

std::string path_of(int members) {
  std::string path = "timing";
  for (int m = 1; m < members; ++m) path += "/a";
  return path;
}

TEST(LoadSweep, AnAxisPathIsBoundedByTheScenarioNestingLimit) {
  // 20000 members built a document 20000 deep past the 64-level reader: SIGSEGV in the schema's
  // default filling.
  const std::string deep = sweep_error([](auto& d) { d["axes"][0]["path"] = path_of(20000); });
  EXPECT_THAT(deep, StartsWith("axes[0].path = \"timing/a/a/a"));
  EXPECT_THAT(deep, HasSubstr("expected at most 63 '/'-separated members (a scenario nests at "
                              "most 64 levels of objects)"));
  EXPECT_LT(deep.size(), 300u);
  EXPECT_THAT(sweep_error([](auto& d) { d["axes"][0]["path"] = path_of(64); }),
              HasSubstr("expected at most 63 '/'-separated members"));
  // 63 members reach the scenario's own checks (no field timing.a).
  const std::string at_limit = sweep_error([](auto& d) { d["axes"][0]["path"] = path_of(63); });
  EXPECT_THAT(at_limit, Not(HasSubstr("'/'-separated members"))) << at_limit;
  EXPECT_THAT(at_limit, HasSubstr("timing"));
  EXPECT_THAT(sweep_error([](auto& d) { d["axes"][0]["path"] = "///"; }),
              HasSubstr("axes[0].path = \"///\", expected '/'-separated members"));
}

TEST(LoadSweep, PointsBeyondTheLimitAreRefusedBeforeAnyIsResolved) {
  const auto start = std::chrono::steady_clock::now();
  const std::string error = sweep_error([](auto& d) {
    d["axes"] = {{{"path", "timing/T"}, {"values", std::vector<double>(10000, 0.5)}},
                 {{"path", "agents/dynamics/k"}, {"values", std::vector<double>(10000, 1.0)}}};
  });
  EXPECT_EQ(error,
            "axes: expected at most 100000 points (grid cells x seeds, docs/limits.md), the "
            "sweep has 10000 x 10000 values x 2 seeds = 200000000 points");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  EXPECT_THAT(sweep_error([](auto& d) {
                d["axes"] = {{{"path", "timing/T"}, {"values", std::vector<double>(50001, 0.5)}}};
              }),
              HasSubstr("50001 values x 2 seeds = 100002 points"));
  EXPECT_EQ(config::kMaxSweepPoints, 100000);
}

TEST(LoadSweep, LabelsAreBoundedLikeRunLabels) {
  EXPECT_THAT(sweep_error([](auto& d) { d["axes"][0]["label"] = std::string(201, 'x'); }),
              HasSubstr("axes[0].label = \"xxx"));
  EXPECT_THAT(sweep_error([](auto& d) { d["axes"][0]["label"] = std::string(201, 'x'); }),
              HasSubstr("expected a string of at most 200 characters"));
  EXPECT_EQ(sweep_error([](auto& d) { d["axes"][0]["label"] = std::string(200, 'x'); }),
            "<no error>");
  EXPECT_THAT(sweep_error([](auto& d) {
                d["marks"] = {{{"label", std::string(100000, 'm')}, {"at", {0.5}}}};
              }),
              HasSubstr("marks[0].label = \"mmm"));
  EXPECT_EQ(sweep_error([](auto& d) {
              d["marks"] = {{{"label", "run 1"}, {"at", {0.5}}}};
            }),
            "<no error>");
}

TEST(LoadSweep, FieldsOfTheWrongTypeAreNamed) {
  // Each was a raw nlohmann type_error (or silently taken).
  EXPECT_EQ(sweep_error([](auto& d) { d["name"] = 7; }), "name = 7, expected a string");
  EXPECT_EQ(sweep_error([](auto& d) { d["run"] = 7; }), "run = 7, expected a string");
  EXPECT_EQ(sweep_error([](auto& d) { d["axes"][0]["label"] = 7; }),
            "axes[0].label = 7, expected a string of at most 200 characters");
  EXPECT_EQ(sweep_error([](auto& d) { d["axes"][0]["scale"] = 7; }),
            "axes[0].scale = 7, expected a string");
  EXPECT_EQ(sweep_error([](auto& d) { d["seeds"] = nlohmann::json::array(); }),
            "seeds = [], expected a non-empty array of non-negative integers");
  EXPECT_EQ(sweep_error([](auto& d) {
              d["seeds"] = {1, -2};
            }),
            "seeds[1] = -2, expected a non-negative integer");
  EXPECT_THAT(sweep_error([](auto& d) { d["marks"] = {7}; }),
              HasSubstr("marks[0] = 7, expected an object {\"label\", \"at\": [x]}"));
  EXPECT_THAT(sweep_error([](auto& d) {
                d["marks"] = {{{"at", {1, 2}}}};
              }),
              HasSubstr("marks[0].at = [1,2], expected an object"));
  EXPECT_EQ(sweep_error([](auto& d) {
              d["marks"] = {{{"at", {"x"}}}};
            }),
            "marks[0].at[0] = \"x\", expected a number");
  EXPECT_EQ(sweep_error([](auto& d) { d = nlohmann::json::array(); }),
            "(top level) = [], expected a sweep: an object {\"scenario\", \"axes\"}");
  // A scenario path too long for the file system is named as the field, not a filesystem_error.
  EXPECT_THAT(sweep_error([](auto& d) { d["scenario"] = std::string(300, 's') + ".json"; }),
              HasSubstr("scenario = \"sss"));
  EXPECT_THAT(sweep_error([](auto& d) { d["scenario"] = std::string(300, 's') + ".json"; }),
              HasSubstr("(cannot open the file (File name too long))"));
  // A scenario whose runs are not objects: refused as not naming the run (type_error before).
  EXPECT_EQ(sweep_error([](auto& d) { d["run"] = "nowhere"; }),
            "run = \"nowhere\", expected the slug of a run of the scenario");
}

TEST(RunSweep, ThreadsGiveTheSameRowsAsOneThread) {
  TempDir tmp;
  const auto spec =
      load_sweep(write_sweep(tmp, {{{"path", "timing/T"}, {"values", {0.2, 0.5}}, {"scale", "log"}},
                                   {{"path", "agents/dynamics/k"}, {"values", {1.0, 5.0}}}}));
  const auto one = run_sweep(spec, tmp.path() / "one", 1, false);
  int calls = 0;
  const auto two = run_sweep(spec, tmp.path() / "two", 2, false, [&](int, int) { ++calls; });
  EXPECT_EQ(calls, 8);
  ASSERT_EQ(one.rows.size(), 8u);
  for (std::size_t i = 0; i < one.rows.size(); ++i) {
    EXPECT_EQ(one.rows[i].error, "");
    EXPECT_EQ(one.rows[i].outcome, "converging");
    EXPECT_EQ(one.rows[i].mse_final, two.rows[i].mse_final);
    EXPECT_EQ(one.rows[i].t_star, two.rows[i].t_star);
  }
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "two" / "points"));
  write_sweep_csv(tmp.path() / "two", spec, two);
  output::CsvTable csv;
  ASSERT_EQ(csv.read(tmp.path() / "two" / "sweep.csv"), "");
  EXPECT_EQ(csv.rows().size(), 8u);
  EXPECT_GE(csv.column("agents/dynamics/k"), 0);
  EXPECT_GE(csv.column("theorem1_T_star"), 0);
}

TEST(LoadSweep, AnIntegralAxisValueSetsAnIntegerField) {
  TempDir tmp;
  nlohmann::json scenario = testing::straight_line_scenario();
  scenario["base"]["channel"]["duplex"] = {{"groups", 1}};
  tmp.write_json("scenario.json", scenario);
  const auto file = tmp.write_json(
      "sweep.json", {{"name", "g"},
                     {"scenario", "scenario.json"},
                     {"axes", {{{"path", "channel/duplex/groups"}, {"values", {1, 2, 3}}}}}});
  const auto spec = load_sweep(file);
  ASSERT_EQ(spec.points.size(), 3u);
  EXPECT_EQ(spec.points[2].run.channel.duplex.groups, 3);
}

TEST(LoadSweep, TheMetricIsTheDecayRateOrTheFloor) {
  TempDir tmp;
  tmp.write_json("scenario.json", testing::straight_line_scenario());
  nlohmann::json doc = {{"scenario", "scenario.json"},
                        {"axes", {{{"path", "timing/T"}, {"values", {0.5}}}}}};
  EXPECT_EQ(load_sweep(tmp.write_json("a.json", doc)).metric, "decay_rate");
  doc["metric"] = "floor";
  EXPECT_EQ(load_sweep(tmp.write_json("b.json", doc)).metric, "floor");
  doc["metric"] = "mse";
  try {
    load_sweep(tmp.write_json("c.json", doc));
    ADD_FAILURE() << "an unknown metric was taken";
  } catch (const config::ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), "metric = \"mse\", expected \"decay_rate\" or \"floor\"");
  }
}

TEST(RunSweep, AFloorSweepMeasuresAndPredictsTheNoiseFloorAndDrawsIt) {
  // Single integrators over a radio with noise: the predicted floor is within 2x of the
  // measured one, the floor falls with the SNR, and without noise there is no prediction.
  TempDir tmp;
  nlohmann::json scenario = testing::straight_line_scenario();
  scenario["base"]["timing"] = {{"T", 0.1}, {"horizon", 20}};
  scenario["base"]["integrator"]["dt"] = 0.01;
  scenario["base"]["channel"]["topology"] = {{"kind", "erdos_renyi"}, {"p", 0.5}};
  scenario["base"]["channel"]["radio"] = {
      {"power", 1}, {"range", {{"half_width", 10}}}, {"min_power", 0.1}};
  scenario["base"]["channel"]["impairments"] = {{"noise", {{"snr_db", 20}}}};
  tmp.write_json("scenario.json", scenario);
  const auto file = tmp.write_json(
      "sweep.json", {{"name", "floor"},
                     {"scenario", "scenario.json"},
                     {"run", "straight"},
                     {"metric", "floor"},
                     {"axes",
                      {{{"path", "channel/impairments/noise/snr_db"}, {"values", {15, 25}}},
                       {{"path", "channel/radio/range/half_width"}, {"values", {5, 10}}}}},
                     {"seeds", {1, 2}}});
  const SweepSpec spec = load_sweep(file);
  const SweepResult result = run_sweep(spec, tmp.path() / "out", 2, false);
  ASSERT_EQ(result.rows.size(), 8u);
  for (const SweepRow& r : result.rows) {
    ASSERT_EQ(r.error, "");
    EXPECT_GT(r.mse_floor, 0.0);
    const double ratio = r.mse_floor / r.mse_floor_predicted;
    EXPECT_GT(ratio, 0.5) << "SNR " << r.values[0] << " half-width " << r.values[1];
    EXPECT_LT(ratio, 2.0) << "SNR " << r.values[0] << " half-width " << r.values[1];
  }
  // Rows: SNR 15 then 25 (axis 1 slowest), half-width 5 then 10, two seeds each.
  EXPECT_GT(result.rows[0].mse_floor, 10.0 * result.rows[4].mse_floor) << "10 dB is 100x";
  EXPECT_GT(result.rows[2].mse_floor, 2.0 * result.rows[0].mse_floor) << "twice the range";
  write_sweep_csv(tmp.path() / "out", spec, result);
  output::CsvTable csv;
  ASSERT_EQ(csv.read(tmp.path() / "out" / "sweep.csv"), "");
  EXPECT_GE(csv.column("mse_floor"), 0);
  EXPECT_GE(csv.column("mse_floor_predicted"), 0);
  EXPECT_EQ(plot_heatmap(tmp.path() / "out", spec, result), "");
  EXPECT_EQ(plot_floor(tmp.path() / "out", spec, result), "");
  EXPECT_TRUE(std::filesystem::exists(tmp.path() / "out" / "floor.png"));
  EXPECT_TRUE(std::filesystem::exists(tmp.path() / "out" / "heatmap.png"));
}

TEST(RunSweep, WithoutNoiseThereIsNoPredictedFloorAndNoFloorFigure) {
  TempDir tmp;
  const auto spec = load_sweep(write_sweep(tmp, {{{"path", "timing/T"}, {"values", {0.5}}}}));
  const auto result = run_sweep(spec, tmp.path() / "out", 1, false);
  ASSERT_EQ(result.rows.size(), 2u);
  EXPECT_TRUE(std::isnan(result.rows[0].mse_floor_predicted));
  EXPECT_GE(result.rows[0].mse_floor, 0.0);
  EXPECT_EQ(plot_floor(tmp.path() / "out", spec, result), "");
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "out" / "floor.png"));
}

}  // namespace
}  // namespace otaform::analysis
