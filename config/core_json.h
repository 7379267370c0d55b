#pragma once
/// The JSON spellings of core's enums and dynamics models, as scenario files write them.
/// (nlohmann maps an unknown string to the first value: the schema has rejected those already.)

#include <nlohmann/json.hpp>
#include <string>

#include "core/scenario.h"

namespace otaform::core {

// Found by ADL: nlohmann::json j = IntegratorMethod::kRk4;  // "rk4"
NLOHMANN_JSON_SERIALIZE_ENUM(IntegratorMethod,
                             {{IntegratorMethod::kRk4, "rk4"}, {IntegratorMethod::kEuler, "euler"}})
NLOHMANN_JSON_SERIALIZE_ENUM(TopologyKind, {{TopologyKind::kErdosRenyi, "erdos_renyi"},
                                            {TopologyKind::kComplete, "complete"},
                                            {TopologyKind::kRing, "ring"},
                                            {TopologyKind::kGeometric, "geometric"},
                                            {TopologyKind::kSwitching, "switching"}})
NLOHMANN_JSON_SERIALIZE_ENUM(CoefficientKind, {{CoefficientKind::kUniform, "uniform"},
                                               {CoefficientKind::kTrace, "trace"},
                                               {CoefficientKind::kStatic, "static"},
                                               {CoefficientKind::kRayleigh, "rayleigh"},
                                               {CoefficientKind::kRician, "rician"},
                                               {CoefficientKind::kPathLoss, "path_loss"}})
NLOHMANN_JSON_SERIALIZE_ENUM(Protocol, {{Protocol::kOverTheAir, "ota"},
                                        {Protocol::kNodeToNode, "node_to_node"}})

}  // namespace otaform::core

namespace otaform::config {

/// "single_integrator", "unicycle", "double_integrator", "differential_drive" or "car_like":
/// the scenario file's "model".
std::string model_name(const core::DynamicsSpec& dynamics);

}  // namespace otaform::config
