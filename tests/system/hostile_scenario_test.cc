/// Hostile scenario files against the real `otaform sim` (docs/limits.md): each is refused
/// before anything runs or is written, with exit 2 and a message naming the field, the value and
/// the limit; nothing appears in the --out directory (nor in the working directory, where the
/// default out/<name> would go). A FIFO and /dev/zero are refused at once, not read forever. A
/// run label with a command substitution and a line break is valid: the run succeeds, nothing
/// runs the command and no gnuplot string is split by the line break. The same for what the other
/// commands read: sweep files (exit 2), --out "" (exit 64), a spoilt output directory handed to
/// `otaform analyze` (exit 1), inject's --file (exit 64) and --deployment record (exit 1). No DDS.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "process_harness.h"

namespace {

using namespace otaform::system_test;  // NOLINT(google-build-using-namespace)
using nlohmann::json;

const std::string kBin = OTAFORM_BIN_DIR;
const std::string kPaper = std::string(OTAFORM_SCENARIOS_DIR) + "/paper.json";
/// A refusal takes milliseconds; anything near this is reading or running what it should not.
constexpr milliseconds kRefusalTimeout(10000);
/// The paper's three runs with their figures.
constexpr milliseconds kRunTimeout(40000);

json paper() { return json::parse(read_text(kPaper)); }

/// `doc` as text with the string value "@HOLE@" replaced by `raw` (text nlohmann would never
/// write: 1e999, a duplicate field, 30000 levels of brackets).
std::string with_hole(const json& doc, const std::string& raw) {
  std::string text = doc.dump(1);
  const std::string hole = "\"@HOLE@\"";
  const auto at = text.find(hole);
  EXPECT_NE(at, std::string::npos) << "no hole in the scenario";
  if (at != std::string::npos) text.replace(at, hole.size(), raw);
  return text;
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << "cannot write " << file;
}

/// Runs in `dir` while it lives: the working directory of the processes a test starts (the
/// harness's Child inherits it).
class WorkingDirectory {
 public:
  explicit WorkingDirectory(const fs::path& dir) : previous_(fs::current_path()) {
    fs::current_path(dir);
  }
  WorkingDirectory(const WorkingDirectory&) = delete;
  WorkingDirectory& operator=(const WorkingDirectory&) = delete;
  ~WorkingDirectory() {
    std::error_code ignored;
    fs::current_path(previous_, ignored);
  }

