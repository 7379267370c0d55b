/// otaform_bench: Google Benchmark timings of the in-process simulator's hot paths.
///   bm_unicycle_rk4_interval   one RK4 flow interval (T = 0.1 s, dt = 1e-3) of a core::Unicycle
///   bm_superpose/n           core::superpose over a SettingChannel realisation, n agents
///   bm_paper_experiment       scenarios/paper.json, every run through sim::simulate_run into an
///                            output::RunRecorder writing CSVs to a temporary directory
///   bm_sim_scale/n            10 rounds of bench/scale_scenario.h (n single integrators, sparse
///                            Erdos-Renyi with mean in-degree 4), as bm_paper_experiment; the
///                            counter per_round is the time of one round

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "bench/scale_scenario.h"
#include "config/scenario_loader.h"
#include "core/channel_model.h"
#include "core/integrator.h"
#include "core/scenario.h"
#include "core/unicycle.h"
#include "core/wmac.h"
#include "output/run_recorder.h"
#include "sim/simulator.h"

#ifndef OTAFORM_BENCH_PAPER_SCENARIO
#error "OTAFORM_BENCH_PAPER_SCENARIO must name scenarios/paper.json (set by bench/CMakeLists.txt)"
#endif

namespace core = otaform::core;
namespace fs = std::filesystem;

namespace {

void bm_unicycle_rk4_interval(benchmark::State& state) {
  const core::UnicycleParams params{{1.0, 0.5, 0.9}};
  const core::Unicycle system(params);
  const core::IntegratorSpec spec{core::IntegratorMethod::kRk4, 1e-3};
  const core::Vec2 r(1.0, 2.0);
  const core::State x0 = system.initial_state(core::Vec2(-3.0, 4.0), 0.3);
  core::State x = x0;
  for (auto _ : state) {
    x = x0;  // restart from the same state so every interval does the same work
    core::integrate(system, r, 0.0, 0.1, spec, x);
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
  }
  state.counters["steps"] = core::step_count(0.0, 0.1, spec.dt);
}
BENCHMARK(bm_unicycle_rk4_interval);

void bm_superpose(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  core::ChannelSpec spec;  // over-the-air, directed Erdos-Renyi p = 0.2, xi ~ U(0, 1]
  const core::SettingChannel channel(spec, n, 42);
  std::vector<core::Vec2> positions(static_cast<std::size_t>(n), core::Vec2::Zero());
  core::ChannelRealisation realisation;
  channel.realise(0, positions, realisation);

  std::vector<core::SlotVector> amplitudes(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    amplitudes[static_cast<std::size_t>(j)] << 0.1 * j, -0.2 * j, 1.0;
  }
  const std::vector<char> transmitted(static_cast<std::size_t>(n), 1);
  std::vector<core::Aggregate> out;
  for (auto _ : state) {
    core::superpose(realisation, amplitudes, transmitted, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetComplexityN(n);
}
BENCHMARK(bm_superpose)->Arg(6)->Arg(25)->Arg(100);

void bm_paper_experiment(benchmark::State& state) {
  const core::Scenario scenario = otaform::config::load_scenario(OTAFORM_BENCH_PAPER_SCENARIO);
  const fs::path dir = fs::temp_directory_path() /
                       ("otaform_bench_" + std::to_string(static_cast<std::uint64_t>(::getpid())));
  fs::create_directories(dir);
  for (auto _ : state) {
    for (const auto& run : scenario.runs) {
      otaform::output::RunRecorder recorder(dir, run);
      otaform::sim::simulate_run(run, recorder);
      benchmark::DoNotOptimize(recorder.mse_history().data());
    }
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
  state.counters["runs"] = static_cast<double>(scenario.runs.size());
}
BENCHMARK(bm_paper_experiment)->Unit(benchmark::kMillisecond)->UseRealTime();

void bm_sim_scale(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  constexpr int kRounds = 10;
  const core::Scenario scenario =
      otaform::config::parse_scenario(otaform::bench::scale_scenario(n, kRounds), ".");
  const fs::path dir =
      fs::temp_directory_path() /
      ("otaform_bench_scale_" + std::to_string(static_cast<std::uint64_t>(::getpid())));
  fs::create_directories(dir);
  for (auto _ : state) {
    otaform::output::RunRecorder recorder(dir, scenario.runs.front());
    otaform::sim::simulate_run(scenario.runs.front(), recorder);
    benchmark::DoNotOptimize(recorder.mse_history().data());
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
  state.counters["per_round"] = benchmark::Counter(
      kRounds, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetComplexityN(n);
}
BENCHMARK(bm_sim_scale)
    ->Arg(25)
    ->Arg(100)
    ->Arg(300)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Complexity();

}  // namespace

BENCHMARK_MAIN();
