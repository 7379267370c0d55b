// An instant's rows as text (output/run_recorder.h's format_instant): a large table formatted in
// two halves on two threads reads exactly as row after row, and a recorder's reused text holds
// only the latest instant.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "output/run_recorder.h"

namespace otaform::output {
namespace {

/// Instant k of n agents on a line, H_k a ring's (h_ii = 0.75, h_i,i-1 = 0.25).
InstantRecord line_instant(int k, int n) {
  InstantRecord in;
  in.k = k;
  in.t = 0.1 * k;
  std::vector<Eigen::Triplet<double>> h;
  for (int i = 0; i < n; ++i) {
    AgentSample a;
    a.position = core::Vec2(i / 3.0, -i / 7.0);
    a.heading = 0.01 * i;
    a.reference = core::Vec2(i + 0.5, 1.0 / (i + 1));
    in.agents.push_back(a);
    h.emplace_back(i, i, 0.75);
    h.emplace_back(i, (i + n - 1) % n, 0.25);
  }
  in.weights.resize(n, n);
  in.weights.setFromTriplets(h.begin(), h.end());
  return in;
}

std::vector<core::Vec2> shifted_of(const InstantRecord& in) {
  std::vector<core::Vec2> shifted;
  for (const AgentSample& a : in.agents) shifted.push_back(a.shifted());
  return shifted;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(InstantText, ALargeInstantsHalvesReadRowAfterRow) {
  const int n = 9001;  // beyond the rows from which an instant is formatted on two threads
  const InstantRecord in = line_instant(3, n);

  const InstantText text = format_instant(in, shifted_of(in), RoundFigures{});

  const std::vector<std::string> agents = lines_of(text.agents.str());
  ASSERT_EQ(agents.size(), static_cast<std::size_t>(n));
  for (int i : {0, 1, n / 2 - 1, n / 2, n / 2 + 1, n - 1}) {
    const AgentSample& a = in.agents[static_cast<std::size_t>(i)];
    EXPECT_EQ(agents[static_cast<std::size_t>(i)],
              fmt::format("3,{:.17g},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}",
                          in.t, i, a.position.x(), a.position.y(), a.heading, a.reference.x(),
                          a.reference.y(), a.position.x(), a.position.y()));
  }
  const std::vector<std::string> weights = lines_of(text.weights.str());
  ASSERT_EQ(weights.size(), 2U * n);
  EXPECT_EQ(weights[0], "3,0,0,0.75");
  EXPECT_EQ(weights[1], fmt::format("3,0,{},0.25", n - 1));
  EXPECT_EQ(weights[2 * (n / 2)], fmt::format("3,{},{},0.25", n / 2, n / 2 - 1));
  EXPECT_EQ(weights[2 * (n / 2) + 1], fmt::format("3,{},{},0.75", n / 2, n / 2));
  EXPECT_EQ(weights.back(), fmt::format("3,{},{},0.75", n - 1, n - 1));
  EXPECT_GT(text.agents.tail.size(), 0U);  // the two-thread path was taken
}

TEST(InstantText, ReusedTextHoldsOnlyTheLatestInstant) {
  const InstantRecord large = line_instant(1, 6000);
  const InstantRecord small = line_instant(2, 5);
  InstantText reused;
  format_instant(large, shifted_of(large), RoundFigures{}, reused);

  format_instant(small, shifted_of(small), RoundFigures{}, reused);

  const InstantText fresh = format_instant(small, shifted_of(small), RoundFigures{});
  EXPECT_EQ(reused.agents.str(), fresh.agents.str());
  EXPECT_EQ(reused.weights.str(), fresh.weights.str());
  EXPECT_EQ(reused.rounds, fresh.rounds);
  EXPECT_EQ(lines_of(reused.agents.str()).size(), 5U);
  EXPECT_EQ(reused.agents.tail.size(), 0U);
}

}  // namespace
}  // namespace otaform::output
