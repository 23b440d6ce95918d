#pragma once

#include <string>

#include "ecgrasp/io/camera_file.h"
#include "ecgrasp/scene/ground_truth.h"
#include "ecgrasp/scene/renderer.h"
#include "ecgrasp/scene/scene.h"

namespace ecgrasp::scene {

struct RenderSummary {
  int valid_pixels = 0;   ///< pixels with a depth measurement
  int object_pixels = 0;  ///< pixels that see the target object
  int faces = 0;
  int concave_edges = 0;
  int convex_edges = 0;
  double render_time_s = 0.0;
  double ground_truth_time_s = 0.0;
};

/// What RenderToDirectory's camera.json holds: the scene's camera with its pose in the world.
io::CameraFile CameraFileOf(const Scene& scene);
/// What its object.json holds: the target object box in the world frame.
io::ObjectFile ObjectFileOf(const Scene& scene);

/// Renders the scene and writes into `out_dir` (created if needed): depth.png (uint16, units of
/// depth_scale, 0 = invalid), labels.png (uint16 shape ids, see ground_truth.json "labels"),
/// boundaries.png (uint8 PixelBoundary), camera.json (with pose_world_camera), object.json
/// (target box in the world frame), robot_base.json (io::FormatPoseFile of X_WRobotBase) and
/// ground_truth.json.
/// @throws std::runtime_error naming the file that cannot be written.
RenderSummary RenderToDirectory(const Scene& scene, const std::string& out_dir);

}  // namespace ecgrasp::scene
