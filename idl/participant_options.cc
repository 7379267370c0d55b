#include "idl/participant_options.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <sys/socket.h>

#include <charconv>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace otaform::idl {
int parse_domain(std::string_view text, std::string_view source) {
  long long domain = -1;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, domain);
  // from_chars takes a leading '-' and reports an overflow of long long: both are out of range.
  if (text.empty() || text.front() == '-' || stop != end || error != std::errc() || domain < 0 ||
      domain > kMaxDomain) {
    throw std::invalid_argument(
        std::string(source) + " = '" + std::string(text) +
        "', expected an integer 0 <= domain <= " + std::to_string(kMaxDomain));
  }
  return static_cast<int>(domain);
}

std::optional<int> domain_from_env() {
  const char* text = std::getenv("OTAFORM_DOMAIN");
  if (text == nullptr || *text == '\0') return std::nullopt;
  return parse_domain(text, "OTAFORM_DOMAIN");
}

std::optional<int> ros_domain_from_env() {
  const char* text = std::getenv("ROS_DOMAIN_ID");
  if (text == nullptr || *text == '\0') return std::nullopt;
  return parse_domain(text, "ROS_DOMAIN_ID");
}

bool uses_shared_memory(Transport transport) {
  return transport == Transport::kSharedMemory || transport == Transport::kDefault;
}

Transport late_joiner_transport(Transport deployment) {
  return deployment == Transport::kSharedMemory ? Transport::kUdpLoopback : deployment;
}

Transport parse_transport(const std::string& name) {
  std::string names;
  for (const Transport t : kTransports) {
    if (name == transport_name(t)) return t;
    names += (names.empty() ? "" : ", ") + std::string(transport_name(t));
  }
  throw std::invalid_argument("transport = '" + name + "', expected one of " + names);
}

Transport transport_from_env() {
  const char* text = std::getenv("OTAFORM_TRANSPORT");
  if (text == nullptr || *text == '\0') return Transport::kDefault;
  try {
    return parse_transport(text);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("OTAFORM_TRANSPORT: ") + e.what());
  }
}

DdsLog dds_log_from_env() {
  const char* text = std::getenv("OTAFORM_DDS_LOG");
  if (text == nullptr || *text == '\0') return DdsLog::kError;
  const std::string name(text);
  if (name == "error") return DdsLog::kError;
  if (name == "warning") return DdsLog::kWarning;
  if (name == "info") return DdsLog::kInfo;
  throw std::invalid_argument("OTAFORM_DDS_LOG = '" + name +
                              "', expected error, warning or info (Fast DDS's log)");
}

std::string security_dir_from_env() {
  const char* text = std::getenv("OTAFORM_SECURITY_DIR");
  return text == nullptr ? std::string() : std::string(text);
}

const char* transport_name(Transport transport) {
  switch (transport) {
    case Transport::kDefault:
      return "default";
    case Transport::kUdpLoopback:
      return "udp_loopback";
    case Transport::kSharedMemory:
      return "shm";
    case Transport::kUdp:
      return "udp";
  }
  return "?";
}

std::vector<std::string> parse_peers(const std::string& list) {
  constexpr const char* kBlank = " \t";
  std::vector<std::string> peers;
  if (list.find_first_not_of(kBlank) == std::string::npos) return peers;
  std::stringstream entries(list);
  for (std::string entry; std::getline(entries, entry, ',');) {
    const std::size_t first = entry.find_first_not_of(kBlank);
    if (first == std::string::npos) {
      throw std::invalid_argument("peers = '" + list + "': entry " +
                                  std::to_string(peers.size() + 1) +
                                  " is empty, expected IPv4 addresses or host names separated "
                                  "by commas");
    }
    peers.push_back(entry.substr(first, entry.find_last_not_of(kBlank) - first + 1));
  }
  if (list.back() == ',') {
    throw std::invalid_argument("peers = '" + list +
                                "': ends with a comma, expected IPv4 "
                                "addresses or host names separated by commas");
  }
  return peers;
}

std::vector<std::string> peers_from_env() {
  const char* text = std::getenv("OTAFORM_PEERS");
  if (text == nullptr) return {};
  try {
    return parse_peers(text);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("OTAFORM_PEERS: ") + e.what());
  }
}

std::optional<std::string> resolve_host(const std::string& host, std::string& why) {
  in_addr parsed{};
  if (inet_pton(AF_INET, host.c_str(), &parsed) == 1) return host;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const int rc = getaddrinfo(host.c_str(), nullptr, &hints, &found);
  if (rc != 0 || found == nullptr) {
    why = gai_strerror(rc);
    return std::nullopt;
  }
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(found->ai_addr)->sin_addr, text, sizeof text);
  freeaddrinfo(found);
  return std::string(text);
}

