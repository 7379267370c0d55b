/// A run that cannot write its results says so. Up front: what a scenario writes is estimated
/// (output/output_estimate.h; within 15 % of what `otaform sim` writes, checked here) and a
/// scenario that cannot fit on the output file system is refused before anything starts, unless
/// --no-space-check. During the run: on a full disk (a small tmpfs) `otaform sim` and
/// `otaform run` end with exit 1 naming the file and the system's reason, first on the terminal
/// and in summary.json ("failed", the run that broke off "incomplete"), never "wrote
/// .../summary.json"; what they leave on disk is never a truncated summary, and every CSV ends
/// with a whole row. Mounting a tmpfs
/// needs root (CAP_SYS_ADMIN); without it the cases skip, saying so. Domains 180, 187.

#include <gtest/gtest.h>
#include <sys/mount.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "process_harness.h"

namespace {

using namespace otaform::system_test;  // NOLINT(google-build-using-namespace)

const std::string kBin = OTAFORM_BIN_DIR;
const std::string kPaper = std::string(OTAFORM_SCENARIOS_DIR) + "/paper.json";

/// A tmpfs of `bytes` mounted on a fresh directory, unmounted at the end.
class SmallDisk {
 public:
  SmallDisk(const std::string& tag, std::size_t bytes) : dir_(tag) {
    mount_ = dir_.path() / "disk";
    fs::create_directories(mount_);
    const std::string options = "size=" + std::to_string(bytes);
    if (::mount("tmpfs", mount_.c_str(), "tmpfs", 0, options.c_str()) == 0) {
      mounted_ = true;
    } else {
      why_ = std::string("cannot mount a tmpfs (needs root): ") + std::strerror(errno);
    }
  }
  ~SmallDisk() {
    if (mounted_) ::umount2(mount_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  const std::string& why() const { return why_; }
  const fs::path& path() const { return mount_; }
  const fs::path& scratch() const { return dir_.path(); }

 private:
  TempDir dir_;
  fs::path mount_;
  bool mounted_ = false;
  std::string why_;
};

/// Every summary.json under `dir` is whole JSON (written atomically, never a part).
void expect_no_truncated_summary(const fs::path& dir) {
  std::error_code ec;
  for (const auto& entry : fs::recursive_directory_iterator(dir, ec)) {
    if (entry.path().filename() != "summary.json") continue;
    const auto doc = nlohmann::json::parse(read_text(entry.path()), nullptr, false);
    EXPECT_FALSE(doc.is_discarded()) << entry.path() << " is not whole JSON";
  }
}

/// FILE of the first "cannot write FILE: No space left on device" in `text`; "" when none.
std::string first_full_file(const std::string& text) {
  const std::string cannot = "cannot write ";
  const std::string no_space = ": No space left on device";
  const std::size_t end = text.find(no_space);
  if (end == std::string::npos) return "";
  const std::size_t at = text.rfind(cannot, end);
  if (at == std::string::npos) return "";
  return text.substr(at + cannot.size(), end - at - cannot.size());
}

/// What a run that filled its disk leaves: exit 1; the error of the file that could not be
/// written, first on the terminal (before anything that failed after it, e.g. summary.json) and
/// in summary.json's failure ("status": "failed"); the run that broke off in "runs" as
/// incomplete; every CSV ending with a whole row, those of that run at its last instant. Which
/// CSV fills the disk first depends on the disk's rounding: any file the run was writing will do.
void expect_full_disk_recorded(int code, const std::string& output, const fs::path& disk,
                               const fs::path& out) {
  EXPECT_EQ(code, 1) << (code == -1 ? "still running at the deadline:\n" : "") << output;
  EXPECT_EQ(output.find("wrote " + disk.string()), std::string::npos) << "claims success:\n"
                                                                      << output;
  const std::string named = first_full_file(output);
  ASSERT_NE(named, "") << "the message names no file on the full disk:\n" << output;
  EXPECT_EQ(named.rfind(out.string() + "/", 0), 0u) << named << "\n" << output;
  EXPECT_TRUE(fs::is_regular_file(named)) << "names a file that is not there: " << named;
  EXPECT_EQ(fs::path(named).filename().string().rfind("summary.json", 0), std::string::npos)
      << "the first error named is summary.json's, not the run's own:\n"
      << output;

  int csvs = 0;
  std::error_code ec;
  for (const auto& entry : fs::recursive_directory_iterator(out, ec)) {
    if (entry.path().extension() != ".csv") continue;
    ++csvs;
    const std::string text = read_text(entry.path());
    ASSERT_FALSE(text.empty()) << entry.path() << " is empty (not even its header)";
    EXPECT_EQ(text.back(), '\n') << entry.path() << " ends in the middle of a row: ..."
                                 << text.substr(text.size() -
                                                std::min<std::size_t>(40, text.size()));
  }
  EXPECT_GE(csvs, 3) << "no CSVs under " << out;

  const auto summary = nlohmann::json::parse(read_text(out / "summary.json"), nullptr, false);
  ASSERT_TRUE(summary.is_object()) << "summary.json is not whole JSON";
  EXPECT_EQ(summary.value("status", ""), "failed") << summary.dump(2);
  const nlohmann::json failure = summary.value("failure", nlohmann::json::object());
  EXPECT_EQ(first_full_file(failure.value("reason", "")), named) << summary.dump(2);
  const std::string run = failure.value("run", "");
  const int last = failure.value("last_instant", -1);
  ASSERT_NE(run, "") << summary.dump(2);
  EXPECT_GE(last, 0) << summary.dump(2);
  bool entered = false;
  for (const auto& r : summary.value("runs", nlohmann::json::array())) {
    if (r.value("slug", "") != run) continue;
    entered = true;
    EXPECT_EQ(r.value("status", ""), "incomplete") << r.dump(2);
    EXPECT_EQ(r.value("last_instant", -2), last) << r.dump(2);
  }
  EXPECT_TRUE(entered) << run << " is not in runs: " << summary.dump(2);
  for (const char* name : {"rounds.csv", "agents.csv", "weights.csv"}) {
    const auto rows = read_csv(out / run / name);
    ASSERT_GE(rows.size(), 2u) << out / run / name;
    EXPECT_EQ(rows.back().front(), std::to_string(last))
        << out / run / name << " does not end at the run's last instant";
  }
}

TEST(FullDisk, SimEndsWithAnErrorNamingTheFile) {
  SmallDisk disk("full_disk_sim", 200 * 1024);
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const fs::path out = disk.path() / "out";

  // Past the estimate's refusal: what is tested is the disk filling up mid-run (another writer,
  // or an estimate that was short).
  Child sim(
      {kBin + "/otaform", "sim", kPaper, "--out", out.string(), "--no-plots", "--no-space-check"},
      disk.scratch() / "sim.log");
  const int code = sim.wait(std::chrono::seconds(60));

  expect_full_disk_recorded(code, sim.output(), disk.path(), out);
  expect_no_truncated_summary(out);
}

TEST(FullDisk, ADeploymentEndsWithAnErrorNamingTheFile) {
  SmallDisk disk("full_disk_run", 200 * 1024);
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const fs::path out = disk.path() / "out";

  Child run({kBin + "/otaform", "run", kPaper, "--out", out.string(), "--no-plots", "--domain",
             "180", "--no-space-check"},
            disk.scratch() / "run.log");
  const int code = run.wait(std::chrono::seconds(90));

  expect_full_disk_recorded(code, run.output(), disk.path(), out);
  expect_no_truncated_summary(out);
  // The orchestrator stopped the others (an abort: exit 4), rather than leaving them to find it
  // gone (exit 5).
  const auto processes = nlohmann::json::parse(read_text(out / "processes.json"), nullptr, false);
  ASSERT_TRUE(processes.is_object()) << "no processes.json:\n" << run.output();
  for (const auto& p : processes["processes"]) {
    if (p.value("name", "") == "orchestrator") continue;
    EXPECT_EQ(p.value("exit_code", -1), 4) << p.dump() << "\n" << run.output();
  }
}

/// The bytes of "writes about 4.81 MB" in a log; -1 when it says none.
double estimated_bytes(const std::string& log) {
  static const std::regex said(R"(writes about ([0-9.]+) (B|kB|MB|GB|TB|PB))");
  std::smatch m;
  if (!std::regex_search(log, m, said)) return -1.0;
  const std::string unit = m[2];
  const double scale = unit == "B"    ? 1.0
                       : unit == "kB" ? 1e3
                       : unit == "MB" ? 1e6
                       : unit == "GB" ? 1e9
                       : unit == "TB" ? 1e12
                                      : 1e15;
  return std::stod(m[1]) * scale;
}

/// Bytes of the runs' files under `out`: every CSV of a run folder, and every recording as it
/// would be stored plain (summary.json's mcap.uncompressed_bytes: what the estimate predicts, an
/// upper bound of the zstd-compressed file, whose size must be the one summary.json gives).
double written_bytes(const fs::path& out) {
  double bytes = 0.0;
  for (const auto& entry : fs::recursive_directory_iterator(out)) {
    if (entry.is_regular_file() && entry.path().extension() == ".csv") {
      bytes += static_cast<double>(entry.file_size());
    }
  }
  const nlohmann::json summary = read_json(out / "summary.json");
  for (const auto& run : summary.at("runs")) {
    if (!run.contains("mcap")) continue;
    const fs::path recording = out / (run.at("slug").get<std::string>() + ".mcap");
    EXPECT_EQ(run["mcap"]["bytes"].get<std::uintmax_t>(), fs::file_size(recording));
    EXPECT_LE(run["mcap"]["bytes"].get<double>(), run["mcap"]["uncompressed_bytes"].get<double>());
    bytes += run["mcap"]["uncompressed_bytes"].get<double>();
  }
  return bytes;
}

TEST(OutputEstimate, IsWithinFifteenPercentOfWhatSimWrites) {
  TempDir dir("output_estimate");
  // 300 single integrators on Erdos-Renyi p = 0.2: weights.csv and the recording's dense
  // /channel/weights dominate, as in the 500-agent runs that wrote 38 MB/s.
  const fs::path crowd = dir.path() / "crowd.json";
  std::ofstream(crowd) << R"({"name": "crowd", "seed": 5, "base": {
      "agents": {"count": 300, "formation": {"polygon": {"radius": 150}},
                 "initial_position": {"uniform_box": {"x": [-10, 10], "y": [-10, 10]}},
                 "dynamics": {"model": "single_integrator", "k": 2}},
      "timing": {"T": 0.1, "horizon": 1.0}, "integrator": {"method": "rk4", "dt": 0.01},
      "channel": {"topology": {"kind": "erdos_renyi", "p": 0.2},
                  "coefficients": {"kind": "uniform", "xi_min": 0.1}}}})";
  const std::vector<std::string> scenarios = {
      kPaper, std::string(OTAFORM_SCENARIOS_DIR) + "/radio.json",
      std::string(OTAFORM_SCENARIOS_DIR) + "/switching.json", crowd.string()};
  int case_no = 0;
  for (const std::string& scenario : scenarios) {
    for (const bool mcap : {false, true}) {
      const fs::path out = dir.path() / ("out" + std::to_string(case_no++));
      std::vector<std::string> args = {
          kBin + "/otaform", "--log-level", "debug",      "sim",
          scenario,          "--out",       out.string(), "--no-plots"};
      if (mcap) args.emplace_back("--mcap");
      const fs::path log = out.string() + ".log";
      ASSERT_EQ(run_to_completion(args, log, std::chrono::seconds(120)), 0) << read_text(log);
      const double estimate = estimated_bytes(read_text(log));
      ASSERT_GT(estimate, 0.0) << "no estimate said:\n" << read_text(log);
      const double written = written_bytes(out);
      // Measured (2026-12-25): within 6 % on paper, radio and the crowd, 10 % on switching (its
      // rows hold short values: tau1 = 1, hull excess 0, t = 24.5); 2 % or less with --mcap
      // (the recording as stored plain).
      EXPECT_LT(std::abs(estimate - written), 0.15 * written)
          << scenario << (mcap ? " --mcap" : "") << ": estimated " << estimate << " B, wrote "
          << written << " B";
    }
  }
}

