#include "core/topology.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/random_stream.h"

namespace otaform::core {
namespace {

/// Nodes reachable from node 0 over the n x n 0/1 edges (edge[i n + j]: j -> i), forward
/// (j -> i) or backward.
int reachable_from_first(const std::vector<std::uint8_t>& edge, int n, bool forward) {
  std::vector<char> seen(static_cast<std::size_t>(n), 0);
  std::vector<int> stack{0};
  seen[0] = 1;
  int count = 1;
  while (!stack.empty()) {
    const int u = stack.back();
    stack.pop_back();
    for (int v = 0; v < n; ++v) {
      const std::size_t at =
          forward ? static_cast<std::size_t>(v) * n + u : static_cast<std::size_t>(u) * n + v;
      if (edge[at] != 0 && !seen[static_cast<std::size_t>(v)]) {
        seen[static_cast<std::size_t>(v)] = 1;
        ++count;
        stack.push_back(v);
      }
    }
  }
  return count;
}

/// Attempt `attempt` of round `round`: each edge j -> i (i != j) with probability p, from the
/// attempt's stream in row-major order over the off-diagonal entries (entry (i, j) is word
/// i (n - 1) + j - [j > i]). nullopt when the draw is not strongly connected. The stream is
/// counter-based, so a draw stops at the first receiver that hears nobody without changing what
/// any other attempt draws: most draws at mean degree ~4 fail that way, long before their last
/// row. Equal to drawing the whole matrix and testing is_strongly_connected (topology_test).
/// `edge` and `out_degree` are scratch space, resized here.
std::optional<Matrix> strongly_connected_erdos_renyi(int n, double p, std::uint64_t seed, int round,
                                                     int attempt, std::vector<std::uint8_t>& edge,
                                                     std::vector<int>& out_degree) {
  const RandomStream rng(seed, StreamPurpose::kTopology, static_cast<std::uint64_t>(round),
                         static_cast<std::uint64_t>(attempt));
  const auto side = static_cast<std::size_t>(n);
  edge.assign(side * side, 0);
  out_degree.assign(side, 0);
  std::uint64_t word = 0;
  for (std::size_t i = 0; i < side; ++i) {
    int in_degree = 0;
    for (std::size_t j = 0; j < side; ++j) {
      if (i == j) continue;
      if (RandomStream::unit(rng.at(word++)) < p) {
        edge[i * side + j] = 1;
        ++in_degree;
        ++out_degree[j];
      }
    }
    if (n > 1 && in_degree == 0) return std::nullopt;
  }
  if (n > 1 &&
      (std::find(out_degree.begin(), out_degree.end(), 0) != out_degree.end() ||
       reachable_from_first(edge, n, true) != n || reachable_from_first(edge, n, false) != n)) {
    return std::nullopt;
  }
  Matrix a = Matrix::Identity(n, n);
  for (std::size_t i = 0; i < side; ++i) {
    for (std::size_t j = 0; j < side; ++j) {
      if (edge[i * side + j] != 0)
        a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = 1.0;
    }
  }
  return a;
}

}  // namespace

bool is_strongly_connected(const Matrix& adjacency) {
  const int n = static_cast<int>(adjacency.rows());
  if (n <= 1) return true;
  std::vector<std::uint8_t> edge(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      edge[static_cast<std::size_t>(i) * static_cast<std::size_t>(n) +
           static_cast<std::size_t>(j)] = adjacency(i, j) != 0.0 ? 1 : 0;
    }
  }
  return reachable_from_first(edge, n, true) == n && reachable_from_first(edge, n, false) == n;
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
  std::vector<std::uint8_t> edge;
  std::vector<int> out_degree;
  for (int attempt = 0; attempt < max_attempts; ++attempt) {
    if (auto a = strongly_connected_erdos_renyi(n, spec.edge_probability, seed, round, attempt,
                                                edge, out_degree)) {
      return *std::move(a);
    }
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
