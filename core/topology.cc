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

/// A directed graph by receivers: receiver i hears the sources source[start[i] .. start[i + 1])
/// (ascending, i itself left out). What an Erdos-Renyi attempt draws before it is a matrix.
struct Receivers {
  std::vector<int> start;
  std::vector<int> source;
  void clear() {
    start.assign(1, 0);
    source.clear();
  }
  int size() const { return static_cast<int>(start.size()) - 1; }
};

/// How many nodes node 0 reaches along the adjacency lists adj[off[u] .. off[u + 1]).
int reached_from_first(const std::vector<int>& off, const std::vector<int>& adj, int n,
                       std::vector<char>& seen, std::vector<int>& stack) {
  seen.assign(static_cast<std::size_t>(n), 0);
  stack.assign(1, 0);
  seen[0] = 1;
  int count = 1;
  while (!stack.empty()) {
    const int u = stack.back();
    stack.pop_back();
    for (int e = off[static_cast<std::size_t>(u)]; e < off[static_cast<std::size_t>(u) + 1]; ++e) {
      const int v = adj[static_cast<std::size_t>(e)];
      if (!seen[static_cast<std::size_t>(v)]) {
        seen[static_cast<std::size_t>(v)] = 1;
        ++count;
        stack.push_back(v);
      }
    }
  }
  return count;
}

/// Strong connectivity in O(n + m): node 0 reaches everyone backwards (along the sources) and
/// forwards (along the transposed lists, built here).
bool strongly_connected(const Receivers& g) {
  const int n = g.size();
  if (n <= 1) return true;
  std::vector<char> seen;
  std::vector<int> stack;
  if (reached_from_first(g.start, g.source, n, seen, stack) != n) return false;
  std::vector<int> off(static_cast<std::size_t>(n) + 1, 0);
  for (int j : g.source) ++off[static_cast<std::size_t>(j) + 1];
  for (std::size_t u = 0; u < static_cast<std::size_t>(n); ++u) off[u + 1] += off[u];
  std::vector<int> fill(off.begin(), off.end() - 1);
  std::vector<int> hearers(g.source.size());
  for (int i = 0; i < n; ++i) {
    for (int e = g.start[static_cast<std::size_t>(i)]; e < g.start[static_cast<std::size_t>(i) + 1];
         ++e) {
      hearers[static_cast<std::size_t>(fill[static_cast<std::size_t>(g.source[e])]++)] = i;
    }
  }
  return reached_from_first(off, hearers, n, seen, stack) == n;
}

/// The graph with self-loops as a 0/1 matrix.
SparseMatrix with_self_loops(const Receivers& g) {
  const int n = g.size();
  SparseMatrix a(n, n);
  a.reserve(static_cast<Eigen::Index>(g.source.size()) + n);
  for (int i = 0; i < n; ++i) {
    a.startVec(i);
    bool self = false;
    for (int e = g.start[static_cast<std::size_t>(i)]; e < g.start[static_cast<std::size_t>(i) + 1];
         ++e) {
      const int j = g.source[static_cast<std::size_t>(e)];
      if (!self && j > i) {
        a.insertBack(i, i) = 1.0;
        self = true;
      }
      a.insertBack(i, j) = 1.0;
    }
    if (!self) a.insertBack(i, i) = 1.0;
  }
  a.finalize();
  return a;
}

/// Attempt `attempt` of round `round` of erdos_renyi: each edge j -> i (i != j) with probability
/// p, from the attempt's stream in row-major order over the off-diagonal entries (entry (i, j) is
/// word i (n - 1) + j - [j > i]). False when the draw is not strongly connected. The stream is
/// counter-based, so a draw stops at the first receiver that hears nobody without changing what
/// any other attempt draws: most draws at mean degree ~4 fail that way, long before their last
/// row. Equal to drawing the whole matrix and testing is_strongly_connected (topology_test).
bool draw_erdos_renyi(int n, double p, std::uint64_t seed, int round, int attempt, Receivers& g) {
  const RandomStream rng(seed, StreamPurpose::kTopology, static_cast<std::uint64_t>(round),
                         static_cast<std::uint64_t>(attempt));
  g.clear();
  std::uint64_t word = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i != j && RandomStream::unit(rng.at(word++)) < p) g.source.push_back(j);
    }
    g.start.push_back(static_cast<int>(g.source.size()));
    if (n > 1 && g.start[static_cast<std::size_t>(i) + 1] == g.start[static_cast<std::size_t>(i)]) {
      return false;
    }
  }
  return strongly_connected(g);
}

