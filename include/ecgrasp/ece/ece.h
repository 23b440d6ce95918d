#pragma once

#include <array>
#include <string_view>

#include "ecgrasp/core/contact_modes.h"
#include "ecgrasp/core/obb.h"
#include "ecgrasp/core/orientation_set.h"
#include "ecgrasp/core/wrench.h"

namespace ecgrasp::ece {

/// The six environmental-constraint exploitations of the paper's Section IV.
enum class EceKind {
  kPositioning,   ///< visually-constrained positioning (free space)
  kCaging,        ///< object-constrained caging (box pre-grasp)
  kSliding,       ///< surface-constrained sliding
  kSurfaceGrasp,  ///< surface-constrained grasp
  kWallGrasp,     ///< wall-constrained grasp (concave edge)
  kEdgeGrasp,     ///< edge-constrained grasp (convex edge)
};

inline constexpr std::array<EceKind, 6> kAllEceKinds = {
    EceKind::kPositioning,  EceKind::kCaging,    EceKind::kSliding,
    EceKind::kSurfaceGrasp, EceKind::kWallGrasp, EceKind::kEdgeGrasp};

/// JSON name: positioning, caging, sliding, surface_grasp, wall_grasp, edge_grasp.
std::string_view ToString(EceKind kind);
/// @throws std::invalid_argument for any other name.
EceKind EceKindFromString(std::string_view name);

/// One environmental-constraint exploitation, X̃_ECE(obb, R, C, w) of the paper's eq. (1).
/// Every quantity is in the world frame W.
struct Ece {
  int id = 0;
  EceKind kind = EceKind::kPositioning;
  /// Hand (palm) positions p_WH [m].
  core::Obb obb;
  /// Hand orientations R_WH.
  core::OrientationSet orientations;
  /// Wrench the environment exerts on the hand inside this ECE.
  core::Wrench wrench;
  /// Object–hand relations.
  core::ContactModes modes;

  /// True iff grasped ∈ C: a goal of the plan search.
  bool is_goal() const { return modes.Contains(core::ContactMode::kGrasped); }
  /// True iff the hand pose (p_WH, R_WH) is inside this ECE: p in obb, nearest cell of R in
  /// orientations.
  bool ContainsPose(const Eigen::Isometry3d& X_WH) const;
};

}  // namespace ecgrasp::ece
