#include "core/modulation.h"

#include <algorithm>
#include <cmath>

namespace otaform::core {

SlotVector Modulation::encode(const Vec2& shifted, int* clipped) const {
  SlotVector a;
  if (!radio_) {
    a << shifted, 1.0;
    if (clipped) *clipped = 0;
    return a;
  }
  const RadioSpec& r = *radio_;
  int count = 0;
  for (int c = 0; c < kDim; ++c) {
    const double q = r.power * ((shifted(c) - r.lo(c)) / (r.hi(c) - r.lo(c)));
    count += !(q >= 0.0 && q <= r.power);
    a(c) = std::clamp(q, 0.0, r.power);
  }
  a(kNormalizationSlot) = r.power;
  if (clipped) *clipped = count;
  return a;
}

int Modulation::clipped_components(const Vec2& shifted) const {
  int count = 0;
  encode(shifted, &count);
  return count;
}

Vec2 Modulation::zeta(const SlotVector& nu) const {
  const double norm = nu(kNormalizationSlot);
  if (!radio_) return Vec2(nu(0) / norm, nu(1) / norm);
  const RadioSpec& r = *radio_;
  Vec2 z;
  for (int c = 0; c < kDim; ++c) z(c) = r.lo(c) + (r.hi(c) - r.lo(c)) * (nu(c) / norm);
  return z;
}

double Modulation::noise_sigma(double snr_db) const {
  if (!radio_) return std::pow(10.0, -snr_db / 20.0);
  return radio_->power * std::pow(10.0, -snr_db / 10.0);
}

double Modulation::span(int c) const { return radio_ ? radio_->hi(c) - radio_->lo(c) : 1.0; }

double Modulation::round_off_scale() const {
  if (!radio_) return 0.0;
  return std::max(radio_->lo.lpNorm<Eigen::Infinity>(), radio_->hi.lpNorm<Eigen::Infinity>());
}

}  // namespace otaform::core
