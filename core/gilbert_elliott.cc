#include "core/gilbert_elliott.h"

#include <stdexcept>
#include <string>

#include "core/random_stream.h"

namespace otaform::core {

GilbertElliott::GilbertElliott(const OutageSpec& spec, int n, std::uint64_t seed, int first_round)
    : spec_(spec),
      n_(n),
      seed_(seed),
      first_round_(first_round),
      bad_(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0) {}

double GilbertElliott::stationary_outage() const {
  const double sum = spec_.p_good_bad + spec_.p_bad_good;
  return sum > 0.0 ? spec_.p_good_bad / sum : 0.0;
}

double GilbertElliott::draw(int round, int i, int j) const {
  return RandomStream(seed_, StreamPurpose::kOutage, static_cast<std::uint64_t>(round),
                      static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(j))
      .uniform();
}

void GilbertElliott::start() {
  const double pi_bad = stationary_outage();
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) {
      bad_[static_cast<std::size_t>(i * n_ + j)] = i != j && draw(first_round_, i, j) < pi_bad;
    }
  }
  round_ = first_round_;
}

void GilbertElliott::step() {
  ++round_;
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) {
      if (i == j) continue;
      char& bad = bad_[static_cast<std::size_t>(i * n_ + j)];
      const double u = draw(round_, i, j);
      bad = bad ? !(u < spec_.p_bad_good) : u < spec_.p_good_bad;
    }
  }
}

void GilbertElliott::advance_to(int round) {
  if (round < first_round_) {
    throw std::out_of_range("GilbertElliott: round " + std::to_string(round) +
                            " precedes the chain's first round " + std::to_string(first_round_));
  }
  if (round_ < 0 || round < round_) start();
  while (round_ < round) step();
}

}  // namespace otaform::core
