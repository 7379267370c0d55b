#pragma once
/// Writes one run's DIR/<slug>/rounds.csv, agents.csv and weights.csv (the realised H_k, for
/// products over windows offline), and on request DIR/<slug>.mcap, flushed instant by instant,
/// and keeps what the summary needs. With a TopicSink (the live view) it hands it the same
/// messages as the recording (output/run_topics.h), once they are on disk.

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/metrics.h"
#include "core/scenario.h"
#include "output/file_io.h"
#include "output/run_mcap.h"
#include "output/run_record.h"
#include "output/run_topics.h"
#include "output/topic_sink.h"

namespace otaform::output {

/// {"p50", "p90", "p99", "max", "samples"} of `samples` (linear-interpolated); {"samples": 0}
/// when there are none.
nlohmann::json percentiles_json(const std::vector<double>& samples);

class RunRecorder {
 public:
  /// Creates DIR/<slug>/ and writes the CSV headers; with `mcap`, DIR/<slug>.mcap too
  /// (output/run_mcap.h); with `live`, tells it the run begins (it must outlive this). Throws
  /// WriteError (output/file_io.h) naming the file when one cannot be opened or written.
  RunRecorder(const std::filesystem::path& out_dir, const core::RunSpec& run, bool mcap = false,
              TopicSink* live = nullptr);
  ~RunRecorder();
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  /// Computes the instant's metrics, appends its rows and flushes the files; throws WriteError
  /// when they cannot be written (a full disk, an I/O error).
  void record(const InstantRecord& instant);
  /// Closes the files, checked (the run's rows are all on disk when it returns).
  void close();

  /// summary.json entry for this run; `extra` fields (e.g. DDS traffic) are merged in.
  nlohmann::json summary(const nlohmann::json& extra = nlohmann::json::object()) const;

  const std::filesystem::path& dir() const { return dir_; }
  const std::vector<double>& mse_history() const { return mse_; }
  /// k of the last instant recorded; -1 before the first.
  int last_instant() const { return last_k_; }
  const std::vector<double>& times() const { return times_; }
  const core::TransmissionCount& transmissions() const { return total_; }

 private:
  const core::RunSpec& run_;
  std::filesystem::path dir_;
  void flush();
  std::unique_ptr<OutputFile> rounds_;
  std::unique_ptr<OutputFile> agents_;
  std::unique_ptr<OutputFile> weights_;
  RunTopics topics_;
  std::unique_ptr<RunMcap> mcap_;
  TopicSink* live_ = nullptr;
  std::vector<double> times_;
  std::vector<double> mse_;
  std::vector<double> latencies_ms_;
  core::TransmissionCount total_;
  int rounds_done_ = 0;
  int last_k_ = -1;
  int links_total_ = 0;
  double hull_excess_max_ = 0.0;
  int channel_events_ = 0;
  long long late_ = 0;                      ///< broadcasts that missed their slot, over the rounds
  long long held_ = 0;                      ///< references held, over the rounds
  std::vector<long long> slots_missed_;     ///< per agent
  std::vector<long long> references_held_;  ///< per agent
};

/// JSON name of a protocol ("ota" / "node_to_node").
std::string protocol_name(core::Protocol protocol);

}  // namespace otaform::output
