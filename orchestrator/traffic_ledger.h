#pragma once
/// The DDS traffic of each run, from the processes' cumulative counters (their Status
/// "run-done", and the orchestrator's own): what summary.json's `dds_traffic` says of a run.
/// Apart from DDS; tests/orchestrator test it alone.

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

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

}  // namespace otaform::orchestrator
