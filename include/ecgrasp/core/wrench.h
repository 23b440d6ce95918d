#pragma once

#include <Eigen/Core>

namespace ecgrasp::core {

/// Per-component tolerance below which two wrenches count as equal: 1e-6 N for forces and
/// 1e-6 N·m for torques. ECE wrenches are nominal values set by the extractors (a few N), so
/// anything smaller is rounding, not a change of contact.
inline constexpr double kWrenchTolerance = 1e-6;

/// The 6-D wrench the environment exerts on the hand, expressed in the world frame W.
struct Wrench {
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_Nm = Eigen::Vector3d::Zero();

  static Wrench Zero() { return {}; }
  static Wrench Force(const Eigen::Vector3d& force_N) { return {force_N, Eigen::Vector3d::Zero()}; }

  /// (force, torque) stacked.
  Eigen::Matrix<double, 6, 1> AsVector() const {
    Eigen::Matrix<double, 6, 1> v;
    v << force_N, torque_Nm;
    return v;
  }

  /// True iff every component is finite.
  bool IsFinite() const { return force_N.allFinite() && torque_Nm.allFinite(); }
};

/// The transition term w_j − w_i ≠ 0: true iff some force or torque component differs by more
/// than `tolerance` (N or N·m).
inline bool Differs(const Wrench& a, const Wrench& b, double tolerance = kWrenchTolerance) {
  return (a.AsVector() - b.AsVector()).cwiseAbs().maxCoeff() > tolerance;
}

}  // namespace ecgrasp::core
