#include "core/schedule.h"

#include <cmath>

#include "core/random_stream.h"

namespace otaform::core {

Schedule::Schedule(const TimingSpec& timing, std::uint64_t seed) {
  constexpr double kSlack = 1e-9;
  instants_.push_back(0.0);
  if (timing.fixed()) {
    const auto rounds = static_cast<int>(std::floor(timing.horizon / timing.T_min + kSlack));
    for (int k = 1; k <= rounds; ++k) instants_.push_back(k * timing.T_min);  // no drift
    return;
  }
  for (std::uint64_t k = 0;; ++k) {
    RandomStream rng(seed, StreamPurpose::kPeriod, k);
    const double next = instants_.back() + rng.uniform(timing.T_min, timing.T_max);
    if (next > timing.horizon * (1.0 + kSlack)) break;
    instants_.push_back(next);
  }
}

}  // namespace otaform::core
