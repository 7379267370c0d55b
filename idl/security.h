#pragma once
/// DDS Security on a participant: the properties of Fast DDS's built-in plugins (PKI-DH
/// authentication, Access-Permissions, AES-GCM-GMAC) for one identity of a security directory
/// made by `otaform security init` (deploy/security.h).

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <filesystem>
#include <string>

namespace otaform::idl {

/// Sets the security properties of `identity` (e.g. "agent-3") from `dir`. Throws
/// std::invalid_argument naming the first missing file: "security: no identity 'agent-9' in DIR
/// (DIR/identities/agent-9.pem missing; run `otaform security init DIR --scenario F`)", and one
/// that says so when DIR's permissions predate deployment ids (their grants name the partition
/// "agent-9", where writers now write in "otaform/<deployment>/agent-9").
void apply_security(const std::filesystem::path& dir, const std::string& identity,
                    eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace otaform::idl
