#include "config/json_file.h"

#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "config/scenario_error.h"

namespace otaform::config {

nlohmann::json read_json_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ScenarioError(file.string(), "", "cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_json_text(text.str(), file.string());
}

nlohmann::json parse_json_text(const std::string& text, const std::string& where) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann: "[json.exception.parse_error.101] parse error at line 3, column 5: <detail>".
    static const std::regex kPosition("parse error at line ([0-9]+), column ([0-9]+): (.*)");
    std::smatch m;
    const std::string what = e.what();
    const std::string expectation = std::regex_search(what, m, kPosition)
                                        ? "invalid JSON at line " + m.str(1) + ", column " +
                                              m.str(2) + " (byte " + std::to_string(e.byte) +
                                              "): " + m.str(3)
                                        : "invalid JSON: " + what;
    throw ScenarioError(where, "", expectation);
  }
}

}  // namespace otaform::config
