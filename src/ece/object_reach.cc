// Where the object can be (physics the geometric transition rule does not know): on its support
// or on a surface it can be pushed onto from there.
#include <cmath>

#include "ecgrasp/ece/extractors.h"

namespace ecgrasp::ece {
namespace {

// Height above the object's centre, along up, where the vertical through the centre meets the
// plane through c with normal n (n not horizontal).
double PlaneHeightAtObject(const Environment& env, const Eigen::Vector3d& n,
                           const Eigen::Vector3d& c) {
  const Eigen::Vector3d up = env.object_up_W();
  return n.dot(c - env.object_W.center()) / n.dot(up);
}

}  // namespace

bool ObjectCanReach(const Environment& env, int s, const EceParams& params) {
  if (s < 0 || s >= static_cast<int>(env.surfaces.size())) return false;
  const Surface& surface = env.surfaces[static_cast<size_t>(s)];
  if (surface.on_object) return false;
  const Eigen::Vector3d up = env.object_up_W();
  if (surface.normal_W.dot(up) < std::cos(params.support_max_tilt_rad)) return false;
  double support_height = -env.object_W.HalfExtentAlong(up);  // the box's lowest point
  if (env.object_support) {
    const Surface& support = env.surfaces[static_cast<size_t>(*env.object_support)];
    if (s == *env.object_support) return true;
    support_height = PlaneHeightAtObject(env, support.normal_W, support.centroid_W);
  }
  const double height = PlaneHeightAtObject(env, surface.normal_W, surface.centroid_W);
  return std::abs(height - support_height) <= params.support_max_step_m;
}

}  // namespace ecgrasp::ece
