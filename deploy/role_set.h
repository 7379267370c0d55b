#pragma once
/// Which processes of a deployment one host starts: `otaform host --roles orchestrator,channel,
/// agents=0-2`. `otaform run` starts every role (RoleSet::everything()).

#include <cstddef>
#include <string>
#include <vector>

namespace otaform::deploy {

class RoleSet {
 public:
  /// The orchestrator, the channel service and every agent: one host runs the whole deployment.
  static RoleSet everything();

  /// Parses a comma-separated list of roles: `orchestrator`, `channel`, `agents` (every agent of
  /// the scenario) or `agents=IDS`, where IDS are ids and inclusive ranges, and the ids and
  /// ranges that follow (`agents=0-2,5` is 0, 1, 2, 5). Throws std::invalid_argument naming the
  /// spec, the offending entry and what was expected: an empty spec, an unknown role, an empty
  /// range, a role or agent given twice.
  static RoleSet parse(const std::string& spec);

  bool orchestrator() const { return orchestrator_; }
  bool channel() const { return channel_; }
  /// The ids of the agents this host starts, ascending, for a scenario of n agents. Throws
  /// std::invalid_argument naming the spec and the first id >= n, with the range expected.
  std::vector<int> agent_ids(std::size_t n) const;
  /// As given to parse(), or "everything".
  const std::string& spec() const { return spec_; }

 private:
  std::string spec_;
  bool orchestrator_ = false;
  bool channel_ = false;
  bool all_agents_ = false;
  std::vector<int> agents_;  ///< ascending, unique; unused when all_agents_
};

}  // namespace otaform::deploy
