#include "runtime/channel_scout.h"

#include <algorithm>

namespace otaform::runtime {
namespace {

std::string key_of(const idl::PeerIdentity& p) {
  if (!p.guid.empty()) return p.guid;
  return idl::deployment_id_hex(p.deployment) + "/" + p.name + "/" + std::to_string(p.pid) + "@" +
         p.host;
}

}  // namespace

bool ChannelScout::settled(const std::vector<idl::PeerIdentity>& peers, Clock::time_point now) {
  if (!first_) first_ = now;
  channels_.clear();
  deployments_.clear();
  for (const idl::PeerIdentity& p : peers) {
    if (seen_.insert(key_of(p)).second) last_new_ = now;
    deployments_.insert(p.deployment);
    if (p.role == idl::kRoleChannel) channels_.push_back(p);
  }
  std::sort(channels_.begin(), channels_.end(), idl::joined_before);
  if (channels_.empty() || now - *first_ < kWatch) return false;
  const auto quiet = now - last_new_;
  if (quiet < kQuiet) return false;
  return without_channel().empty() || quiet >= kOrphanQuiet;
}

std::vector<idl::DeploymentId> ChannelScout::without_channel() const {
  std::vector<idl::DeploymentId> missing;
  for (idl::DeploymentId d : deployments_) {
    const bool has = std::any_of(channels_.begin(), channels_.end(),
                                 [d](const idl::PeerIdentity& c) { return c.deployment == d; });
    if (!has) missing.push_back(d);
  }
  return missing;
}

}  // namespace otaform::runtime
