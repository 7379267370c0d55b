#include "core/fading.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace otaform::core {

double rician_power_gain(double k_factor, RandomStream& rng) {
  const double los = std::sqrt(k_factor / (k_factor + 1.0));
  const double scatter = std::sqrt(0.5 / (k_factor + 1.0));  // per real dimension
  const auto [z1, z2] = rng.normal_pair();
  const double re = los + scatter * z1;
  const double im = scatter * z2;
  return re * re + im * im;
}

double fading_coefficient(double power_gain, double saturation, double floor) {
  return std::min(1.0, std::max(floor, power_gain / saturation));
}

double path_gain(double distance, double exponent, double reference_distance,
                 double shadowing_db) {
  const double ratio = reference_distance / std::max(distance, reference_distance);
  return std::pow(ratio, exponent) * std::pow(10.0, shadowing_db / 10.0);
}

namespace {

RandomStream link_stream(std::uint64_t seed, StreamPurpose purpose, int round, int i, int j) {
  return RandomStream(seed, purpose, static_cast<std::uint64_t>(round),
                      static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(j));
}

double coefficient(const CoefficientSpec& spec, std::uint64_t seed, int round,
                   const std::vector<Vec2>& positions, int i, int j) {
  switch (spec.kind) {
    case CoefficientKind::kUniform:
      return link_stream(seed, StreamPurpose::kCoefficient, round, i, j)
          .uniform_open_closed(spec.xi_min, 1.0);
    case CoefficientKind::kStatic:
      return link_stream(seed, StreamPurpose::kStaticCoefficient, 0, i, j)
          .uniform_open_closed(spec.xi_min, 1.0);
    case CoefficientKind::kRayleigh:
    case CoefficientKind::kRician: {
      const double k = spec.kind == CoefficientKind::kRayleigh ? 0.0 : spec.k_factor;
      RandomStream rng = link_stream(seed, StreamPurpose::kFading, round, i, j);
      return fading_coefficient(rician_power_gain(k, rng), spec.saturation, spec.floor);
    }
    case CoefficientKind::kPathLoss: {
      const double d = (positions[static_cast<std::size_t>(i)] -
                        positions[static_cast<std::size_t>(j)])
                           .norm();
      const double x =
          spec.shadowing_db * link_stream(seed, StreamPurpose::kShadowing, round, i, j)
                                  .normal_pair()
                                  .first;
      const double g = path_gain(d, spec.exponent, spec.reference_distance, x);
      return std::min(1.0, std::max(spec.floor, g));
    }
    case CoefficientKind::kTrace:
      break;
  }
  throw std::invalid_argument("draw_coefficients: a trace is replayed, not drawn");
}

}  // namespace

void draw_coefficients(const CoefficientSpec& spec, std::uint64_t seed, int round,
                       const std::vector<Vec2>& positions, Matrix& xi) {
  if (spec.kind == CoefficientKind::kPathLoss &&
      positions.size() != static_cast<std::size_t>(xi.rows())) {
    throw std::invalid_argument("draw_coefficients: path loss needs every agent's position");
  }
  for (int i = 0; i < xi.rows(); ++i) {
    for (int j = 0; j < xi.cols(); ++j) {
      if (xi(i, j) != 0.0) xi(i, j) = coefficient(spec, seed, round, positions, i, j);
    }
  }
}

}  // namespace otaform::core
