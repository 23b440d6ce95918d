#include "ecgrasp/sim/arm_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "ecgrasp/core/check.h"

namespace ecgrasp::sim {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// Gains are explicit (the torques of a step come from the state at its start), so a gain acting
// on an effective inertia m is stable only while d dt / m and k dt^2 / m stay small
// (semi-implicit Euler of m x'' = -k x - d x' needs k dt^2 / m < 4 - 2 d dt / m). These caps
// keep a margin of ~10x for the coupling between directions that the per-direction bound
// ignores.
constexpr double kMaxDampingStep = 0.5;    // max d dt / m
constexpr double kMaxStiffnessStep = 0.2;  // max k dt^2 / m

bool AllFiniteNonNegative(const Eigen::MatrixXd& m) {
  return m.allFinite() && (m.array() >= 0.0).all();
}

// [R a; R b] for a 6-vector [a; b].
Vector6d Rotate(const Eigen::Matrix3d& R, const Vector6d& v) {
  Vector6d result;
  result.head<3>() = R * v.head<3>();
  result.tail<3>() = R * v.tail<3>();
  return result;
}

// Adds the joint-space PD torques towards q_desired to tau.
void AddJointPdTorques(const World& world, const Eigen::VectorXd& q_desired,
                       const JointPdGains& gains, const Eigen::VectorXd& q,
                       const Eigen::VectorXd& qdot, Eigen::VectorXd* tau) {
  // Each joint's gains are capped at the explicit-integration stability bound of its
  // effective inertia m = 1 / (M^-1)_jj (see EffectiveGainLimits): with the wrist joints
  // aligned (q4 or q6 near 0) that inertia falls to ~1e-3 kg m^2 and a fixed kd would
  // make J5 and J7 oscillate.
  const Eigen::Matrix<double, 7, 7> M_inv =
      world.ArmMassMatrix().ldlt().solve(Eigen::Matrix<double, 7, 7>::Identity());
  const double dt = world.params().time_step_s;
  for (int j = 0; j < World::kNumArmJoints; ++j) {
    const double m = 1.0 / M_inv(j, j);
    const double kp = std::min(gains.kp[j], kMaxStiffnessStep * m / (dt * dt));
    const double kd = std::min(gains.kd[j], kMaxDampingStep * m / dt);
    (*tau)[j] += kp * (q_desired[j] - q[j]) - kd * qdot[j];
  }
}

// The wrench the palm exerts on the world, about the palm origin, in W: minus what the sensor
// reads (the world on the hand), moved from the sensor origin.
Vector6d ExertedWrenchInWorld(const World& world, const Eigen::Isometry3d& X_WPalm) {
  const Wrench sensed_W = world.SensorWrenchInWorld();
  const Eigen::Vector3d p_WSensor = world.LinkPose("ft_sensor").translation();
  Vector6d exerted_W;
  exerted_W.head<3>() =
      -(sensed_W.torque_Nm + (p_WSensor - X_WPalm.translation()).cross(sensed_W.force_N));
  exerted_W.tail<3>() = -sensed_W.force_N;
  return exerted_W;
}

// Lambda^-1 (in W) rotated into the task frame T: its diagonal holds the inverse of each task
// direction's effective mass (inertia).
Eigen::Matrix<double, 6, 6> TaskInertiaInverseInT(const Eigen::Matrix<double, 6, 6>& Lambda_inv,
                                                  const Eigen::Matrix3d& R_TW) {
  Eigen::Matrix<double, 6, 6> R6 = Eigen::Matrix<double, 6, 6>::Zero();
  R6.topLeftCorner<3, 3>() = R_TW;
  R6.bottomRightCorner<3, 3>() = R_TW;
  return R6 * Lambda_inv * R6.transpose();
}

// The wrench to command in T: the force loop (PI on the sensed wrench, plus damping) in the
// force-controlled directions, impedance in the others. Advances the force integral.
Vector6d TaskCommandInT(const HybridCommand& c, const Eigen::Matrix<double, 6, 6>& Lambda_inv_T,
                        const Vector6d& error_T, const Vector6d& velocity_T,
                        const Vector6d& exerted_T, double dt, Vector6d* force_integral_T) {
  // m is the effective mass (inertia) of task direction i in T, 1 / (Lambda^-1)_ii: the gains
  // of a direction are capped at its explicit-integration stability bound.
  Vector6d& integral_T = *force_integral_T;
  Vector6d command_T;
  for (int i = 0; i < 6; ++i) {
    if (c.force_controlled[i]) {
      integral_T[i] += c.force_integral_gain_per_s * (c.wrench_T[i] - exerted_T[i]) * dt;
      // Anti-windup: the integral never asks for more than the desired value again.
      const double bound = std::abs(c.wrench_T[i]) + (i < 3 ? 1.0 : 5.0);
      integral_T[i] = std::clamp(integral_T[i], -bound, bound);
      const double m = 1.0 / Lambda_inv_T(i, i);
      const double damping =
          std::min(i < 3 ? c.torque_damping : c.force_damping, kMaxDampingStep * m / dt);
      command_T[i] = c.wrench_T[i] + integral_T[i] - damping * velocity_T[i];
    } else {
      integral_T[i] = 0.0;
      const double m = 1.0 / Lambda_inv_T(i, i);
      const double stiffness = std::min(c.stiffness[i], kMaxStiffnessStep * m / (dt * dt));
      const double damping = std::min(c.damping[i], kMaxDampingStep * m / dt);
      command_T[i] = stiffness * error_T[i] - damping * velocity_T[i];
    }
  }
  return command_T;
}

// Adds the posture torques, projected into the null space of J, to tau.
void AddNullSpacePostureTorques(const HybridCommand& c, const Eigen::Matrix<double, 6, 7>& J,
                                const Eigen::LDLT<Eigen::Matrix<double, 7, 7>>& M_ldlt,
                                const Eigen::Matrix<double, 7, 6>& Minv_Jt,
                                const Eigen::Matrix<double, 6, 6>& Lambda_inv,
                                const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, double dt,
                                Eigen::VectorXd* tau) {
  // Posture in the dynamically consistent null space of J (Khatib 1987):
  // N^T = I - J^T Jbar^T with Jbar = M^-1 J^T Lambda, Lambda = (J M^-1 J^T)^-1, so the
  // posture torque causes no palm acceleration. The plain projector I - J^T J^+T keeps
  // the static equilibrium but couples through M and drives a slow limit cycle of the
  // palm orientation (seen at 0.1 rad with posture stiffness 20).
  const Eigen::Matrix<double, 7, 6> J_bar =
      Minv_Jt * Lambda_inv.ldlt().solve(Eigen::Matrix<double, 6, 6>::Identity());
  const Eigen::Matrix<double, 7, 7> N =
      Eigen::Matrix<double, 7, 7>::Identity() - J.transpose() * J_bar.transpose();
  const Eigen::Matrix<double, 7, 7> M_inv = M_ldlt.solve(Eigen::Matrix<double, 7, 7>::Identity());
  const double m_min = 1.0 / M_inv.diagonal().maxCoeff();
  const double posture_damping = std::min(c.posture_damping, kMaxDampingStep * m_min / dt);
  *tau += N * (c.posture_stiffness * (c.q_posture - q) - posture_damping * qdot);
}

// Adds the torques of the hybrid position/force command c to tau: the palm's task wrench
// through J^T, and the posture in the null space of J.
void AddHybridTorques(const World& world, const HybridCommand& c, const Eigen::VectorXd& q,
                      const Eigen::VectorXd& qdot, Vector6d* force_integral_T,
                      Eigen::VectorXd* tau) {
  const Eigen::Matrix<double, 6, 7> J = world.PalmJacobian();
  const Eigen::Isometry3d X_WPalm = world.PalmPose();
  const Eigen::Matrix3d R_TW = c.R_WT.transpose();
  const Vector6d error_T = Rotate(R_TW, PoseError(c.X_WPalm_desired, X_WPalm));
  const Vector6d velocity_T = Rotate(R_TW, J * qdot);
  const Vector6d exerted_T = Rotate(R_TW, ExertedWrenchInWorld(world, X_WPalm));
  const double dt = world.params().time_step_s;
  const Eigen::Matrix<double, 7, 7> M = world.ArmMassMatrix();
  const Eigen::LDLT<Eigen::Matrix<double, 7, 7>> M_ldlt(M);
  const Eigen::Matrix<double, 7, 6> Minv_Jt = M_ldlt.solve(J.transpose());
  // Near a singularity (WAM: q4 = 0, or q6 = 0 where J5 and J7 align) Lambda blows up;
  // a damping of 1e-3 of its mean eigenvalue bounds it and leaks ~1e-3 of the posture
  // torque into the task elsewhere.
  Eigen::Matrix<double, 6, 6> Lambda_inv = J * Minv_Jt;
  Lambda_inv.diagonal().array() += 1e-3 * Lambda_inv.trace() / 6.0;
  const Vector6d command_T = TaskCommandInT(c, TaskInertiaInverseInT(Lambda_inv, R_TW), error_T,
                                            velocity_T, exerted_T, dt, force_integral_T);
  const Vector6d command_W = Rotate(c.R_WT, command_T);
  *tau += J.transpose() * command_W;
  AddNullSpacePostureTorques(c, J, M_ldlt, Minv_Jt, Lambda_inv, q, qdot, dt, tau);
}

}  // namespace

