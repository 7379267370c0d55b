#pragma once
/// Small valid scenarios the tests start from (Arrange), and a way to read an error's message.

#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "config/scenario_error.h"

namespace otaform::config::testing {

/// Four unicycles from a generator; gamma drawn per agent.
inline nlohmann::json generator_scenario() {
  return nlohmann::json::parse(R"({
    "name": "small",
    "seed": 3,
    "base": {
      "agents": {
        "count": 4,
        "formation": {"polygon": {"radius": 2}},
        "initial_position": {"uniform_box": {"x": [-1, 1], "y": [-1, 1]}},
        "dynamics": {"model": "unicycle", "gamma": {"uniform": [1, 2]}}
      },
      "timing": {"T": 0.1, "horizon": 1}
    }
  })");
}

/// Four agents of three models, listed out of id order.
inline nlohmann::json explicit_scenario() {
  return nlohmann::json::parse(R"({
    "name": "listed",
    "base": {
      "agents": [
        {"id": 2, "position": [2, 0], "dynamics": {"model": "double_integrator", "kp": 3}},
        {"id": 0, "displacement": [1, 1], "position": [0, 0], "heading": 0.5,
         "dynamics": {"model": "unicycle", "gamma": 2, "mu": -1, "kappa": 0.5}},
        {"id": 3, "position": [3, 0], "dynamics": {"model": "single_integrator"}},
        {"id": 1, "position": [1, 0], "dynamics": {"model": "single_integrator", "k": 4}}
      ],
      "timing": {"T": 0.1, "horizon": 1}
    }
  })");
}

/// The message of the ScenarioError that `action` throws, or "<no error>".
inline std::string error_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "<no error>";
}

}  // namespace otaform::config::testing
