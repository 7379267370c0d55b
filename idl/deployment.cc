#include "idl/deployment.h"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <tuple>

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
  const nlohmann::json j = {{"otaform", 1},
                            {"deployment", deployment_id_hex(p.deployment)},
                            {"name", p.name},
                            {"role", p.role},
                            {"pid", p.pid},
                            {"host", p.host},
                            {"scenario_hash", p.scenario_hash},
                            {"joined_ns", p.joined_ns}};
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
    return p;
  } catch (const std::exception&) {  // a field missing or of another type
    return std::nullopt;
  }
}

bool namesake_of(const PeerIdentity& peer, const PeerIdentity& self) {
  return peer.deployment == self.deployment && peer.name == self.name &&
         !(peer.pid == self.pid && peer.host == self.host);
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
