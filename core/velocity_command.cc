#include "core/velocity_command.h"

#include <cmath>

namespace otaform::core {

bool velocity_commanded(const TrackingSystem& system) {
  const State at_rest = system.initial_state(Vec2::Zero(), 0.0);
  const bool heading = system.heading(at_rest).has_value();
  return system.state_dim() == (heading ? 3 : 2);
}

std::optional<VelocityCommand> velocity_command(const TrackingSystem& system, const State& x,
                                                const Vec2& r) {
  if (!velocity_commanded(system) || x.size() != system.state_dim()) return std::nullopt;
  State dx;
  system.derivative(x, r, dx);
  VelocityCommand command;
  const std::optional<double> th = system.heading(x);
  if (!th) {
    command.linear = dx.head<2>();
    return command;
  }
  const Vec2 e(std::cos(*th), std::sin(*th));
  const Vec2 left(-e.y(), e.x());  // J e
  command.linear = Vec2(e.dot(dx.head<2>()), left.dot(dx.head<2>()));
  command.angular = dx(2);
  return command;
}

}  // namespace otaform::core