 private:
  fs::path previous_;
};

struct SimResult {
  int code;
  std::string output;
  milliseconds elapsed;
};

/// `otaform args...` with `dir` as its working directory, its output in dir/sim.log.
SimResult run_otaform(const fs::path& dir, const std::vector<std::string>& args,
                      milliseconds timeout) {
  std::vector<std::string> argv{kBin + "/otaform"};
  argv.insert(argv.end(), args.begin(), args.end());
  WorkingDirectory cwd(dir);
  const auto start = Clock::now();
  Child otaform(argv, dir / "sim.log");
  const int code = otaform.wait(timeout);
  return {code, otaform.output(), std::chrono::duration_cast<milliseconds>(Clock::now() - start)};
}

/// `otaform sim SCENARIO [--out OUT] extra...` with `dir` as its working directory.
SimResult run_sim(const fs::path& dir, const fs::path& scenario, const fs::path& out,
                  const std::vector<std::string>& extra, milliseconds timeout) {
  std::vector<std::string> args{"sim", scenario.string()};
  if (!out.empty()) {
    args.push_back("--out");
    args.push_back(out.string());
  }
  args.insert(args.end(), extra.begin(), extra.end());
  return run_otaform(dir, args, timeout);
}

/// Every entry under `dir`, relative to it.
std::set<std::string> entries(const fs::path& dir) {
  std::set<std::string> found;
  std::error_code ec;
  for (const auto& entry : fs::recursive_directory_iterator(dir, ec)) {
    found.insert(fs::relative(entry.path(), dir).string());
  }
  return found;
}

std::string listing(const std::set<std::string>& names) {
  std::string text;
  for (const auto& name : names) text += "  " + name + "\n";
  return text;
}

/// Exit 2, every `expected` piece in the message, nothing written: `dir` holds only `inputs`
/// (the scenario and the log; no out/, no summary.json, no CSV).
void expect_refused(const SimResult& result, const std::vector<std::string>& expected,
                    const fs::path& dir, std::set<std::string> inputs) {
  EXPECT_NE(result.code, -1) << "still running after " << kRefusalTimeout.count() << " ms:\n"
                             << result.output;
  EXPECT_EQ(result.code, 2) << result.output;
  EXPECT_NE(result.output.find("otaform: invalid scenario: "), std::string::npos) << result.output;
  for (const auto& piece : expected) {
    EXPECT_NE(result.output.find(piece), std::string::npos)
        << "the message lacks \"" << piece << "\":\n"
        << result.output;
  }
  inputs.insert("sim.log");
  const auto found = entries(dir);
  EXPECT_EQ(found, inputs) << "written besides the inputs:\n" << listing(found);
}

/// A scenario file made by a test case: its text (from paper.json) and what the refusal says.
struct HostileCase {
  std::string name;
  std::function<std::string()> text;
  std::vector<std::string> expected;
  /// Whether the run gets --out DIR (else the default out/<name> in the working directory).
  bool give_out = true;
};

std::string mutated(const std::function<void(json&)>& change) {
  json doc = paper();
  change(doc);
  return doc.dump(1);
}

std::vector<HostileCase> hostile_cases() {
  const std::string slug_refusal =
      "expected a file-system safe name of at most 100 characters: letters, digits, '.', '_' or "
      "'-' (not '.' or '..')";
  const std::string name_refusal =
      "expected a file-system safe name of at most 100 characters (letters, digits, '.', '_' or "
      "'-') to name the default output folder out/<name>; rename the scenario or give --out DIR";
  return {
      {"Nesting30000Deep",
       [] {
         json doc = paper();
         doc["base"]["channel"]["timeline"] = "@HOLE@";
         return with_hole(doc, std::string(30000, '[') + std::string(30000, ']'));
       },
       {"scenario.json: base.channel.timeline[0][0][0]",
        "nesting deeper than 64 levels of arrays and objects"}},
      {"Slug200000Characters",
       [] { return mutated([](json& d) { d["runs"][0]["slug"] = std::string(200000, 'a'); }); },
       {"runs[0].slug = \"" + std::string(60, 'a'), slug_refusal}},
      {"Name200000Characters",
       [] { return mutated([](json& d) { d["name"] = std::string(200000, 'a'); }); },
       {"name = \"" + std::string(60, 'a'),
        "expected a non-empty string of at most 200 characters, no control characters"}},
      {"NameWithATerminalEscapeSequence",
       [] { return mutated([](json& d) { d["name"] = "paper\x1b]0;owned\x07\x1b[2J"; }); },
       {"name = \"paper\\u001b]0;owned\\u0007\\u001b[2J\"",
        "expected text without control characters (tabs, newlines, escape sequences)"}},
      {"NameThatWouldLeaveOutNamingTheDefaultOut",
       [] { return mutated([](json& d) { d["name"] = "../../x"; }); },
       {"name = \"../../x\"", name_refusal},
       false},
      {"SlugOf50KiBControlCharacters",
       [] { return mutated([](json& d) { d["runs"][0]["slug"] = std::string(50000, '\x01'); }); },
       {"runs[0].slug = \"\\u0001\\u0001\\u0001", slug_refusal}},
      {"NameOf50KiBControlCharacters",
       [] { return mutated([](json& d) { d["name"] = std::string(50000, '\x01'); }); },
       {"name = \"\\u0001\\u0001\\u0001",
        "expected a non-empty string of at most 200 characters, no control characters"}},
      {"TinyPeriodTooManyRounds",
       [] { return mutated([](json& d) { d["base"]["timing"]["T"] = 1e-9; }); },
       {"runs[0].timing.horizon = 30, expected at most 10000000 rounds, horizon / T_min = "
        "30000000000"}},
      {"TinyStepTooManyStepsPerInterval",
       [] { return mutated([](json& d) { d["base"]["integrator"]["dt"] = 1e-12; }); },
       {"runs[0].integrator.dt = 1e-12, expected at most 10000000 steps per interval, T_max / dt "
        "= 100000000000"}},
      {"TimelineRound2To32",
       [] {
         return mutated([](json& d) {
           d["base"]["channel"]["timeline"] =
               json::array({{{"round", 4294967296LL}, {"leave", {2}}}});
         });
       },
       {"runs[0].channel.timeline[0].round = 4294967296, expected a round in 0..299"}},
      {"NumberBeyondDouble",
       [] {
         json doc = paper();
         doc["base"]["timing"]["T"] = "@HOLE@";
         return with_hole(doc, "1e999");
       },
       {"scenario.json: base.timing.T = 1e999, expected a number within "
        "+-1.7976931348623157e308"}},
      {"DuplicateField",
       [] {
         json doc = paper();
         doc["base"]["timing"]["T"] = "@HOLE@";
         return with_hole(doc, "0.1, \"T\": 0.2");
       },
       {"scenario.json: base.timing.T: duplicate field 'T'"}},
      {"Runs100000",
       [] {
         return mutated([](json& d) {
           json runs = json::array();
           for (int k = 0; k < 100000; ++k) {
             runs.push_back({{"slug", "r" + std::to_string(k)}, {"override", json::object()}});
           }
           d["runs"] = std::move(runs);
         });
       },
       {"runs: has 100000 runs, expected at most 1000"}},
      {"Agents200000",
       [] { return mutated([](json& d) { d["base"]["agents"]["count"] = 200000; }); },
       {"runs[0].agents.count = 200000, expected an integer count in 2..100000"}},
      {"Agents100000OnADenseTopology",
       [] { return mutated([](json& d) { d["base"]["agents"]["count"] = 100000; }); },
       {"runs[0].channel.topology.kind = \"erdos_renyi\", expected erdos_renyi_sparse or ring for "
        "100000 > 2048 agents"}},
      {"FileOver16MiB",
       [] { return mutated([](json& d) { d["description"] = std::string(17 << 20, 'x'); }); },
       {"scenario.json: expected a file of at most 16 MiB, it has "}},
      {"IntegerLiteralBeyond64Bits",
       [] {
         json doc = paper();
         doc["base"]["agents"]["count"] = "@HOLE@";
         return with_hole(doc, "18446744073709551616");
       },
       // Not "count = 1.8446744073709552e+19, expected an integer count in 2..2048".
       {"scenario.json: base.agents.count = 18446744073709551616, expected an integer below "
        "2^63 = 9223372036854775808"}},
      {"TraceFileNameTooLongForTheFileSystem",
       [] {
         return mutated([](json& d) {
           d["base"]["channel"]["coefficients"] = {{"kind", "trace"},
                                                   {"file", std::string(300, 't') + ".json"}};
         });
       },
       // Not "otaform: error: filesystem error: status: File name too long [...]" (exit 1).
       {"runs[0].channel.coefficients.file = \"tttttttt", "expected an existing trace file",
        "cannot open the file (File name too long))"}},
      {"PeriodSoSmallTheRoundCountIsInfinite",
       [] { return mutated([](json& d) { d["base"]["timing"]["T"] = 5e-324; }); },
       // Not "horizon / T_min = null".
       {"runs[0].timing.horizon = 30, expected at most 10000000 rounds, horizon / T_min = inf"}},
  };
}

class HostileScenario : public ::testing::TestWithParam<HostileCase> {};

TEST_P(HostileScenario, IsRefusedWithItsReasonAndNothingWritten) {
  const HostileCase& hostile = GetParam();
  TempDir dir("hostile_" + hostile.name);
  const fs::path scenario = dir.path() / "scenario.json";
  write_text(scenario, hostile.text());
  const fs::path out = hostile.give_out ? dir.path() / "out" : fs::path();

  const SimResult result = run_sim(dir.path(), scenario, out, {"--no-plots"}, kRefusalTimeout);

  expect_refused(result, hostile.expected, dir.path(), {"scenario.json"});
  // The value is cut short in the message, not echoed in full (200000 characters, 50 KiB).
  EXPECT_LT(result.output.size(), 2000u) << result.output.substr(0, 2000);
  EXPECT_EQ(result.output.find('\x01'), std::string::npos) << "a raw control character";
}

INSTANTIATE_TEST_SUITE_P(Limits, HostileScenario, ::testing::ValuesIn(hostile_cases()),
                         [](const auto& p) { return p.param.name; });

/// Not a regular file: refused promptly, never read (a FIFO without a writer would block an
/// open, /dev/zero would never end).
void expect_not_a_regular_file(const fs::path& dir, const fs::path& path,
                               const std::set<std::string>& inputs) {
  const SimResult result =
      run_sim(dir, path, dir / "out", {"--no-plots"}, milliseconds(kRefusalTimeout));
  expect_refused(result,
                 {path.string() + ": expected a regular file (not a directory, FIFO, socket or "
                                  "device)"},
                 dir, inputs);
  EXPECT_LT(result.elapsed.count(), 5000) << "not refused promptly";
}

TEST(NotARegularFile, FifoIsRefusedPromptly) {
  TempDir dir("hostile_fifo");
  const fs::path fifo = dir.path() / "scenario.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << "mkfifo " << fifo;
  expect_not_a_regular_file(dir.path(), fifo, {"scenario.json"});
}

TEST(NotARegularFile, DevZeroIsRefusedPromptly) {
  TempDir dir("hostile_dev_zero");
  expect_not_a_regular_file(dir.path(), "/dev/zero", {});
}

TEST(EmptyOut, IsRefusedNamingTheOption) {
  // --out "" read as no --out: the default out/<name>, a folder nobody asked for.
  TempDir dir("hostile_empty_out");
  const fs::path scenario = dir.path() / "scenario.json";
  write_text(scenario, mutated([](json&) {}));
  const SimResult result =
      run_otaform(dir.path(), {"sim", scenario.string(), "--out", ""}, kRefusalTimeout);
  EXPECT_EQ(result.code, 64) << result.output;
  EXPECT_NE(result.output.find("--out = '', expected a directory"), std::string::npos)
      << result.output;
  EXPECT_EQ(entries(dir.path()), (std::set<std::string>{"scenario.json", "sim.log"}));
}

TEST(ControlCharactersInOut, AreRefusedNamingTheOption) {
  // A newline in --out made a run exit 0 without its figures (gnuplot's scripts took the path
  // for two lines).
  TempDir dir("hostile_newline_out");
  const fs::path scenario = dir.path() / "scenario.json";
  write_text(scenario, mutated([](json&) {}));
  const std::string out = (dir.path() / "a\nb").string();
  const SimResult result =
      run_otaform(dir.path(), {"sim", scenario.string(), "--out", out}, kRefusalTimeout);
  EXPECT_EQ(result.code, 64) << result.output;
  EXPECT_NE(result.output.find("expected a directory name without control characters (a newline "
                               "at byte " +
                               std::to_string(out.find('\n')) + ")"),
            std::string::npos)
      << result.output;
  EXPECT_EQ(entries(dir.path()), (std::set<std::string>{"scenario.json", "sim.log"}));
}

/// A sweep over the paper scenario, in dir/a/b (the working directory: out/../../x would be
/// dir/x): its files, and what `otaform sweep` printed and returned.
struct SweepRun {
  fs::path cwd;
  SimResult result;
};

SweepRun run_sweep_file(const fs::path& dir, const std::string& text,
                        const std::vector<std::string>& extra) {
  const fs::path cwd = dir / "a" / "b";
  fs::create_directories(cwd);
  write_text(cwd / "scenario.json", mutated([](json&) {}));
  write_text(cwd / "sweep.json", text);
  std::vector<std::string> args{"sweep", (cwd / "sweep.json").string(), "--no-plots"};
  args.insert(args.end(), extra.begin(), extra.end());
  return {cwd, run_otaform(cwd, args, kRefusalTimeout)};
}

json sweep_doc(const std::function<void(json&)>& change) {
  json doc = {{"name", "sw"},
              {"scenario", "scenario.json"},
              {"axes", {{{"path", "timing/T"}, {"values", {0.1, 0.2}}}}},
              {"seeds", {1}}};
  change(doc);
  return doc;
}

/// Exit 2 with every `expected` piece, promptly, and nothing beside the sweep's inputs.
void expect_sweep_refused(const fs::path& dir, const SweepRun& run,
                          const std::vector<std::string>& expected) {
  const SimResult& result = run.result;
  EXPECT_NE(result.code, -1) << "still running after " << kRefusalTimeout.count() << " ms";
  EXPECT_EQ(result.code, 2) << result.output.substr(0, 2000);
  EXPECT_NE(result.output.find("otaform: invalid scenario: "), std::string::npos)
      << result.output.substr(0, 2000);
  for (const auto& piece : expected) {
    EXPECT_NE(result.output.find(piece), std::string::npos)
        << "the message lacks \"" << piece << "\":\n"
        << result.output.substr(0, 2000);
  }
  EXPECT_LT(result.output.size(), 2000u) << "the value is shortened";
  EXPECT_LT(result.elapsed.count(), 5000) << "not refused promptly";
  const auto found = entries(dir);
  EXPECT_EQ(found, (std::set<std::string>{"a", "a/b", "a/b/scenario.json", "a/b/sweep.json",
                                          "a/b/sim.log"}))
      << "written besides the inputs:\n"
      << listing(found);
}

TEST(HostileSweep, AnAxisPathOf20000MembersIsRefusedNamingTheField) {
  // It built a document 20000 levels deep past the reader's 64: SIGSEGV (exit 139).
  TempDir dir("hostile_sweep_path");
  std::string path;
  for (int k = 0; k < 20000; ++k) path += "a/";
  const SweepRun run = run_sweep_file(
      dir.path(), sweep_doc([&](json& d) { d["axes"][0]["path"] = path + "b"; }).dump(), {});
  expect_sweep_refused(dir.path(), run,
                       {"axes[0].path = \"a/a/a/a", "expected at most 63 '/'-separated members"});
}

TEST(HostileSweep, A10To8GridIsRefusedBeforeAnyPointIsResolved) {
  // It was accepted and resolved point by point for minutes.
  TempDir dir("hostile_sweep_grid");
  const SweepRun run = run_sweep_file(
      dir.path(),
      sweep_doc([](json& d) {
        d["axes"] = {
            {{"path", "timing/T"}, {"values", std::vector<double>(10000, 0.1)}},
            {{"path", "agents/dynamics/kappa"}, {"values", std::vector<double>(10000, 0.5)}}};
      }).dump(),
      {});
  expect_sweep_refused(
      dir.path(), run,
      {"axes: expected at most 100000 points (grid cells x seeds, docs/limits.md), "
       "the sweep has 10000 x 10000 values x 1 seeds = 100000000 points"});
}

TEST(HostileSweep, LabelsAreBoundedLikeRunLabels) {
  TempDir dir("hostile_sweep_label");
  const SweepRun run = run_sweep_file(
      dir.path(),
      sweep_doc([](json& d) { d["axes"][0]["label"] = std::string(100000, 'x'); }).dump(), {});
  expect_sweep_refused(dir.path(), run,
                       {"axes[0].label = \"xxxx", "expected a string of at most 200 characters"});
}

TEST(HostileSweep, ANameThatWouldLeaveOutIsRefusedWithoutOut) {
  // "out" / "../../SWX" and "out" / "/abs" wrote outside out/.
  for (const std::string& name : {std::string("../../SWX"), std::string("ABS")}) {
    SCOPED_TRACE(name);
    TempDir dir("hostile_sweep_name");
    const std::string value = name == "ABS" ? (dir.path() / "ABS").string() : name;
    const SweepRun run =
        run_sweep_file(dir.path(), sweep_doc([&](json& d) { d["name"] = value; }).dump(), {});
    expect_sweep_refused(dir.path(), run,
                         {"name = \"" + value + "\"",
                          "to name the default output folder out/<name>; rename the sweep or give "
                          "--out DIR"});
    EXPECT_FALSE(fs::exists(dir.path() / "SWX"));
    EXPECT_FALSE(fs::exists(dir.path() / "ABS"));
  }
}

TEST(HostileSweep, AnEmptyOutIsRefusedNamingTheOption) {
  TempDir dir("hostile_sweep_empty_out");
  const SweepRun run = run_sweep_file(dir.path(), sweep_doc([](json&) {}).dump(), {"--out", ""});
  EXPECT_EQ(run.result.code, 64) << run.result.output;
  EXPECT_NE(run.result.output.find("--out = '', expected a directory"), std::string::npos)
      << run.result.output;
  EXPECT_FALSE(fs::exists(run.cwd / "out"));
}

/// An output directory of `otaform sim` (the paper's first run over 1 s, no figures) to hand to
/// `otaform analyze` after a test has spoilt one of its files.
class HostileAnalyze : public ::testing::Test {
 protected:
  HostileAnalyze() : dir_("hostile_analyze") {}

