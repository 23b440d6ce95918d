#pragma once

#include <string>

#include <Eigen/Core>

namespace ecgrasp::control {

/// What the automaton builder needs to know of the hand: where H sits on the palm, the palm
/// plate's size, and each finger as a planar two-link chain in its flexion plane. Defaults are
/// the BarrettHand BH-262 of data/urdf/bh262.urdf (../shared/robot-facts.md, sections 2.1-2.3);
/// test/control/hand_geometry_test.cc checks them against the URDF's forward kinematics.
///
/// A finger's flexion plane holds H's z axis: F3's is H's y-z plane on the +y side; F1's and
/// F2's are mirrored to -y at x = -/+ finger_offset_x_m (spread 0). In that plane "lateral" is
/// the distance from H's z axis (outward positive) and "depth" the distance beyond the palm
/// face along H's z (positive in front of the palm).
struct HandGeometry {
  /// H's origin on the palm link's z axis: the palm plate's face [m] (bh_palm collision box
  /// centre 0.07243 + half its 0.012 thickness ≈ 0.0785).
  double palm_face_offset_m = 0.0785;
  /// Half sizes of the palm plate along H's x and y [m].
  double palm_half_x_m = 0.038;
  double palm_half_y_m = 0.023;
  /// F1 and F2 sit at x = -/+ this (spread 0) [m].
  double finger_offset_x_m = 0.025;
  /// The proximal flexion axis: lateral 0.05 m, depth 0.0754 - 0.0785 m (behind the face).
  double knuckle_lateral_m = 0.05;
  double knuckle_depth_m = -0.0031;
  /// Link lengths: flexion axis to distal axis, distal axis to the fingertip centre [m].
  double proximal_length_m = 0.07;
  double distal_length_m = 0.05;
  /// The distal link's fixed bend relative to the proximal link [rad], and how much of the
  /// proximal angle the distal joint adds while coupled (BH-262: 1/3).
  double distal_prebend_rad = 0.7330383;
  double distal_coupling = 1.0 / 3.0;
  /// Radius of the fingertip cylinder [m] and half the finger's width across its flexion plane.
  double tip_radius_m = 0.0065;
  double finger_half_width_m = 0.012;
  /// Range of the proximal joint [rad].
  double max_proximal_rad = 2.443;

  /// (lateral, depth) of the fingertip centre at proximal angle q, coupled.
  Eigen::Vector2d TipAt(double proximal_rad) const;
  /// (lateral, depth) of the distal joint (the finger's outermost point for q < pi/2).
  Eigen::Vector2d DistalJointAt(double proximal_rad) const;
  /// How far beyond the palm face the finger reaches at q (fingertip depth + radius) [m].
  double ReachBeyondPalm(double proximal_rad) const;

  /// Every field finite and in range; otherwise *error names the field.
  bool IsValid(std::string* error = nullptr) const;
};

/// The pre-shape (proximal angle [rad], in steps of 0.01) that leaves the fingertips' inner
/// sides `gap_m` outside an object of half-width `object_half_width_m` along the closing axis:
/// the largest angle whose fingertips are that far out. 0 (fully open) when even that is too
/// narrow.
double CagingPreshape(const HandGeometry& hand, double object_half_width_m, double gap_m);

/// The smallest pre-shape whose fingertips reach `depth_m` beyond the palm face and whose
/// inner sides stay `gap_m` outside half-width `object_half_width_m`: the palm face then clears
/// an object `depth_m` tall while the fingertips slide on its support; -1 when no angle does
/// both.
double SlidingPreshape(const HandGeometry& hand, double object_half_width_m, double gap_m,
                       double depth_m);

}  // namespace ecgrasp::control
