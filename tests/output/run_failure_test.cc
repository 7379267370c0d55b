/// What a run's files hold when their writer stops part-way: a write that fails (a full disk)
/// leaves every CSV at the same whole instant, the one the summary names; a writer killed
/// outright leaves rounds.csv behind the others, which recover_run reads back as the summary
/// would have said; the output directory keeps room for recording the failure.

#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "output/csv_table.h"
#include "output/output_directory.h"
#include "output/run_recorder.h"
#include "test_files.h"

namespace otaform::output {
namespace {

namespace fs = std::filesystem;
using testing::slurp;

core::RunSpec two_agents() {
  core::RunSpec run;
  run.label = "a run";
  run.slug = "r1";
  run.agents.resize(2);
  return run;
}

/// Instant k of two agents closing in; a round unless it is the final instant.
InstantRecord closing_in(int k, bool round = true) {
  InstantRecord in;
  in.k = k;
  in.t = 0.1 * k;
  const double spread = 1.0 / (1.0 + k);
  in.agents = {{core::Vec2(-spread, 0.5), 0.1, core::Vec2(0.3, 0.0), core::Vec2::Zero()},
               {core::Vec2(spread, -0.5), 0.2, core::Vec2(-0.3, 0.0), core::Vec2::Zero()}};
  if (round) {
    in.weights = core::sparse_of(core::Matrix::Constant(2, 2, 0.5));
    in.active_links = 2;
    in.transmitters = 2;
    in.latency_ms = 1.0 + k;
  }
  return in;
}

/// The last line of `text` (without its newline), the first cell of it as k.
int last_k(const std::string& text) {
  const std::size_t start = text.rfind('\n', text.size() - 2);
  return std::stoi(text.substr(start == std::string::npos ? 0 : start + 1));
}

TEST(RunFailure, AWriteThatFailsLeavesEveryCsvAtTheSameWholeInstant) {
  const fs::path dir = testing::temp_dir("run_failure_write");
  const core::RunSpec run = two_agents();
  int last = -1;
  nlohmann::json summary;
  {
    // agents.csv grows fastest (two rows of ~150 bytes per instant): it fails first, part-way
    // through an instant whose rounds.csv and weights.csv rows would fit.
    const testing::FileSizeLimit limit(20000);
    RunRecorder rec(dir, run);
    try {
      for (int k = 0; k < 1000; ++k) rec.record(closing_in(k));
      FAIL() << "no error beyond the file size limit";
    } catch (const WriteError& e) {
      EXPECT_EQ(e.path(), dir / "r1" / "agents.csv") << e.what();
    }
    last = rec.last_instant();
    summary = rec.summary();
    rec.close();  // closed already: nothing to do
  }
  ASSERT_GT(last, 10);
  for (const char* name : {"rounds.csv", "agents.csv", "weights.csv"}) {
    const std::string text = slurp(dir / "r1" / name);
    ASSERT_FALSE(text.empty()) << name;
    EXPECT_EQ(text.back(), '\n') << name << " ends in the middle of a row";
    EXPECT_EQ(last_k(text), last) << name << " does not end at the instant the summary names";
  }
  CsvTable rounds;
  ASSERT_EQ(rounds.read(dir / "r1" / "rounds.csv"), "");
  EXPECT_EQ(rounds.rows().size(), static_cast<std::size_t>(last) + 1);
  EXPECT_EQ(summary["rounds"], last + 1) << "the summary counts an instant that is not on disk";
  EXPECT_DOUBLE_EQ(summary["horizon"].get<double>(), 0.1 * last);
}

/// Appends `text` to `path` (what a killed writer got out before it died).
void append(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::app | std::ios::binary) << text;
}

TEST(RunFailure, AKilledWritersRunIsReadBackAsTheSummaryWouldHaveSaidIt) {
  const fs::path dir = testing::temp_dir("run_failure_recover");
  const core::RunSpec run = two_agents();
  nlohmann::json expected;
  {
    RunRecorder rec(dir, run);
    for (int k = 0; k < 6; ++k) rec.record(closing_in(k));
    expected = rec.summary();
    rec.close();
  }
  std::map<std::string, std::string> whole;
  for (const char* name : {"rounds.csv", "agents.csv", "weights.csv"}) {
    whole[name] = slurp(dir / "r1" / name);
  }
  // Killed while it wrote instant 6: agents.csv and weights.csv hold it (rounds.csv goes last),
  // part of a row of instant 7 made it too, rounds.csv got part of its row.
  append(dir / "r1" / "agents.csv",
         "6,0.6,0,-0.14,0.5,0.1,0.3,0,-0.14,0.5\n6,0.6,1,0.14,-0.5,0.2,-0.3,0,0.14,-0.5\n7,0.7,0,-"
         "0.1");
  append(dir / "r1" / "weights.csv", "6,0,0,0.5\n6,0,1,0.5\n6,1,0,0.5\n6,1,1,0.5\n7,0,");
  append(dir / "r1" / "rounds.csv", "6,0.60000000000000009,0.0");

  const RecoveredRun recovered = recover_run(dir, run);

  EXPECT_EQ(recovered.last_instant, 5);
  EXPECT_FALSE(recovered.finished);
  for (const auto& [name, text] : whole) {
    EXPECT_EQ(slurp(dir / "r1" / name), text) << name << " is not cut back to instant 5";
  }
  EXPECT_EQ(recovered.summary, expected) << recovered.summary.dump(2) << "\n" << expected.dump(2);
  const nlohmann::json entry = incomplete_run(recovered.summary, recovered.last_instant);
  EXPECT_EQ(entry["status"], "incomplete");
  EXPECT_EQ(entry["last_instant"], 5);
}

TEST(RunFailure, ARunKilledAsItClosedIsReadBackAsFinished) {
  const fs::path dir = testing::temp_dir("run_failure_finished");
  const core::RunSpec run = two_agents();
  nlohmann::json expected;
  {
    RunRecorder rec(dir, run);
    for (int k = 0; k < 4; ++k) rec.record(closing_in(k));
    rec.record(closing_in(4, false));  // t_K: no round
    expected = rec.summary();
    rec.close();
  }
  const std::string agents = slurp(dir / "r1" / "agents.csv");

  const RecoveredRun recovered = recover_run(dir, run);

  EXPECT_TRUE(recovered.finished);
  EXPECT_EQ(recovered.last_instant, 4);
  EXPECT_EQ(recovered.summary, expected);
  EXPECT_EQ(slurp(dir / "r1" / "agents.csv"), agents) << "a whole file was cut";
}

TEST(RunFailure, ARunKilledBeforeItsFirstInstantKeepsItsHeaders) {
  const fs::path dir = testing::temp_dir("run_failure_empty");
  const core::RunSpec run = two_agents();
  { RunRecorder rec(dir, run); }
  append(dir / "r1" / "agents.csv", "0,0,0,-1,0.5,0.1,0.");

  const RecoveredRun recovered = recover_run(dir, run);

  EXPECT_EQ(recovered.last_instant, -1);
  EXPECT_FALSE(recovered.finished);
  EXPECT_EQ(slurp(dir / "r1" / "agents.csv"),
            "k,t,agent,x,y,heading,ref_x,ref_y,shifted_x,shifted_y\n");
  EXPECT_EQ(recovered.summary["rounds"], 0);
}

core::Scenario one_run_scenario() {
  core::Scenario s;
  s.name = "t";
  s.hash = "0123";
  s.runs = {two_agents()};
  return s;
}

TEST(RunFailure, TheOutputDirectoryKeepsRoomForItsFailureUntilItFailsOrEnds) {
  const fs::path dir = testing::temp_dir("run_failure_reserve");
  const core::Scenario s = one_run_scenario();
  {
    OutputDirectory out(dir, s, "sim");
    ASSERT_TRUE(fs::exists(reserve_path(dir)));
    EXPECT_GE(fs::file_size(reserve_path(dir)), 64u * 1024);
    out.begin_run(s.runs[0]).record(closing_in(0));
    out.fail("failed", {{"reason", "a test"}, {"process", "otaform sim"}});
    EXPECT_FALSE(fs::exists(reserve_path(dir))) << "fail() kept the room it is for";
  }
  {
    OutputDirectory out(dir, s, "sim");
    out.begin_run(s.runs[0]).record(closing_in(0, false));
    out.end_run();
    out.finish(false);
    EXPECT_TRUE(fs::exists(reserve_path(dir)));  // what follows finish() may still fail
  }
  EXPECT_FALSE(fs::exists(reserve_path(dir))) << "left behind after a run that ended";
}

/// A tmpfs of `bytes` on a fresh directory (needs root), unmounted at the end.
class SmallDisk {
 public:
  /// Named after this process too: a folder another test process mounted on is left alone.
  SmallDisk(const std::string& name, std::size_t bytes)
      : path_(testing::temp_dir(name + "_" + std::to_string(::getpid()))) {
    const std::string options = "size=" + std::to_string(bytes);
    if (::mount("tmpfs", path_.c_str(), "tmpfs", 0, options.c_str()) == 0) {
      mounted_ = true;
    } else {
      why_ = std::string("cannot mount a tmpfs (needs root): ") + std::strerror(errno);
    }
  }
  ~SmallDisk() {
    if (mounted_) ::umount2(path_.c_str(), MNT_DETACH);
    std::error_code ignored;
    fs::remove(path_, ignored);
  }
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;
  bool mounted() const { return mounted_; }
  const std::string& why() const { return why_; }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
  bool mounted_ = false;
  std::string why_;
};

TEST(RunFailure, OnAFullDiskSummaryJsonStillSaysWhichFileFailedAndWhy) {
  SmallDisk disk("run_failure_full_disk", 128 * 1024);
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const fs::path dir = disk.path() / "out";
  const core::Scenario s = one_run_scenario();
  OutputDirectory out(dir, s, "sim");
  RunRecorder& rec = out.begin_run(s.runs[0]);
  std::string reason;
  try {
    for (int k = 0; k < 100000; ++k) rec.record(closing_in(k));
    FAIL() << "the disk never filled";
  } catch (const WriteError& e) {
    EXPECT_EQ(e.error(), ENOSPC) << e.what();
    reason = e.what();
  }
  const int last = rec.last_instant();

  out.fail("failed", {{"reason", reason}, {"process", "otaform sim"}});  // ends `rec`

  std::ifstream in(dir / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["status"], "failed") << summary.dump(2);
  EXPECT_NE(summary["failure"]["reason"].get<std::string>().find("No space left on device"),
            std::string::npos)
      << summary.dump(2);
  ASSERT_EQ(summary["runs"].size(), 1u) << summary.dump(2);
  EXPECT_EQ(summary["runs"][0]["status"], "incomplete");
  EXPECT_EQ(summary["runs"][0]["last_instant"], last);
  for (const char* name : {"rounds.csv", "agents.csv", "weights.csv"}) {
    const std::string text = slurp(dir / "r1" / name);
    ASSERT_FALSE(text.empty()) << name;
    EXPECT_EQ(text.back(), '\n') << name << " ends in the middle of a row";
    EXPECT_EQ(last_k(text), last) << name;
  }
}

}  // namespace
}  // namespace otaform::output
