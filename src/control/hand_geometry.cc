#include "ecgrasp/control/hand_geometry.h"

#include <cmath>

namespace ecgrasp::control {
namespace {

constexpr double kPreshapeStep_rad = 0.01;

Eigen::Vector2d Direction(double angle) { return {std::cos(angle), std::sin(angle)}; }

}  // namespace

Eigen::Vector2d HandGeometry::DistalJointAt(double proximal_rad) const {
  return Eigen::Vector2d(knuckle_lateral_m, knuckle_depth_m) +
         proximal_length_m * Direction(proximal_rad);
}

Eigen::Vector2d HandGeometry::TipAt(double proximal_rad) const {
  // The distal link is bent inward (toward more depth, then back toward the axis) by its
  // pre-bend plus the coupled share of the proximal angle.
  const double distal_angle = proximal_rad + distal_prebend_rad + distal_coupling * proximal_rad;
  return DistalJointAt(proximal_rad) + distal_length_m * Direction(distal_angle);
}

double HandGeometry::ReachBeyondPalm(double proximal_rad) const {
  return TipAt(proximal_rad).y() + tip_radius_m;
}

bool HandGeometry::IsValid(std::string* error) const {
  std::string message;
  auto check = [&message](double value, const char* name, bool positive) {
    if (message.empty() && !(std::isfinite(value) && (positive ? value > 0.0 : true))) {
      message = std::string(name) + (positive ? " must be a finite number > 0" : " must be finite");
    }
  };
  check(palm_face_offset_m, "palm_face_offset_m", false);
  check(palm_half_x_m, "palm_half_x_m", true);
  check(palm_half_y_m, "palm_half_y_m", true);
  check(finger_offset_x_m, "finger_offset_x_m", false);
  check(knuckle_lateral_m, "knuckle_lateral_m", true);
  check(knuckle_depth_m, "knuckle_depth_m", false);
  check(proximal_length_m, "proximal_length_m", true);
  check(distal_length_m, "distal_length_m", true);
  check(distal_prebend_rad, "distal_prebend_rad", false);
  check(distal_coupling, "distal_coupling", false);
  check(tip_radius_m, "tip_radius_m", true);
  check(finger_half_width_m, "finger_half_width_m", true);
  check(max_proximal_rad, "max_proximal_rad", true);
  if (error != nullptr) *error = message;
  return message.empty();
}

double CagingPreshape(const HandGeometry& hand, double object_half_width_m, double gap_m) {
  double best = 0.0;
  for (double q = 0.0; q <= hand.max_proximal_rad; q += kPreshapeStep_rad) {
    if (hand.TipAt(q).x() - hand.tip_radius_m < object_half_width_m + gap_m) break;
    best = q;
  }
  return best;
}

double SlidingPreshape(const HandGeometry& hand, double object_half_width_m, double gap_m,
                       double depth_m) {
  for (double q = 0.0; q <= hand.max_proximal_rad; q += kPreshapeStep_rad) {
    if (hand.TipAt(q).x() - hand.tip_radius_m < object_half_width_m + gap_m) return -1.0;
    if (hand.ReachBeyondPalm(q) >= depth_m) return q;
  }
  return -1.0;
}

}  // namespace ecgrasp::control