  void SetUp() override {
    const fs::path scenario = dir_.path() / "scenario.json";
    write_text(scenario, mutated([](json& d) {
                 d["runs"] = json::array({d["runs"][0]});
                 d["base"]["timing"]["horizon"] = 1;
               }));
    const SimResult sim = run_sim(dir_.path(), scenario, out(), {"--no-plots"}, kRunTimeout);
    ASSERT_EQ(sim.code, 0) << sim.output;
  }

  fs::path out() const { return dir_.path() / "out"; }
  fs::path run_file(const std::string& name) const { return out() / "run1-mu0-T0.1" / name; }

  /// `otaform analyze out --no-plots`: exit 1 promptly with every `expected` piece.
  void expect_refused(const std::vector<std::string>& expected) {
    const SimResult result =
        run_otaform(dir_.path(), {"analyze", out().string(), "--no-plots"}, kRefusalTimeout);
    EXPECT_NE(result.code, -1) << "still running after " << kRefusalTimeout.count() << " ms";
    EXPECT_EQ(result.code, 1) << result.output.substr(0, 2000);
    EXPECT_NE(result.output.find("otaform: error: "), std::string::npos) << result.output;
    for (const auto& piece : expected) {
      EXPECT_NE(result.output.find(piece), std::string::npos)
          << "the message lacks \"" << piece << "\":\n"
          << result.output.substr(0, 2000);
    }
    EXPECT_LT(result.output.size(), 2000u);
    EXPECT_LT(result.elapsed.count(), 5000) << "not refused promptly";
  }

