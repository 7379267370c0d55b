#include "deploy/role_set.h"

#include <numeric>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "idl/agent_ids.h"

namespace otaform::deploy {
namespace {

constexpr const char* kExpectedRoles =
    "expected orchestrator, channel, agents or agents=IDS (ids and ranges, e.g. agents=0-2,5)";

std::invalid_argument bad_roles(const std::string& spec, const std::string& what) {
  return std::invalid_argument("--roles = '" + spec + "': " + what);
}

/// "3" -> [3, 3], "0-2" -> [0, 2]; nullopt when the entry is neither an id nor a range.
std::optional<std::pair<int, int>> id_range(const std::string& entry, const std::string& spec) {
  return idl::parse_id_range(entry, "--roles = '" + spec + "'");
}

}  // namespace

RoleSet RoleSet::everything() {
  RoleSet roles;
  roles.spec_ = "everything";
  roles.orchestrator_ = roles.channel_ = roles.all_agents_ = true;
  return roles;
}

RoleSet RoleSet::parse(const std::string& spec) {
  if (spec.empty()) throw bad_roles(spec, "no role, " + std::string(kExpectedRoles));
  if (spec.back() == ',')
    throw bad_roles(spec, "ends with a comma, " + std::string(kExpectedRoles));
  RoleSet roles;
  roles.spec_ = spec;
  bool agents_given = false;
  bool in_agents = false;  // the previous entry belongs to agents=...: bare ids extend it
  std::set<int> ids;
  const auto once = [&](bool& given, const char* role) {
    if (given)
      throw bad_roles(spec, std::string("role '") + role + "' given twice, expected it once");
    given = true;
  };
  const auto add = [&](std::pair<int, int> range) {
    for (int id = range.first; id <= range.second; ++id) {
      if (!ids.insert(id).second) {
        throw bad_roles(spec,
                        "agent " + std::to_string(id) + " given twice, expected each agent once");
      }
    }
  };
  std::stringstream entries(spec);
  for (std::string entry; std::getline(entries, entry, ',');) {
    const bool continues_agents = in_agents;
    in_agents = false;
    if (entry == "orchestrator") {
      once(roles.orchestrator_, "orchestrator");
    } else if (entry == "channel") {
      once(roles.channel_, "channel");
    } else if (entry == "agents") {
      once(agents_given, "agents");
      roles.all_agents_ = true;
    } else if (entry.rfind("agents=", 0) == 0) {
      once(agents_given, "agents");
      const std::string ids_text = entry.substr(7);
      const auto range = id_range(ids_text, spec);
      if (!range) {
        throw bad_roles(spec, "'" + ids_text +
                                  "' after agents= is not an agent id or range, expected ids and "
                                  "ranges such as agents=0-2,5");
      }
      add(*range);
      in_agents = true;
    } else if (const auto range = id_range(entry, spec); range && continues_agents) {
      add(*range);
      in_agents = true;
    } else if (range) {
      throw bad_roles(
          spec, "'" + entry + "' is an agent id outside agents=..., expected agents=" + entry);
    } else if (entry.empty()) {
      throw bad_roles(spec, "an empty entry, " + std::string(kExpectedRoles));
    } else {
      throw bad_roles(spec, "'" + entry + "' is not a role, " + kExpectedRoles);
    }
  }
  roles.agents_.assign(ids.begin(), ids.end());
  return roles;
}

std::vector<int> RoleSet::agent_ids(std::size_t n) const {
  if (all_agents_) {
    std::vector<int> all(n);
    std::iota(all.begin(), all.end(), 0);
    return all;
  }
  for (int id : agents_) {
    if (static_cast<std::size_t>(id) >= n) {
      throw bad_roles(spec_, "agent " + std::to_string(id) +
                                 " is out of range, expected 0 <= id < " + std::to_string(n) +
                                 " (the scenario has " + std::to_string(n) + " agents)");
    }
  }
  return agents_;
}

}  // namespace otaform::deploy
