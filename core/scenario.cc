#include "core/scenario.h"

namespace otaform::core {
namespace {

bool same_dynamics(const DynamicsSpec& a, const DynamicsSpec& b) {
  if (a.index() != b.index()) return false;
  if (const auto* x = std::get_if<SingleIntegratorParams>(&a)) {
    return x->k == std::get<SingleIntegratorParams>(b).k;
  }
  if (const auto* x = std::get_if<UnicycleParams>(&a)) {
    const auto& y = std::get<UnicycleParams>(b);
    return x->gamma == y.gamma && x->mu == y.mu && x->kappa == y.kappa;
  }
  const auto& x = std::get<DoubleIntegratorParams>(a);
  const auto& y = std::get<DoubleIntegratorParams>(b);
  return x.kp == y.kp && x.kd == y.kd;
}

bool same_agent(const AgentSpec& a, const AgentSpec& b) {
  return a.id == b.id && a.displacement == b.displacement && a.position == b.position &&
         a.heading == b.heading && same_dynamics(a.dynamics, b.dynamics);
}

}  // namespace

bool same_system(const RunSpec& a, const RunSpec& b) {
  if (a.seed != b.seed || a.agents.size() != b.agents.size()) return false;
  for (std::size_t i = 0; i < a.agents.size(); ++i) {
    if (!same_agent(a.agents[i], b.agents[i])) return false;
  }
  const auto& ca = a.channel;
  const auto& cb = b.channel;
  return a.timing.T_min == b.timing.T_min && a.timing.T_max == b.timing.T_max &&
         a.timing.horizon == b.timing.horizon && a.integrator.method == b.integrator.method &&
         a.integrator.dt == b.integrator.dt && ca.topology.kind == cb.topology.kind &&
         ca.topology.edge_probability == cb.topology.edge_probability &&
         ca.coefficients.kind == cb.coefficients.kind &&
         ca.coefficients.xi_min == cb.coefficients.xi_min &&
         ca.coefficients.trace == cb.coefficients.trace &&
         ca.coefficients.trace_path == cb.coefficients.trace_path;
}

}  // namespace otaform::core
