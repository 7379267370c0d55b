#include "runtime/deployment_check.h"

#include <algorithm>
#include <iterator>
#include <map>
#include <set>
#include <utility>

#include "idl/agent_ids.h"
#include "idl/messages.h"

namespace otaform::runtime {
namespace {

using idl::PeerIdentity;

std::vector<PeerIdentity> in_join_order(std::vector<PeerIdentity> peers) {
  std::sort(peers.begin(), peers.end(), idl::joined_before);
  return peers;
}

std::string host_of(const PeerIdentity& p) { return p.host.empty() ? "?" : p.host; }

/// "pid 4242 on host lab-3".
std::string where(const PeerIdentity& p) {
  return "pid " + std::to_string(p.pid) + " on host " + host_of(p);
}

}  // namespace

std::optional<PeerIdentity> older_namesake(const PeerIdentity& self,
                                           const std::vector<PeerIdentity>& peers) {
  for (const PeerIdentity& p : in_join_order(peers)) {
    if (idl::namesake_of(p, self) && idl::joined_before(p, self)) {
      return p;
    }
  }
  return std::nullopt;
}

std::optional<std::string> step_back_reason(const PeerIdentity& self,
                                            const std::vector<PeerIdentity>& peers, int domain) {
  const auto older = older_namesake(self, peers);
  if (!older) return std::nullopt;
  return "refusing to join deployment " + idl::deployment_id_hex(self.deployment) +
         " on DDS domain " + std::to_string(domain) + " as " + self.name + ": " +
         idl::describe(*older) +
         " joined first. Stop one of the two, or start this one in another deployment (--domain "
         "or --deployment-id)";
}

std::optional<Refusal> orchestrator_refusal(const PeerIdentity& self,
                                            const std::vector<PeerIdentity>& peers, int domain,
                                            bool share_domain) {
  const std::string d = std::to_string(domain);
  const std::string own = idl::deployment_id_hex(self.deployment);
  for (const PeerIdentity& p : in_join_order(peers)) {
    if (p.role != idl::kRoleOrchestrator || !idl::joined_before(p, self)) continue;
    if (p.deployment == self.deployment) {
      return Refusal{"another orchestrator of deployment " + own + " (" + where(p) +
                         ") joined DDS domain " + d +
                         " first: its processes are this deployment's. Start the second "
                         "deployment on another --domain, or give it its own --deployment-id",
                     false};
    }
    if (!share_domain) {
      return Refusal{"DDS domain " + d + " is in use by another deployment: its orchestrator (" +
                         where(p) + ", deployment " + idl::deployment_id_hex(p.deployment) +
                         ", scenario hash " + p.scenario_hash +
                         ") joined first. Pick another --domain (or give this deployment its own "
                         "--deployment-id to share the domain on purpose)",
                     true};
    }
  }
  std::map<std::string, std::vector<PeerIdentity>> by_name;
  for (const PeerIdentity& p : in_join_order(peers)) {
    if (p.deployment != self.deployment || p.role == idl::kRoleInject) continue;
    for (const std::string& name : idl::claimed_names(p)) by_name[name].push_back(p);
  }
  std::string duplicates;
  for (const auto& [name, claimants] : by_name) {
    if (claimants.size() < 2) continue;
    std::string list;
    for (std::size_t i = 0; i < claimants.size(); ++i) {
      list += (i == 0                      ? ""
               : i + 1 == claimants.size() ? " and "
                                           : ", ") +
              where(claimants[i]) + (i == 0 ? " (joined first)" : "");
    }
    duplicates += (duplicates.empty() ? "" : "; ") + std::to_string(claimants.size()) +
                  " processes claim " + name + ": " + list;
  }
  if (!duplicates.empty()) {
    return Refusal{"deployment " + own + " on DDS domain " + d + ": " + duplicates +
                       ". Stop the stray process (or start it in another deployment: --domain "
                       "or --deployment-id)",
                   true};
  }
  return std::nullopt;
}

std::vector<PeerIdentity> namesakes_elsewhere(const PeerIdentity& self,
                                              const std::vector<PeerIdentity>& peers,
                                              const std::vector<std::string>& missing) {
  std::vector<PeerIdentity> found;
  for (const PeerIdentity& p : in_join_order(peers)) {
    if (p.deployment == self.deployment || p.role == idl::kRoleInject) continue;
    if (std::any_of(missing.begin(), missing.end(),
                    [&](const std::string& name) { return idl::claims(p, name); })) {
      found.push_back(p);
    }
  }
  return found;
}

std::size_t processes_holding(const PeerIdentity& self, const std::vector<PeerIdentity>& peers,
                              const std::vector<std::string>& names) {
  std::set<std::pair<std::string, std::uint32_t>> processes;
  for (const PeerIdentity& p : peers) {
    if (p.deployment != self.deployment) continue;
    if (std::any_of(names.begin(), names.end(),
                    [&](const std::string& name) { return idl::claims(p, name); })) {
      processes.emplace(p.host, p.pid);
    }
  }
  return processes.size();
}

namespace {

/// The latest participant of each agent process (pid and host) of self's deployment.
std::map<std::pair<std::string, std::uint32_t>, const PeerIdentity*> agent_process_peers(
    const PeerIdentity& self, const std::vector<PeerIdentity>& peers) {
  std::map<std::pair<std::string, std::uint32_t>, const PeerIdentity*> latest;
  for (const PeerIdentity& p : peers) {
    if (p.deployment != self.deployment || p.role != idl::kRoleAgent) continue;
    const PeerIdentity*& slot = latest[{p.host, p.pid}];
    if (slot == nullptr || idl::joined_before(*slot, p)) slot = &p;
  }
  return latest;
}

}  // namespace

std::size_t agent_processes(const PeerIdentity& self, const std::vector<PeerIdentity>& peers) {
  return agent_process_peers(self, peers).size();
}

std::optional<std::vector<std::pair<int, int>>> receiver_ranges(
    const PeerIdentity& self, const std::vector<PeerIdentity>& peers, int n, bool every_agent) {
  const auto latest = agent_process_peers(self, peers);
  std::vector<bool> hosted(static_cast<std::size_t>(std::max(n, 0)), false);
  std::vector<std::pair<int, int>> ranges;
  for (const auto& [process, p] : latest) {
    const std::vector<int> ids = idl::hosted_agents(*p);
    for (const auto& range : idl::id_ranges(ids)) ranges.push_back(range);
    for (const int id : ids) {
      if (id >= 0 && id < n) hosted[static_cast<std::size_t>(id)] = true;
    }
  }
  if (every_agent && std::find(hosted.begin(), hosted.end(), false) != hosted.end()) {
    return std::nullopt;
  }
  return ranges;
}

std::optional<int> receiver_readers(const PeerIdentity& self,
                                    const std::vector<PeerIdentity>& peers, int n) {
  const auto ranges = receiver_ranges(self, peers, n);
  if (!ranges) return std::nullopt;
  return static_cast<int>(ranges->size());
}

std::vector<std::pair<int, int>> aggregate_groups(const std::vector<std::pair<int, int>>& ranges,
                                                  int n) {
  std::set<int> starts{0};  // where a group begins; n ends the last
  for (const auto& [first, last] : ranges) {
    if (first > 0 && first < n) starts.insert(first);
    if (last + 1 > 0 && last + 1 < n) starts.insert(last + 1);
  }
  std::vector<std::pair<int, int>> groups;
  if (n <= 0) return groups;
  for (auto it = starts.begin(); it != starts.end(); ++it) {
    const auto next = std::next(it);
    groups.emplace_back(*it, (next == starts.end() ? n : *next) - 1);
  }
  return groups;
}

std::vector<std::pair<int, int>> aggregate_samples(const std::vector<std::pair<int, int>>& ranges,
                                                   int n) {
  if (n > 0 && static_cast<long>(ranges.size()) * n <= kOneAggregateSampleEntries) {
    return {{0, n - 1}};
  }
  return aggregate_groups(ranges, n);
}

std::vector<PeerIdentity> other_deployments(const PeerIdentity& self,
                                            const std::vector<PeerIdentity>& peers) {
  std::map<idl::DeploymentId, PeerIdentity> first;
  for (const PeerIdentity& p : in_join_order(peers)) {
    if (p.deployment == self.deployment || p.role == idl::kRoleInject) continue;
    auto [it, fresh] = first.try_emplace(p.deployment, p);
    if (!fresh && it->second.role != idl::kRoleOrchestrator && p.role == idl::kRoleOrchestrator) {
      it->second = p;
    }
  }
  std::vector<PeerIdentity> out;
  for (const auto& [id, p] : first) out.push_back(p);
  return in_join_order(out);
}

}  // namespace otaform::runtime
