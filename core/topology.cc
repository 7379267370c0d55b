#include "core/topology.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/random_stream.h"

namespace otaform::core {
namespace {

/// Nodes reachable from node 0 following edges forward (forward = true: j -> i) or backward.
int reachable_from_first(const Matrix& a, bool forward) {
  const int n = static_cast<int>(a.rows());
  std::vector<char> seen(n, 0);
  std::vector<int> stack{0};
  seen[0] = 1;
  int count = 1;
  while (!stack.empty()) {
    const int u = stack.back();
    stack.pop_back();
    for (int v = 0; v < n; ++v) {
      const double edge = forward ? a(v, u) : a(u, v);
      if (edge != 0.0 && !seen[v]) {
        seen[v] = 1;
        ++count;
        stack.push_back(v);
      }
    }
  }
  return count;
}

Matrix erdos_renyi(int n, double p, std::uint64_t seed, int round, int attempt) {
  RandomStream rng(seed, StreamPurpose::kTopology, static_cast<std::uint64_t>(round),
                   static_cast<std::uint64_t>(attempt));
  Matrix a = Matrix::Identity(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i != j && rng.uniform() < p) a(i, j) = 1.0;
    }
  }
  return a;
}

}  // namespace

bool is_strongly_connected(const Matrix& adjacency) {
  const int n = static_cast<int>(adjacency.rows());
  if (n <= 1) return true;
  return reachable_from_first(adjacency, true) == n && reachable_from_first(adjacency, false) == n;
}

Matrix ring_topology(int n) {
  Matrix a = Matrix::Identity(n, n);
  for (int j = 0; j < n && n > 1; ++j) a((j + 1) % n, j) = 1.0;
  return a;
}

Matrix complete_topology(int n) { return Matrix::Ones(n, n); }

double erdos_renyi_connectivity_bound(int n, double p) {
  if (n <= 1) return 1.0;
  return std::pow(1.0 - std::pow(1.0 - p, n - 1), n);
}

double erdos_renyi_min_p(int n, double bound) {
  double lo = 0.0;
  double hi = 1.0;
  while (hi - lo > 1e-6) {  // the bound grows with p
    const double mid = 0.5 * (lo + hi);
    (erdos_renyi_connectivity_bound(n, mid) >= bound ? hi : lo) = mid;
  }
  return hi;
}

Matrix geometric_topology(const std::vector<Vec2>& positions, double radius) {
  const int n = static_cast<int>(positions.size());
  Matrix a = Matrix::Identity(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i != j && (positions[i] - positions[j]).norm() <= radius) a(i, j) = 1.0;
    }
  }
  return a;
}

Matrix switching_topology(const TopologySpec& spec, int n, int round) {
  const int period = std::max(1, spec.period);
  const int phase = round % period;
  if (!spec.sequence.empty()) {
    return spec.sequence[static_cast<std::size_t>(round) % spec.sequence.size()];
  }
  Matrix a = Matrix::Identity(n, n);
  for (int i = phase; i < n; i += period) a.row(i).setOnes();
  return a;
}

Matrix draw_topology(const TopologySpec& spec, const std::vector<Vec2>& positions,
                     std::uint64_t seed, int round, int max_attempts) {
  const int n = static_cast<int>(positions.size());
  switch (spec.kind) {
    case TopologyKind::kComplete:
      return complete_topology(n);
    case TopologyKind::kRing:
      return ring_topology(n);
    case TopologyKind::kGeometric:
      return geometric_topology(positions, spec.radius);
    case TopologyKind::kSwitching:
      return switching_topology(spec, n, round);
    case TopologyKind::kErdosRenyi:
      break;
  }
  for (int attempt = 0; attempt < max_attempts; ++attempt) {
    Matrix a = erdos_renyi(n, spec.edge_probability, seed, round, attempt);
    if (is_strongly_connected(a)) return a;
  }
  throw std::runtime_error(
      "topology: no strongly connected Erdos-Renyi graph with n = " + std::to_string(n) +
      ", p = " + std::to_string(spec.edge_probability) + " in " + std::to_string(max_attempts) +
      " draws of round " + std::to_string(round));
}

Matrix draw_topology(const TopologySpec& spec, int n, std::uint64_t seed, int round,
                     int max_attempts) {
  if (spec.kind == TopologyKind::kGeometric) {
    throw std::invalid_argument("topology: a geometric graph needs the agents' positions");
  }
  return draw_topology(spec, std::vector<Vec2>(static_cast<std::size_t>(n), Vec2::Zero()), seed,
                       round, max_attempts);
}

}  // namespace otaform::core
