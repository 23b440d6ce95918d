#include "ecgrasp/ece/ece_params.h"

#include <cmath>

namespace ecgrasp::ece {

bool EceParams::IsValid(std::string* error) const {
  auto fail = [error](const char* what) {
    if (error != nullptr) *error = what;
    return false;
  };
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (so3_level < core::So3Grid::kMinLevel || so3_level > core::So3Grid::kMaxLevel) {
    return fail("so3_level must be 0..3");
  }
  if (!positive(palm_half_size_m)) return fail("palm_half_size_m must be > 0");
  if (!positive(finger_reach_m)) return fail("finger_reach_m must be > 0");
  if (!positive(contact_force_N)) return fail("contact_force_N must be > 0");
  if (!positive(edge_torque_Nm)) return fail("edge_torque_Nm must be > 0");
  for (double t : {sliding_tolerance_rad, grasp_tolerance_rad}) {
    if (!(t >= 0.0 && t <= M_PI)) return fail("orientation tolerances must be in [0, pi]");
  }
  if (!(support_max_tilt_rad > 0.0 && support_max_tilt_rad < M_PI_2)) {
    return fail("support_max_tilt_rad must be in (0, pi/2)");
  }
  if (!positive(rectangle_cell_m) || !positive(slab_half_thickness_m)) {
    return fail("rectangle_cell_m and slab_half_thickness_m must be > 0");
  }
  if (!(wall_min_dihedral_rad < wall_max_dihedral_rad)) {
    return fail("wall_min_dihedral_rad must be < wall_max_dihedral_rad");
  }
  if (!(edge_min_dihedral_rad < edge_max_dihedral_rad)) {
    return fail("edge_min_dihedral_rad must be < edge_max_dihedral_rad");
  }
  if (!positive(free_space_step_m) || !positive(free_space_max_half_extent_m)) {
    return fail("free_space_step_m and free_space_max_half_extent_m must be > 0");
  }
  if (!(free_space_margin_m >= 0.0 && std::isfinite(free_space_margin_m))) {
    return fail("free_space_margin_m must be >= 0");
  }
  if (!(default_hand_height_m >= 0.06 && default_hand_height_m <= 2.0)) {
    return fail("default_hand_height_m must be in [0.06, 2] m");
  }
  return true;
}

}  // namespace ecgrasp::ece
