#include "core/wmac.h"

#include <algorithm>
#include <cmath>

#include "core/convex_hull.h"

namespace otaform::core {

void ChannelRealisation::set_all_slots(const Matrix& coefficients) {
  for (auto& slot : xi) slot = coefficients;
}

int delivered_links(const ChannelRealisation& channel, const std::vector<char>& transmitted) {
  const int n = channel.size();
  int count = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) count += i != j && channel.hears(i, j, transmitted);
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
  for (int i = 0; i < n; ++i) {
    Aggregate& a = out[i];
    a.nu.setZero();
    a.contributors = 0;
    for (int j = 0; j < n; ++j) {
      if (!channel.hears(i, j, transmitted)) continue;
      ++a.contributors;
      for (int s = 0; s < kSlots; ++s) a.nu(s) += channel.xi[s](i, j) * amplitudes[j](s);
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
  for (int j = 0; j < channel.size(); ++j) {
    if (channel.hears(receiver, j, transmitted)) {
      links.push_back({j, amplitudes[j], channel.links()(receiver, j)});
    } else if (j == receiver) {
      if (const double w = channel.local_weight(receiver, transmitted); w > 0.0) {
        links.push_back({j, amplitudes[j], w});
      }
    }
  }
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

Matrix realised_weights(const ChannelRealisation& channel, const std::vector<char>& transmitted) {
  const int n = channel.size();
  Matrix h = Matrix::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    double sum = 0.0;
    for (int j = 0; j < n; ++j) {
      if (channel.hears(i, j, transmitted)) sum += channel.links()(i, j);
    }
    const double w = channel.local_weight(i, transmitted);
    sum += w;
    if (sum <= 0.0) continue;
    for (int j = 0; j < n; ++j) {
      if (channel.hears(i, j, transmitted)) h(i, j) = channel.links()(i, j) / sum;
    }
    if (w > 0.0) h(i, i) = w / sum;
  }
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
    for (int j = 0; j < channel.size(); ++j) {
      if (channel.hears(i, j, transmitted)) heard.push_back(modulation.value(amplitudes[j]));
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
