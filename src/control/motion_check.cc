// The hand's free-space motions against measured points: the straight lines the paper names
// "prone to obstacle collisions" (Sec. VI), checked before they are run.
#include "ecgrasp/control/motion_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "ecgrasp/control/jump_condition.h"

namespace ecgrasp::control {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr double kMaxMotion_m = 10.0;  // a free-space motion longer than this is bad input

double SegmentDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-18), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

}  // namespace

std::string DescribeHit(const MotionHit& hit) {
  if (!hit.hit) return "";
  char text[200];
  std::snprintf(text, sizeof(text),
                "%s would touch the measured surface at (%.3f, %.3f, %.3f) m, the hand at (%.3f, "
                "%.3f, %.3f) m",
                hit.part.c_str(), hit.p_W.x(), hit.p_W.y(), hit.p_W.z(), hit.p_WH.x(), hit.p_WH.y(),
                hit.p_WH.z());
  return text;
}

HandShape::HandShape(const HandGeometry& hand, double proximal_rad)
    : palm_half_extents_m(hand.palm_half_x_m, hand.palm_half_y_m, 0.5 * kPalmDepth_m),
      palm_center_H(0.0, 0.0, -0.5 * kPalmDepth_m),
      finger_radius_m(hand.finger_half_width_m) {
  const Eigen::Vector2d knuckle(hand.knuckle_lateral_m, hand.knuckle_depth_m);
  const Eigen::Vector2d distal = hand.DistalJointAt(proximal_rad);
  const Eigen::Vector2d tip = hand.TipAt(proximal_rad);
  const std::array<double, 3> x = {-hand.finger_offset_x_m, hand.finger_offset_x_m, 0.0};
  const std::array<double, 3> side = {-1.0, -1.0, 1.0};
  const std::array<Eigen::Vector2d, 3> planar = {knuckle, distal, tip};
  for (int f = 0; f < 3; ++f) {
    for (int k = 0; k < 3; ++k) {
      fingers[f][k] = Vector3d(x[f], side[f] * planar[k].x(), planar[k].y());
      radius_m = std::max(radius_m, fingers[f][k].norm() + finger_radius_m);
    }
  }
  radius_m =
      std::max(radius_m, Vector3d(hand.palm_half_x_m, hand.palm_half_y_m, kPalmDepth_m).norm());
}

const char* HandShape::PartAt(const Isometry3d& X_HW, const Vector3d& p_W) const {
  const Vector3d p = X_HW * p_W;
  if (((p - palm_center_H).cwiseAbs().array() <= palm_half_extents_m.array()).all()) {
    return "palm";
  }
  static constexpr std::array<const char*, 3> kNames = {"F1", "F2", "F3"};
  for (int f = 0; f < 3; ++f) {
    const auto& s = fingers[f];
    if (SegmentDistance(p, s[0], s[1]) <= finger_radius_m ||
        SegmentDistance(p, s[1], s[2]) <= finger_radius_m) {
      return kNames[f];
    }
  }
  return nullptr;
}

bool MovesInFreeSpace(const HybridAutomaton& a, int m) {
  const ControlMode& mode = a.modes[m];
  if (mode.kind == ModeKind::kApproach) return true;
  if (mode.kind != ModeKind::kPositioning && mode.kind != ModeKind::kCaging) return false;
  if (m > 0) {
    const PalmControl& before = a.modes[m - 1].palm;
    const bool from_contact =
        std::any_of(before.force_axes.begin(), before.force_axes.end(), [](bool b) { return b; });
    if (from_contact) return false;  // a lift off the surface it slid on
  }
  return true;
}

Isometry3d FreeSpaceMotion::At(int s) const {
  const double t = static_cast<double>(s) / steps;
  const Eigen::Quaterniond q_from(X_from.linear()), q_to(X_to.linear());
  Isometry3d X = Isometry3d::Identity();
  X.linear() = q_from.slerp(t, q_to).toRotationMatrix();
  X.translation() = (1.0 - t) * X_from.translation() + t * X_to.translation();
  return X;
}

