#include "core/fading.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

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

double path_gain(double distance, double exponent, double reference_distance, double shadowing_db) {
  const double ratio = reference_distance / std::max(distance, reference_distance);
  return std::pow(ratio, exponent) * std::pow(10.0, shadowing_db / 10.0);
}

namespace {

RandomStream link_stream(const LinkDraw& link, StreamPurpose purpose, int round) {
  return RandomStream(link.seed, purpose, static_cast<std::uint64_t>(round),
                      static_cast<std::uint64_t>(link.i), static_cast<std::uint64_t>(link.j));
}

}  // namespace

// The draws of the table's entries (core/coefficient_models.h).

double ModelTraits<UniformCoefficients>::draw(const UniformCoefficients& c, const LinkDraw& link) {
  return link_stream(link, StreamPurpose::kCoefficient, link.round)
      .uniform_open_closed(c.xi_min, 1.0);
}

double ModelTraits<StaticCoefficients>::draw(const StaticCoefficients& c, const LinkDraw& link) {
  return link_stream(link, StreamPurpose::kStaticCoefficient, 0).uniform_open_closed(c.xi_min, 1.0);
}

double ModelTraits<RayleighCoefficients>::draw(const RayleighCoefficients& c,
                                               const LinkDraw& link) {
  RandomStream rng = link_stream(link, StreamPurpose::kFading, link.round);
  return fading_coefficient(rician_power_gain(0.0, rng), c.saturation, c.floor);
}

double ModelTraits<RicianCoefficients>::draw(const RicianCoefficients& c, const LinkDraw& link) {
  RandomStream rng = link_stream(link, StreamPurpose::kFading, link.round);
  return fading_coefficient(rician_power_gain(c.k_factor, rng), c.saturation, c.floor);
}

double ModelTraits<PathLossCoefficients>::draw(const PathLossCoefficients& c,
                                               const LinkDraw& link) {
  const std::vector<Vec2>& p = *link.positions;
  const double d =
      (p[static_cast<std::size_t>(link.i)] - p[static_cast<std::size_t>(link.j)]).norm();
  const double x =
      c.shadowing_db * link_stream(link, StreamPurpose::kShadowing, link.round).normal_pair().first;
  return std::min(1.0, std::max(c.floor, path_gain(d, c.exponent, c.reference_distance, x)));
}

void draw_coefficients(const CoefficientSpec& spec, std::uint64_t seed, int round,
                       const std::vector<Vec2>& positions, SparseMatrix& xi) {
  std::visit(
      [&](const auto& c) {
        using P = std::decay_t<decltype(c)>;
        if constexpr (std::is_same_v<P, TraceCoefficients>) {
          throw std::invalid_argument("draw_coefficients: a trace is replayed, not drawn");
        } else {
          if (ModelTraits<P>::kNeedsPositions &&
              positions.size() != static_cast<std::size_t>(xi.rows())) {
            throw std::invalid_argument("draw_coefficients: " + std::string(ModelTraits<P>::kName) +
                                        " needs every agent's position");
          }
          LinkDraw link{seed, round, 0, 0, &positions};
          for (link.i = 0; link.i < xi.rows(); ++link.i) {
            for (SparseMatrix::InnerIterator it(xi, link.i); it; ++it) {
              link.j = static_cast<int>(it.col());
              if (it.value() != 0.0) it.valueRef() = ModelTraits<P>::draw(c, link);
            }
          }
        }
      },
      spec);
}

}  // namespace otaform::core
