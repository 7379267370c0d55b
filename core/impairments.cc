#include "core/impairments.h"

#include <algorithm>
#include <cmath>

#include "core/random_stream.h"

namespace otaform::core {

void draw_dropout(double dropout, std::uint64_t seed, int round, std::vector<char>& transmitted) {
  if (dropout <= 0.0) return;
  for (std::size_t j = 0; j < transmitted.size(); ++j) {
    RandomStream rng(seed, StreamPurpose::kDropout, static_cast<std::uint64_t>(round), j);
    if (rng.uniform() < dropout) transmitted[j] = 0;
  }
}

void apply_slot_drift(double drift, std::uint64_t seed, int round, ChannelRealisation& channel) {
  if (drift <= 0.0) return;
  const SparseMatrix& base = channel.links();
  for (int s = 0; s < kNormalizationSlot; ++s) channel.xi[s] = base;  // base's entries, drifted
  for (int i = 0; i < base.rows(); ++i) {
    for (SparseMatrix::InnerIterator it(base, i); it; ++it) {
      if (it.value() <= 0.0) continue;
      const auto j = static_cast<std::uint64_t>(it.col());
      RandomStream rng(seed, StreamPurpose::kSlotDrift, static_cast<std::uint64_t>(round),
                       static_cast<std::uint64_t>(i), j);
      // the entry's place in base: the same in each slot's copy of it
      const Eigen::Index at = &it.value() - base.valuePtr();
      for (int s = 0; s < kNormalizationSlot; ++s) {
        channel.xi[s].valuePtr()[at] =
            std::min(1.0, it.value() * (1.0 + drift * rng.uniform(-1.0, 1.0)));
      }
    }
  }
}

void draw_receiver_noise(double sigma, int listens, std::uint64_t seed, int round,
                         ChannelRealisation& channel) {
  const int n = channel.size();
  channel.noise.setZero(n, kSlots);
  for (int i = 0; i < n; ++i) {
    RandomStream rng(seed, StreamPurpose::kNoise, static_cast<std::uint64_t>(round),
                     static_cast<std::uint64_t>(i));
    for (int sub = 0; sub < listens; ++sub) {
      for (int s = 0; s < kSlots; s += 2) {
        const auto [a, b] = rng.normal_pair();
        channel.noise(i, s) += sigma * a;
        if (s + 1 < kSlots) channel.noise(i, s + 1) += sigma * b;
      }
    }
  }
}

}  // namespace otaform::core
