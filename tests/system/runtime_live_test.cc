/// The live view (`--live PORT`, output/live_server.h), watched with Foxglove's own client:
/// @foxglove/ws-protocol's FoxgloveClient over the ws package (npm, pinned in
/// tests/live/package-lock.json, installed by `npm ci` into the build directory) subscribes to
/// every channel of `otaform sim --live` and of `otaform run --live` as they stream, and what it
/// received is compared with the run's agents.csv, rounds.csv and weights.csv: the same values,
/// every instant from the first it saw to the end of each run, at the pace asked for. An
/// injection (`otaform inject`) shows up on /events at the round it took effect; a port in use
/// is refused before anything runs; without the option nothing changes. Domain 216.

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "process_harness.h"

namespace {

using namespace otaform::system_test;  // NOLINT(google-build-using-namespace)
using nlohmann::json;

const std::string kBin = OTAFORM_BIN_DIR;
const std::string kShort = std::string(RUNTIME_SCENARIO_DIR) + "/runtime_short.json";
const std::string kInject = std::string(RUNTIME_SCENARIO_DIR) + "/runtime_inject.json";
const fs::path kClientSource = LIVE_CLIENT_SOURCE_DIR;
const fs::path kClient = LIVE_CLIENT_DIR;
constexpr int kDomain = 216;

class LiveClientPackage : public ::testing::Environment {
 public:
  void SetUp() override {
    npm_ci(kClientSource, kClient, {"package.json", "package-lock.json", "live_client.cjs"},
           fs::path("@foxglove") / "ws-protocol" / "package.json");
  }
};
const auto* const kEnvironment = ::testing::AddGlobalTestEnvironment(new LiveClientPackage);

/// The port `process` logged that its live view listens on, once it has (up to 20 s); 0 if it
/// did not.
int live_port(Child& process, const fs::path& log) {
  const std::regex line("live view: serving the Foxglove WebSocket protocol on port ([0-9]+)");
  const auto deadline = Clock::now() + milliseconds(20000);
  while (Clock::now() < deadline && process.running()) {
    std::smatch m;
    const std::string text = read_text(log);
    if (std::regex_search(text, m, line)) return std::stoi(m[1]);
    std::this_thread::sleep_for(milliseconds(20));
  }
  return 0;
}

/// Whether `log` shows `text` while `process` runs, within 30 s.
bool wait_for_text(const fs::path& log, const std::string& text, Child& process) {
  const auto deadline = Clock::now() + milliseconds(30000);
  while (Clock::now() < deadline && process.running()) {
    if (read_text(log).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(milliseconds(20));
  }
  return false;
}

/// live_client.cjs watching ws://127.0.0.1:PORT until the server closes; finish() waits for it.
struct Watcher {
  fs::path out, log;
  std::unique_ptr<Child> child;
  Watcher(int port, const fs::path& dir, const std::vector<std::string>& extra = {})
      : out(dir / "live.json"), log(dir / "live_client.log") {
    std::vector<std::string> args = {"/usr/bin/env", "node", (kClient / "live_client.cjs").string(),
                                     "ws://127.0.0.1:" + std::to_string(port), out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    child = std::make_unique<Child>(args, log);
  }
  /// What it received, null when it failed (its output says why).
  json finish() {
    if (child->wait(milliseconds(60000)) != 0) return json();
    return json::parse(read_text(out), nullptr, false);
  }
};

double number(const std::string& text) { return std::strtod(text.c_str(), nullptr); }
std::uint64_t ns_of(const std::string& t) {
  return static_cast<std::uint64_t>(std::llround(number(t) * 1e9));
}

/// The messages received on `topic`, split into the runs they belong to: each run starts its
/// clock at t = 0 again, so a log time below the one before begins the next run's part.
std::vector<std::vector<json>> parts_of(const json& received, const std::string& topic) {
  std::vector<std::vector<json>> parts;
  std::uint64_t last = 0;
  for (const json& m : received["messages"]) {
    if (m["topic"] != topic) continue;
    const std::uint64_t t = std::stoull(m["time"].get<std::string>());
    if (parts.empty() || t < last) parts.emplace_back();
    parts.back().push_back(m);
    last = t;
  }
  return parts;
}

/// A CSV as rows of named cells.
std::vector<std::map<std::string, std::string>> rows_of(const fs::path& csv) {
  const auto table = read_csv(csv);
  std::vector<std::map<std::string, std::string>> rows;
  for (std::size_t r = 1; r < table.size(); ++r) {
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < table[0].size() && c < table[r].size(); ++c) {
      row[table[0][c]] = table[r][c];
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

/// The instants of `rows` (one row per instant, or per agent and instant) from the one logged at
/// `first` on: each received message is the next one, up to the last. Returns the rows' index of
/// `first`, or fails naming what did not match.
std::size_t first_row(const std::vector<std::map<std::string, std::string>>& rows,
                      const std::vector<json>& part, const std::string& what) {
  const std::uint64_t first = std::stoull(part.at(0)["time"].get<std::string>());
  std::size_t at = 0;
  while (at < rows.size() && ns_of(rows[at].at("t")) != first) ++at;
  EXPECT_LT(at, rows.size()) << what << ": no instant logged at " << first << " ns";
  EXPECT_EQ(rows.size() - at, part.size())
      << what << ": " << part.size() << " messages from t = " << first
      << " ns, expected one per instant to the end of the run";
  return at;
}

/// Compares run `slug`'s part of what was received with DIR/<slug>/*.csv: every message equal
/// to its row, from the first instant the client saw to the last. Returns the instants seen.
std::size_t expect_part_matches(const json& received, std::size_t part, const fs::path& run) {
  const auto rounds = rows_of(run / "rounds.csv");
  const auto round_parts = parts_of(received, "/round");
  if (part >= round_parts.size()) {
    ADD_FAILURE() << run << ": no part " << part << " of /round received";
    return 0;
  }
  const auto& round = round_parts[part];
  const std::size_t r0 = first_row(rounds, round, run.string() + " /round");
  for (std::size_t j = 0; j < round.size() && r0 + j < rounds.size(); ++j) {
    const auto& row = rounds[r0 + j];
    const json& m = round[j]["data"];
    const std::string at = run.filename().string() + " /round k = " + row.at("k");
    EXPECT_EQ(round[j]["time"], std::to_string(ns_of(row.at("t")))) << at;
    EXPECT_EQ(m["k"].get<int>(), std::stoi(row.at("k"))) << at;
    for (const char* f : {"t", "mse", "disagreement", "active_links", "ota_transmissions",
                          "node_to_node_transmissions", "ota_cumulative", "node_to_node_cumulative",
                          "channel_events"}) {
      EXPECT_EQ(m.at(f).get<double>(), number(row.at(f))) << at << ": " << f;
    }
    if (row.at("hull_excess") != "nan") {
      for (const char* f : {"hull_excess", "transmitters", "late", "held"}) {
        EXPECT_EQ(m.at(f).get<double>(), number(row.at(f))) << at << ": " << f;
      }
    } else {
      EXPECT_FALSE(m.contains("hull_excess")) << at;
    }
  }
  // Every agent's three poses and /formation, instant by instant.
  const auto agents = rows_of(run / "agents.csv");
  const auto formation = parts_of(received, "/formation").at(part);
  for (std::size_t a = 0;; ++a) {
    std::vector<std::map<std::string, std::string>> mine;
    for (const auto& row : agents) {
      if (row.at("agent") == std::to_string(a)) mine.push_back(row);
    }
    if (mine.empty()) break;
    const std::string prefix = "/agent_" + std::to_string(a);
    const auto pose = parts_of(received, prefix + "/pose").at(part);
    const auto reference = parts_of(received, prefix + "/reference").at(part);
    const auto shifted = parts_of(received, prefix + "/shifted").at(part);
    const std::size_t p0 = first_row(mine, pose, run.string() + " " + prefix + "/pose");
    for (std::size_t j = 0; j < pose.size() && p0 + j < mine.size(); ++j) {
      const auto& row = mine[p0 + j];
      const std::string at = run.filename().string() + " " + prefix + " k = " + row.at("k");
      const json& p = pose[j]["data"]["pose"];
      EXPECT_EQ(pose[j]["data"]["frame_id"], "world") << at;
      EXPECT_EQ(p["position"]["x"].get<double>(), number(row.at("x"))) << at;
      EXPECT_EQ(p["position"]["y"].get<double>(), number(row.at("y"))) << at;
      EXPECT_EQ(p["orientation"]["z"].get<double>(), std::sin(number(row.at("heading")) / 2)) << at;
      EXPECT_EQ(p["orientation"]["w"].get<double>(), std::cos(number(row.at("heading")) / 2)) << at;
    }
    const std::size_t q0 = first_row(mine, reference, run.string() + " " + prefix + "/reference");
    for (std::size_t j = 0; j < reference.size() && q0 + j < mine.size(); ++j) {
      const json& q = reference[j]["data"]["pose"]["position"];
      EXPECT_EQ(q["x"].get<double>(), number(mine[q0 + j].at("ref_x"))) << prefix;
      EXPECT_EQ(q["y"].get<double>(), number(mine[q0 + j].at("ref_y"))) << prefix;
    }
    const std::size_t s0 = first_row(mine, shifted, run.string() + " " + prefix + "/shifted");
    for (std::size_t j = 0; j < shifted.size() && s0 + j < mine.size(); ++j) {
      const json& q = shifted[j]["data"]["pose"]["position"];
      EXPECT_EQ(q["x"].get<double>(), number(mine[s0 + j].at("shifted_x"))) << prefix;
      EXPECT_EQ(q["y"].get<double>(), number(mine[s0 + j].at("shifted_y"))) << prefix;
    }
    const std::size_t f0 = first_row(mine, formation, run.string() + " /formation");
    for (std::size_t j = 0; j < formation.size() && f0 + j < mine.size(); ++j) {
      const json& q = formation[j]["data"]["poses"].at(a)["position"];
      EXPECT_EQ(q["x"].get<double>(), number(mine[f0 + j].at("x"))) << "/formation " << prefix;
      EXPECT_EQ(q["y"].get<double>(), number(mine[f0 + j].at("y"))) << "/formation " << prefix;
    }
  }
  return round.size();
}

/// H_k on /channel/weights equals weights.csv: its nonzero entries as listed, every other 0.
void expect_weights_match(const json& received, std::size_t part, const fs::path& run) {
  std::map<std::string, double> nonzero;
  for (const auto& row : rows_of(run / "weights.csv")) {
    nonzero[row.at("k") + "," + row.at("i") + "," + row.at("j")] = number(row.at("h"));
  }
  const auto parts = parts_of(received, "/channel/weights");
  ASSERT_GT(parts.size(), part);
  ASSERT_FALSE(parts[part].empty());
  for (const json& m : parts[part]) {
    const json& h = m["data"]["h"];
    const std::string k = std::to_string(m["data"]["k"].get<int>());
    for (std::size_t i = 0; i < h.size(); ++i) {
      for (std::size_t j = 0; j < h[i].size(); ++j) {
        const auto it = nonzero.find(k + "," + std::to_string(i) + "," + std::to_string(j));
        EXPECT_EQ(h[i][j].get<double>(), it == nonzero.end() ? 0.0 : it->second)
            << run.filename() << " H at k = " << k << ": h_" << i << j;
      }
    }
  }
}

/// The channels every run advertises: 4 agents' poses, then the run's own, JSON with JSON
/// Schemas of Foxglove's and otaform's names.
void expect_channels_advertised(const json& received) {
  std::map<std::string, std::string> schema_of;
  for (const json& c : received["advertised"]) {
    EXPECT_EQ(c["encoding"], "json") << c["topic"];
    EXPECT_EQ(c["schemaEncoding"], "jsonschema") << c["topic"];
    EXPECT_EQ(json::parse(c["schema"].get<std::string>()).at("type"), "object") << c["topic"];
    schema_of[c["topic"].get<std::string>()] = c["schemaName"].get<std::string>();
  }
  EXPECT_EQ(schema_of.size(), 16u);
  for (int a = 0; a < 4; ++a) {
    for (const char* what : {"/pose", "/reference", "/shifted"}) {
      EXPECT_EQ(schema_of["/agent_" + std::to_string(a) + what], "foxglove.PoseInFrame");
    }
  }
  EXPECT_EQ(schema_of["/formation"], "foxglove.PosesInFrame");
  EXPECT_EQ(schema_of["/round"], "otaform.Round");
  EXPECT_EQ(schema_of["/channel/weights"], "otaform.Weights");
  EXPECT_EQ(schema_of["/events"], "otaform.Event");
  EXPECT_EQ(received["subprotocol"], "foxglove.websocket.v1");
  EXPECT_EQ(received["close"]["code"], 1001);     // going away: the run is over
  EXPECT_TRUE(received["unadvertised"].empty());  // both runs have the same channels
}

std::size_t rows_in(const fs::path& csv) { return read_csv(csv).size() - 1; }

TEST(RuntimeLive, ASimulatorStreamsEveryInstantAtItsPaceAndTheMessagesEqualTheCsvs) {
  TempDir dir("live_sim");
  const fs::path out = dir.path() / "sim", log = dir.path() / "sim.log";
  // Half real time: each run of 2 s lasts 4 s, time enough to connect during the first.
  Child sim({kBin + "/otaform", "sim", kShort, "--out", out.string(), "--no-plots", "--live", "0",
             "--real-time-factor", "0.5"},
            log);
  const int port = live_port(sim, log);
  ASSERT_GT(port, 0) << read_text(log);
  Watcher watcher(port, dir.path(), {"--unsubscribe", "/channel/weights:5"});
  const fs::path refused_log = dir.path() / "refused.log";
  EXPECT_EQ(run_to_completion({"/usr/bin/env", "node", (kClient / "live_client.cjs").string(),
                               "--refused", "ws://127.0.0.1:" + std::to_string(port)},
                              refused_log, milliseconds(30000)),
            0)
      << read_text(refused_log);
  ASSERT_EQ(sim.wait(milliseconds(60000)), 0) << read_text(log);
  const json received = watcher.finish();
  ASSERT_TRUE(received.is_object()) << read_text(watcher.log);
  EXPECT_EQ(received["serverInfo"]["name"], "otaform sim");
  expect_channels_advertised(received);
  ASSERT_EQ(parts_of(received, "/round").size(), 2u) << "the client saw part of both runs";
  expect_part_matches(received, 0, out / "fixed");
  // The second run began after the client had subscribed: it saw all of it.
  EXPECT_EQ(expect_part_matches(received, 1, out / "random"),
            rows_in(out / "random" / "rounds.csv"));
  // Unsubscribed after 5 H_k: what was already on its way may follow, no more.
  EXPECT_EQ(received["unsubscribed"], json({{"topic", "/channel/weights"}, {"after", 5}}));
  expect_weights_match(received, 0, out / "fixed");
  const std::size_t weights = parts_of(received, "/channel/weights").at(0).size();
  EXPECT_EQ(weights, 5u);
  EXPECT_LT(weights + received["afterUnsubscribe"].get<std::size_t>(),
            rows_in(out / "fixed" / "rounds.csv") - 5);
  EXPECT_TRUE(parts_of(received, "/events").empty());  // the simulator has no injections
  // Paced: the last instant t_K no earlier than the run's start + t_K / 0.5.
  const json summary = json::parse(read_text(out / "summary.json"));
  ASSERT_EQ(summary["runs"].size(), 2u);
  for (const json& r : summary["runs"]) {
    const auto slug = r["slug"].get<std::string>();
    const double t_end = number(rows_of(out / slug / "rounds.csv").back().at("t"));
    EXPECT_GE(r["wall_ms"].get<double>(), 1000 * t_end / 0.5) << slug;
  }
}

/// A free TCP port of the loopback interface, held (listening) while this lives.
class HeldPort {
 public:
  HeldPort() {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in at{};
    at.sin_family = AF_INET;
    at.sin_addr.s_addr = htonl(INADDR_ANY);
    at.sin_port = 0;
    EXPECT_EQ(::bind(fd_, reinterpret_cast<const sockaddr*>(&at), sizeof at), 0);
    EXPECT_EQ(::listen(fd_, 1), 0);
    socklen_t size = sizeof at;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&at), &size);
    port_ = ntohs(at.sin_port);
  }
  ~HeldPort() { ::close(fd_); }
  std::string port() const { return std::to_string(port_); }

 private:
  int fd_ = -1;
  int port_ = 0;
};

TEST(RuntimeLive, APortInUseIsRefusedNamingItBeforeAnythingRuns) {
  TempDir dir("live_busy");
  const HeldPort busy;
  const std::string named = "cannot serve the live view on TCP port " + busy.port() + ": ";
  const fs::path sim = dir.path() / "sim", run = dir.path() / "run";
  const fs::path sim_log = dir.path() / "sim.log", run_log = dir.path() / "run.log";
  EXPECT_EQ(run_to_completion({kBin + "/otaform", "sim", kShort, "--out", sim.string(),
                               "--no-plots", "--live", busy.port()},
                              sim_log, milliseconds(30000)),
            64);
  EXPECT_NE(read_text(sim_log).find(named), std::string::npos) << read_text(sim_log);
  EXPECT_FALSE(fs::exists(sim)) << "the simulator wrote before it was refused";
  EXPECT_EQ(
      run_to_completion({kBin + "/otaform", "run", kShort, "--out", run.string(), "--no-plots",
                         "--domain", std::to_string(kDomain), "--live", busy.port()},
                        run_log, milliseconds(30000)),
      64);
  EXPECT_NE(read_text(run_log).find(named), std::string::npos) << read_text(run_log);
  EXPECT_FALSE(fs::exists(run)) << "the deployment started before it was refused";
  // The orchestrator itself (the port taken after the launcher's check): refused before it joins
  // the domain.
  const fs::path orchestrator_log = dir.path() / "orchestrator.log";
  EXPECT_EQ(run_to_completion({kBin + "/otaform-orchestrator", "--scenario", kShort, "--out",
                               (dir.path() / "orchestrator").string(), "--domain",
                               std::to_string(kDomain), "--live", busy.port()},
                              orchestrator_log, milliseconds(30000)),
            64);
  EXPECT_NE(read_text(orchestrator_log).find(named), std::string::npos)
      << read_text(orchestrator_log);
}

TEST(RuntimeLive, ABadPortOrAHostWithoutTheOrchestratorIsRefusedNamingTheOption) {
  TempDir dir("live_options");
  const fs::path log = dir.path() / "bad.log";
  EXPECT_EQ(run_to_completion({kBin + "/otaform", "sim", kShort, "--out",
                               (dir.path() / "sim").string(), "--live", "70000"},
                              log, milliseconds(30000)),
            64);
  EXPECT_NE(read_text(log).find(
                "--live = 70000, expected a TCP port in 0..65535 (0: any free port, named in the "
                "log)"),
            std::string::npos)
      << read_text(log);
  const fs::path host_log = dir.path() / "host.log";
  EXPECT_EQ(run_to_completion(
                {kBin + "/otaform", "host", kShort, "--roles", "agents", "--domain",
                 std::to_string(kDomain), "--out", (dir.path() / "host").string(), "--live", "0"},
                host_log, milliseconds(30000)),
            64);
  EXPECT_NE(read_text(host_log).find("--live: given on a host without the orchestrator"),
            std::string::npos)
      << read_text(host_log);
}

TEST(RuntimeLive, WithTheLiveViewTheFilesAreThoseOfARunWithout) {
  TempDir dir("live_same");
  const fs::path with = dir.path() / "with", without = dir.path() / "without";
  ASSERT_EQ(run_to_completion({kBin + "/otaform", "sim", kShort, "--out", with.string(),
                               "--no-plots", "--mcap", "--live", "0", "--real-time-factor", "0"},
                              dir.path() / "with.log", milliseconds(30000)),
            0)
      << read_text(dir.path() / "with.log");
  ASSERT_EQ(run_to_completion({kBin + "/otaform", "sim", kShort, "--out", without.string(),
                               "--no-plots", "--mcap"},
                              dir.path() / "without.log", milliseconds(30000)),
            0);
  EXPECT_EQ(read_text(dir.path() / "without.log").find("live view"), std::string::npos);
  for (const std::string slug : {"fixed", "random"}) {
    EXPECT_TRUE(read_text(with / (slug + ".mcap")) == read_text(without / (slug + ".mcap")))
        << slug;
    for (const char* f : {"agents.csv", "rounds.csv", "weights.csv"}) {
      EXPECT_EQ(read_text(with / slug / f), read_text(without / slug / f)) << slug << "/" << f;
    }
  }
}

TEST(RuntimeLive, ADeploymentStreamsItsRunsAtRealTimeAndTheyEqualTheCsvsAndTheSimulator) {
  TempDir dir("live_run");
  const fs::path run = dir.path() / "run", sim = dir.path() / "sim";
  const fs::path log = dir.path() / "run.log";
  ASSERT_EQ(
      run_to_completion({kBin + "/otaform", "sim", kShort, "--out", sim.string(), "--no-plots"},
                        dir.path() / "sim.log", milliseconds(30000)),
      0);
  // --live alone paces the deployment at real time.
  Child deployment({kBin + "/otaform", "run", kShort, "--out", run.string(), "--no-plots",
                    "--domain", std::to_string(kDomain), "--live", "0"},
                   log);
  const int port = live_port(deployment, log);
  ASSERT_GT(port, 0) << read_text(log);
  Watcher watcher(port, dir.path());
  ASSERT_EQ(deployment.wait(milliseconds(90000)), 0) << read_text(log);
  const json received = watcher.finish();
  ASSERT_TRUE(received.is_object()) << read_text(watcher.log);
  EXPECT_EQ(received["serverInfo"]["name"], "otaform-orchestrator");
  expect_channels_advertised(received);
  ASSERT_EQ(parts_of(received, "/round").size(), 2u);
  expect_part_matches(received, 0, run / "fixed");
  EXPECT_EQ(expect_part_matches(received, 1, run / "random"),
            rows_in(run / "random" / "rounds.csv"));
  expect_weights_match(received, 0, run / "fixed");
  expect_weights_match(received, 1, run / "random");
  expect_same_run(sim, run, {"fixed", "random"});
  const json summary = json::parse(read_text(run / "summary.json"));
  for (const json& r : summary["runs"]) {
    EXPECT_EQ(r["clock"], "paced") << r["slug"];
    EXPECT_EQ(r["real_time_factor"], 1) << r["slug"];
  }
}

TEST(RuntimeLive, AnInjectionShowsUpLiveOnEventsAtTheRoundItTookEffect) {
  TempDir dir("live_inject");
  const fs::path run = dir.path() / "run", log = dir.path() / "run.log";
  // 200 rounds of 0.1 s at four times real time: 5 s to inject in.
  Child deployment({kBin + "/otaform", "run", kInject, "--out", run.string(), "--no-plots",
                    "--domain", std::to_string(kDomain), "--live", "0", "--real-time-factor", "4"},
                   log);
  const int port = live_port(deployment, log);
  ASSERT_GT(port, 0) << read_text(log);
  Watcher watcher(port, dir.path());
  // Connected (it subscribes at once) before the command goes out.
  ASSERT_TRUE(wait_for_text(log, "live view: 127.0.0.1:", deployment)) << read_text(log);
  ASSERT_TRUE(wait_for_rows(run / "default" / "rounds.csv", 11, deployment)) << read_text(log);
  const fs::path inject_log = dir.path() / "inject.log";
  ASSERT_EQ(
      run_to_completion({kBin + "/otaform", "inject", "--deployment", run.string(), "--timeout",
                         "20", "--json", R"({"coefficients": {"kind": "rayleigh"}})"},
                        inject_log, milliseconds(45000)),
      0)
      << read_text(inject_log);
  ASSERT_EQ(deployment.wait(milliseconds(90000)), 0) << read_text(log);
  const json received = watcher.finish();
  ASSERT_TRUE(received.is_object()) << read_text(watcher.log);
  const json summary = json::parse(read_text(run / "summary.json"));
  const json& injections = summary["runs"].at(0)["injections"];
  ASSERT_EQ(injections.size(), 1u) << summary.dump(2);
  const int applied = injections[0]["applied_round"].get<int>();
  // /events carries the injection as summary.json records it, at its round and time.
  const auto events = parts_of(received, "/events");
  ASSERT_EQ(events.size(), 1u);
  ASSERT_EQ(events[0].size(), 1u);
  const json& event = events[0][0];
  EXPECT_EQ(event["data"]["k"], applied);
  EXPECT_EQ(event["data"]["injection"], injections[0]);
  EXPECT_EQ(event["data"]["injection"]["event"]["coefficients"]["kind"], "rayleigh");
  EXPECT_EQ(
      event["time"],
      std::to_string(ns_of(
          rows_of(run / "default" / "rounds.csv").at(static_cast<std::size_t>(applied)).at("t"))));
  // And /round counts it at that round, as rounds.csv does.
  expect_part_matches(received, 0, run / "default");
  const auto rounds = parts_of(received, "/round");
  for (const json& m : rounds.at(0)) {
    EXPECT_EQ(m["data"]["channel_events"], m["data"]["k"] == applied ? 1 : 0) << m["data"]["k"];
  }
}

}  // namespace
