#pragma once

#include <string>

#include "ecgrasp/core/so3_grid.h"

namespace ecgrasp::ece {

/// Parameters of the six extractors (Section IV of the paper). Hand sizes are the BarrettHand
/// BH-262's (../shared/robot-facts.md: palm plate 76 × 46 mm, finger A1 + A2 + A3 = 50 + 70 +
/// 50 mm); forces are the nominal contact wrenches the controllers will regulate.
struct EceParams {
  int so3_level = core::So3Grid::kDefaultLevel;
  /// Half the palm's size [m] and the reach of an open finger from the palm [m].
  double palm_half_size_m = 0.04;
  double finger_reach_m = 0.17;
  /// Caging closes across the object's longer side too when that side is at most this wide
  /// [m]: the BH-262's open fingertips are 0.3 m apart, the fingers then close 2.5 cm outside
  /// it.
  double max_caging_width_m = 0.25;
  /// Nominal contact force between hand and environment [N] and the edge-grasp torque [N·m]
  /// from fingers still on the surface while the palm has passed the edge.
  double contact_force_N = 5.0;
  double edge_torque_Nm = 0.5;
  /// Orientation sets: while sliding, the palm faces the surface within this angle, any yaw
  /// (the surface constrains the hand, not its pitch) [rad]; grasp and caging orientation sets
  /// around their nominal approach [rad]. Both exceed the 4608-cell grid's covering radius.
  double sliding_tolerance_rad = 0.8;
  double grasp_tolerance_rad = 0.6;
  /// Approach of wall and edge grasps: tilted from the support's −normal toward the wall /
  /// toward the open side of the edge by this angle [rad].
  double wall_approach_tilt_rad = 0.785;
  double edge_approach_tilt_rad = 0.52;
  /// A support is a segment whose normal is within this angle of "up" [rad].
  double support_max_tilt_rad = 0.35;
  /// The object can be pushed from its support onto a surface it can rest on whose plane, on
  /// the vertical through the object, is at most this far above or below the support's (a
  /// table seen in pieces, a mat; not a 3 cm keyboard or a book) [m]. Without a support seen
  /// under the object, the box's lowest point stands for it.
  double support_max_step_m = 0.015;
  /// Sliding: segments smaller than this are not slid on [m²]; slab half thickness [m] (palm
  /// positions from touching the surface, or the object, to a palm above it);
  /// inscribed-rectangle grid cell [m].
  double sliding_min_area_m2 = 0.01;
  double slab_half_thickness_m = 0.04;
  double rectangle_cell_m = 0.01;
  /// Wall grasps on concave edges whose free-space angle is in this range [rad] (the paper
  /// found ~90°–~140° to work).
  double wall_min_dihedral_rad = 1.40;  // 80°
  double wall_max_dihedral_rad = 2.53;  // 145°
  /// Edge grasps on convex edges whose material angle is in this range [rad].
  double edge_min_dihedral_rad = 1.05;  // 60°
  double edge_max_dihedral_rad = 2.10;  // 120°
  /// Visible free space: growth step, largest half extent, clearance to measurements [m], and
  /// the highest the default hand pose goes above the object's top (it takes the highest free
  /// point up to there, in steps of 2 cm) [m].
  /// The half extent is at most kMaxFreeSpaceSteps steps (the test points grow as its cube).
  double free_space_step_m = 0.02;
  double free_space_max_half_extent_m = 0.6;
  static constexpr int kMaxFreeSpaceSteps = 100;
  double free_space_margin_m = 0.01;
  double default_hand_height_m = 0.3;
  /// Side grasps, where the hand cannot come from above (under a shelf board or a cabinet):
  /// the palm-down hand needs the column above the object's top visibly free this high [m]
  /// (the BH-262's palm face to the WAM's wrist centre, 0.0785 + 0.06, plus the forearm's
  /// radius and the caging clearance); otherwise each vertical face of the object with
  /// visible free space in front of it gets a caging ECE and a surface grasp from the side
  /// (palm facing the face, fingers closing along the support), if the object is at least
  /// side_grasp_min_height_m tall: the side hand, pitched 0.2 rad down, holds its palm centre
  /// about 7 cm over the support (its lower fingertip, 5.6 cm below it, a finger gap over the
  /// support), and F3's fingertip, 2 cm below the palm centre, must still meet the object [m].
  double top_grasp_headroom_m = 0.22;
  double side_grasp_min_height_m = 0.055;

  /// Every field in range; otherwise *error names the field.
  bool IsValid(std::string* error = nullptr) const;
};

}  // namespace ecgrasp::ece
