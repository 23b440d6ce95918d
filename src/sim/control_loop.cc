#include "ecgrasp/sim/control_loop.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ecgrasp::sim {

void ControlLoop::Run(double seconds) {
  const int steps = static_cast<int>(std::lround(seconds / world_.params().time_step_s));
  for (int i = 0; i < steps; ++i) {
    arm_.Update(world_);
    hand_.Update(world_);
    world_.Step();
  }
}

void ControlLoop::MovePalm(const Eigen::Isometry3d& from, const Eigen::Isometry3d& to,
                           double seconds) {
  if (arm_.mode() != ArmController::Mode::kHybrid) {
    throw std::logic_error("ControlLoop::MovePalm: the arm controller is not in hybrid mode");
  }
  const double dt = world_.params().time_step_s;
  const int steps = std::max(1, static_cast<int>(std::lround(seconds / dt)));
  const Eigen::Quaterniond q_from(from.linear()), q_to(to.linear());
  const Eigen::Matrix<double, 6, 1> wrench_T = arm_.hybrid_command().wrench_T;
  for (int i = 1; i <= steps; ++i) {
    const double s = static_cast<double>(i) / steps;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = q_from.slerp(s, q_to).toRotationMatrix();
    X.translation() = (1.0 - s) * from.translation() + s * to.translation();
    arm_.UpdateHybridTarget(X, wrench_T);
    Run(dt);
  }
}

}  // namespace ecgrasp::sim
