#include "core/wmac.h"

#include <algorithm>
#include <cmath>

#include "core/convex_hull.h"

namespace otaform::core {

void ChannelRealisation::set_all_slots(const Matrix& coefficients) {
  for (auto& slot : xi) slot = coefficients;
}

int delivered_links(const ChannelRealisation& channel, const std::vector<char>& transmitted) {
  const Matrix& xi = channel.links();
  int count = 0;
  for (int i = 0; i < xi.rows(); ++i) {
    for (int j = 0; j < xi.cols(); ++j) {
      count += i != j && transmitted[j] && xi(i, j) > 0.0;
    }
  }
  return count;
}

namespace {

void finish(Aggregate& a) {
  const double norm = a.normalization();
  a.valid = std::isfinite(norm) && norm > 0.0 && a.nu.allFinite();
  a.zeta = a.valid ? Vec2(a.nu(0) / norm, a.nu(1) / norm) : Vec2::Zero();
}

}  // namespace

void superpose(const ChannelRealisation& channel, const std::vector<SlotVector>& amplitudes,
               const std::vector<char>& transmitted, std::vector<Aggregate>& out) {
  const int n = channel.size();
  out.resize(n);
  const bool noisy = channel.noise.size() != 0;
  for (int i = 0; i < n; ++i) {
    Aggregate& a = out[i];
    a.nu.setZero();
    a.contributors = 0;
    for (int j = 0; j < n; ++j) {
      if (!transmitted[j] || channel.links()(i, j) <= 0.0) continue;
      ++a.contributors;
      for (int s = 0; s < kSlots; ++s) a.nu(s) += channel.xi[s](i, j) * amplitudes[j](s);
    }
    if (noisy) a.nu += channel.noise.row(i).transpose();
    finish(a);
  }
}

std::vector<DecodedLink> decode_links(const ChannelRealisation& channel,
                                      const std::vector<SlotVector>& amplitudes,
                                      const std::vector<char>& transmitted, int receiver) {
  std::vector<DecodedLink> links;
  for (int j = 0; j < channel.size(); ++j) {
    const double xi = channel.links()(receiver, j);
    if (transmitted[j] && xi > 0.0) links.push_back({j, amplitudes[j], xi});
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
  finish(a);
  return a;
}

Matrix realised_weights(const ChannelRealisation& channel, const std::vector<char>& transmitted) {
  const int n = channel.size();
  Matrix h = Matrix::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    double sum = 0.0;
    for (int j = 0; j < n; ++j) {
      if (transmitted[j] && channel.links()(i, j) > 0.0) sum += channel.links()(i, j);
    }
    if (sum <= 0.0) continue;
    for (int j = 0; j < n; ++j) {
      if (transmitted[j] && channel.links()(i, j) > 0.0) h(i, j) = channel.links()(i, j) / sum;
    }
  }
  return h;
}

double hull_excess(const ChannelRealisation& channel, const std::vector<SlotVector>& amplitudes,
                   const std::vector<char>& transmitted, const std::vector<Aggregate>& aggregates) {
  const Matrix& links = channel.links();
  double worst = 0.0;
  std::vector<Vec2> heard;
  for (int i = 0; i < static_cast<int>(aggregates.size()); ++i) {
    if (!aggregates[i].valid) continue;
    heard.clear();
    for (int j = 0; j < links.cols(); ++j) {
      if (transmitted[j] && links(i, j) > 0.0) heard.push_back(amplitudes[j].head<2>());
    }
    worst = std::max(worst, hull_distance(aggregates[i].zeta, heard));
  }
  return worst;
}

}  // namespace otaform::core
