#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "ecgrasp/ece/ece.h"
#include "ecgrasp/io/text_file.h"
#include "ecgrasp/planning/ece_graph.h"
#include "ecgrasp/planning/find_plans.h"

namespace ecgrasp::io {

/// What the collision check of a plan's free-space motions found (ecgrasp-plan
/// --check-collisions): free with the pre-grasp orientation `grasp_orientation` (an index into
/// control::GraspOrientations), or not, and then what the first orientation hit.
struct PlanCollisionCheck {
  bool free = false;
  int grasp_orientation = 0;
  std::string hit;
};

/// The contents of a `plans.json` file (format "ecgrasp.plans", version 1). An ECE set file is
/// the same format without the "graph", "plans" and "search" sections; see README.md ("File
/// formats") for the schema. All quantities are SI, quaternions w,x,y,z.
struct PlanFile {
  /// Frame of every pose and wrench in the file: "world" or "camera".
  std::string frame = "world";
  /// Level of the one SO(3) grid all orientation sets use (So3Grid::ForLevel).
  int so3_level = core::So3Grid::kDefaultLevel;
  /// The current hand pose X_WH, if the file gives one ("hand_pose").
  std::optional<Eigen::Isometry3d> hand_pose;
  /// The camera pose X_WC the planner used ("pose_world_camera") and where it came from
  /// ("gravity_source": "camera pose" when camera.json gave it; otherwise W is the camera frame
  /// rotated so that z is up, and this says how up was found).
  std::optional<Eigen::Isometry3d> pose_world_camera;
  std::string gravity_source;
  std::vector<ece::Ece> eces;

  /// The graph section: edges as (from id, to id), the start ECE id and goal ids.
  bool has_graph = false;
  std::vector<std::pair<int, int>> edges;
  std::optional<int> start_id;
  std::vector<int> goal_ids;

  /// The plans section.
  bool has_plans = false;
  std::vector<planning::Plan> plans;
  /// One per plan when the plans were collision-checked ("collision_check"), else empty.
  std::vector<PlanCollisionCheck> collision_checks;
  bool length_limit_hit = false;
  bool count_limit_hit = false;
  bool expansion_limit_hit = false;  ///< the search stopped at its step limit
  /// Every path to every grasp (true) or one plan per final grasp (false, the default).
  bool all_paths = false;
  std::string no_plan_reason;

  /// Wall-clock time per stage [s], by stage name.
  std::map<std::string, double> timings_s;
};

/// Parses `json_text`; `source_name` (usually the file path) prefixes every error message.
/// @throws std::runtime_error naming the source and the field, e.g.
///   "plans.json: eces[2].obb.half_extents_m[1]: expected a number >= 0, got -0.1".
PlanFile ParsePlanFile(const std::string& json_text, const std::string& source_name);

/// Reads and parses a file. @throws std::runtime_error on an unreadable file or bad contents.
PlanFile ReadPlanFile(const std::string& path);

/// The file's JSON text (2-space indent, keys in a fixed order, numbers round-trip exactly).
std::string FormatPlanFile(const PlanFile& file);

/// `file` as a program reading its plans.json gets it: FormatPlanFile, then ParsePlanFile. The
/// numbers round-trip, but rotations pass through quaternions, so matrices differ in their last
/// bits, and simulated contacts are sensitive to those.
PlanFile ReadBack(const PlanFile& file);

/// Writes FormatPlanFile(file). @throws std::runtime_error if the file cannot be written.
void WritePlanFile(const PlanFile& file, const std::string& path);

/// Fills the graph (and, when `search` is given, the plans) sections from a built graph.
void SetGraph(const planning::EceGraph& graph, std::optional<int> start_vertex, PlanFile* file);
void SetPlans(const planning::PlanSearchResult& search, PlanFile* file);

/// A pose file: {"translation": [x, y, z], "rotation_quat_wxyz": [w, x, y, z]} (metres).
/// @throws std::runtime_error naming the source and field.
Eigen::Isometry3d ParsePose(const std::string& json_text, const std::string& source_name);
Eigen::Isometry3d ReadPoseFile(const std::string& path);
/// The pose file of X (ParsePose reads it back).
std::string FormatPoseFile(const Eigen::Isometry3d& X);

}  // namespace ecgrasp::io