std::vector<FreeSpaceMotion> FreeSpaceMotions(const HybridAutomaton& a, double step_m) {
  if (!(std::isfinite(step_m) && step_m >= 1e-4)) {
    throw std::invalid_argument("control::FreeSpaceMotions: step_m must be >= 1e-4");
  }
  std::vector<FreeSpaceMotion> motions;
  const std::vector<Isometry3d> ends = NominalEnds(a);
  double previous_q = a.modes.empty() ? 0.0 : a.modes.front().hand.proximal_rad;
  for (int m = 0; m < static_cast<int>(a.modes.size()); ++m) {
    const ControlMode& mode = a.modes[m];
    const double q_mode =
        mode.hand.action == HandCommand::Action::kOpen ? mode.hand.proximal_rad : previous_q;
    if (MovesInFreeSpace(a, m)) {
      const Isometry3d entry = m == 0 ? a.X_WH_start : ends[static_cast<std::size_t>(m - 1)];
      std::vector<Isometry3d> poses;
      for (const Waypoint& w : mode.palm.waypoints) poses.push_back(ResolveWaypoint(w, entry));
      if (poses.empty()) poses.push_back(entry);
      Isometry3d from = entry;
      for (std::size_t k = 0; k < poses.size(); ++k) {
        FreeSpaceMotion motion;
        motion.mode = m;
        motion.segment = static_cast<int>(k);
        motion.X_from = from;
        motion.X_to = poses[k];
        motion.proximal_before_rad = previous_q;
        motion.proximal_rad = q_mode;
        const double distance = (motion.X_to.translation() - motion.X_from.translation()).norm();
        if (!(distance <= kMaxMotion_m)) {
          throw std::invalid_argument("control::CheckFreeSpaceMotions: mode '" + mode.name +
                                      "' moves the hand " + std::to_string(distance) +
                                      " m (more than " + std::to_string(kMaxMotion_m) +
                                      " m: not a motion of a robot arm)");
        }
        const double angle = Eigen::Quaterniond(motion.X_from.linear())
                                 .angularDistance(Eigen::Quaterniond(motion.X_to.linear()));
        motion.steps =
            std::max(1, static_cast<int>(std::ceil(std::max(distance / step_m, angle / 0.05))));
        motions.push_back(motion);
        from = poses[k];
      }
    }
    previous_q = q_mode;
  }
  return motions;
}

MotionHit CheckFreeSpaceMotions(const HybridAutomaton& a, const HandGeometry& hand,
                                const std::vector<Vector3d>& points_W, const core::Obb& object_W,
                                double step_m, double margin_m) {
  if (!(std::isfinite(step_m) && step_m >= 1e-4 && std::isfinite(margin_m) && margin_m >= 0.0)) {
    throw std::invalid_argument(
        "control::CheckFreeSpaceMotions: step_m must be >= 1e-4 and margin_m >= 0");
  }
  MotionHit result;
  const double reach = hand.knuckle_lateral_m + hand.proximal_length_m + hand.distal_length_m +
                       hand.finger_half_width_m + HandShape::kPalmDepth_m;
  for (const FreeSpaceMotion& motion : FreeSpaceMotions(a, step_m)) {
    // The points near the motion, obstacles only.
    const Vector3d& from = motion.X_from.translation();
    const Vector3d& to = motion.X_to.translation();
    const Vector3d lo = from.cwiseMin(to).array() - reach;
    const Vector3d hi = from.cwiseMax(to).array() + reach;
    std::vector<Vector3d> near;
    for (const Vector3d& p : points_W) {
      if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any()) continue;
      if (object_W.Contains(p, margin_m)) continue;
      near.push_back(p);
    }
    for (const double q : {motion.proximal_before_rad, motion.proximal_rad}) {
      const HandShape shape(hand, q);
      const double r2 = shape.radius_m * shape.radius_m;
      for (int s = 0; s <= motion.steps; ++s) {
        const Isometry3d X_t = motion.At(s);
        const Isometry3d X_HW = X_t.inverse();
        const Vector3d o = X_t.translation();
        for (const Vector3d& p : near) {
          if ((p - o).squaredNorm() > r2) continue;  // cheap: most points are far
          if (const char* part = shape.PartAt(X_HW, p)) {
            result.hit = true;
            result.mode = a.modes[static_cast<std::size_t>(motion.mode)].name;
            result.part = part;
            result.p_W = p;
            result.p_WH = o;
            return result;
          }
        }
      }
    }
  }
  return result;
}

CheckedAutomaton BuildCollisionFreeAutomaton(const planning::Plan& plan,
                                             const std::vector<ece::Ece>& eces,
                                             const core::Obb& object_W, const Vector3d& gravity_W,
                                             const Isometry3d& X_WH_start, const MotionCheck& check,
                                             const AutomatonOptions& options) {
  const int count =
      static_cast<int>(GraspOrientations(plan, eces, object_W, gravity_W, X_WH_start).size());
  CheckedAutomaton result;
  for (int k = options.grasp_orientation; k < count || k == options.grasp_orientation; ++k) {
    AutomatonOptions o = options;
    o.grasp_orientation = k;
    HybridAutomaton a = BuildAutomaton(plan, eces, object_W, gravity_W, X_WH_start, o);
    const MotionHit hit = check(a);
    if (!hit.hit) {
      result.automaton = std::move(a);
      result.orientation = k;
      result.arm_branch = hit.arm_branch;
      result.collision_free = true;
      return result;
    }
    if (k == options.grasp_orientation) {
      result.automaton = std::move(a);
      result.orientation = k;
      result.first_hit = hit;
    }
  }
  return result;
}

CheckedAutomaton BuildCollisionFreeAutomaton(const planning::Plan& plan,
                                             const std::vector<ece::Ece>& eces,
                                             const core::Obb& object_W, const Vector3d& gravity_W,
                                             const Isometry3d& X_WH_start,
                                             const std::vector<Vector3d>& points_W,
                                             const AutomatonOptions& options) {
  const MotionCheck check = [&](const HybridAutomaton& a) {
    return CheckFreeSpaceMotions(a, options.hand, points_W, object_W);
  };
  return BuildCollisionFreeAutomaton(plan, eces, object_W, gravity_W, X_WH_start, check, options);
}

}  // namespace ecgrasp::control
