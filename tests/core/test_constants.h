#pragma once
/// Constants the core tests share: one definition each, so that a unity build (tests/
/// CMakeLists.txt) can compile the tests in batches.

#include <limits>

#include "core/types.h"

namespace otaform::core::testing {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kN = 6;                     ///< agents, as in the paper's experiment
inline const Vec2 kReference{0.5, -1.0};  ///< the reference the tracking tests steer to

}  // namespace otaform::core::testing
