#pragma once
/// Gilbert-Elliott bursty link outages: per directed link j -> i (i != j) a two-state Markov
/// chain over rounds, good -> bad with probability p = p_good_bad, bad -> good with r = p_bad_good.
/// Stationary outage rate pi_bad = p / (p + r); mean burst (run of bad rounds) 1 / r.
/// The state in round first_round is drawn from the stationary distribution, every later round
/// makes one transition; both from the stream (kOutage, round, i, j), so the state in round k is
/// a pure function of (seed, k, i, j). States are cached: rounds asked in increasing order cost one
/// step each, an earlier round recomputes from first_round.

#include <cstdint>
#include <vector>

#include "core/scenario.h"

namespace otaform::core {

class GilbertElliott {
 public:
  GilbertElliott(const OutageSpec& spec, int n, std::uint64_t seed, int first_round = 0);

  /// Moves the chains to `round` (>= first_round).
  void advance_to(int round);
  /// Is link j -> i out in the round last advanced to? (never for i == j)
  bool out(int i, int j) const { return bad_[static_cast<std::size_t>(i * n_ + j)] != 0; }

  /// Stationary outage rate p / (p + r).
  double stationary_outage() const;
  /// Mean number of consecutive bad rounds, 1 / r.
  double mean_burst() const { return 1.0 / spec_.p_bad_good; }

 private:
  double draw(int round, int i, int j) const;
  void start();
  void step();

  OutageSpec spec_;
  int n_;
  std::uint64_t seed_;
  int first_round_;
  int round_ = -1;  ///< the round bad_ holds; -1 = none yet
  std::vector<char> bad_;
};

}  // namespace otaform::core
