/// The radio in the simulator, checked against an independent implementation of its round: a
/// trace that carries each round's coefficients, half-duplex groups and receiver noise fixes the
/// channel, and every reference in agents.csv is recomputed here from the recorded positions with
/// plain loops (docs/channels.md "Radio"); and without noise or clipping the radio's run is the
/// paper's run within 1e-12 m.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/random_stream.h"
#include "core/scenario.h"
#include "output/run_recorder.h"
#include "sim/simulator.h"

namespace otaform::sim {
namespace {

namespace fs = std::filesystem;
constexpr int kAgents = 5;
constexpr int kRounds = 40;

fs::path scratch(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("otaform_radio_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  return d;
}

core::RunSpec single_integrators() {
  core::RunSpec run;
  run.label = run.slug = "radio";
  run.seed = 4;
  run.timing = {0.1, 0.1, 0.1 * kRounds};
  for (int i = 0; i < kAgents; ++i) {
    core::AgentSpec a;
    a.id = i;
    a.displacement = core::Vec2(2.0 * std::cos(i), 2.0 * std::sin(i));
    a.position = core::Vec2(1.5 * i - 3.0, 0.8 * i * i - 4.0);
    core::SingleIntegratorParams params;
    params.k = 1.0 + 0.5 * i;
    a.dynamics = params;
    run.agents.push_back(a);
  }
  return run;
}

/// A trace of kRounds rounds: xi in [0.05, 1] on about 60 % of the links (diagonal 0: half
/// duplex does not use it), groups of 3 and noise of 0.05 P in every round but every fourth.
std::shared_ptr<core::CoefficientTrace> trace_with_groups_and_noise() {
  auto trace = std::make_shared<core::CoefficientTrace>();
  trace->n = kAgents;
  core::RandomStream rng(3, core::StreamPurpose::kTest);
  trace->groups.resize(kRounds);
  trace->noise.resize(kRounds);
  for (int k = 0; k < kRounds; ++k) {
    core::Matrix xi = core::Matrix::Zero(kAgents, kAgents);
    for (int i = 0; i < kAgents; ++i) {
      for (int j = 0; j < kAgents; ++j) {
        if (i != j && rng.uniform() < 0.6) xi(i, j) = rng.uniform(0.05, 1.0);
      }
    }
    trace->rounds.push_back(xi);
    for (int i = 0; i < kAgents; ++i)
      trace->groups[k].push_back(static_cast<int>(rng.uniform() * 3));
    if (k % 4 == 3) continue;
    trace->noise[k] = core::Matrix(kAgents, core::kSlots);
    for (int i = 0; i < kAgents; ++i) {
      for (int s = 0; s < core::kSlots; ++s) trace->noise[k](i, s) = 0.05 * rng.normal_pair().first;
    }
  }
  return trace;
}

struct Row {
  double x, y, ref_x, ref_y;
};

/// agents.csv as rows[k][i].
std::vector<std::vector<Row>> read_agents(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // k,t,agent,x,y,heading,ref_x,ref_y,shifted_x,shifted_y
  std::vector<std::vector<Row>> rows;
  while (std::getline(in, line)) {
    std::vector<double> cells;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(std::stod(cell));
    const auto k = static_cast<std::size_t>(cells[0]);
    if (rows.size() <= k) rows.resize(k + 1);
    rows[k].push_back({cells[3], cells[4], cells[6], cells[7]});
  }
  return rows;
}

TEST(RadioReplay, EveryReferenceIsTheIndependentlyComputedRadioRound) {
  core::RunSpec run = single_integrators();
  core::RadioSpec radio;
  radio.power = 2.0;
  radio.lo = core::Vec2(-4.0, -6.0);  // the agents start partly outside: clipping happens
  radio.hi = core::Vec2(3.0, 5.0);
  radio.min_power = 1.3;  // above w P = 1.2: a receiver that hears no other group holds
  run.channel.radio = radio;
  run.channel.duplex.groups = 3;
  run.channel.duplex.self_weight = 0.6;
  const auto trace = trace_with_groups_and_noise();
  run.channel.coefficients = core::TraceCoefficients{"memory", trace};
  const fs::path out = scratch("replay");
  {
    output::RunRecorder recorder(out, run);
    simulate_run(run, recorder);
    recorder.close();
  }
  const auto rows = read_agents(out / "radio" / "agents.csv");
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(kRounds + 1));

  int clipped = 0, held = 0, checked = 0;
  std::vector<double> previous_x(kAgents), previous_y(kAgents);
  for (int i = 0; i < kAgents; ++i) {
    previous_x[i] = run.agents[i].position.x();  // the initial reference: the initial position
    previous_y[i] = run.agents[i].position.y();
  }
  for (int k = 0; k < kRounds; ++k) {
    // What each radio sends: q = clip(P (p~ - lo) / (hi - lo), 0, P) per component, P.
    double q[kAgents][2];
    for (int j = 0; j < kAgents; ++j) {
      const double shifted[2] = {rows[k][j].x - run.agents[j].displacement.x(),
                                 rows[k][j].y - run.agents[j].displacement.y()};
      for (int c = 0; c < 2; ++c) {
        const double lo = c == 0 ? radio.lo.x() : radio.lo.y();
        const double hi = c == 0 ? radio.hi.x() : radio.hi.y();
        const double raw = radio.power * (shifted[c] - lo) / (hi - lo);
        clipped += raw < 0.0 || raw > radio.power;
        q[j][c] = std::min(std::max(raw, 0.0), radio.power);
      }
    }
    for (int i = 0; i < kAgents; ++i) {
      // Receiver i hears the other groups' transmitters and adds itself with weight w.
      double nu[3] = {0.6 * q[i][0], 0.6 * q[i][1], 0.6 * radio.power};
      for (int j = 0; j < kAgents; ++j) {
        const double xi = trace->rounds[k](i, j);
        if (j == i || xi <= 0.0 || trace->groups[k][j] == trace->groups[k][i]) continue;
        nu[0] += xi * q[j][0];
        nu[1] += xi * q[j][1];
        nu[2] += xi * radio.power;
      }
      if (trace->noise[k].size() != 0) {
        for (int s = 0; s < 3; ++s) nu[s] += trace->noise[k](i, s);
      }
      double ref_x = previous_x[i], ref_y = previous_y[i];  // held below the threshold
      if (nu[2] > radio.min_power) {
        ref_x = run.agents[i].displacement.x() + radio.lo.x() +
                (radio.hi.x() - radio.lo.x()) * nu[0] / nu[2];
        ref_y = run.agents[i].displacement.y() + radio.lo.y() +
                (radio.hi.y() - radio.lo.y()) * nu[1] / nu[2];
      } else {
        ++held;
      }
      const double scale = 1.0 + std::abs(ref_x) + std::abs(ref_y) + 10.0;
      EXPECT_NEAR(rows[k][i].ref_x, ref_x, 1e-13 * scale) << "round " << k << " receiver " << i;
      EXPECT_NEAR(rows[k][i].ref_y, ref_y, 1e-13 * scale) << "round " << k << " receiver " << i;
      previous_x[i] = rows[k][i].ref_x;
      previous_y[i] = rows[k][i].ref_y;
      ++checked;
    }
  }
  EXPECT_EQ(checked, kAgents * kRounds);
  EXPECT_GT(clipped, 0) << "the example clips";
  EXPECT_GT(held, 0) << "the example holds below the threshold";
}

TEST(RadioReplay, WithoutNoiseOrClippingTheRadioRunIsThePapersRunWithin1e12Metres) {
  core::RunSpec plain = single_integrators();
  plain.channel.topology.edge_probability = 0.4;
  plain.agents[1].dynamics = core::UnicycleParams{{2.0, 0.0, 0.8}};  // a headway law too
  core::RunSpec radio = plain;
  radio.channel.radio = core::RadioSpec();
  radio.channel.radio->power = 0.3;
  radio.channel.radio->lo = core::Vec2(-40.0, -35.0);
  radio.channel.radio->hi = core::Vec2(45.0, 30.0);
  const fs::path a = scratch("plain"), b = scratch("radio");
  for (const auto& [spec, dir] : {std::pair{plain, a}, std::pair{radio, b}}) {
    output::RunRecorder recorder(dir, spec);
    simulate_run(spec, recorder);
    recorder.close();
  }
  const auto x = read_agents(a / "radio" / "agents.csv");
  const auto y = read_agents(b / "radio" / "agents.csv");
  ASSERT_EQ(x.size(), y.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    for (int i = 0; i < kAgents; ++i) {
      worst = std::max({worst, std::abs(x[k][i].x - y[k][i].x), std::abs(x[k][i].y - y[k][i].y),
                        std::abs(x[k][i].ref_x - y[k][i].ref_x),
                        std::abs(x[k][i].ref_y - y[k][i].ref_y)});
    }
  }
  EXPECT_LE(worst, 1e-12);
}

}  // namespace
}  // namespace otaform::sim
