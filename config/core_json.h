#pragma once
/// The JSON spellings of core's enums, and models read and written through their table entries
/// (core/model_table.h): the "model" of a dynamics object, the "kind" of a coefficients object.
/// (nlohmann maps an unknown enum string to the first value: the schema has rejected those
/// already. An unknown model name throws: named_model.)

#include <nlohmann/json.hpp>
#include <string>

#include "config/json_path.h"
#include "config/scenario_error.h"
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
NLOHMANN_JSON_SERIALIZE_ENUM(Protocol, {{Protocol::kOverTheAir, "ota"},
                                        {Protocol::kNodeToNode, "node_to_node"}})

}  // namespace otaform::core

namespace otaform::config {

/// "a, b, c": the names of the models of `Variant`.
template <class Variant>
std::string model_name_list() {
  std::string text;
  for (const std::string_view name : core::model_names<Variant>()) {
    text += (text.empty() ? "" : ", ") + std::string(name);
  }
  return text;
}

/// The model (of core::DynamicsSpec or core::CoefficientSpec) that `name`, the value at `path`,
/// names, with its default parameters. Throws ScenarioError naming the value and the models the
/// table has when none has that name (the schema's enum should have caught it first).
template <class Variant>
Variant named_model(const nlohmann::json& name, const JsonPath& path) {
  if (name.is_string()) {
    if (auto model = core::default_model<Variant>(name.get<std::string>())) return *model;
  }
  throw_at(path, name, "expected one of " + model_name_list<Variant>());
}

/// Sets every parameter of `params` from the number of the same name in `object` (defaults
/// applied: the schema's are the table's, tests/config/model_schema_test.cc).
template <class P>
void read_params(const nlohmann::json& object, P& params) {
  for (const auto& param : core::params_of<P>()) {
    param.ref(params) = object.at(param.name).template get<double>();
  }
}

/// Writes every parameter of `params` into `object` under its field name.
template <class P>
void write_params(const P& params, nlohmann::json& object) {
  for (const auto& param : core::params_of<P>()) object[param.name] = param.cref(params);
}

}  // namespace otaform::config
