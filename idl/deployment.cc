#include "idl/deployment.h"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <tuple>

#include "idl/agent_ids.h"
#include "idl/messages.h"

namespace otaform::idl {

std::string deployment_id_hex(DeploymentId id) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(id));
  return text;
}

DeploymentId parse_deployment_id(std::string_view text, std::string_view source) {
  const auto refuse = [&] {
    return std::invalid_argument(std::string(source) + " = '" + std::string(text) +
                                 "', expected 1 to 16 hexadecimal digits");
  };
  if (text.empty() || text.size() > 16) throw refuse();
  DeploymentId id = 0;
  for (const char c : text) {
    int digit = 0;
    if (c >= '0' && c <= '9') {
      digit = c - '0';
    } else if (c >= 'a' && c <= 'f') {
      digit = c - 'a' + 10;
    } else if (c >= 'A' && c <= 'F') {
      digit = c - 'A' + 10;
    } else {
      throw refuse();
    }
    id = (id << 4) | static_cast<DeploymentId>(digit);
  }
  return id;
}

DeploymentId random_deployment_id() {
  std::random_device device;
  return (static_cast<DeploymentId>(device()) << 32) ^ static_cast<DeploymentId>(device());
}

DeploymentId derived_deployment_id(std::string_view scenario_hash, int domain) {
  const std::string text = "otaform/" + std::string(scenario_hash) + "/" + std::to_string(domain);
  DeploymentId h = 0xcbf29ce484222325ULL;  // FNV-1a, 64 bit
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string deployment_partition(DeploymentId id) { return "otaform/" + deployment_id_hex(id); }

std::string deployment_partition(DeploymentId id, std::string_view identity) {
  return deployment_partition(id) + "/" + std::string(identity);
}

std::vector<std::uint8_t> encode_identity(const PeerIdentity& p) {
  nlohmann::json j = {{"otaform", 1},
                      {"deployment", deployment_id_hex(p.deployment)},
                      {"name", p.name},
                      {"role", p.role},
                      {"pid", p.pid},
                      {"host", p.host},
                      {"scenario_hash", p.scenario_hash},
                      {"joined_ns", p.joined_ns}};
  if (!p.agents.empty()) j["agents"] = agent_ids_text(p.agents);
  const std::string text = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return {text.begin(), text.end()};
}

std::optional<PeerIdentity> decode_identity(const std::vector<std::uint8_t>& user_data) {
  const auto j = nlohmann::json::parse(user_data.begin(), user_data.end(), nullptr, false);
  if (!j.is_object() || j.value("otaform", 0) != 1) return std::nullopt;
  try {
    PeerIdentity p;
    p.deployment = parse_deployment_id(j.at("deployment").get<std::string>(), "deployment");
    p.name = j.at("name").get<std::string>();
    p.role = j.at("role").get<std::string>();
    p.pid = j.at("pid").get<std::uint32_t>();
    p.host = j.at("host").get<std::string>();
    p.scenario_hash = j.at("scenario_hash").get<std::string>();
    p.joined_ns = j.at("joined_ns").get<std::int64_t>();
    if (j.contains("agents"))
      p.agents = parse_agent_ids(j.at("agents").get<std::string>(), "agents");
    return p;
  } catch (const std::exception&) {  // a field missing, of another type or malformed
    return std::nullopt;
  }
}

std::vector<std::string> claimed_names(const PeerIdentity& peer) {
  std::vector<std::string> names = {peer.name};
  for (const int id : peer.agents) names.push_back(agent_name(id));
  return names;
}

bool claims(const PeerIdentity& peer, const std::string& name) {
  if (peer.name == name) return true;
  return std::any_of(peer.agents.begin(), peer.agents.end(),
                     [&](int id) { return agent_name(id) == name; });
}

std::vector<int> hosted_agents(const PeerIdentity& peer) {
  if (!peer.agents.empty() || peer.role != kRoleAgent) return peer.agents;
  constexpr std::string_view kPrefix = "agent-";
  if (peer.name.rfind(kPrefix, 0) != 0) return {};
  try {
    const auto range = parse_id_range(std::string_view(peer.name).substr(kPrefix.size()), "name");
    if (range && range->first == range->second) return {range->first};
  } catch (const std::invalid_argument&) {  // an id too large: no agent of any scenario
  }
  return {};
}

bool namesake_of(const PeerIdentity& peer, const PeerIdentity& self) {
  if (peer.deployment != self.deployment || (peer.pid == self.pid && peer.host == self.host)) {
    return false;
  }
  const auto names = claimed_names(self);
  return std::any_of(names.begin(), names.end(),
                     [&](const std::string& name) { return claims(peer, name); });
}

bool joined_before(const PeerIdentity& a, const PeerIdentity& b) {
  return std::tie(a.joined_ns, a.guid) < std::tie(b.joined_ns, b.guid);
}

std::string describe(const PeerIdentity& p) {
  return p.name + " (pid " + std::to_string(p.pid) + " on host " +
         (p.host.empty() ? std::string("?") : p.host) + ", deployment " +
         deployment_id_hex(p.deployment) + ")";
}

}  // namespace otaform::idl