  void replace_with_fifo(const fs::path& file) {
    fs::remove(file);
    ASSERT_EQ(::mkfifo(file.c_str(), 0600), 0) << file;
  }

  TempDir dir_;
};

const char* const kNotRegular =
    ": expected a regular file (not a directory, FIFO, socket or device)";

TEST_F(HostileAnalyze, ASummaryThatIsAFifoIsRefusedAtOnce) {
  replace_with_fifo(out() / "summary.json");  // it blocked analyze forever
  expect_refused({(out() / "summary.json").string() + kNotRegular});
}

TEST_F(HostileAnalyze, ASummaryNested100000DeepIsRefusedNamingTheNesting) {
  std::string deep;
  for (int k = 0; k < 100000; ++k) deep += "{\"a\":";
  write_text(out() / "summary.json", deep + "1" + std::string(100000, '}'));
  expect_refused({(out() / "summary.json").string() + ": a.a.a.a",
                  "nesting deeper than 64 levels of arrays and objects"});
}

TEST_F(HostileAnalyze, ASummaryWithABadNumberOrADuplicateOrAWrongTypeNamesTheField) {
  const std::string text = read_text(out() / "summary.json");
  const std::string file = (out() / "summary.json").string();
  std::string changed = text;
  changed.replace(changed.find("\"mode\""), 6, "\"wall\": 1e999, \"mode\"");
  write_text(out() / "summary.json", changed);
  // [json.exception.out_of_range.406] before.
  expect_refused({file + ": wall = 1e999, expected a number within +-1.7976931348623157e308"});
  changed = text;
  changed.replace(changed.find("\"mode\""), 6, "\"mode\": \"run\", \"mode\"");
  write_text(out() / "summary.json", changed);
  expect_refused({file + ": mode: duplicate field 'mode'"});  // taken silently before
  json doc = json::parse(text);
  doc["runs"][0]["label"] = 3;
  write_text(out() / "summary.json", doc.dump());
  // [json.exception.type_error.302] before.
  expect_refused({file + ": runs[0].label = 3, expected a string"});
}

TEST_F(HostileAnalyze, ACsvLinkedToDevZeroOrAFifoIsRefusedAtOnce) {
  fs::remove(run_file("agents.csv"));
  fs::create_symlink("/dev/zero", run_file("agents.csv"));  // read forever before
  expect_refused({run_file("agents.csv").string() + kNotRegular});
  replace_with_fifo(run_file("weights.csv"));
  fs::remove(run_file("agents.csv"));
  write_text(run_file("agents.csv"), "k,t,agent,x,y,ref_x,ref_y\n0,0,0,0,0,0,0\n");
  expect_refused({run_file("weights.csv").string() + kNotRegular});
}

/// `otaform inject args...`: refused before it joins any DDS domain.
SimResult inject(const fs::path& dir, std::vector<std::string> args) {
  args.insert(args.begin(), "inject");
  args.insert(args.end(), {"--timeout", "0.5"});
  return run_otaform(dir, args, kRefusalTimeout);
}

TEST(HostileInject, AFileThatIsNotARegularFileIsABadOption) {
  // A FIFO blocked the read, /dev/zero was read without bound.
  TempDir dir("hostile_inject_file");
  const fs::path fifo = dir.path() / "event.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const fs::path& file : {fifo, fs::path("/dev/zero")}) {
    SCOPED_TRACE(file);
    const SimResult result = inject(dir.path(), {"--file", file.string(), "--domain", "231"});
    EXPECT_EQ(result.code, 64) << result.output;
    EXPECT_NE(result.output.find("--file = \"" + file.string() + "\", expected a regular file"),
              std::string::npos)
        << result.output;
    EXPECT_LT(result.elapsed.count(), 5000) << "not refused promptly";
  }
  // Larger than a channel command may be (64 KiB): refused without sending it.
  const fs::path big = dir.path() / "big.json";
  write_text(big, "[" + std::string(70000, ' ') + "]");
  const SimResult result = inject(dir.path(), {"--file", big.string(), "--domain", "231"});
  EXPECT_EQ(result.code, 64) << result.output;
  EXPECT_NE(result.output.find("expected a file of at most 64 KiB, it has 70002 bytes"),
            std::string::npos)
      << result.output;
}

