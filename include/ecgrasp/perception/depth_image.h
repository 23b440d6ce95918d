#pragma once

#include <cstdint>
#include <vector>

#include "ecgrasp/core/camera.h"

namespace ecgrasp::perception {

/// A depth image in metres along the optical axis, row-major; NaN marks invalid pixels.
struct DepthImage {
  core::CameraIntrinsics intrinsics;
  std::vector<float> depth_m;

  int width() const { return intrinsics.width; }
  int height() const { return intrinsics.height; }
  float at(int u, int v) const { return depth_m[static_cast<size_t>(v) * intrinsics.width + u]; }

  /// From 16-bit units (value × intrinsics.depth_scale metres in double, rounded to float once,
  /// as a depth PNG is read; 0 = invalid).
  /// @throws std::invalid_argument if units.size() != width · height or the intrinsics are
  /// invalid.
  static DepthImage FromUnits(const core::CameraIntrinsics& intrinsics,
                              const std::vector<std::uint16_t>& units);
};

/// Where the intrinsics of a depth image made from a point cloud came from
/// (DepthFromOrganizedCloud, pipeline::LoadPlanInputsFromCloud).
enum class IntrinsicsSource { kGiven, kEstimatedFromCloud };

}  // namespace ecgrasp::perception
