#include "core/formation_agent.h"

#include <stdexcept>
#include <string>

#include "core/dynamics_factory.h"
#include "core/integrator.h"

namespace otaform::core {

FormationAgent::FormationAgent(const AgentSpec& spec, const IntegratorSpec& integrator,
                               const Modulation& modulation)
    : id_(spec.id),
      displacement_(spec.displacement),
      integrator_(integrator),
      modulation_(modulation),
      system_(make_tracking_system(spec.dynamics)),
      x_(system_->initial_state(spec.position, spec.heading)),
      reference_(spec.position),
      initial_heading_(spec.heading) {}

double FormationAgent::heading() const { return system_->heading(x_).value_or(initial_heading_); }

SlotVector FormationAgent::broadcast() const { return modulation_.encode(shifted_position()); }

void FormationAgent::jump(const Vec2& zeta) {
  reference_ = displacement_ + zeta;
  const Vec2 p = position();
  const double scale = 1.0 + displacement_.lpNorm<Eigen::Infinity>() +
                       zeta.lpNorm<Eigen::Infinity>() + p.lpNorm<Eigen::Infinity>() +
                       modulation_.round_off_scale();
  if ((reference_ - p).lpNorm<Eigen::Infinity>() <= kReferenceRoundOff * scale) reference_ = p;
}

void FormationAgent::restore(const State& x, const Vec2& reference) {
  if (x.size() != system_->state_dim()) {
    throw std::invalid_argument("FormationAgent::restore: agent " + std::to_string(id_) + " (" +
                                std::string(system_->name()) + ") state size mismatch, expecting " +
                                std::to_string(system_->state_dim()) + " is " +
                                std::to_string(x.size()));
  }
  x_ = x;
  reference_ = reference;
}

void FormationAgent::flow(double t0, double t1) {
  integrate(*system_, reference_, t0, t1, integrator_, x_);
}

FormationAgent run_agent(const RunSpec& run, std::size_t index) {
  return FormationAgent(run.agents.at(index), run.integrator, Modulation(run.channel.radio));
}

}  // namespace otaform::core
