#include "config/schema_validator.h"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <utility>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include "config/scenario_error.h"

namespace otaform::config {
namespace {

using nlohmann::json;

bool has_type(const std::string& type, const json& value) {
  if (type == "number") return value.is_number();
  if (type == "integer") return value.is_number_integer();
  if (type == "string") return value.is_string();
  if (type == "object") return value.is_object();
  if (type == "array") return value.is_array();
  if (type == "boolean") return value.is_boolean();
  if (type == "null") return value.is_null();
  throw std::logic_error("unknown JSON Schema type '" + type + "'");
}

bool type_matches(const json& type, const json& value) {
  if (type.is_string()) return has_type(type.get<std::string>(), value);
  return std::any_of(type.begin(), type.end(),
                     [&](const json& t) { return has_type(t.get<std::string>(), value); });
}

/// "a, b, c": strings bare, anything else as JSON.
std::string joined(const json& values) {
  std::string text;
  for (const json& v : values) {
    text += (text.empty() ? "" : ", ") + (v.is_string() ? v.get<std::string>() : v.dump());
  }
  return text;
}

std::string joined_keys(const json& object) {
  std::string text;
  for (const auto& item : object.items()) text += (text.empty() ? "" : ", ") + item.key();
  return text;
}

std::string type_phrase(const json& type) {
  const auto phrase = [](const std::string& t) -> std::string {
    if (t == "integer" || t == "object" || t == "array") return "an " + t;
    if (t == "boolean") return "true or false";
    return t == "null" ? t : "a " + t;
  };
  if (type.is_string()) return phrase(type.get<std::string>());
  std::string text;
  for (const json& t : type) text += (text.empty() ? "" : " or ") + phrase(t.get<std::string>());
  return text;
}

/// Does `value` satisfy an "if" condition? Only the keywords the schemas use there.
bool matches(const json& condition, const json& value) {
  for (const auto& [keyword, argument] : condition.items()) {
    bool ok = true;
    if (keyword == "description") {
      continue;
    } else if (keyword == "type") {
      ok = type_matches(argument, value);
    } else if (keyword == "const") {
      ok = value == argument;
    } else if (keyword == "enum") {
      ok = std::find(argument.begin(), argument.end(), value) != argument.end();
    } else if (keyword == "required") {
      ok = !value.is_object() || std::all_of(argument.begin(), argument.end(), [&](const json& k) {
        return value.contains(k.get<std::string>());
      });
    } else if (keyword == "properties") {
      for (const auto& [key, sub] : argument.items()) {
        ok = ok && (!value.is_object() || !value.contains(key) || matches(sub, value.at(key)));
      }
    } else {
      throw std::logic_error("unsupported keyword '" + keyword + "' in an 'if' condition");
    }
    if (!ok) return false;
  }
  return true;
}

/// What `keyword` (with `argument`) asks of `value` when `value` violates it; empty otherwise.
std::string keyword_failure(const std::string& keyword, const json& argument, const json& value) {
  if (keyword == "enum") {
    const bool ok = std::find(argument.begin(), argument.end(), value) != argument.end();
    return ok ? "" : "one of " + joined(argument);
  }
  if (keyword == "const") return value == argument ? "" : argument.dump();
  if (value.is_number() && argument.is_number()) {
    // long double holds every int64 and uint64 exactly: seeds near 2^63 compare right.
    const auto x = value.get<long double>();
    const auto a = argument.get<long double>();
    if (keyword == "minimum" && x < a) return "a number >= " + argument.dump();
    if (keyword == "exclusiveMinimum" && x <= a) return "a number > " + argument.dump();
    if (keyword == "maximum" && x > a) return "a number <= " + argument.dump();
    if (keyword == "exclusiveMaximum" && x >= a) return "a number < " + argument.dump();
  }
  if (value.is_string()) {
    const auto& s = value.get_ref<const std::string&>();
    if (keyword == "minLength" && s.size() < argument.get<std::size_t>()) {
      return "a string of at least " + argument.dump() + " characters";
    }
    if (keyword == "maxLength" && s.size() > argument.get<std::size_t>()) {
      return "a string of at most " + argument.dump() + " characters";
    }
  }
  if (value.is_array()) {
    if (keyword == "minItems" && value.size() < argument.get<std::size_t>()) {
      return "at least " + argument.dump() + " items";
    }
    if (keyword == "maxItems" && value.size() > argument.get<std::size_t>()) {
      return "at most " + argument.dump() + " items";
    }
  }
  if (value.is_object()) {
    if (keyword == "minProperties" && value.size() < argument.get<std::size_t>()) {
      return "at least " + argument.dump() + " fields";
    }
    if (keyword == "maxProperties" && value.size() > argument.get<std::size_t>()) {
      return "at most " + argument.dump() + " fields";
    }
  }
  return "";
}

/// The human reading of why `value` fails the applicable schema `nodes`, if one can be found.
/// Order: type, then missing and unknown fields, then every other keyword; a node's
/// "description" (written as the expectation, e.g. "0 < kappa < 1") beats the keyword's phrase.
std::optional<ScenarioError> explain(const std::vector<const json*>& nodes, const json& value,
                                     const JsonPath& path) {
  const auto expected = [&](const json& node, const std::string& phrase) {
    const auto description = node.find("description");
    const bool described = description != node.end() && description->is_string();
    return ScenarioError(path.str(), error_value_text(value),
                         "expected " + (described ? description->get<std::string>() : phrase));
  };
  for (const json* node : nodes) {
    const auto type = node->find("type");
    if (type != node->end() && !type_matches(*type, value))
      return expected(*node, type_phrase(*type));
  }
  if (value.is_object()) {
    for (const json* node : nodes) {
      for (const json& key : node->value("required", json::array())) {
        if (!value.contains(key.get<std::string>())) {
          return ScenarioError(path.str(), "",
                               "missing required field '" + key.get<std::string>() + "'");
        }
      }
    }
    for (const json* node : nodes) {
      const auto additional = node->find("additionalProperties");
      if (additional == node->end() || *additional != false) continue;
      const json properties = node->value("properties", json::object());
      for (const auto& item : value.items()) {
        if (!properties.contains(item.key())) {
          return ScenarioError(path.str(), "",
                               "unknown field '" + item.key() + "' (expected one of " +
                                   joined_keys(properties) + ")");
        }
      }
    }
  }
  for (const json* node : nodes) {
    if (!node->is_object()) continue;
    for (const auto& [keyword, argument] : node->items()) {
      const std::string phrase = keyword_failure(keyword, argument, value);
      if (!phrase.empty()) return expected(*node, phrase);
    }
  }
  return std::nullopt;
}

/// "[name]" -> "name": valijson's context tokens.
std::string context_token(const std::string& token) {
  return token.size() >= 2 && token.front() == '[' && token.back() == ']'
             ? token.substr(1, token.size() - 2)
             : token;
}

bool insert_defaults(const std::vector<const json*>& nodes, json& value) {
  bool inserted = false;
  for (const json* node : nodes) {
    const auto properties = node->find("properties");
    if (properties == node->end() || !properties->is_object()) continue;
    for (const auto& [key, schema] : properties->items()) {
      if (!value.contains(key) && schema.is_object() && schema.contains("default")) {
        value[key] = schema.at("default");
        inserted = true;
      }
    }
  }
  return inserted;
}

}  // namespace

struct SchemaValidator::Compiled {
  valijson::Schema schema;
};

SchemaValidator::SchemaValidator(nlohmann::json schema, std::string_view definition)
    : document_(std::move(schema)), compiled_(std::make_unique<Compiled>()) {
  json target;
  if (definition.empty()) {
    root_ = &document_;
    target = document_;
  } else {
    const std::string name(definition);
    root_ = &resolve("#/definitions/" + name);
    target = {{"$ref", "#/definitions/" + name}, {"definitions", document_.at("definitions")}};
  }
  try {
    valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
    const valijson::adapters::NlohmannJsonAdapter adapter(target);
    parser.populateSchema(adapter, compiled_->schema);
  } catch (const std::exception& e) {
    throw std::logic_error(std::string("invalid JSON Schema: ") + e.what());
  }
}

SchemaValidator::~SchemaValidator() = default;

const nlohmann::json& SchemaValidator::resolve(const std::string& ref) const {
  if (ref.empty() || ref.front() != '#') {
    throw std::logic_error("only local schema references are supported, not '" + ref + "'");
  }
  try {
    return document_.at(json::json_pointer(ref.substr(1)));
  } catch (const json::exception&) {
    throw std::logic_error("unresolved schema reference '" + ref + "'");
  }
}

void SchemaValidator::expand_into(const nlohmann::json& node, const nlohmann::json& value,
                                  Nodes& out) const {
  out.push_back(&node);
  if (!node.is_object()) return;  // boolean schema
  if (const auto ref = node.find("$ref"); ref != node.end()) {
    expand_into(resolve(ref->get<std::string>()), value, out);
    return;  // draft 7: the siblings of $ref are ignored
  }
  if (const auto all = node.find("allOf"); all != node.end()) {
    for (const json& sub : *all) expand_into(sub, value, out);
  }
  if (const auto condition = node.find("if"); condition != node.end()) {
    const auto branch = node.find(matches(*condition, value) ? "then" : "else");
    if (branch != node.end()) expand_into(*branch, value, out);
  }
}

SchemaValidator::Nodes SchemaValidator::expand(const Nodes& nodes,
                                               const nlohmann::json& value) const {
  Nodes out;
  for (const json* node : nodes) expand_into(*node, value, out);
  return out;
}

SchemaValidator::Nodes SchemaValidator::children(const Nodes& expanded,
                                                 const nlohmann::json& container,
                                                 const std::string& token) {
  Nodes out;
  for (const json* node : expanded) {
    if (!node->is_object()) continue;
    if (container.is_array()) {
      const auto items = node->find("items");
      if (items != node->end() && !items->is_array()) out.push_back(&*items);
      continue;
    }
    const auto properties = node->find("properties");
    if (properties != node->end() && properties->contains(token)) {
      out.push_back(&properties->at(token));
      continue;
    }
    const auto additional = node->find("additionalProperties");
    if (additional != node->end() && additional->is_object()) out.push_back(&*additional);
  }
  return out;
}

void SchemaValidator::fill_defaults(const Nodes& nodes, nlohmann::json& value) const {
  Nodes expanded = expand(nodes, value);
  if (value.is_object()) {
    // A default can switch an if/then branch on (e.g. "kind"), which brings more defaults.
    while (insert_defaults(expanded, value)) expanded = expand(nodes, value);
    for (auto& item : value.items()) {
      fill_defaults(children(expanded, value, item.key()), item.value());
    }
  } else if (value.is_array()) {
    const Nodes items = children(expanded, value, "");
    for (json& element : value) fill_defaults(items, element);
  }
}

void SchemaValidator::apply_defaults(nlohmann::json& doc) const { fill_defaults({root_}, doc); }

void SchemaValidator::validate(const nlohmann::json& doc, const JsonPath& prefix) const {
  valijson::Validator validator;  // strict types: "1" is not a number
  valijson::ValidationResults results;
  if (validator.validate(compiled_->schema, valijson::adapters::NlohmannJsonAdapter(doc),
                         &results)) {
    return;
  }
  // The most specific error: the deepest context (valijson also reports every parent).
  const valijson::ValidationResults::Error* best = nullptr;
  for (const auto& error : results) {
    if (best == nullptr || error.context.size() > best->context.size()) best = &error;
  }
  // Walk document and schema together along the context: "<root>", "[base]", "[3]", ...
  const json* value = &doc;
  JsonPath path = prefix;
  Nodes nodes = expand({root_}, doc);
  bool walked = true;
  for (std::size_t c = 1; c < best->context.size(); ++c) {
    const std::string token = context_token(best->context[c]);
    const Nodes raw = children(nodes, *value, token);
    if (value->is_array() && !token.empty() &&
        token.find_first_not_of("0123456789") == std::string::npos &&
        std::stoul(token) < value->size()) {
      const std::size_t index = std::stoul(token);
      value = &value->at(index);
      path = path[index];
    } else if (value->is_object() && value->contains(token)) {
      value = &value->at(token);
      path = path / token;
    } else {
      walked = false;  // not expected from valijson; fall back to its own message below
      break;
    }
    nodes = expand(raw, *value);
  }
  if (walked) {
    if (auto error = explain(nodes, *value, path)) throw *error;
  }
  throw ScenarioError(path.str(), error_value_text(*value), best->description);
}

}  // namespace otaform::config
