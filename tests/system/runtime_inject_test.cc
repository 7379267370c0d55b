/// System tests of runtime injection: `otaform inject` changes the channel of a running
/// `otaform run` (real processes over Fast DDS). An accepted command takes effect at the round
/// its ack names, rounds.csv and summary.json record that round, and the run is exactly the
/// simulator's run of the scenario with the event in its timeline; malformed or late commands
/// are refused with their reason and change nothing; a command that joins while the channel is
/// stopped is answered once it goes on. Domains 150..159.
///
/// The RuntimeInject cases share one deployment (a run paced to 10 s, set up once per process:
/// ctest runs this file as one entry) and each checks one thing about it.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>

#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "process_harness.h"

namespace {

using namespace otaform::system_test;  // NOLINT(google-build-using-namespace)
using nlohmann::json;

const std::string kBin = OTAFORM_BIN_DIR;
const std::string kScenario = std::string(RUNTIME_SCENARIO_DIR) + "/runtime_inject.json";

std::size_t column(const std::vector<std::vector<std::string>>& table, const std::string& name) {
  for (std::size_t c = 0; c < table.at(0).size(); ++c) {
    if (table[0][c] == name) return c;
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

/// The JSON line `otaform inject --json` printed (stderr lines are in the same log).
json answer_of(const std::string& output) {
  for (const std::string& line : text_lines(output)) {
    if (!line.empty() && line[0] == '{') return json::parse(line, nullptr, false);
  }
  return json();
}

struct Injected {
  int code = 0;
  std::string output;
  json answer;  ///< the --json line, null if none
};

/// `otaform inject --json EVENT` into the deployment, started now; finish() waits for it.
struct PendingInject {
  fs::path log;
  std::unique_ptr<Child> child;

  PendingInject(const fs::path& deployment, const std::string& event, fs::path log_file)
      : log(std::move(log_file)),
        child(std::make_unique<Child>(
            std::vector<std::string>{kBin + "/otaform", "inject", "--deployment",
                                     deployment.string(), "--timeout", "20", "--json", event},
            log)) {}

  Injected finish() {
    Injected r;
    r.code = child->wait(milliseconds(45000));
    r.output = read_text(log);
    r.answer = answer_of(r.output);
    return r;
  }
};

Injected inject(const fs::path& deployment, const std::string& event, const fs::path& log) {
  return PendingInject(deployment, event, log).finish();
}

/// `otaform sim` of `scenario` into `out`; its exit code.
int simulate(const fs::path& scenario, const fs::path& out, std::string& log_text) {
  const fs::path log = out.string() + ".log";
  const int code = run_to_completion(
      {kBin + "/otaform", "sim", scenario.string(), "--out", out.string(), "--no-plots"}, log,
      milliseconds(30000));
  log_text = read_text(log);
  return code;
}

/// The deployment the cases share: `otaform run` of runtime_inject.json paced at twice real time
/// (200 rounds of 0.1 s take 10 s, time enough to inject) and, while it runs, a command for the
/// next round boundary, one for round 150, three that must be refused; one more once it ended.
struct InjectedDeployment {
  TempDir dir{"inject"};
  fs::path out = dir.path() / "run";
  std::string not_driven;  ///< why the commands could not be sent, "" when they were
  int run_code = -1;
  std::string run_output;
  Injected now, later, bad_id, past, garbled, after;

  InjectedDeployment() {
    Child run({kBin + "/otaform", "run", kScenario, "--out", out.string(), "--domain", "150",
               "--no-plots", "--real-time-factor", "2", "--discovery-timeout", "20"},
              dir.path() / "run.log");
    if (!wait_for_rows(out / "default" / "rounds.csv", 11, run)) {
      not_driven = "the run recorded no 11 instants within 30 s:\n" + run.output();
      return;
    }
    // All five at once: one after another, each client's discovery on a loaded machine added up
    // to more than the paced run lasts, and the last ones found the run over.
    PendingInject pending_now(out, R"({"coefficients": {"kind": "rayleigh"}})",
                              dir.path() / "now.log");
    PendingInject pending_later(out, R"({"leave": [1], "round": 150})", dir.path() / "later.log");
    PendingInject pending_bad_id(out, R"({"leave": [7]})", dir.path() / "bad_id.log");
    PendingInject pending_past(out, R"({"join": [1], "round": 2})", dir.path() / "past.log");
    PendingInject pending_garbled(out, R"({"leave": [1)", dir.path() / "garbled.log");
    now = pending_now.finish();
    later = pending_later.finish();
    bad_id = pending_bad_id.finish();
    past = pending_past.finish();
    garbled = pending_garbled.finish();
    run_code = run.wait(milliseconds(60000));
    run_output = run.output();
    after = inject(out, R"({"leave": [1]})", dir.path() / "after.log");
  }
};

class RuntimeInject : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { deployment_ = std::make_unique<InjectedDeployment>(); }
  static void TearDownTestSuite() { deployment_.reset(); }
  void SetUp() override {
    ASSERT_NE(deployment_, nullptr) << "the shared deployment could not be set up";
    ASSERT_EQ(deployment_->not_driven, "") << "the shared deployment";
  }

  static const InjectedDeployment& d() { return *deployment_; }
  /// Preconditions of the cases that read the run's output directory: the run completed and
  /// both commands were accepted.
  static void require_completed_run() {
    ASSERT_EQ(d().run_code, 0) << d().run_output;
    ASSERT_TRUE(d().now.answer.value("accepted", false)) << d().now.output;
    ASSERT_TRUE(d().later.answer.value("accepted", false)) << d().later.output;
  }
  /// The round the command without a round was applied at (after require_completed_run).
  static int round_a() { return d().now.answer.at("applied_round").get<int>(); }
  /// Both accepted events, in the order they were applied (after require_completed_run).
  static json events() {
    return json::array({d().now.answer.at("event"), d().later.answer.at("event")});
  }

 private:
  static std::unique_ptr<InjectedDeployment> deployment_;
};
std::unique_ptr<InjectedDeployment> RuntimeInject::deployment_;

TEST_F(RuntimeInject, WithoutARoundTheCommandIsAppliedAtTheNextRoundBoundaryTheAckNames) {
  ASSERT_EQ(d().now.code, 0) << d().now.output;
  const json& a = d().now.answer;
  ASSERT_TRUE(a.value("accepted", false)) << d().now.output;
  EXPECT_GE(a.at("applied_round").get<int>(), 11);  // the run had recorded 11 instants
  EXPECT_LT(a.at("applied_round").get<int>(), 150);
  EXPECT_EQ(a.at("event").at("coefficients").at("kind"), "rayleigh");
}

TEST_F(RuntimeInject, ACommandForALaterRoundIsAppliedAtThatRoundAndItsTime) {
  ASSERT_EQ(d().later.code, 0) << d().later.output;
  const json& b = d().later.answer;
  ASSERT_TRUE(b.value("accepted", false)) << d().later.output;
  EXPECT_EQ(b.at("applied_round"), 150);
  EXPECT_NEAR(b.at("applied_t").get<double>(), 15.0, 1e-9);
}

TEST_F(RuntimeInject, AnUnknownAgentIsRefusedNamingTheIdAndTheRange) {
  EXPECT_EQ(d().bad_id.code, 1) << d().bad_id.output;
  EXPECT_NE(d().bad_id.output.find("refused by the channel service: command.leave[0] = 7, "
                                   "expected an agent id in 0..3 (of 4 agents)"),
            std::string::npos)
      << d().bad_id.output;
}

TEST_F(RuntimeInject, ARoundAlreadyPastIsRefused) {
  EXPECT_EQ(d().past.code, 1) << d().past.output;
  EXPECT_NE(d().past.output.find("command.round = 2, expected a round >= "), std::string::npos)
      << d().past.output;
}

TEST_F(RuntimeInject, MalformedJsonIsRefusedNamingWhere) {
  EXPECT_EQ(d().garbled.code, 1) << d().garbled.output;
  EXPECT_NE(d().garbled.output.find("command: invalid JSON at line 1"), std::string::npos)
      << d().garbled.output;
}

TEST_F(RuntimeInject, TheRunCompletesWithTheCommandsInjected) {
  EXPECT_EQ(d().run_code, 0) << d().run_output;
}

TEST_F(RuntimeInject, OnceTheDeploymentHasEndedItsRecordSaysSoAtOnce) {
  EXPECT_EQ(d().after.code, 1) << d().after.output;
  EXPECT_NE(d().after.output.find("that deployment has ended (its launcher, pid "),
            std::string::npos)
      << d().after.output;
}

TEST_F(RuntimeInject, RoundsCsvCountsOneChannelEventAtEachAppliedRoundAndNoneElsewhere) {
  ASSERT_NO_FATAL_FAILURE(require_completed_run());
  const int applied_a = round_a();
  const auto rounds = read_rounds_without_latency(d().out / "default" / "rounds.csv");
  ASSERT_EQ(rounds.size(), 202u);  // header, instants 0..200
  const std::size_t events = column(rounds, "channel_events");
  for (std::size_t r = 1; r < rounds.size(); ++r) {
    const int k = std::stoi(rounds[r][0]);
    EXPECT_EQ(rounds[r][events], (k == applied_a || k == 150) ? "1" : "0") << "instant " << k;
  }
}

TEST_F(RuntimeInject, SummaryListsTheAcceptedCommandsOnlyWithTheirRounds) {
  ASSERT_NO_FATAL_FAILURE(require_completed_run());
  const json summary = json::parse(read_text(d().out / "summary.json"));
  const json& injections = summary["runs"][0]["injections"];
  ASSERT_EQ(injections.size(), 2u) << injections.dump();
  EXPECT_EQ(injections[0]["applied_round"], round_a());
  EXPECT_EQ(injections[0]["event"], events()[0]);
  EXPECT_EQ(injections[1]["applied_round"], 150);
  EXPECT_EQ(injections[1]["event"], events()[1]);
  EXPECT_EQ(summary["runs"][0]["channel_events"], 2);
}

// The injections took effect exactly where the metrics say, and the refusals changed nothing.
TEST_F(RuntimeInject, TheRunIsTheSimulatorsRunWithTheAcceptedEventsInItsTimeline) {
  ASSERT_NO_FATAL_FAILURE(require_completed_run());
  json replay = json::parse(read_text(kScenario));
  replay["base"]["channel"]["timeline"] = events();
  const fs::path replay_file = d().dir.path() / "replay.json";
  std::ofstream(replay_file) << replay.dump(2);
  const fs::path sim = d().dir.path() / "replay";
  std::string log;
  ASSERT_EQ(simulate(replay_file, sim, log), 0) << log;
  EXPECT_TRUE(read_text(sim / "default" / "agents.csv") ==
              read_text(d().out / "default" / "agents.csv"))
      << "agents.csv differs from the replay";
  EXPECT_EQ(read_rounds_without_latency(sim / "default" / "rounds.csv"),
            read_rounds_without_latency(d().out / "default" / "rounds.csv"));
}

TEST_F(RuntimeInject, TheRecordedScenarioWithItsInjectionsReplaysTheDeployment) {
  ASSERT_NO_FATAL_FAILURE(require_completed_run());
  const fs::path record = d().dir.path() / "record";
  std::string log;
  ASSERT_EQ(simulate(d().out / "scenario.json", record, log), 0) << log;
  EXPECT_TRUE(read_text(record / "default" / "agents.csv") ==
              read_text(d().out / "default" / "agents.csv"))
      << "agents.csv differs from the run of DIR/scenario.json";
}

TEST_F(RuntimeInject, WithoutTheCommandsTheRunIsTheSameUpToTheFirstAppliedRoundOnly) {
  ASSERT_NO_FATAL_FAILURE(require_completed_run());
  const int applied_a = round_a();
  const fs::path plain = d().dir.path() / "plain";
  std::string log;
  ASSERT_EQ(simulate(kScenario, plain, log), 0) << log;
  const auto plain_rows = text_lines(read_text(plain / "default" / "agents.csv"));
  const auto run_rows = text_lines(read_text(d().out / "default" / "agents.csv"));
  ASSERT_EQ(plain_rows.size(), run_rows.size());
  for (std::size_t r = 1; r < run_rows.size(); ++r) {
    const int k = std::stoi(csv_cells(run_rows[r])[0]);
    if (k < applied_a) {
      EXPECT_EQ(plain_rows[r], run_rows[r]) << "agents.csv row " << r;
    }
  }
  EXPECT_NE(plain_rows.back(), run_rows.back());
}

TEST(InjectIntoAStalledChannel, ACommandThatJoinsWhileTheChannelIsStoppedIsAnsweredOnceItGoesOn) {
  // A process that opens another's shared-memory port checks that its listener answers; one that
  // got no answer within Fast DDS's default second took the port for dead, made it anew, and was
  // never heard by the channel again, which went on listening on the old one: every command
  // after it failed with "no channel service" (idl/qos.cc, kShmHealthyCheckMs). Under a CPU hog
  // a starved channel did the same to an inject in 2 of 5 suite runs; here it is stopped for 3 s.
  constexpr int kDomain = 158;
  TempDir dir("inject_stalled");
  const fs::path out = dir.path() / "run";
  Child run({kBin + "/otaform", "run", kScenario, "--out", out.string(), "--domain",
             std::to_string(kDomain), "--no-plots", "--real-time-factor", "0.5",
             "--discovery-timeout", "20"},
            dir.path() / "run.log", {}, ProcessGroup::kOwn);
  ASSERT_TRUE(wait_for_rows(out / "default" / "rounds.csv", 5, run)) << run.output();
  pid_t channel = -1;
  for (const ProcInfo& p : list_processes()) {
    if (has_domain(p, kDomain) && !p.argv.empty() &&
        fs::path(p.argv[0]).filename() == "otaform-channel") {
      channel = p.pid;
    }
  }
  ASSERT_GT(channel, 0) << run.output();
  ASSERT_EQ(::kill(channel, SIGSTOP), 0);
  PendingInject first(out, R"({"coefficients": {"kind": "rayleigh"}})", dir.path() / "first.log");
  std::this_thread::sleep_for(milliseconds(3000));
  ::kill(channel, SIGCONT);
  const Injected answered = first.finish();
  EXPECT_EQ(answered.code, 0) << answered.output;
  EXPECT_TRUE(answered.answer.value("accepted", false)) << answered.output;
  // ... and so is the next one, from a new process.
  const Injected next = inject(out, R"({"leave": [1]})", dir.path() / "next.log");
  EXPECT_EQ(next.code, 0) << next.output;
  EXPECT_TRUE(next.answer.value("accepted", false)) << next.output;
  ::kill(run.pid(), SIGTERM);
  run.wait(milliseconds(30000));
}

/// The processes holding a flock on `file` (from /proc/locks), none if it does not exist.
std::set<pid_t> lock_holders(const fs::path& file) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) return {};
  const std::string inode = ":" + std::to_string(st.st_ino) + " ";
  std::set<pid_t> holders;
  for (const std::string& line : text_lines(read_text("/proc/locks"))) {
    if (line.find("FLOCK") == std::string::npos || line.find(inode) == std::string::npos) continue;
    std::istringstream fields(line);
    std::string number, kind, advisory, mode;
    pid_t pid = 0;
    fields >> number >> kind >> advisory >> mode >> pid;
    holders.insert(pid);
  }
  return holders;
}

