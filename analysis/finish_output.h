#pragma once
/// The end of an output directory, the same for `otaform sim` and the orchestrator of
/// `otaform run`, and the log lines both print about it.

#include <nlohmann/json.hpp>
#include <string>

#include "core/scenario.h"
#include "output/output_directory.h"

namespace otaform::analysis {

/// After the last run: OutputDirectory::finish (protocol comparison, figures), then
/// finish_analysis (DIR/scenario.json and the theory). Logs every figure that could not be drawn
/// as a warning, one "theory:" line per run, a failed analysis as a warning (the theory is an
/// addition: the finished runs stand without it), and last "wrote DIR/summary.json". A file that
/// cannot be written throws output::WriteError (the run has failed).
/// `ran`: the scenario as it ran (the orchestrator adds injected events to its runs' timelines).
void finish_output(output::OutputDirectory& out, const core::Scenario& ran, bool plots);

/// A run that cannot go on (an error, an interrupt, a process lost): records it in the output
/// directory (OutputDirectory::fail: the run in progress kept as "incomplete", summary.json's
/// "status" and "failure") and rewrites DIR/scenario.json with `ran`, so that `otaform analyze`
/// works on what was recorded. Never throws: a directory that cannot take even that (a full
/// disk) is logged as an error.
void record_failure(output::OutputDirectory& out, const core::Scenario& ran,
                    const std::string& status, const nlohmann::json& failure);

/// One line per finished run (its summary.json entry, with wall_ms):
/// "slug: converged (MSE 1.2e+01 -> 3.4e-09), 300 rounds in 52 ms, OTA 900 vs node-to-node 6018".
void log_run_summary(const nlohmann::json& run);
/// One "theory:" line per analyzed run of `summary`, then the figures in `warnings`.
void log_theory(const nlohmann::json& summary, const std::string& warnings);
/// Each line of `errors` (figures that could not be drawn) as a warning: plots are optional, the
/// data files are written.
void warn_plot_failures(const std::string& errors);

}  // namespace otaform::analysis
