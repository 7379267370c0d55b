#pragma once
/// DDS Security for a deployment (docs/runtime.md, "Security"): one certificate authority, one
/// identity per process, and the signed governance and permissions documents that Fast DDS's
/// built-in plugins (PKI-DH authentication, Access-Permissions, AES-GCM-GMAC) read.
///
///   otaform security init DIR --scenario F      ->  DIR/ca.pem, DIR/governance.p7s,
///                                                   DIR/permissions.p7s,
///                                                   DIR/identities/<name>.{pem,key}
///
/// Every process of a deployment started with `--security DIR` authenticates with its own
/// identity (orchestrator, channel, agent-<i>, inject) and may publish and subscribe only the
/// topics of its role; a participant without a certificate of DIR's CA cannot join the domain.

#include <filesystem>
#include <string>
#include <vector>

namespace otaform::deploy {

/// The identities of a deployment of n agents, in order: orchestrator, channel, inject,
/// agent-0 .. agent-(n-1).
std::vector<std::string> security_identities(int n);

/// Writes the CA, every identity's key and certificate, the governance and permissions XML and
/// their S/MIME-signed forms into `dir` (created; existing files are replaced), using the openssl
/// command-line tool. Throws std::runtime_error naming the failed step (and openssl's output).
void init_security(const std::filesystem::path& dir, int n);

}  // namespace otaform::deploy
