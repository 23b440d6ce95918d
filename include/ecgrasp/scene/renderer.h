#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "ecgrasp/scene/scene.h"

namespace ecgrasp::scene {

/// Per-pixel classes of the boundary image (boundaries.png).
enum class PixelBoundary : std::uint8_t {
  kNone = 0,
  kOccluding = 1,        ///< near side of a depth discontinuity (|Δz| > 2 % of z, or background)
  kOccluded = 2,         ///< far side of a depth discontinuity: where shadow edges appear
  kProjectorShadow = 3,  ///< surface seen by the camera but not by the projector: invalid depth
};

/// One rendered frame, row-major, width × height.
struct RenderedFrame {
  core::CameraIntrinsics intrinsics;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  /// Measured depth in units of intrinsics.depth_scale; 0 = invalid (depth.png).
  std::vector<std::uint16_t> depth;
  /// Exact depth z along the optical axis [m] of the first surface hit; NaN where the ray hits
  /// nothing. Not affected by the sensor model.
  std::vector<float> true_depth_m;
  /// Which shape each pixel sees: 0 nothing, i + 1 for scene.primitives[i], and
  /// primitives.size() + 1 for the target object (labels.png).
  std::vector<std::uint16_t> labels;
  /// Global face index of the surface hit (see SceneFaces), −1 for none.
  std::vector<std::int32_t> faces;
  /// PixelBoundary per pixel (boundaries.png).
  std::vector<std::uint8_t> boundaries;

  int width() const { return intrinsics.width; }
  int height() const { return intrinsics.height; }
};

/// Ray casts the scene (primitives and target object) from scene.camera and applies
/// scene.sensor (unless ideal), with noise drawn from a generator seeded by scene.seed, so the
/// same scene gives byte-identical frames. Projector shadows are exact: a second ray from the
/// projector to each surface point, invalid when any shape blocks it.
RenderedFrame Render(const Scene& scene);

/// What the camera sees without a sensor: per pixel the exact depth z [m] (NaN for nothing),
/// the shape (labels as in RenderedFrame) and its outward unit normal in W (zero for nothing).
struct SurfaceImage {
  core::CameraIntrinsics intrinsics;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  std::vector<float> true_depth_m;
  std::vector<std::uint16_t> labels;
  std::vector<Eigen::Vector3f> normal_W;
};

/// The first pass of Render alone (no projector, no noise): for pictures, e.g. a simulated
/// execution's frames. Same depth and labels as Render's true_depth_m and labels.
SurfaceImage RenderSurfaces(const Scene& scene);

/// The shapes of a scene as the renderer sees them: primitives then the object.
/// Faces are numbered globally: box faces +x, −x, +y, −y, +z, −z of its frame; cylinder
/// side, top (+z) cap, bottom cap; plane one face.
struct SceneFace {
  int shape = 0;       ///< index into primitives, or primitives.size() for the object
  int local_face = 0;  ///< index within the shape
  bool planar = true;  ///< false for a cylinder side
  Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();  ///< outward, for planar faces
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  /// Half-axis vectors of a rectangular face in W (zero for an unbounded plane direction);
  /// for a cap, axis_u.norm() is the radius.
  Eigen::Vector3d axis_u_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_v_W = Eigen::Vector3d::Zero();
  bool disc = false;       ///< a cylinder cap
  bool unbounded = false;  ///< a plane with a zero extent
};
std::vector<SceneFace> SceneFaces(const Scene& scene);

}  // namespace ecgrasp::scene