TEST(OutputEstimate, SimRefusesUpFrontWhatCannotFitAndWritesNothing) {
  SmallDisk disk("space_sim", 200 * 1024);
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const fs::path out = disk.path() / "out";
  const fs::path log = disk.scratch() / "sim.log";
  EXPECT_EQ(run_to_completion({kBin + "/otaform", "sim", kPaper, "--out", out.string()}, log,
                              std::chrono::seconds(30)),
            64)
      << read_text(log);
  const std::string said = read_text(log);
  EXPECT_NE(said.find("--out: the scenario writes about 1."), std::string::npos) << said;
  EXPECT_NE(said.find(" MB to " + out.string() + " and its file system has 2"), std::string::npos)
      << said;
  EXPECT_NE(said.find("--no-space-check"), std::string::npos) << said;
  EXPECT_FALSE(fs::exists(out)) << "refused, yet it wrote " << out;
}

TEST(OutputEstimate, ALargeSwarmIsNotRecordedNorServed) {
  // 3000 agents: an instant's topics would carry H_k whole (9 10^6 numbers) and 9000 poses.
  TempDir dir("large_swarm_topics");
  const fs::path file = dir.path() / "swarm.json";
  std::ofstream(file) << nlohmann::json{
      {"name", "swarm"},
      {"base",
       {{"agents",
         {{"count", 3000},
          {"formation", {{"polygon", {{"radius", 100}}}}},
          {"initial_position", {{"uniform_box", {{"x", {-10, 10}}, {"y", {-10, 10}}}}}},
          {"dynamics", {{"model", "single_integrator"}}}}},
        {"timing", {{"T", 0.1}, {"horizon", 0.2}}},
        {"channel", {{"topology", {{"kind", "erdos_renyi_sparse"}, {"mean_degree", 16}}}}}}}};
  for (const std::vector<std::string>& option :
       {std::vector<std::string>{"--mcap"}, std::vector<std::string>{"--live", "0"}}) {
    const fs::path out = dir.path() / ("out" + option.front());
    std::vector<std::string> args = {kBin + "/otaform", "sim", file.string(), "--out",
                                     out.string()};
    args.insert(args.end(), option.begin(), option.end());
    const fs::path log = dir.path() / "sim.log";
    EXPECT_EQ(run_to_completion(args, log, std::chrono::seconds(60)), 64) << read_text(log);
    const std::string said = read_text(log);
    EXPECT_NE(said.find(option.front() + ": 3000 agents, expected at most 2048 for a recording or "
                                         "the live view"),
              std::string::npos)
        << said;
    EXPECT_FALSE(fs::exists(out)) << "refused, yet it wrote " << out;
  }
}

TEST(OutputEstimate, ADeploymentIsRefusedBeforeAnyProcessStarts) {
  SmallDisk disk("space_run", 200 * 1024);
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const fs::path out = disk.path() / "out";
  const fs::path log = disk.scratch() / "run.log";
  EXPECT_EQ(run_to_completion(
                {kBin + "/otaform", "run", kPaper, "--out", out.string(), "--domain", "187"}, log,
                std::chrono::seconds(30)),
            64)
      << read_text(log);
  EXPECT_NE(read_text(log).find("--out: the scenario writes about"), std::string::npos)
      << read_text(log);
  EXPECT_FALSE(fs::exists(out / "processes.json")) << "processes started";
  EXPECT_TRUE(leftovers(187, std::chrono::milliseconds(0)).empty());
}

}  // namespace
