#pragma once
/// One output directory of `otaform sim` or `otaform run`: summary.json, a folder per run, plots.
/// The simulator and the orchestrator drive it the same way, so both write the same files.

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "output/plots.h"
#include "output/run_recorder.h"
#include "output/summary_writer.h"

namespace otaform::output {

/// The summary.json entry of a run that broke off: its entry so far (RunRecorder::summary: its
/// "horizon" is the time of its last instant, its "outcome" judged on the instants it has) with
/// "status": "incomplete" and "last_instant" (the last instant whose rows are in its CSVs).
nlohmann::json incomplete_run(nlohmann::json run, int last_instant);

/// DIR/.otaform.reserve: room kept on the output directory's disk for recording a failure there.
/// On a full disk (the usual reason a run fails to write) summary.json could not say "failed"
/// otherwise: it is replaced through a copy, as DIR/scenario.json is.
std::filesystem::path reserve_path(const std::filesystem::path& dir);
/// Removes DIR/.otaform.reserve (if any), giving its room to what records the failure.
void release_reserve(const std::filesystem::path& dir);

class OutputDirectory {
 public:
  /// `mode` is "sim" or "run"; written to summary.json with the scenario's name, seed and hash
  /// and "status": "running" until finish() or fail(). Keeps a reserve of room (reserve_path)
  /// as large as summary.json and DIR/scenario.json together and 64 KiB, regrown as a run begins
  /// and ends, given back by fail() and when this is destroyed.
  OutputDirectory(std::filesystem::path dir, const core::Scenario& scenario, std::string mode);
  ~OutputDirectory();
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;

  /// Whether begin_run records DIR/<slug>.mcap too (`--mcap`; off by default).
  void record_mcap(bool on) { mcap_ = on; }
  /// Where begin_run's recorders stream each run's topics (the live view; it must outlive this
  /// directory's runs); nullptr: nowhere (the default).
  void stream_to(TopicSink* live) { live_ = live; }
  RunRecorder& begin_run(const core::RunSpec& run);
  /// Closes the current run's files and appends its summary (with `extra` merged in).
  nlohmann::json end_run(const nlohmann::json& extra = nlohmann::json::object());
  /// Adds `protocol_comparison` to summary.json (every pair of runs of the same system under OTA
  /// and node-to-node, side by side), sets "status": "complete" and draws the figures; returns
  /// the reasons of any figure that could not be drawn.
  std::string finish(bool plots = true);
  /// The runs cannot go on: the reserve is given back, the run in progress (if any) is closed,
  /// its rows kept, and added to summary.json as incomplete_run (last instant -1 for none);
  /// summary.json gets `status` ("failed", "interrupted") and "failure": `failure` (e.g.
  /// {"reason", "process"}) with the run's slug and last instant added. Throws WriteError when
  /// even that cannot be written, or, once it is, when a file of the run cannot be closed (its
  /// CSVs end at the last instant all the same).
  void fail(const std::string& status, nlohmann::json failure);

  SummaryWriter& summary() { return summary_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  /// Grows the reserve to what recording a failure would now need (best effort: never throws).
  void keep_reserve();
  std::filesystem::path dir_;
  SummaryWriter summary_;
  std::unique_ptr<RunRecorder> current_;
  bool mcap_ = false;
  TopicSink* live_ = nullptr;
  std::vector<PlottedRun> plotted_;
  std::vector<core::RunSpec> specs_;  ///< finished runs, in order
};

}  // namespace otaform::output
