#include "config/trace_loader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "config/scenario_error.h"
#include "scenario_samples.h"
#include "temp_dir.h"

namespace otaform::config {
namespace {

using nlohmann::json;
using testing::error_of;
using testing::TempDir;

json two_round_trace() {
  return json::parse(R"({
    "n": 3,
    "rounds": [
      {"xi": [[1.0, 0.5, 0.0], [0.0, 0.2, 0.0], [0.3, 0.0, 0.9]]},
      {"xi": [[0.1, 0.0, 0.0], [0.0, 1.0, 0.7], [0.0, 0.0, 1.0]]}
    ]
  })");
}

TEST(TraceLoader, ReadsRowsAsReceiversAndColumnsAsTransmitters) {
  const TempDir dir;
  const auto file = dir.write_json("t.json", two_round_trace());

  const core::CoefficientTrace trace = load_trace(file);

  EXPECT_EQ(trace.n, 3);
  ASSERT_EQ(trace.rounds.size(), 2u);
  EXPECT_EQ(trace.rounds[0](0, 1), 0.5);  // transmitter 1 -> receiver 0
  EXPECT_EQ(trace.rounds[0](2, 0), 0.3);
  EXPECT_EQ(trace.rounds[0](1, 0), 0.0);  // no link
  EXPECT_EQ(trace.rounds[1](1, 2), 0.7);
  EXPECT_EQ(trace.rounds[1](0, 0), 0.1);
}

TEST(TraceLoader, RejectsAZeroDiagonalUnderFullDuplexOnly) {
  json doc = two_round_trace();
  doc["rounds"][1]["xi"][2][2] = 0;
  const core::CoefficientTrace trace = parse_trace(doc, "t.json");

  EXPECT_EQ(error_of([&] { check_trace_duplex(trace, core::DuplexSpec(), "t.json"); }),
            "t.json: rounds[1].xi[2][2] = 0, expected a diagonal coefficient > 0 (every "
            "receiver hears itself under full duplex; with channel.duplex.groups >= 2 the "
            "diagonal is not used)");
  core::DuplexSpec half;
  half.groups = 2;
  EXPECT_EQ(error_of([&] { check_trace_duplex(trace, half, "t.json"); }), "<no error>");
}

TEST(TraceLoader, ReadsGroupsAndNoisePerRound) {
  json doc = two_round_trace();
  doc["rounds"][1]["groups"] = {1, 0, 1};
  doc["rounds"][1]["noise"] = {{0.1, -0.2, 0.3}, {0, 0, 0}, {-1e-3, 2e-3, 5e-4}};

  const core::CoefficientTrace trace = parse_trace(doc, "t.json");

  EXPECT_EQ(trace.groups_of(0), nullptr);
  EXPECT_EQ(trace.noise_of(0), nullptr);
  ASSERT_NE(trace.groups_of(1), nullptr);
  EXPECT_EQ(*trace.groups_of(1), (std::vector<int>{1, 0, 1}));
  ASSERT_NE(trace.noise_of(1), nullptr);
  EXPECT_EQ((*trace.noise_of(1))(0, 1), -0.2);
  EXPECT_EQ((*trace.noise_of(1))(2, 2), 5e-4);
  EXPECT_EQ(trace.groups_of(2), nullptr) << "past the trace's rounds";
}

TEST(TraceLoader, RejectsGroupsAndNoiseOfTheWrongShape) {
  json groups = two_round_trace();
  groups["rounds"][0]["groups"] = {0, 1};
  EXPECT_EQ(error_of([&] { parse_trace(groups, "t.json"); }),
            "t.json: rounds[0].groups = [0,1], expected n = 3 group indices, found 2");

  json rows = two_round_trace();
  rows["rounds"][0]["noise"] = {{0, 0, 0}, {0, 0, 0}};
  EXPECT_EQ(error_of([&] { parse_trace(rows, "t.json"); }),
            "t.json: rounds[0].noise = [[0,0,0],[0,0,0]], expected n = 3 rows, found 2");

  json row = two_round_trace();
  row["rounds"][1]["noise"] = {{0, 0, 0}, {0, 0}, {0, 0, 0}};
  EXPECT_EQ(
      error_of([&] { parse_trace(row, "t.json"); }),
      "t.json: rounds[1].noise[1] = [0,0], expected 3 (x, y, normalization) noise values, found 2");

  json negative = two_round_trace();
  negative["rounds"][0]["groups"] = {0, -1, 1};
  EXPECT_THAT(error_of([&] { parse_trace(negative, "t.json"); }),
              ::testing::StartsWith("t.json: rounds[0].groups[1] = -1, expected"));
}

TEST(TraceLoader, RejectsNonFiniteNoise) {
  json doc = two_round_trace();
  doc["rounds"][0]["noise"] = {{0, 0, 0}, {0, 1e308, 0}, {0, 0, 0}};
  doc["rounds"][0]["noise"][1][1] = std::numeric_limits<double>::infinity();

  EXPECT_EQ(error_of([&] { parse_trace(doc, "t.json"); }),
            "t.json: rounds[0].noise[1][1] = null, expected a finite number");
}

TEST(TraceLoader, ChecksGroupsAgainstTheRunsDuplex) {
  json doc = two_round_trace();
  doc["rounds"][1]["groups"] = {0, 2, 1};
  const core::CoefficientTrace trace = parse_trace(doc, "t.json");

  EXPECT_EQ(error_of([&] { check_trace_duplex(trace, core::DuplexSpec(), "t.json"); }),
            "t.json: rounds[1].groups: expected no groups: the run is full duplex "
            "(channel.duplex.groups = 1); set channel.duplex.groups >= 2 to replay them");
  core::DuplexSpec two;
  two.groups = 2;
  EXPECT_EQ(error_of([&] { check_trace_duplex(trace, two, "t.json"); }),
            "t.json: rounds[1].groups[1] = 2, expected a group index 0 <= g < 2 "
            "(channel.duplex.groups)");
  core::DuplexSpec three;
  three.groups = 3;
  EXPECT_EQ(error_of([&] { check_trace_duplex(trace, three, "t.json"); }), "<no error>");
}

TEST(TraceLoader, RejectsCoefficientsOutsideZeroOne) {
  json doc = two_round_trace();
  doc["rounds"][0]["xi"][0][1] = 1.5;

  EXPECT_EQ(error_of([&] { parse_trace(doc, "t.json"); }),
            "t.json: rounds[0].xi[0][1] = 1.5, expected a coefficient in [0, 1]");
}

TEST(TraceLoader, RejectsAMatrixOfTheWrongSize) {
  json doc = two_round_trace();
  doc["rounds"][1]["xi"].erase(2);
  EXPECT_EQ(error_of([&] { parse_trace(doc, "t.json"); }),
            "t.json: rounds[1].xi = [[0.1,0.0,0.0],[0.0,1.0,0.7]], expected n = 3 rows, found 2");

  doc = two_round_trace();
  doc["rounds"][0]["xi"][1].push_back(0.0);
  EXPECT_EQ(error_of([&] { parse_trace(doc, "t.json"); }),
            "t.json: rounds[0].xi[1] = [0.0,0.2,0.0,0.0], expected n = 3 coefficients, found 4");
}

TEST(TraceLoader, RejectsAMissingCount) {
  json doc = two_round_trace();
  doc.erase("n");

  EXPECT_EQ(error_of([&] { parse_trace(doc, "t.json"); }), "t.json: missing required field 'n'");
}

TEST(TraceLoader, RejectsACountBeyondTheLargestSwarm) {
  json doc = two_round_trace();
  doc["n"] = 4294967297;  // 2^32 + 1: read as an int it would be 1

  EXPECT_EQ(
      error_of([&] { parse_trace(doc, "t.json"); }),
      "t.json: n = 4294967297, expected an integer agent count 1 <= n <= 2048 (docs/limits.md)");
}

TEST(TraceLoader, ChecksEveryRowBeforeAllocatingTheMatrix) {
  // 2048 empty rows: 6 kB of JSON that would otherwise allocate a 2048 x 2048 matrix per round.
  json doc = {{"n", 2048}, {"rounds", json::array({{{"xi", json::array()}}})}};
  for (int i = 0; i < 2048; ++i) doc["rounds"][0]["xi"].push_back(json::array());

  EXPECT_EQ(error_of([&] { parse_trace(doc, "t.json"); }),
            "t.json: rounds[0].xi[0] = [], expected n = 2048 coefficients, found 0");
}

TEST(TraceLoader, MalformedJsonNamesTheFileAndLine) {
  const TempDir dir;
  const auto file = dir.write("t.json", "{\"n\": 3,\n \"rounds\": [}");

  EXPECT_THAT(error_of([&] { load_trace(file); }),
              ::testing::StartsWith(file.string() + ": invalid JSON at line 2"));
}

}  // namespace
}  // namespace otaform::config
