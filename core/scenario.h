#pragma once
/// The resolved description of a run: every generator expanded, every default applied.
/// config/ builds it from a scenario file; sim/ and the processes consume it. Pure data.

#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "core/types.h"

namespace otaform::core {

/// u = -k (p - r).
struct SingleIntegratorParams {
  double k = 1.0;
};
/// The paper's headway feedback-linearization law: F(z) = -gamma z + mu J z, eps = kappa ||p - r||.
struct UnicycleParams {
  double gamma = 1.0;
  double mu = 0.0;
  double kappa = 0.9;
};
/// p'' = -kp (p - r) - kd p'.
struct DoubleIntegratorParams {
  double kp = 1.0;
  double kd = 2.0;
};
using DynamicsSpec = std::variant<SingleIntegratorParams, UnicycleParams, DoubleIntegratorParams>;

struct AgentSpec {
  int id = 0;
  Vec2 displacement = Vec2::Zero();  ///< d_i
  Vec2 position = Vec2::Zero();      ///< p_i(0)
  double heading = 0.0;              ///< th_i(0), radians
  DynamicsSpec dynamics;
};

/// Communication instants: t_{k+1} - t_k = T_k ~ U[T_min, T_max] (fixed when T_min == T_max).
struct TimingSpec {
  double T_min = 0.1;
  double T_max = 0.1;
  double horizon = 30.0;
  bool fixed() const { return T_min == T_max; }
};

enum class IntegratorMethod { kRk4, kEuler };
struct IntegratorSpec {
  IntegratorMethod method = IntegratorMethod::kRk4;
  double dt = 1e-3;
};

enum class TopologyKind { kErdosRenyi, kComplete, kRing };
struct TopologySpec {
  TopologyKind kind = TopologyKind::kErdosRenyi;
  double edge_probability = 0.2;  ///< directed Erdos-Renyi, resampled until strongly connected
};

/// xi[i][j] per round: coefficient from transmitter j to receiver i (0 = no link).
struct CoefficientTrace {
  int n = 0;
  std::vector<Matrix> rounds;
};

enum class CoefficientKind { kUniform, kTrace };
struct CoefficientSpec {
  CoefficientKind kind = CoefficientKind::kUniform;
  double xi_min = 0.0;  ///< xi ~ U(xi_min, 1]
  std::string trace_path;
  std::shared_ptr<const CoefficientTrace> trace;  ///< loaded by config/ when kind == kTrace
};

enum class Protocol { kOverTheAir, kNodeToNode };
struct ChannelSpec {
  Protocol protocol = Protocol::kOverTheAir;
  TopologySpec topology;
  CoefficientSpec coefficients;
};

struct RunSpec {
  std::string label;  ///< human label, e.g. "mu = 0, T = 0.1"
  std::string slug;   ///< file-system name of the run's output folder
  std::uint64_t seed = 1;
  std::vector<AgentSpec> agents;
  TimingSpec timing;
  IntegratorSpec integrator;
  ChannelSpec channel;
};

struct Scenario {
  std::string name;
  std::string hash;  ///< digest of the resolved runs (and trace contents); processes compare it
  std::uint64_t seed = 1;
  std::vector<RunSpec> runs;
};

}  // namespace otaform::core

namespace otaform::core {

/// True when the two runs describe the same system (agents, timing, integrator, channel model,
/// seed) and may differ only in protocol, label and slug: their trajectories must be identical.
bool same_system(const RunSpec& a, const RunSpec& b);

}  // namespace otaform::core
