#pragma once
/// Writes one run's DIR/<slug>/rounds.csv, agents.csv and weights.csv (the realised H_k, for
/// products over windows offline), and on request DIR/<slug>.mcap, flushed instant by instant,
/// and keeps what the summary needs. With a TopicSink (the live view) it hands it the same
/// messages as the recording (output/run_topics.h), once they are on disk.

#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/metrics.h"
#include "core/scenario.h"
#include "output/file_io.h"
#include "output/instant_sink.h"
#include "output/run_mcap.h"
#include "output/run_record.h"
#include "output/run_topics.h"
#include "output/topic_sink.h"

namespace otaform::output {

/// {"p50", "p90", "p99", "max", "samples"} of `samples` (linear-interpolated); {"samples": 0}
/// when there are none.
nlohmann::json percentiles_json(const std::vector<double>& samples);

/// What a run's summary.json entry counts, instant by instant: RunRecorder as it records, and
/// recover_run from the rounds.csv a killed writer left.
struct RunTally {
  std::vector<double> times;
  std::vector<double> mse;
  std::vector<double> latencies_ms;
  core::TransmissionCount total;
  int rounds = 0;
  int links = 0;
  double hull_excess_max = 0.0;
  int channel_events = 0;
  long long late = 0;          ///< broadcasts that missed their slot, over the rounds
  long long held = 0;          ///< references held, over the rounds
  long long clipped = 0;       ///< component transmissions the radio's budget clipped
  long long unnormalized = 0;  ///< receptions whose normalization sum was not positive
  /// Per agent; empty when not known (recover_run).
  std::vector<long long> slots_missed;
  std::vector<long long> references_held;
  std::vector<long long> clipped_slots;
  std::vector<long long> unnormalized_receptions;

  /// Instant t_k with MSE_k and its round's wall-clock latency (< 0: not measured).
  void add_instant(double t, double mse_k, double latency_ms);
  /// The round of that instant (the final instant t_K has none): its transmissions and the
  /// counts of its record (active links, hull excess, events, late, held, clipped, unnormalized).
  void add_round(const core::TransmissionCount& round, const InstantRecord& counts);
  /// The per-agent counts of a round's record.
  void add_agents(const std::vector<AgentSample>& agents);
};

/// The summary.json entry of `run` from its tally, `extra` merged in (RunRecorder::summary).
nlohmann::json run_summary(const core::RunSpec& run, const RunTally& tally,
                           const nlohmann::json& extra = nlohmann::json::object());

/// A table's rows of one instant as text, in two parts (a large table's halves, formatted on two
/// threads), in order. RunRecorder keeps one from instant to instant so that its storage is
/// reused: an instant of 10^5 agents is about 100 MB of text, which a fresh buffer would grow into
/// (copying itself as it grows) and fault in page by page every instant.
struct TextParts {
  fmt::memory_buffer head;
  fmt::memory_buffer tail;
  std::size_t size() const { return head.size() + tail.size(); }
  std::string str() const;
};
/// One instant's rows of rounds.csv, agents.csv and weights.csv, as RunRecorder::record writes
/// them (output/output_estimate.h formats a sample instant with it to size a scenario's output).
struct InstantText {
  std::string rounds;
  TextParts agents;
  TextParts weights;
};
/// The rows of `in` into `text` (its storage reused); `shifted[i]` = p_i,k - d_i; `figures`: its
/// metrics and transmissions.
void format_instant(const InstantRecord& in, const std::vector<core::Vec2>& shifted,
                    const RoundFigures& figures, InstantText& text);
InstantText format_instant(const InstantRecord& in, const std::vector<core::Vec2>& shifted,
                           const RoundFigures& figures);

class RunRecorder : public InstantSink {
 public:
  /// Creates DIR/<slug>/ and writes the CSV headers; with `mcap`, DIR/<slug>.mcap too
  /// (output/run_mcap.h); with `live`, tells it the run begins (it must outlive this). Throws
  /// WriteError (output/file_io.h) naming the file when one cannot be opened or written.
  RunRecorder(const std::filesystem::path& out_dir, const core::RunSpec& run, bool mcap = false,
              TopicSink* live = nullptr);
  ~RunRecorder() override;
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  /// Computes the instant's metrics, appends its rows and flushes the files; throws WriteError
  /// when they cannot be written (a full disk, an I/O error). Then every CSV is cut back to the
  /// instant before (whole rows, the same instant in each: last_instant()) and closed, and the
  /// summary counts what is on disk. rounds.csv is written last: an instant in it is whole in
  /// agents.csv and weights.csv, whenever the writer stops (recover_run relies on it).
  void record(const InstantRecord& instant) override;
  /// Closes the files, checked (the run's rows are all on disk when it returns).
  void close();

  /// summary.json entry for this run; `extra` fields (e.g. DDS traffic) are merged in; with a
  /// recording, "mcap": {"bytes", "uncompressed_bytes"} (McapWriter::uncompressed_size).
  nlohmann::json summary(const nlohmann::json& extra = nlohmann::json::object()) const;

  const std::filesystem::path& dir() const { return dir_; }
  const std::vector<double>& mse_history() const { return tally_.mse; }
  /// k of the last instant recorded; -1 before the first.
  int last_instant() const { return last_k_; }
  const std::vector<double>& times() const { return tally_.times; }
  const core::TransmissionCount& transmissions() const { return tally_.total; }

 private:
  const core::RunSpec& run_;
  std::filesystem::path dir_;
  std::unique_ptr<OutputFile> rounds_;
  std::unique_ptr<OutputFile> agents_;
  std::unique_ptr<OutputFile> weights_;
  InstantText text_;  ///< the instant's rows, its storage reused from instant to instant
  RunTopics topics_;
  std::unique_ptr<RunMcap> mcap_;
  TopicSink* live_ = nullptr;
  RunTally tally_;
  int last_k_ = -1;
};

/// A run read back from DIR/<slug>/ after its writer was killed (kill -9 of the orchestrator).
struct RecoveredRun {
  /// Its summary.json entry as RunRecorder::summary gives it, but for what the CSVs do not hold:
  /// the per-agent "agents" list and the writer's additions (wall_ms, DDS traffic, ...).
  nlohmann::json summary;
  int last_instant = -1;  ///< the last instant in rounds.csv; -1: none
  bool finished = false;  ///< that instant is the end of the horizon (it has no round)
};

/// Cuts DIR/<slug>/rounds.csv back to its last whole line, and agents.csv and weights.csv back to
/// the instants rounds.csv has (written last: those are whole in them), so that every CSV ends
/// with a whole row of the same instant; then tallies rounds.csv. Throws std::runtime_error
/// naming the file when one cannot be read, WriteError when one cannot be cut.
RecoveredRun recover_run(const std::filesystem::path& out_dir, const core::RunSpec& run);

/// JSON name of a protocol ("ota" / "node_to_node").
std::string protocol_name(core::Protocol protocol);

}  // namespace otaform::output
