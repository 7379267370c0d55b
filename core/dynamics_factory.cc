#include "core/dynamics_factory.h"

#include <type_traits>

namespace otaform::core {

std::unique_ptr<TrackingSystem> make_tracking_system(const DynamicsSpec& spec) {
  return std::visit(
      [](const auto& params) { return ModelTraits<std::decay_t<decltype(params)>>::build(params); },
      spec);
}

}  // namespace otaform::core
