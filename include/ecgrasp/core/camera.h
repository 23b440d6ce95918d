#pragma once

#include <cmath>
#include <cstddef>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ecgrasp::core {

/// Pinhole intrinsics of a depth camera. Camera frame C: x right, y down, z forward (optical
/// axis); pixel (u, v) has its center at integer coordinates, u along x, v along y.
struct CameraIntrinsics {
  int width = 0;    ///< [px]
  int height = 0;   ///< [px]
  double fx = 0.0;  ///< [px]
  double fy = 0.0;  ///< [px]
  double cx = 0.0;  ///< [px]
  double cy = 0.0;  ///< [px]
  /// Metres per unit of a 16-bit depth image (0.001: millimetres).
  double depth_scale = 0.001;

  /// The largest image the library handles: kMaxSide_px a side and kMaxPixels in all
  /// (4096 x 4096; depth sensors give at most a few megapixels).
  static constexpr int kMaxSide_px = 8192;
  static constexpr long long kMaxPixels = 4096LL * 4096LL;

  /// True iff sizes are positive and within kMaxSide_px and kMaxPixels, focal lengths
  /// positive, finite and at most 1e6 px, the principal point within one image size of the
  /// image (|cx - width / 2| <= 1.5 width, likewise cy) and depth_scale in (0, 10] m; otherwise
  /// *error (if given) says which field is wrong.
  bool IsValid(std::string* error = nullptr) const;

  /// Unit-less ray direction (x, y, 1) of pixel (u, v) in C.
  Eigen::Vector3d Ray(double u, double v) const {
    return Eigen::Vector3d((u - cx) / fx, (v - cy) / fy, 1.0);
  }
  /// The pixel (u, v) where p_C projects; nullopt when p_C is not in front of the camera.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_C) const {
    if (!(p_C.z() > 1e-9)) return std::nullopt;
    return Eigen::Vector2d(fx * p_C.x() / p_C.z() + cx, fy * p_C.y() / p_C.z() + cy);
  }
  /// The pixel (column, row) whose centre is nearest to where p_C projects; nullopt when p_C
  /// is not in front of the camera or the pixel is outside the image.
  std::optional<Eigen::Vector2i> PixelOf(const Eigen::Vector3d& p_C) const {
    const std::optional<Eigen::Vector2d> uv = Project(p_C);
    if (!uv || !uv->allFinite()) return std::nullopt;
    const double u = std::round((*uv)[0]);
    const double v = std::round((*uv)[1]);
    if (u < 0.0 || v < 0.0 || u >= width || v >= height) return std::nullopt;
    return Eigen::Vector2i(static_cast<int>(u), static_cast<int>(v));
  }
  /// Row-major index of pixel (column, row) in a width x height image.
  std::size_t IndexOf(const Eigen::Vector2i& pixel) const {
    return static_cast<std::size_t>(pixel.y()) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(pixel.x());
  }
};

}  // namespace ecgrasp::core
