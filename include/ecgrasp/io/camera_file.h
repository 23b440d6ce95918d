#pragma once

#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "ecgrasp/core/camera.h"
#include "ecgrasp/io/text_file.h"

namespace ecgrasp::io {

/// camera.json: {"width","height","fx","fy","cx","cy","depth_scale",
/// "pose_world_camera"?: {"translation","rotation_quat_wxyz"}}.
struct CameraFile {
  core::CameraIntrinsics intrinsics;
  std::optional<Eigen::Isometry3d> X_WC;
};

std::string FormatCameraFile(const CameraFile& camera);
/// @throws std::runtime_error naming the source and the field.
CameraFile ParseCameraFile(const std::string& json_text, const std::string& source);

/// `camera` as a program reading its camera.json gets it (FormatCameraFile, then
/// ParseCameraFile: the pose passes through a quaternion).
CameraFile ReadBack(const CameraFile& camera);

/// A ROS sensor_msgs/CameraInfo YAML (camera_calibration's format or a rostopic echo): width,
/// height and the 3×3 K as "K: [...]", "k: [...]" or "camera_matrix: ... data: [...]"; no
/// pose, depth_scale 0.001. Only these keys are read (no YAML library).
/// @throws std::runtime_error naming the source and the key.
CameraFile ParseCameraInfoYaml(const std::string& yaml_text, const std::string& source);

/// object.json: {"frame": "camera"|"world", "center", "rotation_quat_wxyz", "extents_m"}
/// (full sizes).
struct ObjectFile {
  std::string frame = "world";
  Eigen::Isometry3d X_FO = Eigen::Isometry3d::Identity();  ///< box pose in `frame`
  Eigen::Vector3d extents_m = Eigen::Vector3d::Zero();
};

std::string FormatObjectFile(const ObjectFile& object);
/// @throws std::runtime_error naming the source and the field.
ObjectFile ParseObjectFile(const std::string& json_text, const std::string& source);
/// `object` as a program reading its object.json gets it (the same round trip).
ObjectFile ReadBack(const ObjectFile& object);

}  // namespace ecgrasp::io
