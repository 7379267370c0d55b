#include "deploy/security.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "idl/deployment.h"
#include "idl/topics.h"
#include "output/file_io.h"

namespace otaform::deploy {
namespace {

namespace fs = std::filesystem;

/// What each role may publish and subscribe (topic names of idl/topics.h). It publishes only in
/// the DDS partitions of its own name, "otaform/<deployment>/<name>" for any deployment, where
/// idl::Participant puts its writers: a reader of one identity's partition knows who wrote a
/// sample (the channel binds Broadcast.agent to it).
struct Grant {
  std::string identity;
  std::vector<idl::Topic> publish;
  std::vector<idl::Topic> subscribe;
};

Grant grant_of(const std::string& identity) {
  using idl::Topic;
  if (identity == "orchestrator") {
    return {identity,
            {Topic::kTick, Topic::kControl, Topic::kStatus, Topic::kAgentRestore,
             Topic::kChannelRestore},
            {Topic::kAgentReport, Topic::kChannelReport, Topic::kStatus}};
  }
  if (identity == "channel") {
    return {identity,
            {Topic::kAggregate, Topic::kLink, Topic::kChannelReport, Topic::kChannelCommandAck,
             Topic::kStatus},
            {Topic::kTick, Topic::kBroadcast, Topic::kControl, Topic::kChannelCommand,
             Topic::kStatus, Topic::kChannelRestore}};
  }
  if (identity == "inject") {
    return {identity, {Topic::kChannelCommand}, {Topic::kChannelCommandAck}};
  }
  return {identity,  // agent-<i>
          {Topic::kBroadcast, Topic::kAgentReport, Topic::kStatus},
          {Topic::kTick, Topic::kAggregate, Topic::kLink, Topic::kControl, Topic::kStatus,
           Topic::kAgentRestore}};
}

std::string subject(const std::string& identity) { return "CN=" + identity + ",O=otaform"; }

/// Runs an openssl command (arguments already quoted); throws with its output on failure.
void openssl(const std::string& args, const std::string& step) {
  const std::string command = "openssl " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("security init: cannot run openssl (" + step + ")");
  std::string output;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) output += buffer;
  const int status = pclose(pipe);
  if (status != 0) {
    throw std::runtime_error(fmt::format("security init: openssl failed to {} (exit {}): {}", step,
                                         status, output.empty() ? "no output" : output));
  }
}

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

/// Private keys are readable by their owner only.
void owner_only(const fs::path& key) {
  fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace);
}

void write_text(const fs::path& file, const std::string& text) {
  try {
    output::write_file(file, text);
  } catch (const output::WriteError& e) {
    throw std::runtime_error(std::string("security init: ") + e.what());
  }
}

constexpr const char* kDomains =
    "<domains><id_range><min>0</min><max>232</max></id_range></domains>";

std::string governance_xml() {
  // Join access control: only authenticated participants of the CA take part. Read and write
  // access control on every topic: each participant only what its grant allows. Submessages
  // signed (metadata protection SIGN): samples cannot be forged or altered on the way.
  return fmt::format(R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      {}
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>SIGN</discovery_protection_kind>
      <liveliness_protection_kind>SIGN</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>otaform/*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>false</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>NONE</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)",
                     kDomains);
}

std::string topics_xml(const std::vector<idl::Topic>& topics) {
  std::string out;
  for (idl::Topic t : topics) out += fmt::format("<topic>{}</topic>", idl::topic_name(t));
  return out;
}

std::string permissions_xml(const std::vector<std::string>& identities) {
  std::string grants;
  for (const std::string& identity : identities) {
    const Grant g = grant_of(identity);
    grants += fmt::format(R"(    <grant name="{0}">
      <subject_name>{1}</subject_name>
      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2099-12-31T23:59:59</not_after></validity>
      <allow_rule>
        {2}
        <publish><topics>{3}</topics><partitions><partition>{5}</partition></partitions></publish>
        <subscribe><topics>{4}</topics><partitions><partition>*</partition></partitions></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
)",
                          identity, subject(identity), kDomains, topics_xml(g.publish),
                          topics_xml(g.subscribe), idl::kSecurePublishPartitionPrefix + identity);
  }
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
)" + grants +
         "  </permissions>\n</dds>\n";
}

}  // namespace

std::vector<std::string> security_identities(int n) {
  std::vector<std::string> names = {"orchestrator", "channel", "inject"};
  for (int i = 0; i < n; ++i) names.push_back("agent-" + std::to_string(i));
  return names;
}

void init_security(const fs::path& dir, int n) {
  if (n < 1)
    throw std::invalid_argument("security init: n = " + std::to_string(n) + ", expected >= 1");
  if (fs::absolute(dir).string().find('\'') != std::string::npos) {
    throw std::invalid_argument("security init: DIR = " + dir.string() +
                                ", expected a path without single quotes (it goes to openssl)");
  }
  fs::create_directories(dir / "identities");
  const fs::path ca_key = dir / "ca.key", ca = dir / "ca.pem";
  openssl("genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out " + quoted(ca_key),
          "make the CA key");
  owner_only(ca_key);
  openssl("req -x509 -new -key " + quoted(ca_key) +
              " -sha256 -days 36500 -subj '/O=otaform/CN=otaform CA' -out " + quoted(ca),
          "make the CA certificate");
  const auto identities = security_identities(n);
  for (const std::string& name : identities) {
    const fs::path key = dir / "identities" / (name + ".key");
    const fs::path csr = dir / "identities" / (name + ".csr");
    const fs::path pem = dir / "identities" / (name + ".pem");
    openssl("genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out " + quoted(key),
            "make the key of " + name);
    owner_only(key);
    openssl(
        "req -new -key " + quoted(key) + " -subj '/O=otaform/CN=" + name + "' -out " + quoted(csr),
        "make the certificate request of " + name);
    openssl("x509 -req -in " + quoted(csr) + " -CA " + quoted(ca) + " -CAkey " + quoted(ca_key) +
                " -CAcreateserial -sha256 -days 36500 -out " + quoted(pem),
            "sign the certificate of " + name);
    fs::remove(csr);
  }
  write_text(dir / "governance.xml", governance_xml());
  write_text(dir / "permissions.xml", permissions_xml(identities));
  for (const char* doc : {"governance", "permissions"}) {
    openssl("smime -sign -text -in " + quoted(dir / (std::string(doc) + ".xml")) + " -out " +
                quoted(dir / (std::string(doc) + ".p7s")) + " -signer " + quoted(ca) + " -inkey " +
                quoted(ca_key),
            std::string("sign ") + doc + ".xml");
  }
  spdlog::info("security: {} identities under {} (CA {})", identities.size(),
               (dir / "identities").string(), ca.string());
}

}  // namespace otaform::deploy
