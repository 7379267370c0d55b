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

class OutputDirectory {
 public:
  /// `mode` is "sim" or "run"; written to summary.json with the scenario's name, seed and hash
  /// and "status": "running" until finish() or fail().
  OutputDirectory(std::filesystem::path dir, const core::Scenario& scenario, std::string mode);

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
  /// The runs cannot go on: the run in progress (if any) is closed, its rows kept, and added to
  /// summary.json with "status": "incomplete" and "last_instant" (the last instant recorded,
  /// -1 for none); summary.json gets `status` ("failed", "interrupted") and "failure": `failure`
  /// (e.g. {"reason", "process"}) with the run's slug and last instant added. Throws WriteError
  /// when even that cannot be written.
  void fail(const std::string& status, nlohmann::json failure);

  SummaryWriter& summary() { return summary_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  SummaryWriter summary_;
  std::unique_ptr<RunRecorder> current_;
  bool mcap_ = false;
  TopicSink* live_ = nullptr;
  std::vector<PlottedRun> plotted_;
  std::vector<core::RunSpec> specs_;  ///< finished runs, in order
};

}  // namespace otaform::output
