#include "ecgrasp/robot/robot_model.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include <urdf_model/model.h>

#include "core/module_loader.h"
#include "ecgrasp/core/check.h"
#include "robot/urdf_parse.h"

namespace ecgrasp::robot {
namespace {

using internal::ToIsometry;

// Mass and centre of mass, in frame L, of `link` and every descendant of it except the
// subtree rooted at `skip` (the next chain link), with all joints at zero.
void AccumulateMass(const urdf::Link& link, const Eigen::Isometry3d& X_LD, const urdf::Link* skip,
                    double* mass_kg, Eigen::Vector3d* first_moment_L) {
  if (link.inertial != nullptr && link.inertial->mass > 0.0) {
    const Eigen::Vector3d p_DCm = ToIsometry(link.inertial->origin).translation();
    *mass_kg += link.inertial->mass;
    *first_moment_L += link.inertial->mass * (X_LD * p_DCm);
  }
  for (const urdf::LinkSharedPtr& child : link.child_links) {
    if (child.get() == skip || child->parent_joint == nullptr) continue;
    AccumulateMass(*child, X_LD * ToIsometry(child->parent_joint->parent_to_joint_origin_transform),
                   nullptr, mass_kg, first_moment_L);
  }
}

// The 6-D pose error [angle-axis of R_WT R_WE^T; p_WT - p_WE] in W.
Eigen::Matrix<double, 6, 1> PoseError(const Eigen::Isometry3d& X_WT,
                                      const Eigen::Isometry3d& X_WE) {
  const Eigen::AngleAxisd angle_axis(X_WT.linear() * X_WE.linear().transpose());
  Eigen::Matrix<double, 6, 1> error;
  error.head<3>() = angle_axis.angle() * angle_axis.axis();
  error.tail<3>() = X_WT.translation() - X_WE.translation();
  return error;
}

double RestartLower(double lower) { return std::isfinite(lower) ? lower : -M_PI; }
double RestartUpper(double upper) { return std::isfinite(upper) ? upper : M_PI; }

}  // namespace

std::string DefaultUrdfPath() {
  const std::filesystem::path lib = core::internal::LibraryDirectory();
  if (!lib.empty()) {
    for (const char* up : {"..", "../.."}) {
      const std::filesystem::path p = lib / up / "share/ecgrasp/urdf/wam7_bh262.urdf";
      std::error_code ec;
      if (std::filesystem::is_regular_file(p, ec)) return p.lexically_normal().string();
    }
  }
  return ECGRASP_SOURCE_DATA_DIR "/urdf/wam7_bh262.urdf";
}

RobotModel RobotModel::FromUrdfFile(const std::string& urdf_path, const std::string& base_link,
                                    const std::string& end_link) {
  return FromUrdfString(internal::ReadUrdfText(urdf_path, "RobotModel"), base_link, end_link,
                        urdf_path);
}

RobotModel RobotModel::FromUrdfString(const std::string& urdf_xml, const std::string& base_link,
                                      const std::string& end_link, const std::string& source_name) {
  const urdf::ModelInterfaceSharedPtr urdf_model =
      internal::ParseUrdf(urdf_xml, source_name, "RobotModel");
  const urdf::LinkConstSharedPtr base = urdf_model->getLink(base_link);
  ECGRASP_THROW_UNLESS(base != nullptr,
                       "RobotModel: no link '" << base_link << "' in '" << source_name << "'");
  const urdf::LinkConstSharedPtr end = urdf_model->getLink(end_link);
  ECGRASP_THROW_UNLESS(end != nullptr,
                       "RobotModel: no link '" << end_link << "' in '" << source_name << "'");

  // Walk up from the end link to the base link.
  std::vector<urdf::LinkConstSharedPtr> chain{end};
  while (chain.back() != base) {
    const urdf::LinkConstSharedPtr parent = chain.back()->getParent();
    ECGRASP_THROW_UNLESS(parent != nullptr, "RobotModel: link '"
                                                << end_link << "' is not a descendant of '"
                                                << base_link << "' in '" << source_name << "'");
    chain.push_back(parent);
  }
  std::reverse(chain.begin(), chain.end());

  // Names of the chain's non-fixed joints, to tell which mimic joints follow a chain joint.
  std::vector<std::string> chain_joints;
  for (std::size_t k = 1; k < chain.size(); ++k) {
    if (chain[k]->parent_joint->type != urdf::Joint::FIXED) {
      chain_joints.push_back(chain[k]->parent_joint->name);
    }
  }
  auto follows_chain_joint = [&chain_joints](const urdf::Joint& joint) {
    return joint.mimic != nullptr && std::find(chain_joints.begin(), chain_joints.end(),
                                               joint.mimic->joint_name) != chain_joints.end();
  };

  RobotModel model;
  std::vector<std::string> masters;  // per segment: the mimicked joint's name, or empty
  for (std::size_t k = 0; k < chain.size(); ++k) {
    const urdf::Link& link = *chain[k];
    model.link_names_.push_back(link.name);
    if (k == 0) continue;
    const urdf::Joint& joint = *link.parent_joint;
    Segment segment;
    segment.X_PJ = ToIsometry(joint.parent_to_joint_origin_transform);
    switch (joint.type) {
      case urdf::Joint::FIXED:
        segment.type = JointType::kFixed;
        break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
        segment.type = JointType::kRevolute;
        break;
      case urdf::Joint::PRISMATIC:
        segment.type = JointType::kPrismatic;
        break;
      default:
        ECGRASP_THROW_UNLESS(false, "RobotModel: joint '" << joint.name << "' in '" << source_name
                                                          << "' is floating, planar or unknown; "
                                                             "only fixed, revolute, continuous "
                                                             "and prismatic are supported");
    }
    masters.emplace_back();
    if (segment.type != JointType::kFixed) {
      const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
      ECGRASP_THROW_UNLESS(axis.norm() > 1e-9, "RobotModel: joint '" << joint.name << "' in '"
                                                                     << source_name
                                                                     << "' has a zero axis");
      segment.axis_J = axis.normalized();
      if (follows_chain_joint(joint)) {
        masters.back() = joint.mimic->joint_name;
        segment.multiplier = joint.mimic->multiplier;
        segment.offset = joint.mimic->offset;
      } else {
        segment.q_index = static_cast<int>(model.joint_names_.size());
        JointLimits limits;
        constexpr double kInf = std::numeric_limits<double>::infinity();
        if (joint.limits != nullptr) {
          limits.lower = joint.limits->lower;
          limits.upper = joint.limits->upper;
          limits.velocity = joint.limits->velocity;
          limits.effort = joint.limits->effort;
        }
        if (joint.type == urdf::Joint::CONTINUOUS) {
          limits.lower = -kInf;
          limits.upper = kInf;
        }
        ECGRASP_THROW_UNLESS(limits.lower <= limits.upper,
                             "RobotModel: joint '" << joint.name << "' in '" << source_name
                                                   << "' has lower > upper limit");
        model.joint_names_.push_back(joint.name);
        model.joint_limits_.push_back(limits);
      }
    }
    model.segments_.push_back(segment);
  }
  // A mimic joint takes the q entry of its master.
  for (std::size_t s = 0; s < model.segments_.size(); ++s) {
    if (masters[s].empty()) continue;
    const auto it = std::find(model.joint_names_.begin(), model.joint_names_.end(), masters[s]);
    ECGRASP_THROW_UNLESS(it != model.joint_names_.end(),
                         "RobotModel: joint '" << chain[s + 1]->parent_joint->name << "' in '"
                                               << source_name << "' mimics the mimic joint '"
                                               << masters[s] << "'; not supported");
    model.segments_[s].q_index = static_cast<int>(it - model.joint_names_.begin());
  }

  for (std::size_t k = 0; k < chain.size(); ++k) {
    const urdf::Link* next = k + 1 < chain.size() ? chain[k + 1].get() : nullptr;
    LinkMass link_mass;
    Eigen::Vector3d first_moment_L = Eigen::Vector3d::Zero();
    AccumulateMass(*chain[k], Eigen::Isometry3d::Identity(), next, &link_mass.mass_kg,
                   &first_moment_L);
    if (link_mass.mass_kg > 0.0) link_mass.p_LCm = first_moment_L / link_mass.mass_kg;
    model.link_masses_.push_back(link_mass);
  }
  return model;
}

Eigen::VectorXd RobotModel::lower_limits() const {
  Eigen::VectorXd lower(num_joints());
  for (int i = 0; i < num_joints(); ++i) lower[i] = joint_limits_[i].lower;
  return lower;
}

Eigen::VectorXd RobotModel::upper_limits() const {
  Eigen::VectorXd upper(num_joints());
  for (int i = 0; i < num_joints(); ++i) upper[i] = joint_limits_[i].upper;
  return upper;
}

int RobotModel::LinkIndex(const std::string& link) const {
  const auto it = std::find(link_names_.begin(), link_names_.end(), link);
  ECGRASP_THROW_UNLESS(it != link_names_.end(),
                       "RobotModel: link '" << link << "' is not in the chain " << link_names_[0]
                                            << " -> " << link_names_.back());
  return static_cast<int>(it - link_names_.begin());
}

bool RobotModel::IsWithinLimits(const Eigen::VectorXd& q, double tolerance) const {
  if (q.size() != num_joints() || !q.allFinite()) return false;
  for (int i = 0; i < num_joints(); ++i) {
    if (q[i] < joint_limits_[i].lower - tolerance || q[i] > joint_limits_[i].upper + tolerance) {
      return false;
    }
  }
  return true;
}

Eigen::VectorXd RobotModel::Clamp(const Eigen::VectorXd& q) const {
  ECGRASP_THROW_UNLESS(q.size() == num_joints(), "RobotModel::Clamp: q has "
                                                     << q.size() << " entries, expected "
                                                     << num_joints());
  Eigen::VectorXd clamped(q.size());
  for (int i = 0; i < num_joints(); ++i) {
    clamped[i] = std::clamp(q[i], joint_limits_[i].lower, joint_limits_[i].upper);
  }
  return clamped;
}

void RobotModel::CheckConfiguration(const Eigen::VectorXd& q, const char* caller) const {
  ECGRASP_THROW_UNLESS(q.size() == num_joints(), "RobotModel::" << caller << ": q has " << q.size()
                                                                << " entries, expected "
                                                                << num_joints());
  ECGRASP_THROW_UNLESS(q.allFinite(), "RobotModel::" << caller << ": q is not finite");
}

void RobotModel::ComputeKinematics(const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>* X_WL,
                                   Eigen::Matrix3Xd* axes_W, Eigen::Matrix3Xd* origins_W) const {
  X_WL->assign(link_names_.size(), Eigen::Isometry3d::Identity());
  const Eigen::Index num_segments = static_cast<Eigen::Index>(segments_.size());
  if (axes_W != nullptr) axes_W->resize(3, num_segments);
  if (origins_W != nullptr) origins_W->resize(3, num_segments);
  for (std::size_t k = 1; k < link_names_.size(); ++k) {
    const Segment& segment = segments_[k - 1];
    const Eigen::Isometry3d X_WJ = (*X_WL)[k - 1] * segment.X_PJ;
    Eigen::Isometry3d X_JL = Eigen::Isometry3d::Identity();
    if (segment.q_index >= 0) {
      const double value = segment.multiplier * q[segment.q_index] + segment.offset;
      if (segment.type == JointType::kRevolute) {
        X_JL.linear() = Eigen::AngleAxisd(value, segment.axis_J).toRotationMatrix();
      } else {
        X_JL.translation() = value * segment.axis_J;
      }
    }
    (*X_WL)[k] = X_WJ * X_JL;
    const Eigen::Index s = static_cast<Eigen::Index>(k - 1);
    if (axes_W != nullptr) axes_W->col(s) = X_WJ.linear() * segment.axis_J;
    if (origins_W != nullptr) origins_W->col(s) = X_WJ.translation();
  }
}

std::vector<Eigen::Isometry3d> RobotModel::ForwardKinematics(const Eigen::VectorXd& q) const {
  CheckConfiguration(q, "ForwardKinematics");
  std::vector<Eigen::Isometry3d> X_WL;
  ComputeKinematics(q, &X_WL, nullptr, nullptr);
  return X_WL;
}

Eigen::Isometry3d RobotModel::EndPose(const Eigen::VectorXd& q) const {
  return ForwardKinematics(q).back();
}

Eigen::Matrix<double, 6, Eigen::Dynamic> RobotModel::PalmJacobian(const Eigen::VectorXd& q) const {
  CheckConfiguration(q, "PalmJacobian");
  std::vector<Eigen::Isometry3d> X_WL;
  Eigen::Matrix3Xd axes_W;
  Eigen::Matrix3Xd origins_W;
  ComputeKinematics(q, &X_WL, &axes_W, &origins_W);
  const Eigen::Vector3d p_WEo = X_WL.back().translation();
  Eigen::Matrix<double, 6, Eigen::Dynamic> J =
      Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, num_joints());
  for (std::size_t s = 0; s < segments_.size(); ++s) {
    const Segment& segment = segments_[s];
    if (segment.q_index < 0) continue;
    const Eigen::Vector3d a_W = axes_W.col(static_cast<Eigen::Index>(s));
    if (segment.type == JointType::kRevolute) {
      const Eigen::Vector3d o_W = origins_W.col(static_cast<Eigen::Index>(s));
      J.col(segment.q_index).head<3>() += segment.multiplier * a_W;
      J.col(segment.q_index).tail<3>() += segment.multiplier * a_W.cross(p_WEo - o_W);
    } else {
      J.col(segment.q_index).tail<3>() += segment.multiplier * a_W;
    }
  }
  return J;
}

