#pragma once
#include <memory>

#include "core/scenario.h"
#include "core/tracking_system.h"

namespace otaform::core {

/// The closed-loop system an agent's dynamics spec names.
std::unique_ptr<TrackingSystem> make_tracking_system(const DynamicsSpec& spec);

}  // namespace otaform::core