TEST(InjectAfterAKill, TheProcessThatMadeTheDiscoveryPortTakesNoOnesPortWithItWhenKilled) {
  // Fast DDS takes a domain's shared-memory discovery port for dead once nobody holds the lock on
  // its _sl file, and only the process that made the port does: with that process killed, the
  // next one to join made a new port that nobody else read, and no newcomer was heard again (a
  // killed agent, 1 kill in 3 to 10, made a rejoin or an inject fail). The launcher holds the
  // lock too (deploy/shm_cleanup.h, DiscoveryPortKeeper). Here the port's maker is a bystander
  // over shm that came first (a participant of a deployment that never comes); the newcomer
  // after its death is another shm participant (injects join over UDP loopback: both are tried).
  constexpr int kDomain = 157;
  TempDir dir("inject_port_maker");
  const fs::path out = dir.path() / "run";
  const fs::path port = "/dev/shm/fastrtps_port" + std::to_string(7400 + 250 * kDomain);
  const fs::path port_lock = port.string() + "_sl";
  // A shm participant that floods `deployment` with samples it rejects for `seconds`; like
  // otaform's own replacements it takes a participant id whose ports nobody holds (the killed
  // maker's id would be Fast DDS's choice, and the others still hold that one's ports).
  const auto shm_participant = [&](const std::string& deployment, const std::string& seconds,
                                   const std::string& log) {
    return std::make_unique<Child>(
        std::vector<std::string>{kBin + "/rogue_publisher", "--domain", std::to_string(kDomain),
                                 "--agents", "4", "--seconds", seconds, "--transport", "shm",
                                 "--deployment-id", deployment, "--fresh-participant-id"},
        dir.path() / log);
  };
  const auto maker = shm_participant("00000000000000ab", "600", "maker.log");
  const auto made_by = Clock::now() + milliseconds(10000);
  while (lock_holders(port_lock) != std::set<pid_t>{maker->pid()} && Clock::now() < made_by) {
    std::this_thread::sleep_for(milliseconds(20));
  }
  ASSERT_EQ(lock_holders(port_lock), std::set<pid_t>{maker->pid()})
      << read_text(dir.path() / "maker.log");

  Child run({kBin + "/otaform", "run", kScenario, "--out", out.string(), "--domain",
             std::to_string(kDomain), "--no-plots", "--real-time-factor", "0.5",
             "--discovery-timeout", "20"},
            dir.path() / "run.log");
  ASSERT_TRUE(wait_for_rows(out / "default" / "rounds.csv", 5, run)) << run.output();
  // The launcher holds the port beside its maker, and nobody of the deployment made it.
  EXPECT_EQ(lock_holders(port_lock), (std::set<pid_t>{maker->pid(), run.pid()}));
  ASSERT_EQ(::kill(maker->pid(), SIGKILL), 0);
  maker->wait(milliseconds(5000));

  // A shm newcomer of the deployment is reached: it hears the orchestrator's ticks (and floods
  // the run with samples it rejects) ...
  const std::string deployment =
      read_json(out / "deployment.json").at("deployment_id").get<std::string>();
  const auto newcomer = shm_participant(deployment, "4", "newcomer.log");
  EXPECT_EQ(newcomer->wait(milliseconds(30000)), 0) << newcomer->output();
  std::smatch saw;
  const std::string said = newcomer->output();
  ASSERT_TRUE(std::regex_search(said, saw, std::regex("saw ([0-9]+) ticks"))) << said;
  EXPECT_GT(std::stoull(saw[1].str()), 0u) << said;
  // ... and so is an inject.
  const Injected next = inject(out, R"({"leave": [1]})", dir.path() / "next.log");
  EXPECT_EQ(next.code, 0) << next.output;
  EXPECT_TRUE(next.answer.value("accepted", false)) << next.output;
  ::kill(run.pid(), SIGTERM);
  run.wait(milliseconds(30000));
}

TEST(InjectWithoutADeployment, NoChannelServiceOnTheDomainSaysWhereItLooked) {
  TempDir dir("inject_none");
  const fs::path log = dir.path() / "none.log";
  EXPECT_EQ(run_to_completion({kBin + "/otaform", "inject", "--domain", "159", "--timeout", "1",
                               R"({"leave": [0]})"},
                              log, milliseconds(20000)),
            3);
  EXPECT_NE(read_text(log).find("no channel service on DDS domain 159 (transport shm) within 1 s"),
            std::string::npos)
      << read_text(log);
}

TEST(InjectWithoutADeployment, NeitherDeploymentNorDomainAsksForTheDeployment) {
  TempDir dir("inject_which");
  const fs::path log = dir.path() / "which.log";
  EXPECT_EQ(run_to_completion({kBin + "/otaform", "inject", R"({"leave": [0]})"}, log,
                              milliseconds(20000)),
            64);  // a usage error, before anything
  EXPECT_NE(read_text(log).find("give --deployment DIR"), std::string::npos) << read_text(log);
}

}  // namespace
