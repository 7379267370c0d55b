#include "core/stochastic.h"

#include <algorithm>
#include <cmath>

namespace otaform::core {

double tau1(const Matrix& a) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = i + 1; j < a.rows(); ++j) {
      worst = std::max(worst, (a.row(i) - a.row(j)).cwiseAbs().sum());
    }
  }
  return 0.5 * worst;
}

double tau1_overlap(const Matrix& a) {
  if (a.rows() <= 1) return 0.0;
  double least = 1.0;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = i + 1; j < a.rows(); ++j) {
      least = std::min(least, a.row(i).cwiseMin(a.row(j)).sum());
    }
  }
  return 1.0 - least;
}

Matrix window_product(const std::vector<Matrix>& h, std::size_t k, std::size_t length) {
  Matrix p = h.at(k);
  for (std::size_t s = 1; s < length; ++s) p = h.at(k + s) * p;
  return p;
}

bool is_row_stochastic(const Matrix& a, double tol) {
  if (a.size() == 0 || (a.array() < -tol).any()) return false;
  return ((a.rowwise().sum().array() - 1.0).abs() <= tol).all();
}

}  // namespace otaform::core
