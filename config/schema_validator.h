#pragma once
/// Validates JSON documents against a draft-7 JSON Schema (valijson) and turns the first violation
/// into a ScenarioError that names the field, the value and what was expected; also applies the
/// schema's "default"s, so the schema is the single source of structure, ranges and defaults.
///
/// Besides validation (full draft 7, by valijson), the class walks the schema itself to explain
/// errors and insert defaults. That walk follows "$ref" (local), "allOf", "if"/"then"/"else",
/// "properties", "additionalProperties" and "items"; an "if" may use only "type", "const", "enum",
/// "required" and "properties" (std::logic_error otherwise). "anyOf"/"oneOf" are not walked: the
/// schemas use "if" instead, which keeps errors specific.

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "config/json_path.h"

namespace otaform::config {

class SchemaValidator {
 public:
  /// `schema` is a whole schema document; with `definition`, documents are validated against
  /// its "#/definitions/<definition>" instead of its root. Throws std::logic_error if the schema
  /// cannot be parsed (a bug in the schema, not in user input).
  explicit SchemaValidator(nlohmann::json schema, std::string_view definition = {});
  ~SchemaValidator();
  SchemaValidator(const SchemaValidator&) = delete;
  SchemaValidator& operator=(const SchemaValidator&) = delete;

  /// Inserts the schema's "default" for every absent property whose schema has one, recursively
  /// (objects that are themselves defaulted get their own defaults too).
  void apply_defaults(nlohmann::json& doc) const;

  /// Throws ScenarioError for the most specific violation, its path starting at `prefix`.
  void validate(const nlohmann::json& doc, const JsonPath& prefix) const;

 private:
  using Nodes = std::vector<const nlohmann::json*>;

  /// The given schema nodes plus every node that applies through $ref, allOf and if/then/else.
  Nodes expand(const Nodes& nodes, const nlohmann::json& value) const;
  void expand_into(const nlohmann::json& node, const nlohmann::json& value, Nodes& out) const;
  /// The (unexpanded) schema nodes of member `token` of `container`.
  static Nodes children(const Nodes& expanded, const nlohmann::json& container,
                        const std::string& token);
  void fill_defaults(const Nodes& nodes, nlohmann::json& value) const;
  const nlohmann::json& resolve(const std::string& ref) const;

  nlohmann::json document_;
  const nlohmann::json* root_ = nullptr;
  struct Compiled;
  std::unique_ptr<Compiled> compiled_;
};

}  // namespace otaform::config
