#include "config/schema_validator.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "config/embedded_schemas.h"
#include "config/scenario_error.h"
#include "scenario_samples.h"

namespace otaform::config {
namespace {

using nlohmann::json;
using testing::error_of;

std::string source_text(const char* name) {
  std::ifstream in(std::filesystem::path(OTAFORM_REPO_DIR) / "config" / name);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(EmbeddedSchemas, AreTheSourceFiles) {
  EXPECT_EQ(scenario_schema_text(), source_text("scenario.schema.json"));
  EXPECT_EQ(trace_schema_text(), source_text("trace.schema.json"));
}

/// The keywords valijson checks with std::regex, whose recursion a long enough string (a
/// 200000-character slug) overflows: the schemas must not use them (checks go in C++ instead).
void expect_no_regex_keywords(const json& node, const std::string& where) {
  if (node.is_object()) {
    for (const auto& [key, value] : node.items()) {
      EXPECT_NE(key, "pattern") << where;
      EXPECT_NE(key, "patternProperties") << where;
      EXPECT_NE(key, "format") << where;
      expect_no_regex_keywords(value, where + "/" + key);
    }
  } else if (node.is_array()) {
    for (std::size_t k = 0; k < node.size(); ++k) {
      expect_no_regex_keywords(node[k], where + "/" + std::to_string(k));
    }
  }
}

TEST(EmbeddedSchemas, UseNoKeywordThatRunsARegex) {
  expect_no_regex_keywords(json::parse(scenario_schema_text()), "scenario.schema.json");
  expect_no_regex_keywords(json::parse(trace_schema_text()), "trace.schema.json");
}

const json kSchema = json::parse(R"({
  "type": "object",
  "required": ["kind"],
  "additionalProperties": false,
  "properties": {
    "kind": {"enum": ["a", "b"], "default": "a"},
    "size": {"type": "number", "minimum": 0},
    "items": {"type": "array", "items": {"type": ["integer", "string"]}},
    "inner": {"allOf": [{"$ref": "#/definitions/inner"}], "default": {}}
  },
  "allOf": [{
    "if": {"properties": {"kind": {"const": "a"}}},
    "then": {"properties": {"size": {"default": 1}}}
  }],
  "definitions": {
    "inner": {"type": "object", "properties": {"x": {"type": "number", "default": 2}}}
  }
})");

TEST(SchemaValidator, FillsDefaultsThroughRefsAndTheIfBranchTheyEnable) {
  const SchemaValidator validator(kSchema);
  json doc = json::object();

  validator.apply_defaults(doc);

  EXPECT_EQ(doc, json::parse(R"({"kind": "a", "size": 1, "inner": {"x": 2}})"));
}

TEST(SchemaValidator, LeavesTheOtherBranchesDefaultsOut) {
  const SchemaValidator validator(kSchema);
  json doc = {{"kind", "b"}};

  validator.apply_defaults(doc);

  EXPECT_EQ(doc, json::parse(R"({"kind": "b", "inner": {"x": 2}})"));
}

TEST(SchemaValidator, PhrasesEachKeywordWithoutADescription) {
  const SchemaValidator validator(kSchema);
  const auto error = [&](const json& doc) {
    return error_of([&] { validator.validate(doc, JsonPath("doc")); });
  };

  EXPECT_EQ(error(json::parse(R"({"kind": "a", "size": -1})")),
            "doc.size = -1, expected a number >= 0");
  EXPECT_EQ(error(json::parse(R"({"kind": "c"})")), "doc.kind = \"c\", expected one of a, b");
  EXPECT_EQ(error(json::parse(R"({"kind": "a", "items": [1, 2.5]})")),
            "doc.items[1] = 2.5, expected an integer or a string");
  EXPECT_EQ(error(json::parse(R"({"size": 1})")), "doc: missing required field 'kind'");
  EXPECT_EQ(error(json::parse(R"({"kind": "a", "sise": 1})")),
            "doc: unknown field 'sise' (expected one of inner, items, kind, size)");
  EXPECT_EQ(error(json::parse(R"({"kind": "a", "inner": {"x": "y"}})")),
            "doc.inner.x = \"y\", expected a number");
  EXPECT_EQ(error(json::parse(R"({"kind": "a"})")), "<no error>");
}

TEST(SchemaValidator, RejectsConditionsItCannotEvaluate) {
  const SchemaValidator validator(json::parse(R"({"if": {"minimum": 1}, "then": {}})"));
  json doc = 3;

  EXPECT_THROW(validator.apply_defaults(doc), std::logic_error);
}

TEST(SchemaValidator, RejectsAnInvalidSchema) {
  EXPECT_THROW(SchemaValidator(json::parse(R"({"$ref": "#/definitions/none"})")), std::logic_error);
}

}  // namespace
}  // namespace otaform::config
