#include "analysis/sweep.h"

#include <gtest/gtest.h>

#include "analysis/scenarios.h"
#include "config/scenario_error.h"
#include "config/temp_dir.h"
#include "output/csv_table.h"

namespace otaform::analysis {
namespace {

using config::testing::TempDir;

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

}  // namespace
}  // namespace otaform::analysis
