#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ecgrasp/control/build_automaton.h"
#include "ecgrasp/core/obb.h"
#include "ecgrasp/ece/ece.h"
#include "ecgrasp/ece/ece_params.h"
#include "ecgrasp/ece/environment.h"
#include "ecgrasp/io/camera_file.h"
#include "ecgrasp/io/plan_file.h"
#include "ecgrasp/perception/depth_image.h"
#include "ecgrasp/perception/perception_params.h"
#include "ecgrasp/planning/planner.h"

namespace ecgrasp::pipeline {

/// Where the robot stands: its URDF and the pose of its base in W (the world frame of the
/// camera pose). With it, the default start pose and CheckPlanCollisions check the arm as well
/// as the hand.
struct RobotPlacement {
  std::string urdf_path;
  Eigen::Isometry3d X_WBase = Eigen::Isometry3d::Identity();
};

/// Everything ecgrasp-plan reads, loaded and validated.
struct PlanInputs {
  perception::DepthImage depth;
  /// X_WC when camera.json gives pose_world_camera.
  std::optional<Eigen::Isometry3d> X_WC;
  /// The object box, in the camera frame when object_in_camera_frame, else in W.
  core::Obb object;
  bool object_in_camera_frame = false;
  /// The current hand pose X_WH (in W); default: above the object, palm down.
  std::optional<Eigen::Isometry3d> X_WH;
  /// The robot, when known (needs X_WC): see RobotPlacement.
  std::optional<RobotPlacement> robot;
};

/// Loads depth (16-bit PNG, or a 32-bit float image in metres), camera.json (or a ROS
/// camera_info YAML) and object.json. `depth_scale` overrides camera.json's when given.
/// @throws std::runtime_error with one line naming the file and the problem: missing file,
/// 8-bit or colour PNG, size mismatch with the intrinsics, non-finite or negative intrinsics,
/// an object box behind the camera or outside the image, an empty or all-invalid depth image.
PlanInputs LoadPlanInputs(const std::string& depth_path, const std::string& camera_path,
                          const std::string& object_path, std::optional<double> depth_scale,
                          const std::optional<std::string>& hand_pose_path);

/// LoadPlanInputs from memory (the Python module's path): `depth` (its size must be the
/// camera's; its intrinsics are replaced by the camera's), the camera and the object as parsed
/// from camera.json / object.json; `*_source` name them in messages. @throws std::runtime_error
/// as LoadPlanInputs, naming the source and the field.
PlanInputs MakePlanInputs(perception::DepthImage depth, const io::CameraFile& camera,
                          const io::ObjectFile& object, const std::string& camera_source,
                          const std::string& object_source);

/// Like LoadPlanInputs, with the depth from an organized PCD file (ascii, binary or
/// binary_compressed; 32-bit float x, y, z in metres, read with PCL's PCDReader; PCL's io
/// library is loaded on the first call, see README) instead of a depth image. The points are in
/// the camera's frame (x right, y down, z forward) unless the PCD's VIEWPOINT is not the
/// identity: then they are in the frame the VIEWPOINT places the camera in, which becomes the
/// world frame (X_WC; pose_world_camera in camera_path must then agree). The intrinsics come
/// from camera_path when given (its size must match the cloud's), else are fitted to the points
/// (perception::DepthFromOrganizedCloud); *source (if given) says which.
/// @throws std::runtime_error with one line naming the file, as LoadPlanInputs, and for a PCD
/// that is not organized, lacks 32-bit float x, y or z, is truncated or malformed, or fits no
/// pinhole camera.
PlanInputs LoadPlanInputsFromCloud(const std::string& cloud_path,
                                   const std::optional<std::string>& camera_path,
                                   const std::string& object_path,
                                   const std::optional<std::string>& hand_pose_path,
                                   perception::IntrinsicsSource* source = nullptr);

struct PipelineParams {
  perception::PerceptionParams perception;
  ece::EceParams eces;
  planning::PlanSearchOptions search;
};

/// JSON of the parameters ({"perception": {...}, "eces": {...}, "search": {...}}), and its
/// reader (fields not given keep their defaults; unknown fields are errors naming them).
std::string FormatPipelineParams(const PipelineParams& params);
PipelineParams ParsePipelineParams(const std::string& json_text, const std::string& source);

struct PlanResult {
  std::shared_ptr<const perception::SceneFeatures> features;
  ece::Environment environment;  ///< points into *features
  std::vector<ece::Ece> eces;
  planning::PlannerResult planner;
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  ///< the hand pose used
  std::optional<RobotPlacement> robot;                     ///< PlanInputs::robot
  /// Wall-clock seconds per stage: perception (and its parts), extractors (environment and
  /// ECEs), graph, plans; with default hand poses, graph and plans summed over the poses tried,
  /// and, with the robot known, start_pose_check (their collision checks).
  std::map<std::string, double> timings_s;
};

/// Depth → features → ECEs → graph → plans (the paper's Sections III–IV). Without
/// inputs.X_WH, the hand starts at the first default pose (see ecgrasp-plan --hand-pose) from
/// which a plan exists; with inputs.robot, the first from which some plan starts free
/// (robot::MotionCollisionChecker::CheckStart on the measured points: the hand along its
/// approach, the arm at its start and the approach's end), else the first with a plan.
/// @throws std::invalid_argument on invalid parameters or inputs.robot without inputs.X_WC;
/// std::runtime_error for a URDF that cannot be read.
PlanResult PlanFromDepth(const PlanInputs& inputs, const PipelineParams& params = PipelineParams());

/// The plans.json of a result (what ecgrasp-plan --out writes): world frame with the camera
/// pose, gravity's source, `so3_level` (params.eces.so3_level), the hand pose, the ECEs, graph,
/// plans and search, `checks` (CheckPlanCollisions, or empty) and the timings.
io::PlanFile ToPlanFile(const PlanResult& result, int so3_level,
                        std::vector<io::PlanCollisionCheck> checks = {});

/// The free-space hand motions of every plan's hybrid automaton (control::BuildAutomaton with
/// `options`, gravity along the environment's down) checked with FCL against an OctoMap
/// octree (5 mm leaves) of the frame's measured points, the object box left out
/// (robot::MotionCollisionChecker: the hand, and with result.robot the arm along the
/// motions, on the arm branches ExecutePlan runs): per plan, in order, whether some pre-grasp
/// orientation is free and which, or what the first one hits (control::DescribeHit and the mode:
/// "F3 would touch the measured surface at (x, y, z) m, the hand at (x, y, z) m in mode '1
/// positioning (ECE 0)'").
std::vector<io::PlanCollisionCheck> CheckPlanCollisions(
    const PlanResult& result, const control::AutomatonOptions& options = {});

}  // namespace ecgrasp::pipeline
