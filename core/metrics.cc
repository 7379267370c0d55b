#include "core/metrics.h"

#include <algorithm>

#include "core/convex_hull.h"

namespace otaform::core {

double formation_mse(const std::vector<Vec2>& shifted) {
  if (shifted.empty()) return 0.0;
  Vec2 mean = Vec2::Zero();
  for (const Vec2& x : shifted) mean += x;
  mean /= static_cast<double>(shifted.size());
  double sum = 0.0;
  for (const Vec2& x : shifted) sum += (x - mean).squaredNorm();
  return sum / static_cast<double>(shifted.size());
}

double disagreement(const std::vector<Vec2>& x) {
  if (x.size() > kPairwiseDisagreement) return diameter(x);
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t j = i + 1; j < x.size(); ++j) worst = std::max(worst, (x[i] - x[j]).norm());
  }
  return worst;
}

int active_links(const SparseMatrix& links) {
  int count = 0;
  for (Eigen::Index i = 0; i < links.rows(); ++i) {
    for (SparseMatrix::InnerIterator it(links, i); it; ++it) {
      count += (it.col() != i && it.value() > 0.0);
    }
  }
  return count;
}

TransmissionCount round_transmissions(int active_link_count, int groups) {
  return TransmissionCount{static_cast<long long>(kSlots) * groups,
                           static_cast<long long>(kDim) * active_link_count};
}

}  // namespace otaform::core
