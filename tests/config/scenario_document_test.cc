#include "config/scenario_document.h"

#include <gtest/gtest.h>

#include "config/scenario_loader.h"
#include "scenario_samples.h"

namespace otaform::config {
namespace {

using nlohmann::json;

TEST(ResolvedDocument, LoadsBackToTheSameRuns) {
  const core::Scenario paper =
      load_scenario(std::filesystem::path(OTAFORM_REPO_DIR) / "scenarios/paper.json");

  const json document = resolved_document(paper);
  const core::Scenario again = parse_scenario(document, "/");

  EXPECT_EQ(resolved_document(again), document);
  EXPECT_EQ(again.hash, paper.hash);
}

TEST(ResolvedDocument, WritesEveryAgentExplicitly) {
  const core::Scenario scenario = parse_scenario(testing::generator_scenario(), ".");

  const json run = run_document(scenario.runs.at(0));

  ASSERT_TRUE(run.at("agents").is_array());
  EXPECT_EQ(run["agents"].size(), 4u);
  EXPECT_EQ(run["agents"][2]["dynamics"]["model"], "unicycle");
  EXPECT_EQ(run["agents"][2]["dynamics"]["kappa"], 0.9);
  EXPECT_EQ(run["integrator"], json::parse(R"({"method": "rk4", "dt": 0.001})"));
  EXPECT_EQ(run["channel"]["topology"], json::parse(R"({"kind": "erdos_renyi", "p": 0.2})"));
}

TEST(MergeDiff, IsUndoneByMergePatch) {
  const json source = json::parse(R"({"a": 1, "b": {"c": 2, "d": [1, 2]}, "e": "x"})");
  const json target = json::parse(R"({"a": 1, "b": {"c": 3, "d": [1]}, "f": {"g": true}})");

  const json patch = merge_diff(source, target);
  json patched = source;
  patched.merge_patch(patch);

  EXPECT_EQ(patched, target);
  EXPECT_EQ(patch, json::parse(R"({"b": {"c": 3, "d": [1]}, "e": null, "f": {"g": true}})"));
}

}  // namespace
}  // namespace otaform::config