TEST(HostileInject, ADeploymentRecordThatIsAFifoIsRefusedAtOnce) {
  TempDir dir("hostile_inject_deployment");
  const fs::path deployment = dir.path() / "run";
  fs::create_directories(deployment);
  const fs::path record = deployment / "deployment.json";
  ASSERT_EQ(::mkfifo(record.c_str(), 0600), 0);
  const SimResult result =
      inject(dir.path(), {"--deployment", deployment.string(), R"({"leave": [1]})"});
  EXPECT_EQ(result.code, 1) << result.output;
  EXPECT_NE(result.output.find(record.string() + kNotRegular), std::string::npos) << result.output;
  EXPECT_LT(result.elapsed.count(), 5000) << "not refused promptly";
  // A record read at full width: a domain of 2^32 is no domain 0.
  fs::remove(record);
  write_text(record, R"({"domain": 4294967296})");
  const SimResult wide =
      inject(dir.path(), {"--deployment", deployment.string(), R"({"leave": [1]})"});
  EXPECT_EQ(wide.code, 1) << wide.output;
  EXPECT_NE(wide.output.find("domain = 4294967296, expected a DDS domain id 0..232"),
            std::string::npos)
      << wide.output;
}

/// gnuplot on the PATH: without it otaform skips the figures and writes no .gp script.
bool have_gnuplot() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "");
  for (std::string d; std::getline(dirs, d, ':');) {
    if (!d.empty() && ::access((fs::path(d) / "gnuplot").c_str(), X_OK) == 0) return true;
  }
  return false;
}

