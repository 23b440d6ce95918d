#pragma once

// robot::OccupancyMap's octree (OctoMap) and its collision queries (FCL), in a module of their
// own, libecgrasp_fcl.so (src/fcl_backend): linked, FCL's ~29 000 symbol relocations were most
// of the dynamic loader's work at every process start, though only collision checks use them.

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

namespace ecgrasp::robot::internal {

/// The shapes OccupancyMap collides: a box (params: half extents), a capsule (radius, length
/// along z), a cylinder (radius, length along z), a sphere (radius), each at a pose X_WS.
enum class ShapeKind { kBox, kCapsule, kCylinder, kSphere };

struct OccupancyBackend {
  /// A pruned octree of `resolution_m` leaves holding the (finite) points within the octree's
  /// range; *occupied_leaves its occupied leaves. Free it with destroy.
  void* (*create)(const std::vector<Eigen::Vector3d>& points_W, double resolution_m,
                  std::size_t* occupied_leaves);
  void (*destroy)(void* map);
  /// FCL's first contact of the shape with the octree, or nothing.
  std::optional<Eigen::Vector3d> (*collide)(const void* map, ShapeKind kind,
                                            const Eigen::Vector3d& params,
                                            const Eigen::Isometry3d& X_WS);
};

/// The backend, loaded on the first call (from $ECGRASP_FCL_MODULE, else ecgrasp/ beside
/// libecgrasp, else the install prefix). @throws std::runtime_error if it cannot be loaded.
const OccupancyBackend& LoadOccupancyBackend();

}  // namespace ecgrasp::robot::internal

/// The module's one entry point.
extern "C" const ecgrasp::robot::internal::OccupancyBackend* ecgrasp_fcl_backend();
