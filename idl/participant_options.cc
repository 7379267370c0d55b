#include "idl/participant_options.h"

#include <cstdlib>
#include <stdexcept>

namespace otaform::idl {
namespace {

/// Fast DDS maps domain d to UDP ports 7400 + 250 d + ...: 232 is the last domain below 65535.
constexpr int kMaxDomain = 232;

}  // namespace

int domain_from_env() {
  const char* text = std::getenv("OTAFORM_DOMAIN");
  if (text == nullptr || *text == '\0') return 0;
  char* end = nullptr;
  const long domain = std::strtol(text, &end, 10);
  if (*end != '\0' || domain < 0 || domain > kMaxDomain) {
    throw std::invalid_argument(
        "OTAFORM_DOMAIN = '" + std::string(text) +
        "', expected an integer 0 <= domain <= " + std::to_string(kMaxDomain));
  }
  return static_cast<int>(domain);
}

Transport parse_transport(const std::string& name) {
  if (name == "default") return Transport::kDefault;
  if (name == "udp_loopback") return Transport::kUdpLoopback;
  if (name == "shm") return Transport::kSharedMemory;
  throw std::invalid_argument("transport = '" + name +
                              "', expected one of default, udp_loopback, shm");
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
  }
  return "?";
}

}  // namespace otaform::idl
