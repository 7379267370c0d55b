// Scenario files with the differential-drive and car-like platforms, and
// scenarios/heterogeneous.json.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <variant>
#include <vector>

#include "config/scenario_document.h"
#include "config/scenario_loader.h"
#include "core/channel_round.h"
#include "core/formation_agent.h"
#include "core/metrics.h"
#include "core/outcome.h"
#include "core/schedule.h"
#include "core/swarm_run.h"
#include "core/wmac.h"
#include "scenario_samples.h"

namespace otaform::config {
namespace {

using nlohmann::json;
using testing::error_of;
using testing::explicit_scenario;
using testing::generator_scenario;

const std::filesystem::path kHeterogeneous =
    std::filesystem::path(OTAFORM_REPO_DIR) / "scenarios/heterogeneous.json";

/// The generator scenario with `dynamics` for every agent.
json generated_with(const json& dynamics) {
  json doc = generator_scenario();
  doc["base"]["agents"]["dynamics"] = dynamics;
  return doc;
}

/// The explicit scenario with the agent of id 3 (list entry 2) given `dynamics`.
json listed_with(const json& dynamics) {
  json doc = explicit_scenario();
  doc["base"]["agents"][2]["dynamics"] = dynamics;
  return doc;
}

TEST(Platforms, DifferentialDriveTakesTheLawAndWheelParameters) {
  const json dynamics = json::parse(R"({"model": "differential_drive", "gamma": 3, "mu": 0.5,
      "kappa": 0.7, "wheel_radius": 0.05, "axle_length": 0.3, "max_wheel_speed": 12})");

  const core::Scenario scenario = parse_scenario(listed_with(dynamics), ".");

  const auto& p = std::get<core::DifferentialDriveParams>(scenario.runs[0].agents[3].dynamics);
  EXPECT_EQ(p.law.gamma, 3.0);
  EXPECT_EQ(p.law.mu, 0.5);
  EXPECT_EQ(p.law.kappa, 0.7);
  EXPECT_EQ(p.wheel_radius, 0.05);
  EXPECT_EQ(p.axle_length, 0.3);
  EXPECT_EQ(p.max_wheel_speed, 12.0);
}

TEST(Platforms, OmittedPlatformFieldsTakeTheSchemaDefaultsWhichAreCoreDefaults) {
  const core::Scenario dd = parse_scenario(listed_with({{"model", "differential_drive"}}), ".");
  const core::Scenario car = parse_scenario(listed_with({{"model", "car_like"}}), ".");

  const auto& d = std::get<core::DifferentialDriveParams>(dd.runs[0].agents[3].dynamics);
  const core::DifferentialDriveParams dd_defaults;
  EXPECT_EQ(d.law.gamma, dd_defaults.law.gamma);
  EXPECT_EQ(d.law.mu, dd_defaults.law.mu);
  EXPECT_EQ(d.law.kappa, dd_defaults.law.kappa);
  EXPECT_EQ(d.wheel_radius, dd_defaults.wheel_radius);
  EXPECT_EQ(d.axle_length, dd_defaults.axle_length);
  EXPECT_EQ(d.max_wheel_speed, dd_defaults.max_wheel_speed);
  const auto& c = std::get<core::CarLikeParams>(car.runs[0].agents[3].dynamics);
  const core::CarLikeParams car_defaults;
  EXPECT_EQ(c.gamma, car_defaults.gamma);
  EXPECT_EQ(c.wheelbase, car_defaults.wheelbase);
  EXPECT_EQ(c.max_steering, car_defaults.max_steering);
}

TEST(Platforms, GeneratorsDrawPlatformParametersPerAgent) {
  const json dynamics = json::parse(R"({"model": "car_like", "gamma": {"uniform": [1, 2]},
      "wheelbase": {"uniform": [0.3, 0.6]}, "max_steering": 0.5})");

  const core::Scenario scenario = parse_scenario(generated_with(dynamics), ".");

  const auto& agents = scenario.runs[0].agents;
  const auto& first = std::get<core::CarLikeParams>(agents[0].dynamics);
  const auto& second = std::get<core::CarLikeParams>(agents[1].dynamics);
  EXPECT_NE(first.wheelbase, second.wheelbase);
  EXPECT_NE(first.gamma, second.gamma);
  for (const auto& agent : agents) {
    const auto& p = std::get<core::CarLikeParams>(agent.dynamics);
    EXPECT_GE(p.wheelbase, 0.3);
    EXPECT_LT(p.wheelbase, 0.6);
    EXPECT_EQ(p.max_steering, 0.5);
  }
}

