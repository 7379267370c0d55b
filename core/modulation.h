#pragma once
/// What a transmitter puts in its slots and what a receiver makes of the sums (docs/channels.md
/// "Radio"). Two codes:
///   the paper's (no channel.radio)   a_j = [p~_x, p~_y, 1],          zeta_i = nu_i / nu'_i
///   power modulation (channel.radio) a_jc = q_jc = clip(P (p~_jc - lo_c) / (hi_c - lo_c), 0, P),
///                                    a_j2 = P (normalization slot),
///                                    zeta_ic = lo_c + (hi_c - lo_c) nu_ic / nu'_i
/// With a radio every amplitude is a transmit power in [0, P], as a power-modulating radio sends;
/// without noise or clipping both codes give the same zeta up to round-off, since
/// lo + (hi - lo) sum_j xi_ij q_j / (P sum_j xi_ij) = sum_j h_ij p~_j.

#include <optional>

#include "core/scenario.h"
#include "core/types.h"

namespace otaform::core {

class Modulation {
 public:
  /// The paper's code.
  Modulation() = default;
  /// Power modulation within `radio`'s budget; the paper's code when it is empty.
  explicit Modulation(const std::optional<RadioSpec>& radio) : radio_(radio) {}

  /// True for power modulation.
  bool powered() const { return radio_.has_value(); }

  /// Slot amplitudes of a broadcast of p~. With a radio, `clipped` (when not null) is set to the
  /// number of component slots (0..kDim) whose power the budget clipped to 0 or P; else 0.
  SlotVector encode(const Vec2& shifted, int* clipped = nullptr) const;
  /// Number of components of p~ outside the range (those encode() clips); 0 without a radio.
  int clipped_components(const Vec2& shifted) const;

  /// The value a transmission carries: p~ as the budget let it through (lo + (hi - lo) q / P),
  /// or the amplitudes' first kDim entries without a radio. A broadcast's normalization slot is
  /// P (or 1), so this is the zeta of its amplitudes alone, bit for bit.
  Vec2 value(const SlotVector& amplitudes) const { return zeta(amplitudes); }
  /// zeta of a receiver's per-slot sums nu (nu[kNormalizationSlot] = nu' != 0).
  Vec2 zeta(const SlotVector& nu) const;

  /// The normalization slot's amplitude: 1, or P.
  double normalization() const { return radio_ ? radio_->power : 1.0; }
  /// A receiver decodes only when its nu' is above this (RadioSpec::min_power; 0 without a
  /// radio): else it holds its reference.
  double detection_floor() const { return radio_ ? radio_->min_power : 0.0; }
  /// Receiver noise per slot for impairments.noise at snr_db: sigma = 10^(-snr_db / 20) for a
  /// unit amplitude, or sigma = P 10^(-snr_db / 10) with a radio (the slots carry powers: the
  /// SNR is that of P received with xi = 1 against the noise of the power estimate).
  double noise_sigma(double snr_db) const;
  /// d zeta_c / d (nu_c / nu'): hi_c - lo_c, or 1 without a radio.
  double span(int c) const;
  /// The magnitude of the range, max_c max(|lo_c|, |hi_c|) (0 without a radio): decoding rounds
  /// off at this scale (core::FormationAgent::jump).
  double round_off_scale() const;

 private:
  std::optional<RadioSpec> radio_;
};

}  // namespace otaform::core
