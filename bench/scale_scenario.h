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

/// The swarm of bench/swarm_bench.cc: n agents of `model` (single_integrator, or the paper's
/// unicycle) on the scale scenario's circle, erdos_renyi_sparse with mean in-degree 2 ln n
/// (4 up to n = 100), T = 0.1 s, RK4 with step `dt`.
inline nlohmann::json swarm_scenario(int n, int rounds, const std::string& model, double dt) {
  nlohmann::json s = scale_scenario(n, rounds);
  s["name"] = "swarm-" + std::to_string(n);
  nlohmann::json& base = s["base"];
  base["channel"]["topology"] = {{"kind", "erdos_renyi_sparse"}, {"p", scale_edge_probability(n)}};
  base["integrator"]["dt"] = dt;
  if (model == "unicycle") {
    base["agents"]["dynamics"] = {{"model", "unicycle"}, {"gamma", 5}, {"mu", 0}, {"kappa", 0.9}};
  }
  return s;
}

}  // namespace otaform::bench