IkResult RobotModel::SolveIk(const Eigen::Isometry3d& X_WTarget, const Eigen::VectorXd& q_seed,
                             const IkOptions& options) const {
  CheckConfiguration(q_seed, "SolveIk");
  ECGRASP_THROW_UNLESS(options.position_tolerance_m > 0.0 && options.angle_tolerance_rad > 0.0 &&
                           options.max_iterations_per_attempt > 0 && options.num_restarts >= 0 &&
                           options.initial_damping > 0.0 && options.max_step > 0.0,
                       "RobotModel::SolveIk: tolerances, iterations, damping and step must be "
                       "positive, restarts >= 0");
  ECGRASP_THROW_UNLESS(X_WTarget.matrix().allFinite(), "RobotModel::SolveIk: target not finite");

  std::mt19937_64 rng(options.seed);
  IkResult best;
  double best_cost = std::numeric_limits<double>::infinity();
  int iterations = 0;
  for (int attempt = 0; attempt <= options.num_restarts; ++attempt) {
    Eigen::VectorXd q(num_joints());
    if (attempt == 0) {
      q = Clamp(q_seed);
    } else {
      for (int i = 0; i < num_joints(); ++i) {
        std::uniform_real_distribution<double> u(RestartLower(joint_limits_[i].lower),
                                                 RestartUpper(joint_limits_[i].upper));
        q[i] = u(rng);
      }
    }
    Eigen::Matrix<double, 6, 1> error = PoseError(X_WTarget, EndPose(q));
    double cost = error.squaredNorm();
    double damping = options.initial_damping;
    auto converged = [&options](const Eigen::Matrix<double, 6, 1>& e) {
      return e.tail<3>().norm() <= options.position_tolerance_m &&
             e.head<3>().norm() <= options.angle_tolerance_rad;
    };
    for (int it = 0; it < options.max_iterations_per_attempt && !converged(error); ++it) {
      ++iterations;
      Eigen::Matrix<double, 6, Eigen::Dynamic> J = PalmJacobian(q);
      Eigen::VectorXd dq;
      // Joints at a limit that the step would push further out are frozen (their Jacobian
      // column removed) and the step recomputed, so the others take over their share.
      for (int pass = 0; pass < 3; ++pass) {
        const Eigen::Matrix<double, 6, 6> A =
            J * J.transpose() + damping * damping * Eigen::Matrix<double, 6, 6>::Identity();
        dq = J.transpose() * A.ldlt().solve(error);
        bool froze = false;
        for (int i = 0; i < num_joints(); ++i) {
          const bool at_lower = q[i] <= joint_limits_[i].lower && dq[i] < 0.0;
          const bool at_upper = q[i] >= joint_limits_[i].upper && dq[i] > 0.0;
          if (at_lower || at_upper) {
            J.col(i).setZero();
            froze = true;
          }
        }
        if (!froze) break;
      }
      for (int i = 0; i < num_joints(); ++i) {
        if (J.col(i).isZero()) dq[i] = 0.0;
      }
      const double largest = dq.cwiseAbs().maxCoeff();
      if (largest > options.max_step) dq *= options.max_step / largest;
      const Eigen::VectorXd q_new = Clamp(q + dq);
      const Eigen::Matrix<double, 6, 1> error_new = PoseError(X_WTarget, EndPose(q_new));
      const double cost_new = error_new.squaredNorm();
      if (cost_new < cost) {
        q = q_new;
        error = error_new;
        cost = cost_new;
        damping = std::max(0.5 * damping, 1e-6);
      } else {
        damping *= 4.0;
        if (damping > 1e4) break;  // stuck: no step decreases the error
      }
    }
    if (cost < best_cost) {
      best_cost = cost;
      best.q = q;
      best.success = converged(error);
      best.position_error_m = error.tail<3>().norm();
      best.angle_error_rad = error.head<3>().norm();
    }
    if (best.success) break;
  }
  best.iterations = iterations;
  return best;
}

