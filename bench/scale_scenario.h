#pragma once
/// The scenario of the scale measurements (bench/scale_bench.cc) and tests
/// (tests/system/runtime_scale_test.cc): n single integrators on a circle of radius n/2 from a
/// 20 m box, Erdos-Renyi with mean in-degree 4, T = 0.1 s, `rounds` rounds.

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>

namespace otaform::bench {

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
             {{"topology", {{"kind", "erdos_renyi"}, {"p", std::min(1.0, 4.0 / n)}}},
              {"coefficients", {{"kind", "uniform"}, {"xi_min", 0.1}}}}}}}};
}

}  // namespace otaform::bench
