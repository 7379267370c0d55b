#include "core/wmac.h"

#include <algorithm>
#include <cmath>

#include "core/convex_hull.h"

namespace otaform::core {

void ChannelRealisation::set_all_slots(const SparseMatrix& coefficients) {
  for (auto& slot : xi) slot = coefficients;
}

int delivered_links(const ChannelRealisation& channel, const std::vector<char>& transmitted) {
  const SparseMatrix& links = channel.links();
  int count = 0;
  for (int i = 0; i < channel.size(); ++i) {
    for (SparseMatrix::InnerIterator it(links, i); it; ++it) {
      const int j = static_cast<int>(it.col());
      count += i != j && channel.hears(i, j, it.value(), transmitted);
    }
  }
  return count;
}

namespace {

void finish(Aggregate& a, const Modulation& modulation) {
  const double norm = a.normalization();
  a.valid = std::isfinite(norm) && norm > modulation.detection_floor() && a.nu.allFinite();
  a.zeta = a.valid ? modulation.zeta(a.nu) : Vec2::Zero();
}

}  // namespace

void superpose(const ChannelRealisation& channel, const std::vector<SlotVector>& amplitudes,
               const std::vector<char>& transmitted, const Modulation& modulation,
               std::vector<Aggregate>& out) {
  const int n = channel.size();
  out.resize(n);
  const bool noisy = channel.noise.size() != 0;
  const SparseMatrix& links = channel.links();
  for (int i = 0; i < n; ++i) {
    Aggregate& a = out[i];
    a.nu.setZero();
    a.contributors = 0;
    // The component slots' entries of row i, walked beside the normalization slot's (a slot
    // without an entry where the normalization slot has one contributes 0 xi a_j).
    static_assert(kNormalizationSlot == 2, "one iterator per component slot");
    std::array<SparseMatrix::InnerIterator, kNormalizationSlot> slot{
        {SparseMatrix::InnerIterator(channel.xi[0], i),
         SparseMatrix::InnerIterator(channel.xi[1], i)}};
    for (SparseMatrix::InnerIterator it(links, i); it; ++it) {
      const int j = static_cast<int>(it.col());
      if (!channel.hears(i, j, it.value(), transmitted)) continue;
      ++a.contributors;
      for (int s = 0; s < kNormalizationSlot; ++s) {
        auto& at = slot[static_cast<std::size_t>(s)];
        while (at && at.col() < j) ++at;
        const double xi = at && at.col() == j ? at.value() : 0.0;
        a.nu(s) += xi * amplitudes[j](s);
      }
      a.nu(kNormalizationSlot) += it.value() * amplitudes[j](kNormalizationSlot);
    }
    if (const double w = channel.local_weight(i, transmitted); w > 0.0) {
      ++a.contributors;
      a.nu += w * amplitudes[i];
    }
    if (noisy) a.nu += channel.noise.row(i).transpose();
    finish(a, modulation);
  }
}

std::vector<DecodedLink> decode_links(const ChannelRealisation& channel,
                                      const std::vector<SlotVector>& amplitudes,
                                      const std::vector<char>& transmitted, int receiver) {
  std::vector<DecodedLink> links;
  const double w = channel.local_weight(receiver, transmitted);
  bool own = false;  // the local weight's message, in its place among the transmitters
  const auto add_own = [&](int before) {
    if (!own && w > 0.0 && receiver < before) {
      links.push_back({receiver, amplitudes[receiver], w});
      own = true;
    }
  };
  for (SparseMatrix::InnerIterator it(channel.links(), receiver); it; ++it) {
    const int j = static_cast<int>(it.col());
    add_own(j + (j == receiver ? 1 : 0));
    if (channel.hears(receiver, j, it.value(), transmitted)) {
      links.push_back({j, amplitudes[j], it.value()});
    }
  }
  add_own(channel.size() + 1);
  return links;
}

Aggregate combine_decoded(std::vector<DecodedLink> links) {
  std::sort(links.begin(), links.end(), [](const DecodedLink& a, const DecodedLink& b) {
    return a.transmitter < b.transmitter;
  });
  Aggregate a;
  for (const DecodedLink& link : links) {
    if (link.weight <= 0.0) continue;
    ++a.contributors;
    for (int s = 0; s < kSlots; ++s) a.nu(s) += link.weight * link.amplitude(s);
  }
  finish(a, Modulation());
  return a;
}

SparseMatrix realised_weights(const ChannelRealisation& channel,
                              const std::vector<char>& transmitted) {
  const int n = channel.size();
  const SparseMatrix& links = channel.links();
  SparseMatrix h(n, n);
  h.reserve(links.nonZeros() + n);
  for (int i = 0; i < n; ++i) {
    h.startVec(i);
    double sum = 0.0;
    for (SparseMatrix::InnerIterator it(links, i); it; ++it) {
      if (channel.hears(i, static_cast<int>(it.col()), it.value(), transmitted)) sum += it.value();
    }
    const double w = channel.local_weight(i, transmitted);
    sum += w;
    if (sum <= 0.0) continue;
    bool own = !(w > 0.0);  // under half duplex h_ii = w / sum, never heard over the air
    for (SparseMatrix::InnerIterator it(links, i); it; ++it) {
      const int j = static_cast<int>(it.col());
      if (!own && j >= i) {
        h.insertBack(i, i) = w / sum;
        own = true;
        if (j == i) continue;
      }
      if (channel.hears(i, j, it.value(), transmitted)) h.insertBack(i, j) = it.value() / sum;
    }
    if (!own) h.insertBack(i, i) = w / sum;
  }
  h.finalize();
  return h;
}

double hull_excess(const ChannelRealisation& channel, const std::vector<SlotVector>& amplitudes,
                   const std::vector<char>& transmitted, const Modulation& modulation,
                   const std::vector<Aggregate>& aggregates) {
  double worst = 0.0;
  std::vector<Vec2> heard;
  for (int i = 0; i < static_cast<int>(aggregates.size()); ++i) {
    if (!aggregates[i].valid) continue;
    heard.clear();
    for (SparseMatrix::InnerIterator it(channel.links(), i); it; ++it) {
      const int j = static_cast<int>(it.col());
      if (channel.hears(i, j, it.value(), transmitted)) {
        heard.push_back(modulation.value(amplitudes[j]));
      }
    }
    if (channel.local_weight(i, transmitted) > 0.0) {
      heard.push_back(modulation.value(amplitudes[i]));
    }
    // Valid with nothing heard: noise alone made nu' positive. No hull to stray from.
    if (heard.empty()) continue;
    worst = std::max(worst, hull_distance(aggregates[i].zeta, heard));
  }
  return worst;
}

}  // namespace otaform::core
