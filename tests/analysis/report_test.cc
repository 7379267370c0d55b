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

}  // namespace
}  // namespace otaform::analysis