std::vector<std::string> resolve_peers(const std::vector<std::string>& peers) {
  return resolve_hosts_waiting(peers, std::chrono::milliseconds(0), "peers");
}

namespace {
std::string seconds_text(std::chrono::milliseconds t) {
  std::ostringstream text;
  text << static_cast<double>(t.count()) / 1000.0 << " s";
  return text.str();
}
}  // namespace

std::vector<std::string> resolve_hosts_waiting(
    const std::vector<std::string>& hosts, std::chrono::milliseconds timeout,
    const std::string& what, const std::function<void(const std::string&)>& on_wait,
    const HostResolver& resolver) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::vector<std::optional<std::string>> addresses(hosts.size());
  bool told = false;
  for (;;) {
    std::string missing;
    std::size_t first_missing = hosts.size();
    std::string first_why;
    for (std::size_t i = 0; i < hosts.size(); ++i) {
      if (addresses[i]) continue;
      std::string why;
      addresses[i] = resolver(hosts[i], why);
      if (addresses[i]) continue;
      missing += (missing.empty() ? "" : ", ") + hosts[i];
      if (first_missing == hosts.size()) {
        first_missing = i;
        first_why = why;
      }
    }
    if (missing.empty()) break;
    if (std::chrono::steady_clock::now() >= deadline) {
      throw std::invalid_argument(
          what + "[" + std::to_string(first_missing) + "] = '" + hosts[first_missing] +
          "': not an IPv4 address, and no IPv4 address for that host name (" + first_why + ")" +
          (timeout.count() > 0 ? " within " + seconds_text(timeout) : std::string()) +
          ", expected an IPv4 address or host name");
    }
    if (!told && on_wait) {
      on_wait("waiting for the host name(s) " + missing + " (" + what + ") to resolve, up to " +
              seconds_text(timeout));
      told = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  std::vector<std::string> out;
  for (auto& a : addresses) out.push_back(*a);
  return out;
}

DiscoveryServerAddress parse_discovery_server(const std::string& text, std::string_view source) {
  const auto fail = [&]() -> std::invalid_argument {
    return std::invalid_argument(std::string(source) + " = '" + text +
                                 "', expected ADDR:PORT (an IPv4 address or host name, a port "
                                 "1..65535), e.g. 10.0.0.1:11811");
  };
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) throw fail();
  const std::string port_text = text.substr(colon + 1);
  int port = 0;
  const auto [stop, error] =
      std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (error != std::errc() || stop != port_text.data() + port_text.size() || port < 1 ||
      port > 65535) {
    throw fail();
  }
  DiscoveryServerAddress address{text.substr(0, colon), port};
  if (address.host.find_first_of(" \t,;") != std::string::npos) throw fail();
  return address;
}

std::vector<DiscoveryServerAddress> parse_discovery_servers(const std::string& list,
                                                            std::string_view source) {
  std::vector<DiscoveryServerAddress> servers;
  std::vector<std::string> entries;
  try {
    entries = parse_peers(list);
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument(std::string(source) + " = '" + list +
                                "': an entry is empty, expected ADDR:PORT entries separated by "
                                "commas (entry i is discovery server id i)");
  }
  for (std::size_t i = 0; i < entries.size(); ++i) {
    servers.push_back(
        parse_discovery_server(entries[i], std::string(source) + "[" + std::to_string(i) + "]"));
  }
  return servers;
}

std::optional<std::vector<std::string>> ros_discovery_server_from_env() {
  const char* text = std::getenv("ROS_DISCOVERY_SERVER");
  if (text == nullptr || *text == '\0') return std::nullopt;
  const std::string list = text;
  std::vector<std::string> servers;
  std::stringstream entries(list);
  for (std::string entry; std::getline(entries, entry, ';');) {
    const std::string source = "ROS_DISCOVERY_SERVER[" + std::to_string(servers.size()) + "]";
    if (entry.empty()) {
      throw std::invalid_argument("ROS_DISCOVERY_SERVER = '" + list + "': " + source +
                                  " is empty, expected IP:PORT entries separated by ';' (otaform "
                                  "takes no placeholder server ids)");
    }
    if (entry.find(':') == std::string::npos) {
      entry += ":" + std::to_string(kDefaultDiscoveryServerPort);
    }
    servers.push_back(parse_discovery_server(entry, source).text());
  }
  if (list.back() == ';') {
    throw std::invalid_argument("ROS_DISCOVERY_SERVER = '" + list +
                                "': ends with ';', expected IP:PORT entries separated by ';'");
  }
  return servers;
}

}  // namespace otaform::idl
