#include "orchestrator/handshake.h"

#include <fmt/format.h>

#include <algorithm>

#include "idl/agent_ids.h"

namespace otaform::orchestrator {

std::vector<std::string> expected_names(int agents) {
  std::vector<std::string> names;
  names.reserve(static_cast<std::size_t>(std::max(agents, 0)) + 1);
  for (int i = 0; i < agents; ++i) names.push_back("agent-" + std::to_string(i));
  names.push_back("channel");
  return names;
}
namespace {

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

}  // namespace

std::string names_text(const std::vector<std::string>& names) {
  std::vector<int> ids;
  std::vector<std::string> other;
  for (const std::string& name : names) {
    const std::string digits = name.rfind("agent-", 0) == 0 ? name.substr(6) : "";
    const bool id =
        !digits.empty() && digits.size() < 10 &&
        std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (id) {
      ids.push_back(std::stoi(digits));
    } else {
      other.push_back(name);
    }
  }
  constexpr std::size_t kListed = 8;
  if (ids.size() <= kListed) return joined(names);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::string ranges = idl::agent_ids_text(ids);
  if (constexpr std::size_t kShown = 300; ranges.size() > kShown) {
    ranges = ranges.substr(0, ranges.rfind(',', kShown)) + ",...";
  }
  other.insert(other.begin(), std::to_string(ids.size()) + " agents (ids " + ranges + ")");
  return joined(other);
}

std::string handshake_refusal(const Discovered& found, const std::string& hash,
                              const std::string& scenario_file, idl::DeploymentId self,
                              double timeout_s) {
  std::vector<std::string> mismatched, other_deployment, not_discovered;
  for (const auto& name : found.expected) {
    auto it = found.statuses.find(name);
    if (it != found.statuses.end() && it->second.scenario_hash != hash) {
      mismatched.push_back(fmt::format("{} (pid {}) has scenario hash {}", name, it->second.pid,
                                       it->second.scenario_hash));
    }
  }
  for (const auto& name : found.missing) {
    auto it = std::find_if(found.elsewhere.begin(), found.elsewhere.end(),
                           [&](const idl::PeerIdentity& p) { return p.name == name; });
    if (it == found.elsewhere.end()) {
      // A Status without the participant's identity would be a discovery that did not finish.
      not_discovered.push_back(found.statuses.count(name) == 0
                                   ? name
                                   : name + " (its Status came, its participant's identity not)");
    } else if (it->scenario_hash != hash) {
      mismatched.push_back(fmt::format("{} has scenario hash {} (so it is in deployment {})",
                                       idl::describe(*it), it->scenario_hash,
                                       idl::deployment_id_hex(it->deployment)));
    } else {
      other_deployment.push_back(idl::describe(*it));
    }
  }
  std::vector<std::string> problems;
  if (!mismatched.empty()) {
    problems.push_back(fmt::format("scenario hash mismatch, expected {} ({}): {}", hash,
                                   scenario_file, names_text(mismatched)));
  }
  if (!other_deployment.empty()) {
    problems.push_back(fmt::format(
        "in another deployment than {}: {} (give every process of a deployment the same "
        "--deployment-id)",
        idl::deployment_id_hex(self), names_text(other_deployment)));
  }
  if (!not_discovered.empty()) {
    problems.push_back(fmt::format("{} of {} processes not discovered within {} s: {}",
                                   not_discovered.size(), found.expected.size(), timeout_s,
                                   names_text(not_discovered)));
  }
  return joined(problems);
}

}  // namespace otaform::orchestrator
