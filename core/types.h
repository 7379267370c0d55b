#pragma once
/// Basic types shared by every otaform law. Pure Eigen, no I/O.

#include <Eigen/Core>
#include <cstdint>

namespace otaform::core {

/// Agents move in the plane.
constexpr int kDim = 2;
/// One orthogonal slot per position component plus the separate normalization slot.
constexpr int kSlots = kDim + 1;
/// Index of the normalization slot, in which every agent broadcasts the constant 1.
constexpr int kNormalizationSlot = kDim;
/// Largest state dimension of any dynamics model (keeps states on the stack).
constexpr int kMaxStateDim = 8;

using Vec2 = Eigen::Vector2d;
/// Amplitudes of one broadcast, one per slot: [p~_x, p~_y, 1].
using SlotVector = Eigen::Matrix<double, kSlots, 1>;
/// Dynamic-size state with a fixed upper bound: no heap allocation in the integrator.
using State = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxStateDim, 1>;
using Matrix = Eigen::MatrixXd;

}  // namespace otaform::core
