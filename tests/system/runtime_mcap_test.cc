/// MCAP recordings (`--mcap`, output/run_mcap.h), read back with the official MCAP library: the
/// TypeScript @mcap/core (npm, pinned in tests/mcap/package-lock.json, installed by `npm ci` into
/// the build directory) reads every file with its CRCs validated, and tests/mcap/check_mcap.cjs
/// compares every message with agents.csv, rounds.csv and weights.csv. The recording of a real
/// multi-process deployment equals the simulator's byte for byte; one cut short (a crash) reads
/// up to its last complete record; without the option nothing changes. Domain 215.

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "process_harness.h"

namespace {

using namespace otaform::system_test;  // NOLINT(google-build-using-namespace)

const std::string kBin = OTAFORM_BIN_DIR;
const std::string kScenario = std::string(RUNTIME_SCENARIO_DIR) + "/runtime_short.json";
const fs::path kReaderSource = MCAP_READER_SOURCE_DIR;
const fs::path kReader = MCAP_READER_DIR;
const std::string kPaper = std::string(OTAFORM_SOURCE_DIR) + "/scenarios/paper.json";
const std::string kLayout = std::string(OTAFORM_SOURCE_DIR) + "/docs/foxglove/formation.json";

/// `npm ci` of the pinned reader into the build directory, once per build (the registry is
/// reachable in CI; node and npm come from tools/setup.sh).
class McapReader : public ::testing::Environment {
 public:
  void SetUp() override {
    npm_ci(kReaderSource, kReader, {"package.json", "package-lock.json", "check_mcap.cjs"},
           fs::path("@mcap") / "core" / "package.json");
  }
};
const auto* const kEnvironment = ::testing::AddGlobalTestEnvironment(new McapReader);

/// check_mcap.cjs with `args`: its exit code, its output in `log`.
int check(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> command = {"/usr/bin/env", "node",
                                      (kReader / "check_mcap.cjs").string()};
  command.insert(command.end(), args.begin(), args.end());
  return run_to_completion(command, log, milliseconds(60000));
}

const std::vector<std::string> kSlugs = {"fixed", "random"};

TEST(RuntimeMcap, ASimulatorRecordingReadsBackWithTheOfficialReaderAndMatchesTheCsvs) {
  TempDir dir("mcap_sim");
  const fs::path out = dir.path() / "sim";
  ASSERT_EQ(run_to_completion({kBin + "/otaform", "sim", kScenario, "--out", out.string(),
                               "--no-plots", "--mcap"},
                              dir.path() / "sim.log", milliseconds(30000)),
            0)
      << read_text(dir.path() / "sim.log");
  for (const std::string& slug : kSlugs) {
    const fs::path log = dir.path() / (slug + ".check.log");
    EXPECT_EQ(check({(out / (slug + ".mcap")).string(), (out / slug).string()}, log), 0)
        << read_text(log);
    EXPECT_NE(read_text(log).find("ok: "), std::string::npos) << read_text(log);
    // Every chunk compressed (zstd makes each instant's chunk smaller), and summary.json says by
    // how much: the file's size, and what it would be stored plain.
    const std::string said = read_text(log);
    const auto chunks = said.find(" chunks (");
    ASSERT_NE(chunks, std::string::npos) << said;
    const std::size_t count_at = said.rfind(' ', chunks - 1) + 1;
    EXPECT_EQ(said.substr(count_at, chunks - count_at),
              said.substr(chunks + 9, said.find(' ', chunks + 9) - chunks - 9))
        << "every chunk zstd:\n"
        << said;
    const auto summary = read_json(out / "summary.json");
    for (const auto& run : summary["runs"]) {
      if (run["slug"] != slug) continue;
      const auto bytes = run.at("mcap").at("bytes").get<std::uintmax_t>();
      EXPECT_EQ(bytes, fs::file_size(out / (slug + ".mcap")));
      // Measured (2026-12-25): 2.6x smaller (runtime_short.json), 2.8-3.1x (paper.json).
      EXPECT_LT(2 * bytes, run.at("mcap").at("uncompressed_bytes").get<std::uintmax_t>())
          << "zstd saves less than half";
    }
  }
}

TEST(RuntimeMcap, TheFoxgloveLayoutInDocsShowsTopicsAndFieldsOfThePapersRecording) {
  TempDir dir("mcap_layout");
  const fs::path out = dir.path() / "paper";
  ASSERT_EQ(run_to_completion(
                {kBin + "/otaform", "sim", kPaper, "--out", out.string(), "--no-plots", "--mcap"},
                dir.path() / "sim.log", milliseconds(60000)),
            0)
      << read_text(dir.path() / "sim.log");
  const fs::path log = dir.path() / "layout.log";
  EXPECT_EQ(check({"--layout", kLayout, (out / "run1-mu0-T0.1.mcap").string(),
                   (out / "run1-mu0-T0.1").string()},
                  log),
            0)
      << read_text(log);
  EXPECT_NE(read_text(log).find("ok: layout: 4 panels"), std::string::npos) << read_text(log);
}

TEST(RuntimeMcap, ADeploymentRecordsWhatTheSimulatorRecordsByteForByte) {
  constexpr int kDomain = 215;
  TempDir dir("mcap_run");
  const fs::path sim = dir.path() / "sim", run = dir.path() / "run";
  ASSERT_EQ(run_to_completion({kBin + "/otaform", "sim", kScenario, "--out", sim.string(),
                               "--no-plots", "--mcap"},
                              dir.path() / "sim.log", milliseconds(30000)),
            0)
      << read_text(dir.path() / "sim.log");
  ASSERT_EQ(run_to_completion({kBin + "/otaform", "run", kScenario, "--out", run.string(),
                               "--no-plots", "--mcap", "--domain", std::to_string(kDomain)},
                              dir.path() / "run.log", milliseconds(60000)),
            0)
      << read_text(dir.path() / "run.log");
  for (const std::string& slug : kSlugs) {
    const std::string recorded = read_text(run / (slug + ".mcap"));
    EXPECT_GT(recorded.size(), 1000u) << slug;
    EXPECT_TRUE(recorded == read_text(sim / (slug + ".mcap"))) << slug;
    const fs::path log = dir.path() / (slug + ".check.log");
    EXPECT_EQ(check({(run / (slug + ".mcap")).string(), (run / slug).string()}, log), 0)
        << read_text(log);
  }
}

TEST(RuntimeMcap, ARecordingCutShortReadsUpToItsLastCompleteRecord) {
  TempDir dir("mcap_cut");
  const fs::path out = dir.path() / "sim";
  ASSERT_EQ(run_to_completion({kBin + "/otaform", "sim", kScenario, "--out", out.string(),
                               "--no-plots", "--mcap"},
                              dir.path() / "sim.log", milliseconds(30000)),
            0);
  const std::string full = read_text(out / "fixed.mcap");
  ASSERT_GT(full.size(), 1000u);
  // A crash leaves whatever the last flush put on disk: here cut in the middle of a record.
  const fs::path cut = dir.path() / "cut.mcap";
  std::ofstream(cut, std::ios::binary) << full.substr(0, full.size() / 2 + 3);
  const fs::path log = dir.path() / "cut.check.log";
  EXPECT_EQ(check({"--truncated", cut.string(), (out / "fixed.mcap").string()}, log), 0)
      << read_text(log);
  // And the checker is no yes-man: a recording that lost its end is not a complete one.
  const fs::path strict = dir.path() / "cut.strict.log";
  EXPECT_EQ(check({cut.string(), (out / "fixed").string()}, strict), 1) << read_text(strict);
}

TEST(RuntimeMcap, WithoutTheOptionThereIsNoRecordingAndTheCsvsAreUnchanged) {
  TempDir dir("mcap_off");
  const fs::path with = dir.path() / "with", without = dir.path() / "without";
  for (const auto& [out, extra] :
       {std::pair{with, std::string("--mcap")}, std::pair{without, std::string("--no-plots")}}) {
    ASSERT_EQ(run_to_completion(
                  {kBin + "/otaform", "sim", kScenario, "--out", out.string(), "--no-plots", extra},
                  dir.path() / "sim.log", milliseconds(30000)),
              0);
  }
  for (const std::string& slug : kSlugs) {
    EXPECT_FALSE(fs::exists(without / (slug + ".mcap"))) << slug;
    EXPECT_TRUE(fs::exists(with / (slug + ".mcap"))) << slug;
    for (const char* f : {"agents.csv", "rounds.csv", "weights.csv"}) {
      EXPECT_EQ(read_text(with / slug / f), read_text(without / slug / f)) << slug << "/" << f;
    }
  }
}

}  // namespace
