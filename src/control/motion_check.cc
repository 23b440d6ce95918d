// The hand's free-space motions against measured points: the straight lines the paper names
// "prone to obstacle collisions" (Sec. VI), checked before they are run.
#include "ecgrasp/control/motion_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ecgrasp/control/jump_condition.h"

namespace ecgrasp::control {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr double kPalmDepth_m = 0.08;  // the housing behind the palm plate's face
constexpr double kMaxMotion_m = 10.0;  // a free-space motion longer than this is bad input

double SegmentDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-18), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

// The hand at one pose and pre-shape, in H: three two-segment fingers and the palm box.
struct HandShape {
  std::array<std::array<Vector3d, 3>, 3> fingers;  // knuckle, distal joint, tip per finger

  HandShape(const HandGeometry& hand, double proximal_rad) {
    const Eigen::Vector2d knuckle(hand.knuckle_lateral_m, hand.knuckle_depth_m);
    const Eigen::Vector2d distal = hand.DistalJointAt(proximal_rad);
    const Eigen::Vector2d tip = hand.TipAt(proximal_rad);
    // F1, F2 at x = -/+ offset opening toward -y; F3 at x = 0 toward +y.
    const std::array<double, 3> x = {-hand.finger_offset_x_m, hand.finger_offset_x_m, 0.0};
    const std::array<double, 3> side = {-1.0, -1.0, 1.0};
    for (int f = 0; f < 3; ++f) {
      const std::array<Eigen::Vector2d, 3> planar = {knuckle, distal, tip};
      for (int k = 0; k < 3; ++k) {
        fingers[f][k] = Vector3d(x[f], side[f] * planar[k].x(), planar[k].y());
        radius = std::max(radius, fingers[f][k].norm() + hand.finger_half_width_m);
      }
    }
    radius =
        std::max(radius, Vector3d(hand.palm_half_x_m, hand.palm_half_y_m, kPalmDepth_m).norm());
  }

  double radius = 0.0;  // of a sphere about H's origin that holds the whole hand
};

// The part of the hand (at X_WH) that contains p_W, or nullptr.
const char* PartAt(const HandShape& shape, const HandGeometry& hand, const Isometry3d& X_HW,
                   const Vector3d& p_W) {
  const Vector3d p = X_HW * p_W;
  if (std::abs(p.x()) <= hand.palm_half_x_m && std::abs(p.y()) <= hand.palm_half_y_m &&
      p.z() <= 0.0 && p.z() >= -kPalmDepth_m) {
    return "palm";
  }
  static constexpr std::array<const char*, 3> kNames = {"F1", "F2", "F3"};
  for (int f = 0; f < 3; ++f) {
    const auto& s = shape.fingers[f];
    if (SegmentDistance(p, s[0], s[1]) <= hand.finger_half_width_m ||
        SegmentDistance(p, s[1], s[2]) <= hand.finger_half_width_m) {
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

}  // namespace

MotionHit CheckFreeSpaceMotions(const HybridAutomaton& a, const HandGeometry& hand,
                                const std::vector<Vector3d>& points_W, const core::Obb& object_W,
                                double step_m, double margin_m) {
  if (!(std::isfinite(step_m) && step_m >= 1e-4 && std::isfinite(margin_m) && margin_m >= 0.0)) {
    throw std::invalid_argument(
        "control::CheckFreeSpaceMotions: step_m must be >= 1e-4 and margin_m >= 0");
  }
  MotionHit result;
  const double reach = hand.knuckle_lateral_m + hand.proximal_length_m + hand.distal_length_m +
                       hand.finger_half_width_m + kPalmDepth_m;
  const std::vector<Isometry3d> ends = NominalEnds(a);
  double previous_q = a.modes.empty() ? 0.0 : a.modes.front().hand.proximal_rad;
  for (int m = 0; m < static_cast<int>(a.modes.size()); ++m) {
    const ControlMode& mode = a.modes[m];
    const Isometry3d& X_from = m == 0 ? a.X_WH_start : ends[static_cast<std::size_t>(m - 1)];
    const Isometry3d& X = ends[static_cast<std::size_t>(m)];
    const double q_mode =
        mode.hand.action == HandCommand::Action::kOpen ? mode.hand.proximal_rad : previous_q;
    if (MovesInFreeSpace(a, m)) {
      // The points near the motion, obstacles only.
      const Vector3d lo = X_from.translation().cwiseMin(X.translation()).array() - reach;
      const Vector3d hi = X_from.translation().cwiseMax(X.translation()).array() + reach;
      std::vector<Vector3d> near;
      for (const Vector3d& p : points_W) {
        if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any()) continue;
        if (object_W.Contains(p, margin_m)) continue;
        near.push_back(p);
      }
      const double distance = (X.translation() - X_from.translation()).norm();
      if (!(distance <= kMaxMotion_m)) {
        throw std::invalid_argument("control::CheckFreeSpaceMotions: mode '" + mode.name +
                                    "' moves the hand " + std::to_string(distance) +
                                    " m (more than " + std::to_string(kMaxMotion_m) +
                                    " m: not a motion of a robot arm)");
      }
      const Eigen::Quaterniond q_from(X_from.linear()), q_to(X.linear());
      const double angle = q_from.angularDistance(q_to);
      const int steps =
          std::max(1, static_cast<int>(std::ceil(std::max(distance / step_m, angle / 0.05))));
      for (const double q : {previous_q, q_mode}) {
        const HandShape shape(hand, q);
        for (int s = 0; s <= steps; ++s) {
          const double t = static_cast<double>(s) / steps;
          Isometry3d X_t = Isometry3d::Identity();
          X_t.linear() = q_from.slerp(t, q_to).toRotationMatrix();
          X_t.translation() = (1.0 - t) * X_from.translation() + t * X.translation();
          const Isometry3d X_HW = X_t.inverse();
          const Vector3d o = X_t.translation();
          const double r2 = shape.radius * shape.radius;
          for (const Vector3d& p : near) {
            if ((p - o).squaredNorm() > r2) continue;  // cheap: most points are far
            if (const char* part = PartAt(shape, hand, X_HW, p)) {
              result.hit = true;
              result.mode = mode.name;
              result.part = part;
              result.p_W = p;
              result.p_WH = X_t.translation();
              return result;
            }
          }
        }
      }
    }
    previous_q = q_mode;
  }
  return result;
}

CheckedAutomaton BuildCollisionFreeAutomaton(const planning::Plan& plan,
                                             const std::vector<ece::Ece>& eces,
                                             const core::Obb& object_W, const Vector3d& gravity_W,
                                             const Isometry3d& X_WH_start,
                                             const std::vector<Vector3d>& points_W,
                                             const AutomatonOptions& options) {
  const int count =
      static_cast<int>(GraspOrientations(plan, eces, object_W, gravity_W, X_WH_start).size());
  CheckedAutomaton result;
  for (int k = options.grasp_orientation; k < count || k == options.grasp_orientation; ++k) {
    AutomatonOptions o = options;
    o.grasp_orientation = k;
    HybridAutomaton a = BuildAutomaton(plan, eces, object_W, gravity_W, X_WH_start, o);
    const MotionHit hit = CheckFreeSpaceMotions(a, options.hand, points_W, object_W);
    if (!hit.hit) {
      result.automaton = std::move(a);
      result.orientation = k;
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

}  // namespace ecgrasp::control
