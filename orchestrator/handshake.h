#pragma once
/// The orchestrator's start-up refusals, apart from DDS: what it says when discovery ends with
/// processes missing, of another scenario or of another deployment (the node gathers what
/// discovery found; tests/orchestrator test the verdicts alone). Protocol:
/// docs/runtime.md#start-up-and-failure.

#include <map>
#include <string>
#include <vector>

#include "idl/deployment.h"
#include "idl/messages.h"

namespace otaform::orchestrator {

/// The processes a deployment of `agents` agents waits for, by Status name: agent-0 ..
/// agent-<agents - 1>, then channel.
std::vector<std::string> expected_names(int agents);

/// Process names for a log line or a refusal: as they are up to 8 agents; more agents ("agent-<i>"
/// names: 3000 of a 10 000-agent deployment) as their count and id ranges, cut after about 300
/// characters, then the other names.
std::string names_text(const std::vector<std::string>& names);

/// What discovery found when it ended.
struct Discovered {
  std::vector<std::string> expected;  ///< every process of the deployment (agent-<i>, channel)
  std::vector<std::string> missing;   ///< of them, those not discovered in this deployment
  /// The latest Status of each process heard from, by name.
  std::map<std::string, idl::StatusMsg> statuses;
  /// Participants of other deployments on the domain that bear a missing name.
  std::vector<idl::PeerIdentity> elsewhere;
};

/// What the start-up handshake of deployment `self` (scenario hash `hash`, read from
/// `scenario_file`) refuses, "" when nothing: processes that report another scenario hash (here,
/// or a namesake elsewhere, which is then in another deployment), namesakes of the same scenario
/// in another deployment (another --deployment-id), and processes not discovered within
/// `timeout_s` (a Status whose participant's identity did not come is said so). Each kind names
/// its processes (names_text); the kinds are joined by ", ".
std::string handshake_refusal(const Discovered& found, const std::string& hash,
                              const std::string& scenario_file, idl::DeploymentId self,
                              double timeout_s);

}  // namespace otaform::orchestrator
