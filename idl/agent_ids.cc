#include "idl/agent_ids.h"

#include <algorithm>
#include <set>
#include <stdexcept>

namespace otaform::idl {
namespace {

/// "7" -> 7; nullopt unless all digits.
std::optional<int> agent_id(std::string_view text, const std::string& what) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string_view::npos) {
    return std::nullopt;
  }
  const std::string digits(text);
  if (digits.size() > 5 || std::stoi(digits) > kMaxAgentId) {
    throw std::invalid_argument(
        what + ": agent id " + digits +
        " is too large, expected 0 <= id <= " + std::to_string(kMaxAgentId));
  }
  return std::stoi(digits);
}

}  // namespace

std::optional<std::pair<int, int>> parse_id_range(std::string_view entry, const std::string& what) {
  const auto dash = entry.find('-');
  if (dash == std::string_view::npos) {
    const auto id = agent_id(entry, what);
    if (!id) return std::nullopt;
    return std::make_pair(*id, *id);
  }
  const auto first = agent_id(entry.substr(0, dash), what);
  const auto last = agent_id(entry.substr(dash + 1), what);
  if (!first || !last) return std::nullopt;
  if (*first > *last) {
    throw std::invalid_argument(what + ": range '" + std::string(entry) +
                                "' is empty, expected FIRST-LAST with FIRST <= LAST");
  }
  return std::make_pair(*first, *last);
}

std::vector<int> parse_agent_ids(std::string_view text, std::string_view option) {
  const std::string what = std::string(option) + " = '" + std::string(text) + "'";
  const auto bad = [&](const std::string& why) { return std::invalid_argument(what + ": " + why); };
  constexpr const char* kExpected = "expected agent ids and ranges such as 0-9,20,30-39";
  if (text.empty()) throw bad(std::string("an empty list, ") + kExpected);
  std::set<int> ids;
  std::size_t at = 0;
  for (;;) {
    const auto comma = text.find(',', at);
    const std::string_view entry =
        text.substr(at, comma == std::string_view::npos ? std::string_view::npos : comma - at);
    if (entry.empty()) throw bad(std::string("an empty entry, ") + kExpected);
    const auto range = parse_id_range(entry, what);
    if (!range) {
      throw bad("'" + std::string(entry) + "' is not an agent id or range, " + kExpected);
    }
    for (int id = range->first; id <= range->second; ++id) {
      if (!ids.insert(id).second) {
        throw bad("agent " + std::to_string(id) + " given twice, expected each agent once");
      }
    }
    if (comma == std::string_view::npos) break;
    at = comma + 1;
  }
  return {ids.begin(), ids.end()};
}

std::vector<std::pair<int, int>> id_ranges(const std::vector<int>& ids) {
  std::vector<std::pair<int, int>> ranges;
  for (const int id : ids) {
    if (!ranges.empty() && ranges.back().second + 1 == id) {
      ranges.back().second = id;
    } else {
      ranges.emplace_back(id, id);
    }
  }
  return ranges;
}

std::string agent_ids_text(const std::vector<int>& ids) {
  std::string text;
  for (const auto& [first, last] : id_ranges(ids)) {
    if (!text.empty()) text += ",";
    text += std::to_string(first);
    if (last > first) text += "-" + std::to_string(last);
  }
  return text;
}

std::string agent_name(int id) { return "agent-" + std::to_string(id); }

std::string agents_process_name(const std::vector<int>& ids) {
  if (ids.size() == 1) return agent_name(ids.front());
  return "agents-" + agent_ids_text(ids);
}

}  // namespace otaform::idl
