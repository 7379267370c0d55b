#pragma once
/// The JSON spellings of core's enums, and models read and written through their table entries
/// (core/model_table.h): the "model" of a dynamics object, the "kind" of a coefficients object.
/// An unknown enum spelling or model name throws, naming the field (read_enum, named_model):
/// nothing falls back to a default, even past the schema.

#include <array>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "config/json_path.h"
#include "config/scenario_error.h"
#include "core/scenario.h"
#include "core/topology.h"

namespace otaform::config {

/// The JSON spelling of every value of a core enum, in the schema's order. Only the enums below
/// have one: reading or writing another does not compile (tests/config/core_json_test.cc checks
/// these lists against the schema's enums).
template <class E>
struct EnumSpellings;

template <>
struct EnumSpellings<core::IntegratorMethod> {
  static constexpr std::array<std::pair<core::IntegratorMethod, std::string_view>, 2> values{
      {{core::IntegratorMethod::kRk4, "rk4"}, {core::IntegratorMethod::kEuler, "euler"}}};
};

/// The topology kinds' names are their rows' in core::kTopologyKinds.
template <std::size_t... I>
constexpr auto topology_spellings(std::index_sequence<I...>) {
  return std::array<std::pair<core::TopologyKind, std::string_view>, sizeof...(I)>{
      {{core::kTopologyKinds[I].kind, core::kTopologyKinds[I].name}...}};
}
template <>
struct EnumSpellings<core::TopologyKind> {
  static constexpr auto values =
      topology_spellings(std::make_index_sequence<core::kTopologyKinds.size()>{});
};

template <>
struct EnumSpellings<core::Protocol> {
  static constexpr std::array<std::pair<core::Protocol, std::string_view>, 2> values{
      {{core::Protocol::kOverTheAir, "ota"}, {core::Protocol::kNodeToNode, "node_to_node"}}};
};

template <>
struct EnumSpellings<core::GroupAssignment> {
  static constexpr std::array<std::pair<core::GroupAssignment, std::string_view>, 2> values{
      {{core::GroupAssignment::kRandom, "random"}, {core::GroupAssignment::kRotating, "rotating"}}};
};

/// "a, b, c": the spellings of E.
template <class E>
std::string spelling_list() {
  std::string text;
  for (const auto& [value, name] : EnumSpellings<E>::values) {
    text += (text.empty() ? "" : ", ") + std::string(name);
  }
  return text;
}

/// The spelling of `value`. Throws std::logic_error for a value the list lacks (an enum value
/// added without its spelling).
template <class E>
std::string_view spelling(E value) {
  for (const auto& [known, name] : EnumSpellings<E>::values) {
    if (known == value) return name;
  }
  throw std::logic_error("config::spelling: a value of an enum without its JSON spelling");
}

/// The value that `name`, the value at `path`, spells. Throws ScenarioError naming the field,
/// the value and the spellings when it spells none.
template <class E>
E read_enum(const nlohmann::json& name, const JsonPath& path) {
  if (name.is_string()) {
    for (const auto& [value, known] : EnumSpellings<E>::values) {
      if (name.get<std::string>() == known) return value;
    }
  }
  throw_at(path, name, "expected one of " + spelling_list<E>());
}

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

namespace otaform::core {

// Found by ADL: nlohmann::json j = IntegratorMethod::kRk4;  // "rk4". No from_json: read_enum.
inline void to_json(nlohmann::json& j, IntegratorMethod value) {
  j = std::string(config::spelling(value));
}
inline void to_json(nlohmann::json& j, TopologyKind value) {
  j = std::string(config::spelling(value));
}
inline void to_json(nlohmann::json& j, Protocol value) { j = std::string(config::spelling(value)); }
inline void to_json(nlohmann::json& j, GroupAssignment value) {
  j = std::string(config::spelling(value));
}

}  // namespace otaform::core
