#include "ecgrasp/perception/pcl_cloud.h"

#include <cmath>
#include <limits>
#include <string>

#include "ecgrasp/core/check.h"

namespace ecgrasp::perception {
namespace {

bool Valid(const pcl::PointXYZ& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && p.z > 0.0f;
}

// Least-squares line t = a·s + b through (s, t) sums; false if s takes one value only.
struct LineFit {
  double n = 0, s = 0, t = 0, ss = 0, st = 0, tt = 0;
  void Add(double si, double ti) {
    n += 1;
    s += si;
    t += ti;
    ss += si * si;
    st += si * ti;
    tt += ti * ti;
  }
  bool Solve(double* a, double* b, double* rms) const {
    const double det = n * ss - s * s;
    if (!(det > 1e-9 * n * n)) return false;
    *a = (n * st - s * t) / det;
    *b = (t - *a * s) / n;
    // Residual sum of squares from the sums: Σ(t − a s − b)².
    const double rss = tt - 2 * *a * st - 2 * *b * t + *a * *a * ss + 2 * *a * *b * s + n * *b * *b;
    *rms = std::sqrt(std::max(0.0, rss) / n);
    return true;
  }
};

}  // namespace

DepthImage DepthFromOrganizedCloud(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                                   const std::optional<core::CameraIntrinsics>& intrinsics,
                                   IntrinsicsSource* source) {
  const long long width = cloud.width, height = cloud.height;
  ECGRASP_THROW_UNLESS(cloud.isOrganized() && width >= 2,
                       "DepthFromOrganizedCloud: the cloud is not organized (width "
                           << width << ", height " << height << "): it needs its image grid");
  ECGRASP_THROW_UNLESS(width <= core::CameraIntrinsics::kMaxSide_px &&
                           height <= core::CameraIntrinsics::kMaxSide_px &&
                           width * height <= core::CameraIntrinsics::kMaxPixels,
                       "DepthFromOrganizedCloud: a " << width << "x" << height
                                                     << " cloud is larger than 4096 x 4096");
  ECGRASP_THROW_UNLESS(static_cast<long long>(cloud.size()) == width * height,
                       "DepthFromOrganizedCloud: " << cloud.size() << " points for a " << width
                                                   << "x" << height << " cloud");
  DepthImage depth;
  depth.depth_m.assign(cloud.size(), std::numeric_limits<float>::quiet_NaN());
  LineFit fit_u, fit_v;
  int valid = 0;
  for (long long v = 0; v < height; ++v) {
    for (long long u = 0; u < width; ++u) {
      const pcl::PointXYZ& p = cloud.points[static_cast<std::size_t>(v * width + u)];
      if (!Valid(p)) continue;
      ++valid;
      depth.depth_m[static_cast<std::size_t>(v * width + u)] = p.z;
      fit_u.Add(static_cast<double>(u), static_cast<double>(p.x) / p.z);
      fit_v.Add(static_cast<double>(v), static_cast<double>(p.y) / p.z);
    }
  }
  ECGRASP_THROW_UNLESS(valid > 0, "DepthFromOrganizedCloud: the cloud has no valid point");
  if (intrinsics) {
    std::string error;
    ECGRASP_THROW_UNLESS(intrinsics->IsValid(&error),
                         "DepthFromOrganizedCloud: intrinsics: " << error);
    ECGRASP_THROW_UNLESS(intrinsics->width == width && intrinsics->height == height,
                         "DepthFromOrganizedCloud: the cloud is "
                             << width << "x" << height << " but the intrinsics say "
                             << intrinsics->width << "x" << intrinsics->height);
    depth.intrinsics = *intrinsics;
    if (source != nullptr) *source = IntrinsicsSource::kGiven;
    return depth;
  }
  double a_u = 0, b_u = 0, rms_u = 0, a_v = 0, b_v = 0, rms_v = 0;
  ECGRASP_THROW_UNLESS(fit_u.Solve(&a_u, &b_u, &rms_u) && fit_v.Solve(&a_v, &b_v, &rms_v),
                       "DepthFromOrganizedCloud: the valid points span fewer than two columns "
                       "or rows: no intrinsics can be estimated (give them)");
  ECGRASP_THROW_UNLESS(rms_u < 1e-4 && rms_v < 1e-4 && a_u > 0.0 && a_v > 0.0,
                       "DepthFromOrganizedCloud: the points fit no pinhole camera (RMS "
                           << rms_u << ", " << rms_v
                           << " in x/z, y/z): give the intrinsics, or the cloud is not in "
                              "its camera's frame");
  core::CameraIntrinsics k;
  k.width = static_cast<int>(width);
  k.height = static_cast<int>(height);
  k.fx = 1.0 / a_u;
  k.cx = -b_u / a_u;
  k.fy = 1.0 / a_v;
  k.cy = -b_v / a_v;
  k.depth_scale = 0.001;
  std::string error;
  ECGRASP_THROW_UNLESS(k.IsValid(&error),
                       "DepthFromOrganizedCloud: the estimated intrinsics are invalid: " << error);
  depth.intrinsics = k;
  if (source != nullptr) *source = IntrinsicsSource::kEstimatedFromCloud;
  return depth;
}

}  // namespace ecgrasp::perception
