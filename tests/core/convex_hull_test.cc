#include "core/convex_hull.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

}  // namespace
}  // namespace otaform::core
