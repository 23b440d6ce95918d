#pragma once

// A depth image back-projected through its intrinsics: the organized cloud a ROS user holds
// (camera frame, x right, y down, z forward; NaN where the depth is invalid).

#include <cmath>
#include <cstdint>
#include <limits>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "ecgrasp/perception/depth_image.h"

namespace ecgrasp::test {

inline pcl::PointCloud<pcl::PointXYZ> CloudOf(const perception::DepthImage& depth) {
  const core::CameraIntrinsics& k = depth.intrinsics;
  pcl::PointCloud<pcl::PointXYZ> cloud(static_cast<std::uint32_t>(k.width),
                                       static_cast<std::uint32_t>(k.height));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const float z = depth.at(u, v);
      pcl::PointXYZ& p = cloud.at(static_cast<std::size_t>(u), static_cast<std::size_t>(v));
      if (!std::isfinite(z)) {
        p = pcl::PointXYZ(nan, nan, nan);
        continue;
      }
      p = pcl::PointXYZ(static_cast<float>((u - k.cx) / k.fx * z),
                        static_cast<float>((v - k.cy) / k.fy * z), z);
    }
  }
  return cloud;
}

}  // namespace ecgrasp::test
