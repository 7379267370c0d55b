#include "core/convex_hull.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace otaform::core {
namespace {

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

/// Counter-clockwise hull without repeated or collinear points.
std::vector<Vec2> hull(std::vector<Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  std::vector<Vec2> h(2 * pts.size());
  std::size_t k = 0;
  for (const Vec2& p : pts) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p) <= 0.0) --k;
    h[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(h[k - 2], h[k - 1], pts[i]) <= 0.0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  return h;
}

}  // namespace

double hull_distance(const Vec2& point, std::vector<Vec2> points) {
  if (points.empty()) return std::numeric_limits<double>::infinity();
  const std::vector<Vec2> h = hull(std::move(points));
  if (h.size() == 1) return (point - h[0]).norm();
  bool inside = h.size() >= 3;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t e = 0; e < h.size(); ++e) {
    const Vec2& a = h[e];
    const Vec2& b = h[(e + 1) % h.size()];
    if (cross(a, b, point) < 0.0) inside = false;
    best = std::min(best, segment_distance(point, a, b));
  }
  return inside ? 0.0 : best;
}

double diameter(std::vector<Vec2> points) {
  const std::vector<Vec2> h = hull(std::move(points));
  const std::size_t m = h.size();
  if (m < 2) return 0.0;
  if (m == 2) return (h[0] - h[1]).norm();
  double best = 0.0;
  std::size_t j = 1;
  for (std::size_t i = 0; i < m; ++i) {
    const Vec2& a = h[i];
    const Vec2& b = h[(i + 1) % m];
    // The vertex farthest from edge ab: the area of (a, b, h[j]) grows until it, then falls.
    for (std::size_t steps = 0; steps < m && cross(a, b, h[(j + 1) % m]) > cross(a, b, h[j % m]);
         ++steps) {
      j = (j + 1) % m;
    }
    for (std::size_t d = 0; d < 3; ++d) {  // j's neighbours too: ties and rounding
      const Vec2& c = h[(j + m - 1 + d) % m];
      best = std::max({best, (a - c).norm(), (b - c).norm()});
    }
  }
  return best;
}

}  // namespace otaform::core
