#pragma once
/// The scenario of the scale measurements (bench/scale_bench.cc) and tests
/// (tests/system/runtime_scale_test.cc): n single integrators on a circle of radius n/2 from a
/// 20 m box, Erdos-Renyi with mean in-degree 4 (above n = 100, 2 ln n: a sparser graph is
/// rarely strongly connected, and the scenario loader refuses it), T = 0.1 s, `rounds` rounds.

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

namespace otaform::bench {

inline double scale_edge_probability(int n) {
  const double mean_degree = n <= 100 ? 4.0 : 2.0 * std::log(static_cast<double>(n));
  return std::min(1.0, mean_degree / n);
}

inline nlohmann::json scale_scenario(int n, int rounds) {
  return {{"name", "scale-" + std::to_string(n)},
          {"seed", 5},
          {"base",
           {{"agents",
             {{"count", n},
              {"formation", {{"polygon", {{"radius", n / 2.0}}}}},
              {"initial_position", {{"uniform_box", {{"x", {-10, 10}}, {"y", {-10, 10}}}}}},
              {"dynamics", {{"model", "single_integrator"}, {"k", 2}}}}},
            {"timing", {{"T", 0.1}, {"horizon", 0.1 * rounds}}},
            {"integrator", {{"method", "rk4"}, {"dt", 0.01}}},
            {"channel",
             {{"topology", {{"kind", "erdos_renyi"}, {"p", scale_edge_probability(n)}}},
              {"coefficients", {{"kind", "uniform"}, {"xi_min", 0.1}}}}}}}};
}

}  // namespace otaform::bench
