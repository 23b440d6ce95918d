#include "ecgrasp/ece/ece_params.h"

#include <cmath>
#include <string>

#include "../core/validity.h"

namespace ecgrasp::ece {

bool EceParams::IsValid(std::string* error) const {
  using core::internal::Invalid;
  using core::internal::Positive;
  if (so3_level < core::So3Grid::kMinLevel || so3_level > core::So3Grid::kMaxLevel) {
    return Invalid(error, "so3_level must be 0..3");
  }
  if (!Positive(palm_half_size_m)) return Invalid(error, "palm_half_size_m must be > 0");
  if (!Positive(finger_reach_m)) return Invalid(error, "finger_reach_m must be > 0");
  if (!(max_caging_width_m >= 0.0 && std::isfinite(max_caging_width_m))) {
    return Invalid(error, "max_caging_width_m must be >= 0");
  }
  if (!Positive(contact_force_N)) return Invalid(error, "contact_force_N must be > 0");
  if (!Positive(edge_torque_Nm)) return Invalid(error, "edge_torque_Nm must be > 0");
  for (double t : {sliding_tolerance_rad, grasp_tolerance_rad}) {
    if (!(t >= 0.0 && t <= M_PI))
      return Invalid(error, "orientation tolerances must be in [0, pi]");
  }
  if (!(support_max_tilt_rad > 0.0 && support_max_tilt_rad < M_PI_2)) {
    return Invalid(error, "support_max_tilt_rad must be in (0, pi/2)");
  }
  if (!Positive(rectangle_cell_m) || !Positive(slab_half_thickness_m)) {
    return Invalid(error, "rectangle_cell_m and slab_half_thickness_m must be > 0");
  }
  if (!(wall_min_dihedral_rad < wall_max_dihedral_rad)) {
    return Invalid(error, "wall_min_dihedral_rad must be < wall_max_dihedral_rad");
  }
  if (!(edge_min_dihedral_rad < edge_max_dihedral_rad)) {
    return Invalid(error, "edge_min_dihedral_rad must be < edge_max_dihedral_rad");
  }
  if (!Positive(free_space_step_m) || !Positive(free_space_max_half_extent_m)) {
    return Invalid(error, "free_space_step_m and free_space_max_half_extent_m must be > 0");
  }
  // The box's points grow as the cube of the steps: 100 each way is 8 million at most.
  if (free_space_max_half_extent_m > kMaxFreeSpaceSteps * free_space_step_m) {
    return Invalid(error, "free_space_max_half_extent_m must be at most " +
                              std::to_string(kMaxFreeSpaceSteps) + " free_space_step_m");
  }
  if (!(free_space_margin_m >= 0.0 && std::isfinite(free_space_margin_m))) {
    return Invalid(error, "free_space_margin_m must be >= 0");
  }
  if (!(default_hand_height_m >= 0.06 && default_hand_height_m <= 2.0)) {
    return Invalid(error, "default_hand_height_m must be in [0.06, 2] m");
  }
  return true;
}

}  // namespace ecgrasp::ece
