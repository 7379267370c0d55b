#pragma once
/// What the orchestrator records of a run besides the recorder's numbers, apart from DDS: the
/// log lines of an instant's injections, summary.json's per-run extras, the events that go into
/// DIR/scenario.json's timeline so the simulator replays the run, and summary.json's
/// "deployment".

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "idl/deployment.h"
#include "orchestrator/instant_assembler.h"

namespace otaform::orchestrator {

/// One line of the orchestrator's log: a warning, or information.
struct LogLine {
  bool warning = false;
  std::string text;
};

/// What otaform inject changed in an instant, and who the channel took out of the run or let
/// back in, one line each (an unreadable injection record as a warning).
std::vector<LogLine> injection_lines(const AssembledInstant& ready);

/// How a run was clocked, as summary.json says it.
struct ClockRecord {
  std::string name;               ///< "lockstep", "paced" or "deadline"
  double real_time_factor = 0.0;  ///< > 0: the ticks' pace, and `jitter_ms` is recorded
  std::vector<double> jitter_ms;  ///< per tick: sent - due
  bool deadline = false;
  double slot_deadline_s = 0.0;  ///< --slot-deadline; 0: half the period
};

/// The "agent-i" of every agent of the run's n that left it (they send no traffic report).
std::vector<std::string> departed_names(const InstantAssembler& assembler, int n);

/// summary.json's extras of a run: wall_ms, dds_traffic (`traffic`), injections, departures and
/// returns (when any), restarts (when any), the clock, and its pace, jitter and slot deadline.
nlohmann::json run_extra(const InstantAssembler& assembler, double wall_ms, nlohmann::json traffic,
                         const nlohmann::json& restarts, const ClockRecord& clock);

/// Adds to `spec`'s timeline the run's recorded injections (each entry's "event", read back as
/// the channel resolved it; paths relative to `base_dir`) and the slot outcomes observed (late
/// broadcasts, held references), in round order (stable). Returns a line per injection that
/// could not be read back (left out).
std::vector<std::string> add_recorded_events(core::RunSpec& spec, const nlohmann::json& injections,
                                             const std::vector<core::ChannelEvent>& observed,
                                             const std::filesystem::path& base_dir);

/// summary.json's "deployment": its id, the domain, and the other deployments seen on the domain
/// (each by the first of its participants seen).
nlohmann::json deployment_json(idl::DeploymentId id, int domain,
                               const std::vector<idl::PeerIdentity>& others,
                               std::uint64_t foreign_participants);

}  // namespace otaform::orchestrator
