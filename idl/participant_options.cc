#include "idl/participant_options.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <sys/socket.h>

#include <charconv>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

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

Transport parse_transport(const std::string& name) {
  if (name == "default") return Transport::kDefault;
  if (name == "udp_loopback") return Transport::kUdpLoopback;
  if (name == "shm") return Transport::kSharedMemory;
  if (name == "udp") return Transport::kUdp;
  throw std::invalid_argument("transport = '" + name +
                              "', expected one of default, udp_loopback, shm, udp");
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

std::vector<std::string> resolve_peers(const std::vector<std::string>& peers) {
  std::vector<std::string> addresses;
  for (std::size_t i = 0; i < peers.size(); ++i) {
    in_addr parsed{};
    if (inet_pton(AF_INET, peers[i].c_str(), &parsed) == 1) {
      addresses.push_back(peers[i]);
      continue;
    }
    addrinfo hints{};
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_DGRAM;
    addrinfo* found = nullptr;
    const int rc = getaddrinfo(peers[i].c_str(), nullptr, &hints, &found);
    if (rc != 0 || found == nullptr) {
      throw std::invalid_argument("peers[" + std::to_string(i) + "] = '" + peers[i] +
                                  "': not an IPv4 address, and no IPv4 address for that host "
                                  "name (" +
                                  gai_strerror(rc) + "), expected an IPv4 address or host name");
    }
    char text[INET_ADDRSTRLEN] = {};
    inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(found->ai_addr)->sin_addr, text,
              sizeof text);
    freeaddrinfo(found);
    addresses.emplace_back(text);
  }
  return addresses;
}

}  // namespace otaform::idl
