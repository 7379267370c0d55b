/// Hostile scenario files against the real `otaform sim` (docs/limits.md): each is refused
/// before anything runs or is written, with exit 2 and a message naming the field, the value and
/// the limit; nothing appears in the --out directory (nor in the working directory, where the
/// default out/<name> would go). A FIFO and /dev/zero are refused at once, not read forever. A
/// run label with a command substitution and a line break is valid: the run succeeds, nothing
/// runs the command and no gnuplot string is split by the line break. No DDS.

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

/// `otaform sim SCENARIO [--out OUT] extra...` with `dir` as its working directory.
SimResult run_sim(const fs::path& dir, const fs::path& scenario, const fs::path& out,
                  const std::vector<std::string>& extra, milliseconds timeout) {
  std::vector<std::string> args{kBin + "/otaform", "sim", scenario.string()};
  if (!out.empty()) {
    args.push_back("--out");
    args.push_back(out.string());
  }
  args.insert(args.end(), extra.begin(), extra.end());
  WorkingDirectory cwd(dir);
  const auto start = Clock::now();
  Child sim(args, dir / "sim.log");
  const int code = sim.wait(timeout);
  return {code, sim.output(), std::chrono::duration_cast<milliseconds>(Clock::now() - start)};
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
      {"Agents100000",
       [] { return mutated([](json& d) { d["base"]["agents"]["count"] = 100000; }); },
       {"runs[0].agents.count = 100000, expected an integer count in 2..2048"}},
      {"FileOver16MiB",
       [] { return mutated([](json& d) { d["description"] = std::string(17 << 20, 'x'); }); },
       {"scenario.json: expected a file of at most 16 MiB, it has "}},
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
