#include "ecgrasp/ece/ece.h"

#include <stdexcept>
#include <string>

#include "ecgrasp/core/check.h"

namespace ecgrasp::ece {
namespace {

constexpr std::array<std::string_view, 6> kKindNames = {
    "positioning", "caging", "sliding", "surface_grasp", "wall_grasp", "edge_grasp"};

}  // namespace

std::string_view ToString(EceKind kind) { return kKindNames[static_cast<size_t>(kind)]; }

EceKind EceKindFromString(std::string_view name) {
  for (size_t i = 0; i < kKindNames.size(); ++i) {
    if (kKindNames[i] == name) return static_cast<EceKind>(i);
  }
  throw std::invalid_argument("unknown ECE kind \"" + std::string(name) +
                              "\" (expected positioning, caging, sliding, surface_grasp, "
                              "wall_grasp or edge_grasp)");
}

bool Ece::ContainsPose(const Eigen::Isometry3d& X_WH) const {
  return obb.Contains(X_WH.translation()) &&
         orientations.ContainsRotation(Eigen::Quaterniond(X_WH.linear()));
}

}  // namespace ecgrasp::ece