Vector6d PoseError(const Eigen::Isometry3d& X_WD, const Eigen::Isometry3d& X_WA) {
  const Eigen::AngleAxisd angle_axis(X_WD.linear() * X_WA.linear().transpose());
  Vector6d error;
  error.head<3>() = angle_axis.angle() * angle_axis.axis();
  error.tail<3>() = X_WD.translation() - X_WA.translation();
  return error;
}

void ArmController::HoldGravityCompensated() { mode_ = Mode::kGravityCompensation; }

void ArmController::SetJointTarget(const Eigen::VectorXd& q_desired, const JointPdGains& gains) {
  ECGRASP_THROW_UNLESS(q_desired.size() == World::kNumArmJoints && q_desired.allFinite(),
                       "ArmController::SetJointTarget: q_desired must be 7 finite values");
  ECGRASP_THROW_UNLESS(gains.kp.size() == World::kNumArmJoints &&
                           gains.kd.size() == World::kNumArmJoints &&
                           AllFiniteNonNegative(gains.kp) && AllFiniteNonNegative(gains.kd),
                       "ArmController::SetJointTarget: gains must be 7 finite values >= 0");
  q_desired_ = q_desired;
  gains_ = gains;
  mode_ = Mode::kJointPd;
}

void ArmController::SetHybrid(const HybridCommand& command) {
  ECGRASP_THROW_UNLESS(command.X_WPalm_desired.matrix().allFinite(),
                       "ArmController::SetHybrid: X_WPalm_desired must be finite");
  ECGRASP_THROW_UNLESS(
      command.R_WT.allFinite() &&
          (command.R_WT.transpose() * command.R_WT - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
          command.R_WT.determinant() > 0.0,
      "ArmController::SetHybrid: R_WT must be a rotation matrix");
  ECGRASP_THROW_UNLESS(command.wrench_T.allFinite(),
                       "ArmController::SetHybrid: wrench_T must be finite");
  ECGRASP_THROW_UNLESS(
      AllFiniteNonNegative(command.stiffness) && AllFiniteNonNegative(command.damping),
      "ArmController::SetHybrid: stiffness and damping must be finite and >= 0");
  ECGRASP_THROW_UNLESS(
      std::isfinite(command.force_integral_gain_per_s) && command.force_integral_gain_per_s >= 0 &&
          std::isfinite(command.force_damping) && command.force_damping >= 0 &&
          std::isfinite(command.torque_damping) && command.torque_damping >= 0 &&
          std::isfinite(command.posture_stiffness) && command.posture_stiffness >= 0 &&
          std::isfinite(command.posture_damping) && command.posture_damping >= 0,
      "ArmController::SetHybrid: force and posture gains must be finite and >= 0");
  ECGRASP_THROW_UNLESS(
      command.q_posture.size() == World::kNumArmJoints && command.q_posture.allFinite(),
      "ArmController::SetHybrid: q_posture must be 7 finite values");
  hybrid_ = command;
  force_integral_T_.setZero();
  mode_ = Mode::kHybrid;
}

void ArmController::UpdateHybridTarget(const Eigen::Isometry3d& X_WPalm_desired,
                                       const Vector6d& wrench_T) {
  if (mode_ != Mode::kHybrid) {
    throw std::logic_error("ArmController::UpdateHybridTarget: not in hybrid mode");
  }
  ECGRASP_THROW_UNLESS(X_WPalm_desired.matrix().allFinite() && wrench_T.allFinite(),
                       "ArmController::UpdateHybridTarget: pose and wrench must be finite");
  hybrid_.X_WPalm_desired = X_WPalm_desired;
  hybrid_.wrench_T = wrench_T;
}

void ArmController::Update(World& world) {
  const Eigen::VectorXd q = world.ArmPositions();
  const Eigen::VectorXd qdot = world.ArmVelocities();
  Eigen::VectorXd tau = world.ArmGravityTorques();
  switch (mode_) {
    case Mode::kGravityCompensation:
      break;
    case Mode::kJointPd:
      AddJointPdTorques(world, q_desired_, gains_, q, qdot, &tau);
      break;
    case Mode::kHybrid:
      AddHybridTorques(world, hybrid_, q, qdot, &force_integral_T_, &tau);
      break;
  }
  world.SetArmTorques(tau);
}

}  // namespace ecgrasp::sim
