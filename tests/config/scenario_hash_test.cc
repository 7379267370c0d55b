#include "config/scenario_hash.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "config/scenario_loader.h"
#include "scenario_samples.h"
#include "temp_dir.h"

namespace otaform::config {
namespace {

using nlohmann::json;
using testing::generator_scenario;
using testing::TempDir;

std::string paper_text() {
  std::ifstream in(std::filesystem::path(OTAFORM_REPO_DIR) / "scenarios/paper.json");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(Fnv1a64, MatchesTheReferenceVectors) {
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

TEST(ScenarioHash, IsSixteenHexDigitsAndSetByTheLoader) {
  const core::Scenario scenario = parse_scenario(generator_scenario(), ".");

  EXPECT_TRUE(std::regex_match(scenario.hash, std::regex("[0-9a-f]{16}")));
  EXPECT_EQ(scenario.hash, scenario_hash(scenario));
}

TEST(ScenarioHash, IsTheSameForTheSameFileReadFromDifferentPaths) {
  const TempDir dir;
  const auto near = dir.write("paper.json", paper_text());
  const auto far = dir.write("deep/er/copy.json", paper_text());

  EXPECT_EQ(load_scenario(near).hash, load_scenario(far).hash);
  EXPECT_EQ(load_scenario(near).hash,
            load_scenario(std::filesystem::path(OTAFORM_REPO_DIR) / "scenarios/paper.json").hash);
}

TEST(ScenarioHash, IgnoresFormattingAndExplicitDefaults) {
  json doc = generator_scenario();
  const std::string plain = parse_scenario(doc, ".").hash;

  doc["base"]["integrator"] = {{"method", "rk4"}, {"dt", 0.001}};
  doc["base"]["agents"]["formation"]["polygon"]["phase"] = 0;

  EXPECT_EQ(parse_scenario(doc, ".").hash, plain);
  EXPECT_EQ(parse_scenario(json::parse(doc.dump(4)), ".").hash, plain);
}

TEST(ScenarioHash, ChangesWithAnyResolvedValueSeedOrLabel) {
  const json base = generator_scenario();
  const std::string original = parse_scenario(base, ".").hash;

  json horizon = base;
  horizon["base"]["timing"]["horizon"] = 2;
  json kappa = base;
  kappa["base"]["agents"]["dynamics"]["kappa"] = 0.8;
  json named = base;
  named["runs"] = json::array({{{"slug", "default"}, {"label", "other"}}});

  EXPECT_NE(parse_scenario(horizon, ".").hash, original);
  EXPECT_NE(parse_scenario(kappa, ".").hash, original);
  EXPECT_NE(parse_scenario(named, ".").hash, original);
  EXPECT_NE(parse_scenario(base, ".", 4).hash, original);
}

TEST(ScenarioHash, FollowsTheTraceContentsNotItsPath) {
  const TempDir dir;
  json trace = {{"n", 4}, {"rounds", json::array()}};
  for (int k = 0; k < 10; ++k) {
    trace["rounds"].push_back({{"xi", {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0.5, 1}}}});
  }
  dir.write_json("a/t.json", trace);
  dir.write_json("b/t2.json", trace);
  const auto scenario_with = [&](const std::string& file) {
    json doc = generator_scenario();
    doc["base"]["channel"] = {{"coefficients", {{"kind", "trace"}, {"file", file}}}};
    return parse_scenario(doc, dir.path()).hash;
  };
  const std::string a = scenario_with("a/t.json");

  EXPECT_EQ(scenario_with("b/t2.json"), a);
  trace["rounds"][9]["xi"][3][2] = 0.25;
  dir.write_json("b/t2.json", trace);
  EXPECT_NE(scenario_with("b/t2.json"), a);
}

}  // namespace
}  // namespace otaform::config
