// config/scenario.schema.json against the model tables (core/dynamics_models.h,
// core/coefficient_models.h), both ways: the schema validates and fills in defaults, the tables
// resolve, write back and compare, so a model or field in one and not the other, or two
// defaults that differ, would silently change what a file means.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "config/core_json.h"
#include "config/embedded_schemas.h"
#include "core/scenario.h"

namespace otaform::config {
namespace {

using nlohmann::json;

const json& schema() {
  static const json parsed = json::parse(scenario_schema_text());
  return parsed;
}

const json& definition(const std::string& name) { return schema().at("definitions").at(name); }

/// The node, with a local "$ref" followed.
const json& resolved(const json& node) {
  const auto ref = node.find("$ref");
  if (ref == node.end()) return node;
  const std::string prefix = "#/definitions/";
  const std::string target = ref->get<std::string>();
  EXPECT_EQ(target.rfind(prefix, 0), 0u) << target;
  return definition(target.substr(prefix.size()));
}

/// The names an "if" branch of `family` selects by its `key` ("const" or "enum").
std::vector<std::string> selected_names(const json& branch, const std::string& key) {
  const json& condition = branch.at("if").at("properties").at(key);
  if (condition.contains("const")) return {condition.at("const").get<std::string>()};
  return condition.at("enum").get<std::vector<std::string>>();
}

/// The "then" schemas of the branches of `family` that select `name`.
std::vector<const json*> branches_for(const json& family, const std::string& key,
                                      const std::string& name) {
  std::vector<const json*> found;
  for (const json& branch : family.at("allOf")) {
    for (const std::string& selected : selected_names(branch, key)) {
      if (selected == name) found.push_back(&resolved(branch.at("then")));
    }
  }
  return found;
}

template <class Variant>
std::vector<std::string> table_names() {
  std::vector<std::string> names;
  for (const std::string_view name : core::model_names<Variant>()) names.emplace_back(name);
  return names;
}

std::set<std::string> field_names(const json& then, const std::string& key) {
  std::set<std::string> names;
  for (const auto& item : then.at("properties").items()) {
    if (item.key() != key) names.insert(item.key());
  }
  return names;
}

std::set<std::string> required_fields(const json& then) {
  const auto required = then.find("required");
  if (required == then.end()) return {};
  return required->get<std::set<std::string>>();
}

/// For every model of `Variant`: one schema branch, closed (additionalProperties false), whose
/// fields are the entry's parameters with the entry's defaults, required exactly when the entry
/// has no default.
template <class Variant>
void expect_schema_matches_table(const std::string& family_name, const std::string& key) {
  const json& family = definition(family_name);
  SCOPED_TRACE(family_name);

  EXPECT_EQ(family.at("properties").at(key).at("enum").get<std::vector<std::string>>(),
            table_names<Variant>());
  const std::vector<std::string> names = table_names<Variant>();
  for (const json& branch : family.at("allOf")) {
    for (const std::string& selected : selected_names(branch, key)) {
      EXPECT_NE(std::find(names.begin(), names.end(), selected), names.end())
          << "the schema has a branch for '" << selected << "', the table no entry";
    }
  }

  core::for_each_model<Variant>([&](const auto& defaults) {
    using P = std::decay_t<decltype(defaults)>;
    const std::string name(core::ModelTraits<P>::kName);
    SCOPED_TRACE(name);
    const std::vector<const json*> branches = branches_for(family, key, name);
    ASSERT_EQ(branches.size(), 1u) << "expected one schema branch for " << name;
    const json& then = *branches.front();
    EXPECT_EQ(then.value("additionalProperties", true), false);

    std::set<std::string> fields;
    std::set<std::string> required;
    if constexpr (std::is_same_v<P, core::TraceCoefficients>) {
      fields = required = {core::ModelTraits<P>::kFileField};
    } else {
      for (const auto& param : core::params_of<P>()) {
        fields.insert(param.name);
        const json& property = then.at("properties").at(param.name);
        if (param.presence == core::Presence::kRequired) {
          required.insert(param.name);
          EXPECT_FALSE(property.contains("default")) << param.name;
        } else {
          ASSERT_TRUE(property.contains("default")) << param.name;
          EXPECT_EQ(property.at("default").template get<double>(), param.default_value())
              << param.name;
        }
      }
    }
    EXPECT_EQ(field_names(then, key), fields);
    EXPECT_EQ(required_fields(then), required);
  });
}

TEST(ModelSchema, DynamicsModelsAreTheTablesWithItsFieldsAndDefaults) {
  expect_schema_matches_table<core::DynamicsSpec>("dynamics", "model");
}

TEST(ModelSchema, CoefficientModelsAreTheTablesWithItsFieldsAndDefaults) {
  expect_schema_matches_table<core::CoefficientSpec>("coefficients", "kind");
}

TEST(ModelSchema, TheDefaultCoefficientKindIsTheDefaultCoefficientSpec) {
  EXPECT_EQ(definition("coefficients").at("properties").at("kind").at("default"),
            std::string(core::model_name(core::CoefficientSpec{})));
}

/// The schema's enum of the field, and its default, against the spellings of E, in order.
template <class E>
void expect_enum_is_the_spellings(const std::string& definition_name, const std::string& field,
                                  E default_value) {
  SCOPED_TRACE(definition_name + "." + field);
  const json& property = definition(definition_name).at("properties").at(field);
  std::vector<std::string> spellings;
  for (const auto& [value, name] : EnumSpellings<E>::values) {
    spellings.emplace_back(name);
    EXPECT_EQ(spelling(value), name);
  }
  EXPECT_EQ(property.at("enum").get<std::vector<std::string>>(), spellings);
  EXPECT_EQ(property.at("default"), std::string(spelling(default_value)));
}

TEST(ModelSchema, EnumFieldsAreTheSpellingsOfTheirEnums) {
  expect_enum_is_the_spellings("integrator", "method", core::IntegratorSpec{}.method);
  expect_enum_is_the_spellings("channel", "protocol", core::ChannelSpec{}.protocol);
  expect_enum_is_the_spellings("topology", "kind", core::TopologySpec{}.kind);
  expect_enum_is_the_spellings("duplex", "assignment", core::DuplexSpec{}.assignment);
}

}  // namespace
}  // namespace otaform::config