/// Attempt `attempt` of round `round` of erdos_renyi_sparse: the same distribution by geometric
/// skipping over the n (n - 1) off-diagonal entries in row-major order: the gap to the next edge
/// is floor(ln u / ln(1 - p)) with u in (0, 1] the attempt's next uniform (stream kSparseTopology),
/// so an attempt costs O(n + m), not O(n^2). Stops at the first receiver that hears nobody.
bool draw_sparse_erdos_renyi(int n, double p, std::uint64_t seed, int round, int attempt,
                             Receivers& g) {
  const RandomStream rng(seed, StreamPurpose::kSparseTopology, static_cast<std::uint64_t>(round),
                         static_cast<std::uint64_t>(attempt));
  g.clear();
  if (n <= 1) {
    g.start.assign(static_cast<std::size_t>(std::max(n, 0)) + 1, 0);
    return true;
  }
  const auto side = static_cast<std::uint64_t>(n - 1);
  const std::uint64_t total = static_cast<std::uint64_t>(n) * side;
  const double log_q = std::log1p(-std::min(p, 1.0));
  std::uint64_t word = 0;
  const auto gap = [&]() -> std::uint64_t {
    if (p >= 1.0) return 0;
    if (p <= 0.0) return total;
    const double u = 1.0 - RandomStream::unit(rng.at(word++));  // (0, 1]
    const double skip = std::floor(std::log(u) / log_q);
    return skip < static_cast<double>(total) ? static_cast<std::uint64_t>(skip) : total;
  };
  g.source.reserve(static_cast<std::size_t>(p * static_cast<double>(total) * 1.1) + 16);
  int row = 0;  // the receiver being filled
  for (std::uint64_t at = gap(); at < total; at += 1 + gap()) {
    const auto i = static_cast<int>(at / side);
    const auto r = static_cast<int>(at % side);
    for (; row < i; ++row) {  // close the rows before i: each must hear someone
      if (g.source.size() == static_cast<std::size_t>(g.start.back())) return false;
      g.start.push_back(static_cast<int>(g.source.size()));
    }
    g.source.push_back(r + (r >= i ? 1 : 0));
  }
  for (; row < n; ++row) {
    if (g.source.size() == static_cast<std::size_t>(g.start.back())) return false;
    g.start.push_back(static_cast<int>(g.source.size()));
  }
  return strongly_connected(g);
}

}  // namespace

bool is_strongly_connected(const SparseMatrix& adjacency) {
  const int n = static_cast<int>(adjacency.rows());
  Receivers g;
  g.clear();
  for (int i = 0; i < n; ++i) {
    for (SparseMatrix::InnerIterator it(adjacency, i); it; ++it) {
      if (it.col() != i && it.value() != 0.0) g.source.push_back(static_cast<int>(it.col()));
    }
    g.start.push_back(static_cast<int>(g.source.size()));
  }
  return strongly_connected(g);
}

SparseMatrix ring_topology(int n) {
  SparseMatrix a(n, n);
  a.reserve(2 * n);
  for (int i = 0; i < n; ++i) {  // receiver i hears itself and j = i - 1 (mod n)
    a.startVec(i);
    const int j = (i + n - 1) % n;
    if (n > 1 && j < i) a.insertBack(i, j) = 1.0;
    a.insertBack(i, i) = 1.0;
    if (n > 1 && j > i) a.insertBack(i, j) = 1.0;
  }
  a.finalize();
  return a;
}

SparseMatrix complete_topology(int n) { return sparse_of(Matrix::Ones(n, n)); }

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

SparseMatrix geometric_topology(const std::vector<Vec2>& positions, double radius) {
  const int n = static_cast<int>(positions.size());
  SparseMatrix a(n, n);
  for (int i = 0; i < n; ++i) {
    a.startVec(i);
    for (int j = 0; j < n; ++j) {
      if (i == j || (positions[i] - positions[j]).norm() <= radius) a.insertBack(i, j) = 1.0;
    }
  }
  a.finalize();
  return a;
}

