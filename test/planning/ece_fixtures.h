#pragma once

#include <random>

#include "../test_util.h"
#include "ecgrasp/ece/ece.h"

namespace ecgrasp::test {

inline ece::Ece MakeEce(int id, ece::EceKind kind, const Eigen::Vector3d& center,
                        const Eigen::Vector3d& half, const core::OrientationSet& orientations,
                        const core::Wrench& wrench, core::ContactModes modes) {
  ece::Ece e;
  e.id = id;
  e.kind = kind;
  e.obb = core::Obb::AxisAligned(center, half);
  e.orientations = orientations;
  e.wrench = wrench;
  e.modes = modes;
  return e;
}

/// A random ECE in a 1 m workspace: random box, random orientation cone, one of a few
/// wrenches, random non-empty modes; `level` picks the SO(3) grid.
inline ece::Ece RandomEce(std::mt19937_64& rng, int id, int level = core::So3Grid::kDefaultLevel) {
  std::uniform_int_distribution<int> kind(0, 5);
  std::uniform_int_distribution<int> modes(1, 7);
  std::uniform_int_distribution<int> wrench(0, 3);
  std::uniform_real_distribution<double> tol(0.2, 1.2);
  ece::Ece e;
  e.id = id;
  e.kind = static_cast<ece::EceKind>(kind(rng));
  e.obb = core::Obb(RandomVector(rng, -0.5, 0.5), RandomQuaternion(rng).toRotationMatrix(),
                    RandomVector(rng, 0.01, 0.2));
  e.orientations = core::OrientationSet::ApproachWithin(RandomVector(rng, -1, 1), tol(rng), level);
  const int w = wrench(rng);
  if (w > 0) e.wrench.force_N = 5.0 * Eigen::Vector3d::Unit(w - 1);
  e.modes = core::ContactModes::FromBits(static_cast<std::uint8_t>(modes(rng)));
  return e;
}

}  // namespace ecgrasp::test
