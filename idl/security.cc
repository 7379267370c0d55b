#include "idl/security.h"

#include <fstream>
#include <iterator>
#include <stdexcept>

#include "idl/deployment.h"

namespace otaform::idl {

void apply_security(const std::filesystem::path& dir, const std::string& identity,
                    eprosima::fastdds::dds::DomainParticipantQos& qos) {
  namespace fs = std::filesystem;
  const fs::path root = fs::absolute(dir);
  const fs::path cert = root / "identities" / (identity + ".pem");
  const fs::path key = root / "identities" / (identity + ".key");
  for (const fs::path& file :
       {root / "ca.pem", root / "governance.p7s", root / "permissions.p7s", cert, key}) {
    if (fs::is_regular_file(file)) continue;
    throw std::invalid_argument("security: no identity '" + identity + "' in " + root.string() +
                                " (" + file.string() + " missing; run `otaform security init " +
                                root.string() + " --scenario F`)");
  }
  // The signed document carries the XML as clear text (S/MIME, -text): a grant of this identity's
  // partitions in any deployment is there, or the directory is older than deployment ids.
  std::ifstream in(root / "permissions.p7s", std::ios::binary);
  const std::string signed_permissions((std::istreambuf_iterator<char>(in)),
                                       std::istreambuf_iterator<char>());
  const std::string grant =
      "<partition>" + std::string(kSecurePublishPartitionPrefix) + identity + "</partition>";
  if (signed_permissions.find(grant) == std::string::npos) {
    throw std::invalid_argument(
        "security: " + (root / "permissions.p7s").string() + " grants '" + identity +
        "' no partition " + std::string(kSecurePublishPartitionPrefix) + identity +
        " (made by an otaform older than deployment ids, or not by `otaform security init`): run "
        "`otaform security init " +
        root.string() + " --scenario F` again");
  }
  auto uri = [](const fs::path& p) { return "file://" + p.string(); };
  auto& props = qos.properties().properties();
  props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(root / "ca.pem"));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(cert));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri(key));
  props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca",
                     uri(root / "ca.pem"));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.governance",
                     uri(root / "governance.p7s"));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions",
                     uri(root / "permissions.p7s"));
  props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace otaform::idl
