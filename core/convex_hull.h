#pragma once
/// Distance of a point from the convex hull of a finite set in the plane: 0 when the point is a
/// convex combination of the set (what zeta_i is under the TDMA assumption without noise).

#include <vector>

#include "core/types.h"

namespace otaform::core {

/// min over q in conv(points) of ||point - q||; +inf for an empty set. Allocates (not for hot
/// loops): Andrew's monotone chain, then the distance to the hull's edges.
double hull_distance(const Vec2& point, std::vector<Vec2> points);

/// max over pairs of ||p_i - p_j|| (0 for fewer than two points) in O(n log n): the farthest pair
/// is a pair of hull vertices, found by rotating calipers around the hull (each vertex's
/// antipodal vertices and their neighbours are compared). Equal to the pairwise maximum up to
/// the rounding of the hull's orientation tests (tests/core/convex_hull_test.cc).
double diameter(std::vector<Vec2> points);

}  // namespace otaform::core