/// The lines of a gnuplot script where a string literal is left open at the line end (a raw
/// line break inside a title): '...' ('' is a quote inside) and "..." (\ escapes).
std::vector<std::string> lines_with_open_strings(const std::string& script) {
  std::vector<std::string> open;
  for (const std::string& line : text_lines(script)) {
    char quote = 0;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quote == 0) {
        if (c == '\'' || c == '"') quote = c;
      } else if (quote == '"' && c == '\\') {
        ++i;
      } else if (c == quote) {
        if (quote == '\'' && i + 1 < line.size() && line[i + 1] == '\'') {
          ++i;
        } else {
          quote = 0;
        }
      }
    }
    if (quote != 0) open.push_back(line);
  }
  return open;
}

/// A label that would run `touch PWNED` if a shell or gnuplot substituted it, with a line break.
class HostileLabel : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(HostileLabel, RunsWithoutRunningItAndKeepsGnuplotStringsWhole) {
  const std::string label = GetParam().second;
  TempDir dir("hostile_label_" + GetParam().first);
  const fs::path scenario = dir.path() / "scenario.json";
  write_text(scenario, mutated([&](json& d) { d["runs"][0]["label"] = label; }));
  const fs::path out = dir.path() / "out";

  const SimResult result = run_sim(dir.path(), scenario, out, {}, kRunTimeout);

