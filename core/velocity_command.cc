#include "core/velocity_command.h"

#include <cmath>
#include <type_traits>
#include <variant>

namespace otaform::core {

bool velocity_commanded(const DynamicsSpec& spec) {
  return std::visit(
      [](const auto& params) {
        return ModelTraits<std::decay_t<decltype(params)>>::kVelocityCommanded;
      },
      spec);
}

std::optional<VelocityCommand> velocity_command(const DynamicsSpec& spec,
                                                const TrackingSystem& system, const State& x,
                                                const Vec2& r) {
  if (!velocity_commanded(spec) || x.size() != system.state_dim()) return std::nullopt;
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
