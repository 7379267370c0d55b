#include "config/scenario_document.h"

#include <gtest/gtest.h>

#include <type_traits>

#include "config/scenario_loader.h"
#include "scenario_samples.h"

namespace otaform::config {
namespace {

using nlohmann::json;

/// The "dynamics" object run_document writes for an agent with `dynamics`.
json run_document_dynamics(const core::DynamicsSpec& dynamics) {
  core::RunSpec run;
  run.agents.resize(1);
  run.agents[0].dynamics = dynamics;
  return run_document(run)["agents"][0]["dynamics"];
}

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

/// Every parameter moved off its default, within the schema's ranges.
template <class P>
P off_default() {
  P params;
  for (const auto& param : core::params_of<P>()) {
    double& x = param.ref(params);
    x = x == 0.0 ? 0.5 : 0.75 * x;
  }
  return params;
}

TEST(ResolvedDocument, EveryModelLoadsBackWithAllItsParameters) {
  // Through the tables both ways: the writer and the resolver see the same fields, so the
  // document (which the scenario hash digests) holds every parameter of every model.
  core::for_each_model<core::DynamicsSpec>([](const auto& defaults) {
    using P = std::decay_t<decltype(defaults)>;
    const core::DynamicsSpec spec = off_default<P>();
    json doc = testing::explicit_scenario();
    doc["base"]["agents"][0]["dynamics"] = run_document_dynamics(spec);

    const core::Scenario scenario = parse_scenario(doc, ".");

    const core::DynamicsSpec& again = scenario.runs.at(0).agents.at(2).dynamics;
    EXPECT_TRUE(core::same_model(again, spec)) << core::ModelTraits<P>::kName;
  });
  core::for_each_model<core::CoefficientSpec>([](const auto& defaults) {
    using P = std::decay_t<decltype(defaults)>;
    if constexpr (!std::is_same_v<P, core::TraceCoefficients>) {  // TraceReplay tests it
      const core::CoefficientSpec spec = off_default<P>();
      json doc = testing::explicit_scenario();
      core::RunSpec run;
      run.channel.coefficients = spec;
      doc["base"]["channel"] = {{"coefficients", run_document(run)["channel"]["coefficients"]}};

      const core::Scenario scenario = parse_scenario(doc, ".");

      EXPECT_TRUE(core::same_model(scenario.runs.at(0).channel.coefficients, spec))
          << core::ModelTraits<P>::kName;
    }
  });
}

TEST(EventDocument, WritesARestoreWithShortestRoundTripNumbers) {
  core::ChannelEvent event;
  event.round = 40;
  event.join = {2};
  core::StateRestore restore;
  restore.agent = 2;
  restore.state = core::State(3);
  restore.state << 0.1 + 0.2, 1e-300, -2.0;
  restore.reference = core::Vec2(1.0 / 3.0, 5.0);
  event.restore = {restore};

  const std::string text = event_document(event).dump();

  EXPECT_EQ(text, R"({"join":[2],"restore":[{"agent":2,"reference":[0.3333333333333333,5.0],)"
                  R"("state":[0.30000000000000004,1e-300,-2.0]}],"round":40})");
  const json back = json::parse(text)["restore"][0];
  EXPECT_EQ(back["state"][0].get<double>(), 0.1 + 0.2);
  EXPECT_EQ(back["state"][1].get<double>(), 1e-300);
  EXPECT_EQ(back["reference"][0].get<double>(), 1.0 / 3.0);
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
