#pragma once

// PCL interop: the organized cloud a ROS user holds (after pcl_conversions) as ecgrasp's depth
// image. Include this header only where you use PCL (it brings in PCL's point types; link PCL's
// common library yourself); the rest of ecgrasp's headers do not need PCL.

#include <optional>
#include <string>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "ecgrasp/core/camera.h"
#include "ecgrasp/perception/depth_image.h"

namespace ecgrasp::perception {

/// The depth image of an organized cloud in its camera's frame (x right, y down, z forward:
/// each point's z is the pixel's depth; NaN, infinite or z <= 0 points are invalid).
/// With `intrinsics` given, they must match the cloud's width and height. Without, fx, cx
/// (fy, cy) are fitted by least squares to x/z = (u − cx)/fx (y/z = (v − cy)/fy) over the
/// valid points, and the fit must explain them (RMS below 1e-4 in x/z, i.e. the cloud is a
/// pinhole projection); depth_scale is then 0.001. *source (if given) says which.
/// @throws std::invalid_argument if the cloud is not organized (height 1) or larger than
/// core::CameraIntrinsics allows, its size does not match the intrinsics, it has no valid point,
/// or (estimating) its points span fewer than two columns or rows or fit no pinhole camera.
DepthImage DepthFromOrganizedCloud(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                                   const std::optional<core::CameraIntrinsics>& intrinsics,
                                   IntrinsicsSource* source = nullptr);

}  // namespace ecgrasp::perception
