#pragma once
/// Small scenario documents for the analysis tests.

#include <nlohmann/json.hpp>

namespace otaform::analysis::testing {

/// Three single integrators (k = 5) on a complete graph with xi ~ U(0.5, 1]: every H_k mixes and
/// every path is a straight line, so both theorems certify (T* < T = 0.5 s).
inline nlohmann::json straight_line_scenario() {
  return nlohmann::json::parse(R"({
    "name": "straight",
    "seed": 3,
    "base": {
      "agents": {
        "count": 3,
        "formation": {"polygon": {"radius": 1, "phase": 0}},
        "initial_position": {"uniform_box": {"x": [-3, 3], "y": [-3, 3]}},
        "dynamics": {"model": "single_integrator", "k": 5}
      },
      "timing": {"T": 0.5, "horizon": 5},
      "integrator": {"method": "rk4", "dt": 0.01},
      "channel": {"protocol": "ota", "topology": {"kind": "complete"},
                  "coefficients": {"kind": "uniform", "xi_min": 0.5}}
    },
    "runs": [
      {"label": "straight", "slug": "straight", "override": {}},
      {"label": "critically damped", "slug": "critical",
       "override": {"agents": {"dynamics": {"model": "double_integrator", "k": null,
                                            "kp": 4, "kd": 4}}}}
    ]
  })");
}

}  // namespace otaform::analysis::testing
