#pragma once
/// When has an `otaform inject` without a deployment id seen enough of its DDS domain to say
/// which deployment it means? Pure: fed the participants discovery lists, it answers.
///
///   ChannelScout scout;
///   while (!scout.settled(node.peers(), Clock::now()) && Clock::now() < deadline) sleep(20 ms);
///   const auto candidates = scout.channels();
///
/// Discovery brings a domain's participants in one by one, and under load far apart (a 2-core CI
/// machine beside other tests: a second deployment's channel 300 ms after the first's). A fixed
/// pause after the first channel therefore sometimes picked the one deployment seen and sent it
/// an event meant to be refused as ambiguous. The scout settles only when discovery is quiet:
/// - at least kWatch since it began to watch: over shm a late joiner hears only channel services
///   (their doors for late joiners on UDP loopback: idl::late_joiner_transport), each answering
///   its announcement by itself (no agent of the second deployment to hold the scout meanwhile,
///   as below): two of them were seen 271 ms apart under ctest -j2, and once beside a CPU hog a
///   door's answer was lost and the door seen only 1 s later. A door announces itself every
///   idl::kDoorAnnouncement (250 ms): kWatch is four of them;
/// - at least one channel service seen, and no new participant for kQuiet;
/// - and every deployment seen (by any of its participants) has its channel seen too, or
///   discovery has been quiet for kOrphanQuiet (a deployment whose channel is down does not hold
///   the inject for its whole timeout). A participant answers a newcomer's announcements at once,
///   but on a loaded machine that answer can be lost (seen beside a CPU hog: a deployment's
///   agent seen, its channel not within 2 s); it is seen at its next periodic announcement,
///   every 3 s by Fast DDS's default: kOrphanQuiet outlasts one period.

#include <chrono>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "idl/deployment.h"
#include "idl/messages.h"

namespace otaform::runtime {

class ChannelScout {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::chrono::milliseconds kWatch{1000};
  static constexpr std::chrono::milliseconds kQuiet{250};
  static constexpr std::chrono::milliseconds kOrphanQuiet{4000};

  /// Takes in the participants discovery lists now; true once the answer will not change.
  bool settled(const std::vector<idl::PeerIdentity>& peers, Clock::time_point now);
  /// The channel services in the last list, joined order (idl::joined_before).
  const std::vector<idl::PeerIdentity>& channels() const { return channels_; }
  /// Deployments with a participant seen but no channel service (the wait kOrphanQuiet is for).
  std::vector<idl::DeploymentId> without_channel() const;

 private:
  std::set<std::string> seen_;  ///< every participant ever listed: guid (or name, pid, host)
  std::set<idl::DeploymentId> deployments_;  ///< of the last list
  std::vector<idl::PeerIdentity> channels_;
  Clock::time_point last_new_{};
  std::optional<Clock::time_point> first_;  ///< the first call of settled: the watch began
};

}  // namespace otaform::runtime
