// libecgrasp_fcl: robot::OccupancyMap's OctoMap octree and FCL collision queries, a module that
// libecgrasp loads the first time a map of points is built (robot/occupancy_backend.h).

#include <memory>

#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <octomap/OcTree.h>

#include "robot/occupancy_backend.h"

namespace ecgrasp::robot::internal {
namespace {

struct Map {
  std::shared_ptr<const octomap::OcTree> octree;
  std::shared_ptr<fcl::OcTree<double>> geometry;
};

void* Create(const std::vector<Eigen::Vector3d>& points_W, double resolution_m,
             std::size_t* occupied_leaves) {
  auto tree = std::make_shared<octomap::OcTree>(resolution_m);
  for (const Eigen::Vector3d& p : points_W) {
    octomap::OcTreeKey key;
    // Outside the octree's range (±32768 leaves) a point cannot be stored: not an obstacle near
    // a robot either.
    if (!tree->coordToKeyChecked(
            octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()),
                             static_cast<float>(p.z())),
            key)) {
      continue;
    }
    tree->updateNode(key, true, /*lazy_eval=*/true);
  }
  tree->updateInnerOccupancy();
  tree->prune();
  *occupied_leaves = 0;
  for (auto it = tree->begin_leafs(); it != tree->end_leafs(); ++it) {
    if (tree->isNodeOccupied(*it)) ++*occupied_leaves;
  }
  auto* map = new Map;
  map->octree = tree;
  map->geometry = std::make_shared<fcl::OcTree<double>>(map->octree);
  return map;
}

void Destroy(void* map) { delete static_cast<Map*>(map); }

std::optional<Eigen::Vector3d> Collide(const void* map, ShapeKind kind,
                                       const Eigen::Vector3d& params,
                                       const Eigen::Isometry3d& X_WS) {
  std::shared_ptr<fcl::CollisionGeometry<double>> shape;
  switch (kind) {
    case ShapeKind::kBox:
      shape = std::make_shared<fcl::Box<double>>(2.0 * params);
      break;
    case ShapeKind::kCapsule:
      shape = std::make_shared<fcl::Capsule<double>>(params[0], params[1]);
      break;
    case ShapeKind::kCylinder:
      shape = std::make_shared<fcl::Cylinder<double>>(params[0], params[1]);
      break;
    case ShapeKind::kSphere:
      shape = std::make_shared<fcl::Sphere<double>>(params[0]);
      break;
  }
  fcl::CollisionObject<double> object(shape, X_WS);
  fcl::CollisionObject<double> octree(static_cast<const Map*>(map)->geometry,
                                      Eigen::Isometry3d::Identity());
  fcl::CollisionRequest<double> request(1, true);
  fcl::CollisionResult<double> result;
  fcl::collide(&object, &octree, request, result);
  if (!result.isCollision()) return std::nullopt;
  Eigen::Vector3d p = result.getContact(0).pos;
  if (!p.allFinite()) p = X_WS.translation();
  return p;
}

const OccupancyBackend kBackend = {&Create, &Destroy, &Collide};

}  // namespace
}  // namespace ecgrasp::robot::internal

extern "C" const ecgrasp::robot::internal::OccupancyBackend* ecgrasp_fcl_backend() {
  return &ecgrasp::robot::internal::kBackend;
}