TEST(Platforms, ResolvedDocumentLoadsBackToTheSameAgents) {
  const json dynamics = json::parse(R"({"model": "differential_drive",
      "max_wheel_speed": {"uniform": [5, 10]}})");
  const core::Scenario scenario = parse_scenario(generated_with(dynamics), ".");

  const core::Scenario again = parse_scenario(resolved_document(scenario), ".");

  EXPECT_EQ(again.hash, scenario.hash);
  EXPECT_TRUE(core::same_system(again.runs[0], scenario.runs[0]));
}

TEST(PlatformErrors, BadPlatformParametersNameThePathAndTheRange) {
  EXPECT_EQ(
      error_of([] {
        parse_scenario(listed_with({{"model", "differential_drive"}, {"wheel_radius", 0}}), ".");
      }),
      "base.agents[2].dynamics.wheel_radius = 0, expected wheel_radius > 0 (m)");
  EXPECT_EQ(error_of([] {
              parse_scenario(listed_with({{"model", "differential_drive"}, {"kappa", 1}}), ".");
            }),
            "base.agents[2].dynamics.kappa = 1, expected 0 < kappa < 1");
  EXPECT_EQ(error_of([] {
              parse_scenario(listed_with({{"model", "car_like"}, {"max_steering", 1.6}}), ".");
            }),
            "base.agents[2].dynamics.max_steering = 1.6, expected 0 < max_steering < pi/2 (rad)");
  EXPECT_EQ(error_of([] {
              parse_scenario(generated_with({{"model", "car_like"}, {"wheelbase", -0.5}}), ".");
            }),
            "base.agents.dynamics.wheelbase = -0.5, expected wheelbase > 0 (m)");
}

TEST(PlatformErrors, DrawnPlatformValueOutOfRangeNamesTheAgent) {
  const json dynamics =
      json::parse(R"({"model": "differential_drive", "max_wheel_speed": {"uniform": [-2, -1]}})");

  EXPECT_THAT(error_of([&] { parse_scenario(generated_with(dynamics), "."); }),
              ::testing::MatchesRegex("base\\.agents\\[0\\]\\.dynamics\\.max_wheel_speed = "
                                      "-1\\.[0-9]+, expected max_wheel_speed > 0 \\(rad/s\\) "
                                      "\\(a value drawn .*\\)"));
}

TEST(PlatformErrors, ParametersOfAnotherModelAreRejected) {
  EXPECT_THAT(error_of([] {
                parse_scenario(listed_with({{"model", "car_like"}, {"kappa", 0.5}}), ".");
              }),
              ::testing::StartsWith("base.agents[2].dynamics: unknown field 'kappa'"));
  EXPECT_THAT(
      error_of([] {
        parse_scenario(listed_with({{"model", "differential_drive"}, {"wheelbase", 1}}), ".");
      }),
      ::testing::StartsWith("base.agents[2].dynamics: unknown field 'wheelbase'"));
}

TEST(HeterogeneousScenario, MixesTheFourPlatformsInOneFormation) {
  const core::Scenario scenario = load_scenario(kHeterogeneous);

  ASSERT_EQ(scenario.runs.size(), 1u);
  const auto& agents = scenario.runs[0].agents;
  int counts[std::variant_size_v<core::DynamicsSpec>] = {};
  for (const auto& agent : agents) ++counts[agent.dynamics.index()];
  EXPECT_EQ(agents.size(), 8u);
  EXPECT_GE(counts[0], 1);  // single_integrator
  EXPECT_GE(counts[1], 1);  // unicycle
  EXPECT_GE(counts[3], 1);  // differential_drive
  EXPECT_GE(counts[4], 1);  // car_like
}

/// MSE_k of the run, stepped by the simulator's round driver (core::SwarmRun).
std::vector<double> simulate_mse(const core::RunSpec& run, std::vector<double>& times) {
  core::SwarmRun swarm(run);
  std::vector<double> mse;
  for (int k = 0;; ++k) {
    std::vector<core::Vec2> shifted;
    for (const auto& a : swarm.agents()) shifted.push_back(a.shifted_position());
    times.push_back(swarm.schedule().t(k));
    mse.push_back(core::formation_mse(shifted));
    if (k == swarm.rounds()) break;
    swarm.exchange(k);
    swarm.flow(k);
  }
  return mse;
}

TEST(HeterogeneousScenario, ReachesItsFormation) {
  const core::Scenario scenario = load_scenario(kHeterogeneous);
  std::vector<double> times;

  const std::vector<double> mse = simulate_mse(scenario.runs[0], times);

  EXPECT_EQ(core::classify_outcome(times, mse), core::Outcome::kConverging);
  EXPECT_LT(mse.back(), 1e-6 * mse.front());
}

}  // namespace
}  // namespace otaform::config
