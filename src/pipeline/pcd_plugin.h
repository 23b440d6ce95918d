#pragma once

#include <string>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace ecgrasp::pipeline {

/// The largest PCD file read (1 GiB: an ascii 4096 x 4096 cloud of x y z).
inline constexpr std::size_t kMaxPcdFileBytes = std::size_t{1} << 30;

/// Reads an organized x y z PCD with PCL's PCDReader, through the libecgrasp_pcd module, loaded
/// on the first call from ECGRASP_PCD_MODULE if set, else from ecgrasp/libecgrasp_pcd.so beside
/// libecgrasp, else from the install prefix's library directory.
/// @throws std::runtime_error with one line naming the file: not a regular file of at most
/// kMaxPcdFileBytes, the module missing, not an organized PCD of 32-bit x, y, z, more than
/// core::CameraIntrinsics::kMaxPixels points, truncated or malformed.
pcl::PointCloud<pcl::PointXYZ> ReadOrganizedPcd(const std::string& path);

}  // namespace ecgrasp::pipeline
