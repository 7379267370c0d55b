#pragma once
/// The DDS traffic of each run, from the processes' cumulative counters (their Status
/// "run-done", and the orchestrator's own): what summary.json's `dds_traffic` says of a run.
/// Apart from DDS; tests/orchestrator test it alone.

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "idl/messages.h"

namespace otaform::orchestrator {

class TrafficLedger {
 public:
  /// Each process's sent traffic so far, by name: {topic: {"samples": S, "bytes": B}, ...},
  /// cumulative over the deployment. Returns this run's, the counts since the previous call:
  /// {"by_topic": {topic: {samples, bytes}}, "samples", "bytes"} over every process. A process
  /// whose counter went down is a new process under the same name (an agent that rejoined),
  /// counted from its start. A process absent from `totals` counts nothing this run and keeps
  /// its earlier counts for the next.
  nlohmann::json run(const std::map<std::string, nlohmann::json>& totals);

 private:
  std::map<std::string, nlohmann::json> last_;  ///< cumulative sent traffic per process
};

/// The traffic report in a process's Status "run-done" of run `run` (detail {"run": run,
/// "traffic": {...}}); nullopt for any other Status.
std::optional<nlohmann::json> run_done_traffic(const idl::StatusMsg& status, std::uint32_t run);

/// The processes `expected` less those `gone` (agents that left the run send no report), in
/// order.
std::vector<std::string> reporting(const std::vector<std::string>& expected,
                                   const std::vector<std::string>& gone);

}  // namespace otaform::orchestrator