Eigen::VectorXd RobotModel::GravityTorques(const Eigen::VectorXd& q,
                                           const Eigen::Vector3d& g_W) const {
  CheckConfiguration(q, "GravityTorques");
  ECGRASP_THROW_UNLESS(g_W.allFinite(), "RobotModel::GravityTorques: g_W is not finite");
  std::vector<Eigen::Isometry3d> X_WL;
  Eigen::Matrix3Xd axes_W;
  Eigen::Matrix3Xd origins_W;
  ComputeKinematics(q, &X_WL, &axes_W, &origins_W);
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(num_joints());
  for (std::size_t k = 1; k < link_names_.size(); ++k) {
    const LinkMass& link_mass = link_masses_[k];
    if (link_mass.mass_kg <= 0.0) continue;
    const Eigen::Vector3d p_WCm = X_WL[k] * link_mass.p_LCm;
    const Eigen::Vector3d f_W = link_mass.mass_kg * g_W;
    // Every joint between the base and link k (segments 0 .. k-1) moves its centre of mass.
    for (std::size_t s = 0; s < k; ++s) {
      const Segment& segment = segments_[s];
      if (segment.q_index < 0) continue;
      const Eigen::Vector3d a_W = axes_W.col(static_cast<Eigen::Index>(s));
      const Eigen::Vector3d o_W = origins_W.col(static_cast<Eigen::Index>(s));
      const Eigen::Vector3d v_W =
          segment.type == JointType::kRevolute ? Eigen::Vector3d(a_W.cross(p_WCm - o_W)) : a_W;
      tau[segment.q_index] -= segment.multiplier * v_W.dot(f_W);
    }
  }
  return tau;
}

}  // namespace ecgrasp::robot
