#pragma once
/// Counter-based random streams. Every draw is a pure function of
/// (seed, purpose, round, i, j, counter), never of call order across agents or processes, so the
/// in-process simulator and a distributed run draw the same numbers.

#include <cmath>
#include <cstdint>
#include <utility>

namespace otaform::core {

/// What a stream is for; part of its key, so two purposes never share numbers.
enum class StreamPurpose : std::uint64_t {
  kTopology = 1,
  kCoefficient = 2,
  kPeriod = 3,
  kInitialPosition = 4,
  kInitialHeading = 5,
  kGain = 6,
  kStaticCoefficient = 7,  ///< static: xi_ij drawn once, keyed (0, i, j)
  kFading = 8,             ///< rayleigh / rician scattered component, keyed (round, i, j)
  kShadowing = 9,          ///< path_loss log-normal shadowing, keyed (round, i, j)
  kOutage = 10,            ///< Gilbert-Elliott initial state and transitions, keyed (round, i, j)
  kDropout = 11,           ///< transmitter dropout, keyed (round, j)
  kSlotDrift = 12,         ///< slot drift, keyed (round, i, j), counter = slot
  kNoise = 13,             ///< receiver noise, keyed (round, i), pairs of normals per slot
  kDuplexGroups = 14,      ///< half-duplex random groups, keyed (round)
  kSparseTopology = 15,    ///< erdos_renyi_sparse: the gaps between edges, keyed (round, attempt)
  kTest = 99,
};

/// SplitMix64 finaliser: a bijective 64-bit mixer with full avalanche.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

class RandomStream {
 public:
  RandomStream(std::uint64_t seed, StreamPurpose purpose, std::uint64_t round = 0,
               std::uint64_t i = 0, std::uint64_t j = 0)
      : key_(mix64(
            mix64(mix64(mix64(mix64(seed) ^ static_cast<std::uint64_t>(purpose)) ^ round) ^ i) ^
            j)) {}

  /// The counter-th 64-bit word of this stream.
  std::uint64_t at(std::uint64_t counter) const { return mix64(key_ ^ mix64(counter)); }
  std::uint64_t next_u64() { return at(counter_++); }
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return unit(next_u64()); }
  /// The uniform in [0, 1) that uniform() makes of the 64-bit word `word` (with at(): the
  /// counter-th uniform of the stream, drawn out of order).
  static double unit(std::uint64_t word) { return static_cast<double>(word >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform in (lo, hi]: the paper's xi ~ U(0, 1] never yields 0.
  double uniform_open_closed(double lo, double hi) { return hi - (hi - lo) * uniform(); }
  /// Two independent standard normals (Box-Muller on two uniforms; the first in (0, 1]).
  std::pair<double, double> normal_pair() {
    const double radius = std::sqrt(-2.0 * std::log(uniform_open_closed(0.0, 1.0)));
    const double angle = 6.283185307179586 * uniform();
    return {radius * std::cos(angle), radius * std::sin(angle)};
  }

 private:
  std::uint64_t key_;
  std::uint64_t counter_ = 0;
};

}  // namespace otaform::core