  ASSERT_EQ(result.code, 0) << result.output;
  const json summary = json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(summary.at("status"), "complete");
  EXPECT_EQ(summary.at("runs").at(0).at("label"), label);
  for (const auto& name : entries(dir.path())) {
    EXPECT_EQ(name.find("PWNED"), std::string::npos) << "the label's command ran: " << name;
  }
  EXPECT_FALSE(fs::exists(fs::current_path() / "PWNED"));

  if (!have_gnuplot()) {
    GTEST_SKIP() << "gnuplot not found: otaform wrote no .gp script to check";
  }
  int titles = 0;
  for (const auto& name : entries(out)) {
    if (fs::path(name).extension() != ".gp") continue;
    SCOPED_TRACE(name);
    const std::string script = read_text(out / name);
    if (script.find("touch PWNED") != std::string::npos) ++titles;
    // gnuplot ran the script (else no PWNED would prove nothing).
    EXPECT_TRUE(fs::exists(out / fs::path(name).replace_extension(".png"))) << "no figure";
    for (const auto& line : lines_with_open_strings(script)) {
      ADD_FAILURE() << "a string left open by a line break:\n" << line;
    }
  }
  EXPECT_GT(titles, 0) << "no gnuplot script shows the label";
}

INSTANTIATE_TEST_SUITE_P(Valid, HostileLabel,
                         ::testing::Values(std::make_pair("Backquotes", "x`touch PWNED`\n"),
                                           std::make_pair("QuoteAndSystem",
                                                          "x' . system('touch PWNED') . '\n`")),
                         [](const auto& p) { return p.param.first; });

}  // namespace
