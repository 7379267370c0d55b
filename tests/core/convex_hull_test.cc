#include "core/convex_hull.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/random_stream.h"

namespace otaform::core {
namespace {

const std::vector<Vec2> kSquare = {Vec2(0, 0), Vec2(2, 0), Vec2(2, 2), Vec2(0, 2), Vec2(1, 1)};

TEST(ConvexHull, PointsInsideOrOnTheHullAreAtDistanceZero) {
  EXPECT_EQ(hull_distance(Vec2(1, 1.5), kSquare), 0.0);
  EXPECT_EQ(hull_distance(Vec2(2, 1), kSquare), 0.0);
  EXPECT_EQ(hull_distance(Vec2(0, 0), kSquare), 0.0);
}

TEST(ConvexHull, OutsideDistanceIsToTheNearestEdgeOrVertex) {
  EXPECT_DOUBLE_EQ(hull_distance(Vec2(3, 1), kSquare), 1.0);
  EXPECT_DOUBLE_EQ(hull_distance(Vec2(3, 3), kSquare), std::sqrt(2.0));
}

TEST(ConvexHull, DegenerateSetsAreAPointOrASegment) {
  EXPECT_DOUBLE_EQ(hull_distance(Vec2(3, 4), {Vec2(0, 0)}), 5.0);
  EXPECT_DOUBLE_EQ(hull_distance(Vec2(1, 1), {Vec2(0, 0), Vec2(2, 0), Vec2(1, 0)}), 1.0);
  EXPECT_EQ(hull_distance(Vec2(1, 0), {Vec2(0, 0), Vec2(2, 0)}), 0.0);
  EXPECT_EQ(hull_distance(Vec2(0, 0), {}), std::numeric_limits<double>::infinity());
}

TEST(ConvexHull, ConvexCombinationsAreInside) {
  const std::vector<Vec2> pts = {Vec2(-3, 1), Vec2(4, -2), Vec2(0.5, 5), Vec2(1, 1)};
  const Vec2 combination = 0.2 * pts[0] + 0.3 * pts[1] + 0.4 * pts[2] + 0.1 * pts[3];
  EXPECT_EQ(hull_distance(combination, pts), 0.0);
}

/// The definition: every pair.
double pairwise_diameter(const std::vector<Vec2>& p) {
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) worst = std::max(worst, (p[i] - p[j]).norm());
  }
  return worst;
}

TEST(ConvexHull, TheDiameterIsTheFarthestPair) {
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    RandomStream rng(seed, StreamPurpose::kTest);
    const int n = 2 + static_cast<int>(seed % 300);
    std::vector<Vec2> p;
    for (int i = 0; i < n; ++i) {
      switch (seed % 4) {
        case 0:  // a box
          p.emplace_back(rng.uniform(-5, 5), rng.uniform(-1, 1));
          break;
        case 1: {  // a regular polygon, as a formation: every point on the hull, many ties
          const double angle = 6.283185307179586 * i / n;
          p.emplace_back(50 * std::cos(angle), 50 * std::sin(angle));
          break;
        }
        case 2:  // a segment, repeated points
          p.emplace_back(static_cast<double>(i % 7), 2.0 * (i % 7));
          break;
        default:  // a Gaussian cloud
          p.emplace_back(rng.normal_pair().first, rng.normal_pair().second);
      }
    }
    EXPECT_NEAR(diameter(p), pairwise_diameter(p), 1e-12 * pairwise_diameter(p)) << "seed " << seed;
  }
  EXPECT_EQ(diameter({}), 0.0);
  EXPECT_EQ(diameter({Vec2(1, 2)}), 0.0);
  EXPECT_EQ(diameter({Vec2(1, 2), Vec2(1, 2)}), 0.0);
  EXPECT_DOUBLE_EQ(diameter({Vec2(0, 0), Vec2(3, 4), Vec2(1, 1)}), 5.0);
}

}  // namespace
}  // namespace otaform::core
