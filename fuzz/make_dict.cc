/// Writes a libFuzzer dictionary (-dict=FILE) for the JSON targets: JSON's own tokens and every
/// field name and enumerated string of the embedded schema, so mutations speak the scenario
/// language and the dictionary never falls behind the schema.
///   otaform_fuzz_dict scenario|trace FILE

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "config/embedded_schemas.h"

namespace {

using nlohmann::json;

void collect(const json& node, std::set<std::string>& words) {
  if (node.is_object()) {
    if (auto p = node.find("properties"); p != node.end() && p->is_object()) {
      for (const auto& item : p->items()) words.insert('"' + item.key() + '"');
    }
    for (const char* key : {"enum", "const"}) {
      if (auto e = node.find(key); e != node.end()) {
        for (const json& value : e->is_array() ? *e : json::array({*e})) {
          if (value.is_string()) words.insert('"' + value.get<std::string>() + '"');
        }
      }
    }
  }
  if (node.is_structured()) {
    for (const json& child : node) collect(child, words);
  }
}

/// A dictionary entry: "..." with '"' and '\' escaped.
std::string entry(const std::string& word) {
  std::string out = "\"";
  for (char c : word) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

int main(int argc, char** argv) {
  const std::string which = argc == 3 ? argv[1] : "";
  if (which != "scenario" && which != "trace") {
    std::fprintf(stderr, "usage: %s scenario|trace FILE\n", argv[0]);
    return 2;
  }
  const auto text = which == "scenario" ? otaform::config::scenario_schema_text()
                                        : otaform::config::trace_schema_text();
  std::set<std::string> words = {"{",
                                 "}",
                                 "[",
                                 "]",
                                 ":",
                                 ",",
                                 "true",
                                 "false",
                                 "null",
                                 "\"\"",
                                 "0",
                                 "-1",
                                 "1e308",
                                 "-1e308",
                                 "1e999",
                                 "4e-324",
                                 "0.5",
                                 "9223372036854775807",
                                 "18446744073709551616",
                                 "\"\\u0000\""};
  collect(json::parse(text), words);
  std::ofstream out(argv[2]);
  for (const std::string& word : words) out << entry(word) << "\n";
  std::printf("wrote %zu dictionary entries to %s\n", words.size(), argv[2]);
  return out ? 0 : 1;
}