SparseMatrix switching_topology(const TopologySpec& spec, int n, int round) {
  const int period = std::max(1, spec.period);
  const int phase = round % period;
  if (!spec.sequence.empty()) {
    return sparse_of(spec.sequence[static_cast<std::size_t>(round) % spec.sequence.size()]);
  }
  SparseMatrix a(n, n);
  for (int i = 0; i < n; ++i) {
    a.startVec(i);
    if (i >= phase && (i - phase) % period == 0) {  // receivers i = k (mod L) hear everyone
      for (int j = 0; j < n; ++j) a.insertBack(i, j) = 1.0;
    } else {
      a.insertBack(i, i) = 1.0;
    }
  }
  a.finalize();
  return a;
}

namespace {

SparseMatrix draw_connected(bool (*draw)(int, double, std::uint64_t, int, int, Receivers&),
                            const TopologySpec& spec, int n, std::uint64_t seed, int round,
                            int max_attempts) {
  Receivers g;
  for (int attempt = 0; attempt < max_attempts; ++attempt) {
    if (draw(n, spec.edge_probability, seed, round, attempt, g)) return with_self_loops(g);
  }
  throw std::runtime_error(
      "topology: no strongly connected Erdos-Renyi graph with n = " + std::to_string(n) +
      ", p = " + std::to_string(spec.edge_probability) + " in " + std::to_string(max_attempts) +
      " draws of round " + std::to_string(round));
}

int topology_size(const std::vector<Vec2>& positions) { return static_cast<int>(positions.size()); }

}  // namespace

namespace topology_draws {

SparseMatrix erdos_renyi(const TopologySpec& spec, const std::vector<Vec2>& positions,
                         std::uint64_t seed, int round, int max_attempts) {
  return draw_connected(draw_erdos_renyi, spec, topology_size(positions), seed, round,
                        max_attempts);
}
SparseMatrix erdos_renyi_sparse(const TopologySpec& spec, const std::vector<Vec2>& positions,
                                std::uint64_t seed, int round, int max_attempts) {
  return draw_connected(draw_sparse_erdos_renyi, spec, topology_size(positions), seed, round,
                        max_attempts);
}
SparseMatrix complete(const TopologySpec&, const std::vector<Vec2>& positions, std::uint64_t, int,
                      int) {
  return complete_topology(topology_size(positions));
}
SparseMatrix ring(const TopologySpec&, const std::vector<Vec2>& positions, std::uint64_t, int,
                  int) {
  return ring_topology(topology_size(positions));
}
SparseMatrix geometric(const TopologySpec& spec, const std::vector<Vec2>& positions, std::uint64_t,
                       int, int) {
  return geometric_topology(positions, spec.radius);
}
SparseMatrix switching(const TopologySpec& spec, const std::vector<Vec2>& positions, std::uint64_t,
                       int round, int) {
  return switching_topology(spec, topology_size(positions), round);
}

double erdos_renyi_links(const TopologySpec& spec, double n) {
  return spec.edge_probability * (n * (n > 0 ? n - 1 : 0));
}
double complete_links(const TopologySpec&, double n) { return n * (n > 0 ? n - 1 : 0); }
double ring_links(const TopologySpec&, double n) { return n; }
double switching_links(const TopologySpec& spec, double n) {
  if (spec.sequence.empty()) return std::ceil(n / spec.period) * (n - 1);
  const Matrix& first = spec.sequence.front();
  double links = 0.0;
  for (Eigen::Index i = 0; i < first.rows(); ++i) {
    for (Eigen::Index j = 0; j < first.cols(); ++j) {
      if (i != j && first(i, j) != 0.0) links += 1.0;
    }
  }
  return links;
}

}  // namespace topology_draws

std::string topology_names(bool sparse_only) {
  std::vector<std::string_view> names;
  for (const TopologyEntry& entry : kTopologyKinds) {
    if (!sparse_only || entry.sparse) names.push_back(entry.name);
  }
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) text += i + 1 == names.size() ? " or " : ", ";
    text += names[i];
  }
  return text;
}

SparseMatrix draw_topology(const TopologySpec& spec, const std::vector<Vec2>& positions,
                           std::uint64_t seed, int round, int max_attempts) {
  return topology_entry(spec.kind).draw(spec, positions, seed, round, max_attempts);
}

SparseMatrix draw_topology(const TopologySpec& spec, int n, std::uint64_t seed, int round,
                           int max_attempts) {
  if (spec.kind == TopologyKind::kGeometric) {
    throw std::invalid_argument("topology: a geometric graph needs the agents' positions");
  }
  return draw_topology(spec, std::vector<Vec2>(static_cast<std::size_t>(n), Vec2::Zero()), seed,
                       round, max_attempts);
}

}  // namespace otaform::core
