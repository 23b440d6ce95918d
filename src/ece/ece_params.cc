#include "ecgrasp/ece/ece_params.h"

#include <cmath>
#include <sstream>
#include <string>

#include "../core/validity.h"

namespace ecgrasp::ece {

bool EceParams::IsValid(std::string* error) const {
  using core::internal::InRange;
  using core::internal::Invalid;
  // Every field is bounded on both sides: what a robot hand and a room can be.
  if (so3_level < core::So3Grid::kMinLevel || so3_level > core::So3Grid::kMaxLevel) {
    return Invalid(error, "so3_level must be 0..3");
  }
  const struct {
    const char* name;
    double value, lo, hi;
    bool open_lo;
  } ranges[] = {
      {"palm_half_size_m", palm_half_size_m, 0.0, 0.5, true},
      {"finger_reach_m", finger_reach_m, 0.0, 1.0, true},
      {"max_caging_width_m", max_caging_width_m, 0.0, 2.0, false},
      {"contact_force_N", contact_force_N, 0.0, 1000.0, true},
      {"edge_torque_Nm", edge_torque_Nm, 0.0, 100.0, true},
      {"sliding_tolerance_rad", sliding_tolerance_rad, 0.0, M_PI, false},
      {"grasp_tolerance_rad", grasp_tolerance_rad, 0.0, M_PI, false},
      {"wall_approach_tilt_rad", wall_approach_tilt_rad, 0.0, M_PI_2, false},
      {"edge_approach_tilt_rad", edge_approach_tilt_rad, 0.0, M_PI_2, false},
      {"support_max_step_m", support_max_step_m, 0.0, 1.0, false},
      {"sliding_min_area_m2", sliding_min_area_m2, 0.0, 100.0, false},
      {"slab_half_thickness_m", slab_half_thickness_m, 0.0, 1.0, true},
      {"rectangle_cell_m", rectangle_cell_m, 0.001, 1.0, false},
      {"wall_min_dihedral_rad", wall_min_dihedral_rad, 0.0, M_PI, false},
      {"wall_max_dihedral_rad", wall_max_dihedral_rad, 0.0, M_PI, false},
      {"edge_min_dihedral_rad", edge_min_dihedral_rad, 0.0, M_PI, false},
      {"edge_max_dihedral_rad", edge_max_dihedral_rad, 0.0, M_PI, false},
      {"free_space_step_m", free_space_step_m, 0.001, 1.0, false},
      {"free_space_max_half_extent_m", free_space_max_half_extent_m, 0.0, 10.0, true},
      {"free_space_margin_m", free_space_margin_m, 0.0, 1.0, false},
      {"default_hand_height_m", default_hand_height_m, 0.06, 2.0, false},
      {"top_grasp_headroom_m", top_grasp_headroom_m, 0.0, 2.0, false},
      {"side_grasp_min_height_m", side_grasp_min_height_m, 0.0, 1.0, false},
  };
  for (const auto& r : ranges) {
    if (!InRange(r.value, r.lo, r.hi) || (r.open_lo && r.value == r.lo)) {
      std::ostringstream what;
      what << r.name << " must be in " << (r.open_lo ? "(" : "[") << r.lo << ", " << r.hi << "]";
      return Invalid(error, what.str());
    }
  }
  if (!(support_max_tilt_rad > 0.0 && support_max_tilt_rad < M_PI_2)) {
    return Invalid(error, "support_max_tilt_rad must be in (0, pi/2)");
  }
  if (!(wall_min_dihedral_rad < wall_max_dihedral_rad)) {
    return Invalid(error, "wall_min_dihedral_rad must be < wall_max_dihedral_rad");
  }
  if (!(edge_min_dihedral_rad < edge_max_dihedral_rad)) {
    return Invalid(error, "edge_min_dihedral_rad must be < edge_max_dihedral_rad");
  }
  // The box's points grow as the cube of the steps: 100 each way is 8 million at most.
  if (free_space_max_half_extent_m > kMaxFreeSpaceSteps * free_space_step_m) {
    return Invalid(error, "free_space_max_half_extent_m must be at most " +
                              std::to_string(kMaxFreeSpaceSteps) + " free_space_step_m");
  }
  return true;
}

}  // namespace ecgrasp::ece
