#pragma once
/// The communication instants t_0 = 0 < t_1 < ... < t_K of a run, T_min <= t_{k+1} - t_k <= T_max.

#include <cstdint>
#include <vector>

#include "core/scenario.h"

namespace otaform::core {

class Schedule {
 public:
  /// Fixed T: t_k = k T for k T <= horizon. Random: T_k ~ U[T_min, T_max] from streams keyed by k,
  /// instants accumulated while they stay within the horizon.
  Schedule(const TimingSpec& timing, std::uint64_t seed);

  /// Number of rounds K (jumps at t_0..t_{K-1}); the run ends at t_K.
  int rounds() const { return static_cast<int>(instants_.size()) - 1; }
  double t(int k) const { return instants_[static_cast<std::size_t>(k)]; }
  double end() const { return instants_.back(); }
  const std::vector<double>& instants() const { return instants_; }

 private:
  std::vector<double> instants_;
};

}  // namespace otaform::core
