#include "ecgrasp/pipeline/plan_from_depth.h"

#include <dlfcn.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <variant>

#include "../io/json_reader.h"
#include "draw/draw_backend.h"
#include "ecgrasp/control/motion_check.h"
#include "ecgrasp/ece/extractors.h"
#include "ecgrasp/io/camera_file.h"
#include "ecgrasp/io/plan_file.h"
#include "ecgrasp/io/png_image.h"
#include "ecgrasp/io/text_file.h"
#include "ecgrasp/perception/extract_features.h"
#include "ecgrasp/perception/pcl_cloud.h"
#include "ecgrasp/robot/collision_check.h"
#include "pipeline/pcd_plugin.h"

namespace ecgrasp::pipeline {
namespace {

using io::internal::json;
using io::internal::ordered_json;
using io::internal::Reader;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The hand on its side facing each face of ece::SideGraspFaces, 20 cm out (beyond the
// fingers' reach; with `more` also 14 cm) at the object's centre, where visibly free.
std::vector<Eigen::Isometry3d> SideStartPoses(const ece::Environment& env,
                                              const ece::EceParams& params, bool more) {
  std::vector<Eigen::Isometry3d> poses;
  const core::Obb& object = env.object_W;
  for (const ece::SideFace& face : ece::SideGraspFaces(env, params)) {
    for (const double stand_off : {0.2, 0.14}) {
      Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
      X_WH.translation() =
          object.center() + (object.HalfExtentAlong(face.normal_W) + stand_off) * face.normal_W;
      X_WH.linear() = face.rotations.front().toRotationMatrix();
      if (ece::PositioningStartsAt(env, X_WH.translation(), params)) poses.push_back(X_WH);
      if (!more) break;
    }
  }
  return poses;
}

// The default hand poses when none is given, in the order they are tried, palm down (hand z
// along −up) but for 0., at points where the positioning extractor finds visible free space, up to
// default_hand_height above the object's top, that free space reaches from 6 cm above the top
// (under a shelf board, lower; never on the board's far side):
// 0. where the hand cannot come from above (ece::SideGraspFaces), first SideStartPoses;
// 1. beside the object by its half size and a palm, over the support, at the highest such
//    point: straight above it the free-space box could not grow down past the object to the
//    surface the hand slides on first. Of eight directions around the object (toward the
//    camera first), the first whose foot point the camera sees on the support;
// 2. straight above the object, at the highest such point: the free-space box grows down to
//    the object's top, the way to cage an object taller than the open hand sliding on the
//    support;
// 3. with `more` (the robot known: for a start the robot cannot stand at), the points of 1. and
//    2. lower, every 4 cm down the free column (to 6 or 8 cm above the top); then the other
//    directions of 1. whose foot the camera sees, each from its highest point down.
// Poses that are not free are left out; if none is, the first candidate of 1. is returned
// (it has no positioning ECE, and the planner says so).
std::vector<Eigen::Isometry3d> DefaultHandPoses(const ece::Environment& env,
                                                const ece::EceParams& params, bool more) {
  const perception::SceneFeatures& features = *env.features;
  const Eigen::Vector3d up = env.object_up_W();
  const core::Obb& object = env.object_W;
  const double top = object.HalfExtentAlong(up);
  const double bottom = top;  // symmetric box: as far below its centre as above
  Eigen::Vector3d toward_camera = env.X_WC.translation() - object.center();
  toward_camera -= toward_camera.dot(up) * up;
  toward_camera = toward_camera.norm() > 1e-6 ? toward_camera.normalized() : up.unitOrthogonal();
  const double aside = object.half_extents().maxCoeff() + 2.0 * params.palm_half_size_m;
  const Eigen::Isometry3d X_CW = env.X_WC.inverse();
  auto seen_at = [&](const Eigen::Vector3d& p_W, int* index) {
    const std::optional<Eigen::Vector2i> pixel = features.intrinsics.PixelOf(X_CW * p_W);
    if (!pixel) return false;
    *index = static_cast<int>(features.intrinsics.IndexOf(*pixel));
    return true;
  };
  // Free: the positioning extractor grows a free-space box there (its rule for visible free
  // space, one definition for both).
  auto free = [&](const Eigen::Vector3d& p_W) {
    return ece::PositioningStartsAt(env, p_W, params);
  };
  auto palm_down_at = [&](const Eigen::Vector3d& p_W) {
    Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
    X_WH.translation() = p_W;
    X_WH.linear() =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), -up).toRotationMatrix();
    return X_WH;
  };
  // The free points above `base` (a point at the object's top height), highest first: heights
  // from default_hand_height down to 6 cm in steps of 2 cm; the highest is the top of the free
  // column from 6 cm up (a pose above a shelf board over the object, free, in the compartment
  // above, starts where no motion reaches the object: the first height that is not free ends
  // the climb), else the highest free one. Below it, with `more`, every 4 cm down the free
  // column.
  auto free_column = [&](const Eigen::Vector3d& base) {
    const int steps =
        static_cast<int>(std::floor((params.default_hand_height_m - 0.06) / 0.02 + 1e-9));
    auto at = [&](int s) { return base + (params.default_hand_height_m - 0.02 * s) * up; };
    std::vector<Eigen::Isometry3d> column;
    int s = 0;
    if (free(at(steps))) {
      s = steps;
      while (s > 0 && free(at(s - 1))) --s;
    } else {
      while (s < steps && !free(at(s))) ++s;
      if (s == steps) return column;  // not free at 6 cm either: nothing
    }
    column.push_back(palm_down_at(at(s)));
    for (int lower = s + 2; more && lower <= steps && free(at(lower)); lower += 2) {
      column.push_back(palm_down_at(at(lower)));
    }
    return column;
  };
  std::vector<std::vector<Eigen::Isometry3d>> beside;  // per seen direction, camera's first
  for (int k = 0; k < 8 && env.object_support; ++k) {
    const Eigen::Vector3d direction = Eigen::AngleAxisd(k * M_PI / 4, up) * toward_camera;
    const Eigen::Vector3d foot = object.center() + aside * direction - bottom * up;
    int i = 0;
    if (!seen_at(foot, &i) ||
        features.segment_of_pixel[static_cast<size_t>(i)] != *env.object_support) {
      continue;
    }
    std::vector<Eigen::Isometry3d> column =
        free_column(object.center() + aside * direction + top * up);
    if (!column.empty()) beside.push_back(std::move(column));
    if (!beside.empty() && !more) break;  // the first direction is all that is tried
  }
  const std::vector<Eigen::Isometry3d> above = free_column(object.center() + top * up);
  // Where the hand cannot come from above, the side pre-grasps first.
  std::vector<Eigen::Isometry3d> poses = SideStartPoses(env, params, more);
  // Each column's highest point first: then beside's and above's lower points (only `more`
  // made any), then the other directions (only `more` looked for them).
  if (!beside.empty()) poses.push_back(beside.front().front());
  if (!above.empty()) poses.push_back(above.front());
  if (!beside.empty()) poses.insert(poses.end(), beside.front().begin() + 1, beside.front().end());
  if (!above.empty()) poses.insert(poses.end(), above.begin() + 1, above.end());
  for (std::size_t k = 1; k < beside.size(); ++k) {
    poses.insert(poses.end(), beside[k].begin(), beside[k].end());
  }
  if (poses.empty()) {
    poses.push_back(palm_down_at(object.center() + aside * toward_camera +
                                 (top + params.default_hand_height_m) * up));
  }
  return poses;
}

io::CameraFile LoadCameraFile(const std::string& camera_path) {
  const std::string camera_text = io::ReadTextFile(camera_path);
  return EndsWith(camera_path, ".yaml") || EndsWith(camera_path, ".yml")
             ? io::ParseCameraInfoYaml(camera_text, camera_path)
             : io::ParseCameraFile(camera_text, camera_path);
}

// The depth image at depth_path (16-bit PNG through libpng; TIFF or EXR, 16-bit or 32-bit
// float metres, through OpenCV), checked against the camera's intrinsics k.
perception::DepthImage ReadDepthImage(const std::string& depth_path, const std::string& camera_path,
                                      const core::CameraIntrinsics& k) {
  auto check_size = [&](int image_width, int image_height) {
    if (image_width != k.width || image_height != k.height) {
      throw std::runtime_error(depth_path + ": image is " + std::to_string(image_width) + "x" +
                               std::to_string(image_height) + " but " + camera_path + " says " +
                               std::to_string(k.width) + "x" + std::to_string(k.height));
    }
  };

  // Checked here: OpenCV would also print a warning of its own.
  if (!std::filesystem::is_regular_file(depth_path)) {
    throw std::runtime_error(io::Printable(depth_path, 200) + ": missing file or not an image");
  }
  io::CheckRegularFile(depth_path, io::kMaxPngFileBytes, "depth image");
  if (!std::ifstream(depth_path, std::ios::binary)) {  // OpenCV would print a warning of its own
    throw std::runtime_error(io::Printable(depth_path, 200) + ": cannot open for reading");
  }
  // PNG through libpng (a corrupt one gets one line naming it; OpenCV lets libpng print its
  // own), other formats (TIFF, EXR: 32-bit float metres) through OpenCV.
  io::PngSamples png;
  draw::internal::CvImage image;
  int channels = 0;
  bool sixteen_bit = false;
  bool float_metres = false;
  int cols = 0;
  int rows = 0;
  const bool from_png = io::IsPngFile(depth_path);
  if (from_png) {
    // The header's size against the camera's before the pixels are decoded.
    const auto [png_width, png_height] = io::ReadPngSize(depth_path);
    check_size(png_width, png_height);
    png = io::ReadPng(depth_path);
    channels = png.channels;
    sixteen_bit = png.bit_depth == 16;
    cols = png.width;
    rows = png.height;
  } else {
    image = draw::internal::LoadDrawBackend().read_image(depth_path);
    if (!image.error.empty()) {
      throw std::runtime_error(depth_path + ": cannot read image: " + image.error);
    }
    if (image.empty) {
      throw std::runtime_error(depth_path +
                               ": not an image (a 16-bit PNG, or a 32-bit float TIFF or EXR)");
    }
    channels = image.channels;
    sixteen_bit = image.sixteen_bit;
    float_metres = image.float_metres;
    cols = image.width;
    rows = image.height;
  }
  if (channels != 1) {
    throw std::runtime_error(depth_path + ": a depth image has one channel, this one has " +
                             std::to_string(channels) + " (a colour image?)");
  }
  if (!sixteen_bit && !float_metres) {
    throw std::runtime_error(depth_path +
                             ": expected 16-bit unsigned (units of depth_scale) or 32-bit float "
                             "(metres) depth, got another bit depth (an 8-bit PNG?)");
  }
  check_size(cols, rows);
  perception::DepthImage depth;
  depth.intrinsics = k;
  depth.depth_m.resize(static_cast<size_t>(k.width) * k.height);
  int valid = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const size_t i = static_cast<size_t>(v) * k.width + u;
      float z = from_png      ? static_cast<float>(png.samples[i] * k.depth_scale)
                : sixteen_bit ? static_cast<float>(image.u16[i] * k.depth_scale)
                              : image.f32[i];
      if (!(std::isfinite(z) && z > 0.0f)) z = std::numeric_limits<float>::quiet_NaN();
      valid += std::isfinite(z);
      depth.depth_m[i] = z;
    }
  }
  if (valid == 0) throw std::runtime_error(depth_path + ": every pixel is invalid (0 or NaN)");
  return depth;
}

// The object box into *inputs, whose depth and X_WC are set; `camera_source` names where X_WC
// came from in messages, `object_source` the object.
void SetObject(const io::ObjectFile& object, const std::string& object_source,
               const std::string& camera_source, PlanInputs* inputs) {
  inputs->object =
      core::Obb(object.X_FO.translation(), object.X_FO.linear(), 0.5 * object.extents_m);
  inputs->object_in_camera_frame = object.frame == "camera";
  if (!inputs->object_in_camera_frame && !inputs->X_WC) {
    throw std::runtime_error(object_source + ": frame: \"world\" needs pose_world_camera in " +
                             camera_source + " (or give the box in the camera frame)");
  }
  const Eigen::Vector3d center_C = inputs->object_in_camera_frame
                                       ? object.X_FO.translation()
                                       : inputs->X_WC->inverse() * object.X_FO.translation();
  const core::CameraIntrinsics& k = inputs->depth.intrinsics;
  const auto uv = k.Project(center_C);
  if (!uv)
    throw std::runtime_error(object_source + ": center: the object box is behind the camera");
  if ((*uv)[0] < 0 || (*uv)[1] < 0 || (*uv)[0] > k.width - 1 || (*uv)[1] > k.height - 1) {
    throw std::runtime_error(object_source + ": center: the object box projects outside the image");
  }
}

void LoadObjectAndHandPose(const std::string& object_path, const std::string& camera_source,
                           const std::optional<std::string>& hand_pose_path, PlanInputs* inputs) {
  SetObject(io::ParseObjectFile(io::ReadTextFile(object_path), object_path), object_path,
            camera_source, inputs);
  if (hand_pose_path) inputs->X_WH = io::ReadPoseFile(*hand_pose_path);
}

}  // namespace

PlanInputs MakePlanInputs(perception::DepthImage depth, const io::CameraFile& camera,
                          const io::ObjectFile& object, const std::string& camera_source,
                          const std::string& object_source) {
  const core::CameraIntrinsics& k = camera.intrinsics;
  if (depth.intrinsics.width != k.width || depth.intrinsics.height != k.height) {
    throw std::runtime_error(camera_source + ": width, height: " + std::to_string(k.width) + "x" +
                             std::to_string(k.height) + ", but the depth image is " +
                             std::to_string(depth.intrinsics.width) + "x" +
                             std::to_string(depth.intrinsics.height));
  }
  int valid = 0;
  for (const float z : depth.depth_m) valid += std::isfinite(z) && z > 0.0f;
  if (valid == 0) throw std::runtime_error("depth: every pixel is invalid (0 or NaN)");
  depth.intrinsics = k;
  PlanInputs inputs;
  inputs.depth = std::move(depth);
  inputs.X_WC = camera.X_WC;
  SetObject(object, object_source, camera_source, &inputs);
  return inputs;
}

PlanInputs LoadPlanInputs(const std::string& depth_path, const std::string& camera_path,
                          const std::string& object_path, std::optional<double> depth_scale,
                          const std::optional<std::string>& hand_pose_path) {
  io::CameraFile camera = LoadCameraFile(camera_path);
  if (depth_scale) {
    if (!(std::isfinite(*depth_scale) && *depth_scale > 0.0)) {
      throw std::runtime_error("--depth-scale: must be a positive number of metres per unit");
    }
    camera.intrinsics.depth_scale = *depth_scale;
  }
  PlanInputs inputs;
  inputs.depth = ReadDepthImage(depth_path, camera_path, camera.intrinsics);
  inputs.X_WC = camera.X_WC;
  LoadObjectAndHandPose(object_path, camera_path, hand_pose_path, &inputs);
  return inputs;
}

PlanInputs LoadPlanInputsFromCloud(const std::string& cloud_path,
                                   const std::optional<std::string>& camera_path,
                                   const std::string& object_path,
                                   const std::optional<std::string>& hand_pose_path,
                                   perception::IntrinsicsSource* source) {
  std::optional<io::CameraFile> camera;
  if (camera_path) camera = LoadCameraFile(*camera_path);
  pcl::PointCloud<pcl::PointXYZ> cloud = ReadOrganizedPcd(cloud_path);
  // VIEWPOINT: the sensor's pose in the cloud's frame. Not the identity, the points are in
  // that frame, taken as the world frame: back into the camera's first.
  Eigen::Isometry3d X_VC = Eigen::Isometry3d::Identity();
  X_VC.translation() = cloud.sensor_origin_.head<3>().cast<double>();
  X_VC.linear() = cloud.sensor_orientation_.cast<double>().normalized().toRotationMatrix();
  const bool viewpoint = !X_VC.isApprox(Eigen::Isometry3d::Identity(), 1e-9);
  if (viewpoint) {
    const Eigen::Isometry3f X_CV = X_VC.inverse().cast<float>();
    for (auto& p : cloud.points) p.getVector3fMap() = X_CV * p.getVector3fMap();
  }
  PlanInputs inputs;
  std::optional<core::CameraIntrinsics> intrinsics;
  if (camera) intrinsics = camera->intrinsics;
  try {
    inputs.depth = perception::DepthFromOrganizedCloud(cloud, intrinsics, source);
  } catch (const std::invalid_argument& e) {
    std::string what = e.what();
    const std::string prefix = "DepthFromOrganizedCloud: ";
    if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
    throw std::runtime_error(
        io::Printable(cloud_path, 200) + ": " + what +
        (camera_path ? " (camera " + io::Printable(*camera_path, 200) + ")" : std::string()));
  }
  if (camera) inputs.X_WC = camera->X_WC;
  if (viewpoint) {
    if (inputs.X_WC && !inputs.X_WC->isApprox(X_VC, 1e-6)) {
      throw std::runtime_error(io::Printable(cloud_path, 200) + ": VIEWPOINT disagrees with " +
                               "pose_world_camera in " + io::Printable(*camera_path, 200) +
                               ": give the camera's pose once");
    }
    inputs.X_WC = X_VC;
  }
  LoadObjectAndHandPose(object_path,
                        camera_path ? *camera_path : cloud_path + " (VIEWPOINT) or --camera",
                        hand_pose_path, &inputs);
  return inputs;
}

namespace {

// The numeric fields of a parameter struct by their names in a params file, in the order
// --print-params prints them: one table read by both the printer and the parser, so the two
// cannot disagree on a field.
template <typename Params>
struct NumericField {
  const char* name;
  std::variant<double Params::*, int Params::*> member;
};

using PerceptionField = NumericField<perception::PerceptionParams>;
using EceField = NumericField<ece::EceParams>;

const std::vector<PerceptionField>& PerceptionFields() {
  using P = perception::PerceptionParams;
  static const std::vector<PerceptionField> fields = {
      {"hole_fill_max_px_vga", &P::hole_fill_max_px_vga},
      {"normal_smoothing_px_vga", &P::normal_smoothing_px_vga},
      {"fine_normal_smoothing_px_vga", &P::fine_normal_smoothing_px_vga},
      {"fine_crease_min_bend_deg", &P::fine_crease_min_bend_deg},
      {"depth_discontinuity_factor", &P::depth_discontinuity_factor},
      {"smoothness_deg", &P::smoothness_deg},
      {"curvature_threshold", &P::curvature_threshold},
      {"min_segment_px_vga", &P::min_segment_px_vga},
      {"min_small_segment_px_vga", &P::min_small_segment_px_vga},
      {"min_segment_width_px_vga", &P::min_segment_width_px_vga},
      {"max_seed_plane_distance_at_1m_m", &P::max_seed_plane_distance_at_1m_m},
      {"max_plane_rms_at_1m_m", &P::max_plane_rms_at_1m_m},
      {"crease_band_px_vga", &P::crease_band_px_vga},
      {"crease_depth_tolerance_at_1m_m", &P::crease_depth_tolerance_at_1m_m},
      {"min_crease_px_vga", &P::min_crease_px_vga},
      {"crease_max_jumps_per_vote", &P::crease_max_jumps_per_vote},
      {"min_boundary_px_vga", &P::min_boundary_px_vga},
      {"min_edge_length_m", &P::min_edge_length_m},
      {"max_edge_gap_px_vga", &P::max_edge_gap_px_vga},
      {"boundary_behind_plane_at_1m_m", &P::boundary_behind_plane_at_1m_m},
      {"boundary_line_tolerance_at_1m_m", &P::boundary_line_tolerance_at_1m_m}};
  return fields;
}

const std::vector<EceField>& EceFields() {
  using E = ece::EceParams;
  static const std::vector<EceField> fields = {
      {"so3_level", &E::so3_level},
      {"palm_half_size_m", &E::palm_half_size_m},
      {"finger_reach_m", &E::finger_reach_m},
      {"max_caging_width_m", &E::max_caging_width_m},
      {"contact_force_N", &E::contact_force_N},
      {"edge_torque_Nm", &E::edge_torque_Nm},
      {"sliding_tolerance_rad", &E::sliding_tolerance_rad},
      {"grasp_tolerance_rad", &E::grasp_tolerance_rad},
      {"wall_approach_tilt_rad", &E::wall_approach_tilt_rad},
      {"edge_approach_tilt_rad", &E::edge_approach_tilt_rad},
      {"support_max_tilt_rad", &E::support_max_tilt_rad},
      {"support_max_step_m", &E::support_max_step_m},
      {"sliding_min_area_m2", &E::sliding_min_area_m2},
      {"slab_half_thickness_m", &E::slab_half_thickness_m},
      {"rectangle_cell_m", &E::rectangle_cell_m},
      {"wall_min_dihedral_rad", &E::wall_min_dihedral_rad},
      {"wall_max_dihedral_rad", &E::wall_max_dihedral_rad},
      {"edge_min_dihedral_rad", &E::edge_min_dihedral_rad},
      {"edge_max_dihedral_rad", &E::edge_max_dihedral_rad},
      {"free_space_step_m", &E::free_space_step_m},
      {"free_space_max_half_extent_m", &E::free_space_max_half_extent_m},
      {"free_space_margin_m", &E::free_space_margin_m},
      {"default_hand_height_m", &E::default_hand_height_m},
      {"top_grasp_headroom_m", &E::top_grasp_headroom_m},
      {"side_grasp_min_height_m", &E::side_grasp_min_height_m}};
  return fields;
}

template <typename Params>
void PrintFields(const Params& params, const std::vector<NumericField<Params>>& fields,
                 ordered_json* section) {
  for (const NumericField<Params>& f : fields) {
    std::visit([&](auto member) { (*section)[f.name] = params.*member; }, f.member);
  }
}

// Reads `key` into params if it names one of the fields (false if none); a number for a double
// field, an integer for an int one, and not negative when non_negative.
template <typename Params>
bool ReadField(const Reader& r, const std::string& key, const json& value, const std::string& path,
               const std::vector<NumericField<Params>>& fields, bool non_negative, Params* params) {
  for (const NumericField<Params>& f : fields) {
    if (key != f.name) continue;
    if (std::holds_alternative<double Params::*>(f.member)) {
      double& field = params->*std::get<double Params::*>(f.member);
      field = r.Number(value, path);
      if (non_negative && field < 0.0) r.Fail(path, "must be >= 0");
    } else {
      int& field = params->*std::get<int Params::*>(f.member);
      field = r.Integer(value, path);
      if (non_negative && field < 0) r.Fail(path, "must be >= 0");
    }
    return true;
  }
  return false;
}

}  // namespace

std::string FormatPipelineParams(const PipelineParams& p) {
  ordered_json j;
  const perception::PerceptionParams& q = p.perception;
  j["perception"] = {
      {"backend", q.backend == perception::PerceptionParams::Backend::kPcl ? "pcl" : "organized"}};
  PrintFields(q, PerceptionFields(), &j["perception"]);
  j["eces"] = ordered_json::object();
  PrintFields(p.eces, EceFields(), &j["eces"]);
  j["search"] = {{"max_plan_length", p.search.max_plan_length},
                 {"max_plans", p.search.max_plans},
                 {"stop_at_first_goal", p.search.stop_at_first_goal},
                 {"max_expansions", p.search.max_expansions},
                 {"all_paths", p.search.all_paths},
                 {"rank", p.search.rank},
                 {"predicted_success_surface", p.search.predicted_success_surface},
                 {"predicted_success_wall", p.search.predicted_success_wall},
                 {"predicted_success_edge", p.search.predicted_success_edge}};
  return j.dump(2) + "\n";
}

PipelineParams ParsePipelineParams(const std::string& json_text, const std::string& source) {
  const Reader r(source);
  const json root = io::internal::ParseObject(r, json_text, source);
  PipelineParams p;
  // Each section: every key must be a known field.
  auto section = [&](const char* name, auto&& read_field) {
    const json* s = r.Find(root, "", name);
    if (s == nullptr) return;
    r.ExpectObject(*s, name);
    for (const auto& [key, value] : s->items()) {
      const std::string path = std::string(name) + "." + key;
      if (!read_field(key, value, path)) r.Fail(path, "unknown parameter");
    }
  };
  for (const auto& [key, value] : root.items()) {
    (void)value;
    if (key != "perception" && key != "eces" && key != "search") r.Fail(key, "unknown section");
  }
  section("perception", [&](const std::string& key, const json& v, const std::string& path) {
    perception::PerceptionParams& q = p.perception;
    if (key == "crease_plane_distance_m") {
      r.Fail(path,
             "no longer a parameter: creases now test the depths between the two segments, "
             "see crease_depth_tolerance_at_1m_m");
    }
    if (key == "backend") {
      const std::string b = r.String(v, path);
      if (b != "organized" && b != "pcl") r.Fail(path, "expected \"organized\" or \"pcl\"");
      q.backend = b == "pcl" ? perception::PerceptionParams::Backend::kPcl
                             : perception::PerceptionParams::Backend::kOrganized;
      return true;
    }
    return ReadField(r, key, v, path, PerceptionFields(), true, &q);
  });
  section("eces", [&](const std::string& key, const json& v, const std::string& path) {
    return ReadField(r, key, v, path, EceFields(), false, &p.eces);
  });
  section("search", [&](const std::string& key, const json& v, const std::string& path) {
    using planning::PlanSearchOptions;
    if (key == "max_plan_length") {
      p.search.max_plan_length = r.Integer(v, path);
      if (p.search.max_plan_length < 1 ||
          p.search.max_plan_length > PlanSearchOptions::kMaxPlanLength) {
        r.Fail(path, "must be in [1, 64]");
      }
    } else if (key == "max_plans") {
      p.search.max_plans = r.Integer(v, path);
      if (p.search.max_plans < 1 || p.search.max_plans > PlanSearchOptions::kMaxPlans) {
        r.Fail(path, "must be in [1, 1000000]");
      }
    } else if (key == "max_expansions") {
      if (!v.is_number_integer()) r.Fail(path, "expected an integer");
      const double n = v.get<double>();
      if (!(n >= 1 && n <= static_cast<double>(PlanSearchOptions::kMaxExpansions))) {
        r.Fail(path, "must be in [1, 1e10]");
      }
      p.search.max_expansions = v.get<long long>();
    } else if (key == "stop_at_first_goal") {
      p.search.stop_at_first_goal = r.Boolean(v, path);
    } else if (key == "all_paths") {
      p.search.all_paths = r.Boolean(v, path);
    } else if (key == "rank") {
      p.search.rank = r.Boolean(v, path);
    } else if (key == "predicted_success_surface" || key == "predicted_success_wall" ||
               key == "predicted_success_edge") {
      const double value = r.Number(v, path);
      if (!(value >= 0.0 && value <= 1.0)) r.Fail(path, "must be in [0, 1]");
      (key == "predicted_success_surface" ? p.search.predicted_success_surface
       : key == "predicted_success_wall"  ? p.search.predicted_success_wall
                                          : p.search.predicted_success_edge) = value;
    } else {
      return false;
    }
    return true;
  });
  std::string error;
  if (!p.perception.IsValid(&error)) r.Fail("perception", error);
  if (!p.eces.IsValid(&error)) r.Fail("eces", error);
  return p;
}

namespace {

Eigen::Vector3d GravityOf(const ece::Environment& env) { return -9.81 * env.object_up_W(); }

// The collision checker of the plans: the frame's measured points in an octree of 5 mm leaves,
// the object box grown by 1 cm left out; the hand, and the arm where the robot is known.
robot::MotionCollisionChecker PlanChecker(const perception::SceneFeatures* features,
                                          const ece::Environment& env,
                                          const control::HandGeometry& hand,
                                          const std::optional<RobotPlacement>& robot) {
  std::vector<Eigen::Vector3d> points_W;
  if (features != nullptr) {
    points_W.reserve(features->points_C.size());
    for (const Eigen::Vector3f& p_C : features->points_C) {
      if (p_C.allFinite()) points_W.push_back(env.X_WC * p_C.cast<double>());
    }
  }
  robot::OccupancyMap map = robot::OccupancyMap::FromPoints(points_W, 0.005, env.object_W, 0.01);
  if (!robot) return robot::MotionCollisionChecker(std::move(map), hand);
  return robot::MotionCollisionChecker(std::move(map), hand,
                                       robot::RobotModel::FromUrdfFile(robot->urdf_path),
                                       robot->urdf_path, robot->X_WBase);
}

// Whether the robot can start at X_WH for some plan: in some pre-grasp orientation, the hand
// free along the plan's approach and the arm free at its start and end on some arm branch
// (MotionCollisionChecker::CheckStart; the whole plan's check costs too much for every
// candidate start).
bool SomePlanStartsFree(const std::vector<planning::Plan>& plans, const std::vector<ece::Ece>& eces,
                        const ece::Environment& env, const Eigen::Isometry3d& X_WH,
                        const robot::MotionCollisionChecker& checker) {
  const control::MotionCheck start = [&](const control::HybridAutomaton& a) {
    return checker.CheckStart(a);
  };
  return std::any_of(plans.begin(), plans.end(), [&](const planning::Plan& plan) {
    return control::BuildCollisionFreeAutomaton(plan, eces, env.object_W, GravityOf(env), X_WH,
                                                start, {})
        .collision_free;
  });
}

// No hand pose given: the hand at the first default pre-position (DefaultHandPoses: beside
// the object over its support, then straight above it, then the others) from which a plan
// exists; where the robot is known (result->robot), the first from which some plan starts free
// (SomePlanStartsFree), else the first with a plan. If none has a plan, the first. Only
// positioning depends on the pose. Sets result's X_WH, eces and planner; adds the graph, search
// and check times.
void ChooseDefaultStart(const ece::Environment& env, const ece::EceParams& params,
                        const planning::PlannerOptions& options, PlanResult* result,
                        double* graph_s, double* search_s, double* check_s) {
  const std::vector<ece::Ece> rest = ece::ExtractHandIndependentEces(env, params);
  const std::vector<Eigen::Isometry3d> poses =
      DefaultHandPoses(env, params, result->robot.has_value());
  std::optional<robot::MotionCollisionChecker> checker;  // built for the first start checked
  bool have_plans = false;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const Eigen::Isometry3d& X_WH = poses[k];
    std::vector<ece::Ece> eces = ece::WithPositioning(env, X_WH.translation(), params, rest);
    planning::PlannerResult planner = planning::PlanGrasps(eces, X_WH, options);
    *graph_s += planner.graph_time_s;
    *search_s += planner.search_time_s;
    bool take = k == 0;
    bool free = false;
    if (!planner.search.plans.empty()) {
      free = true;  // without the robot nothing to check: the first with a plan
      if (result->robot) {
        const auto check_start = std::chrono::steady_clock::now();
        if (!checker) {
          checker.emplace(
              PlanChecker(result->features.get(), env, control::HandGeometry{}, result->robot));
        }
        free = SomePlanStartsFree(planner.search.plans, eces, env, X_WH, *checker);
        *check_s += Seconds(check_start);
      }
      take = take || !have_plans || free;
      have_plans = true;
    }
    if (take) {
      result->X_WH = X_WH;
      result->eces = std::move(eces);
      result->planner = std::move(planner);
    }
    if (free) break;
  }
}

}  // namespace

PlanResult PlanFromDepth(const PlanInputs& inputs, const PipelineParams& params) {
  if (inputs.robot && !inputs.X_WC) {
    throw std::invalid_argument(
        "pipeline::PlanFromDepth: PlanInputs::robot is in the world frame, but X_WC (the camera's "
        "pose in it) is not given");
  }
  PlanResult result;
  auto t0 = std::chrono::steady_clock::now();
  auto features = std::make_shared<perception::SceneFeatures>(
      perception::ExtractFeatures(inputs.depth, params.perception));
  result.features = features;
  result.timings_s["perception"] = Seconds(t0);
  result.timings_s["perception.normals"] = features->normals_s;
  result.timings_s["perception.segmentation"] = features->segmentation_s;
  result.timings_s["perception.edges"] = features->edges_s;

  t0 = std::chrono::steady_clock::now();
  result.environment =
      ece::MakeEnvironment(*features, inputs.X_WC, inputs.object, inputs.object_in_camera_frame,
                           params.eces.support_max_tilt_rad, params.eces.rectangle_cell_m);
  const ece::Environment& env = result.environment;
  planning::PlannerOptions options;
  options.search = params.search;
  // Graph and search times, summed over the hand poses tried; the rest is extraction.
  double graph_s = 0.0;
  double search_s = 0.0;
  double check_s = 0.0;  // the collision checks of the default start poses
  result.robot = inputs.robot;
  if (inputs.X_WH) {
    result.X_WH = *inputs.X_WH;
    result.eces = ece::ExtractEces(env, result.X_WH.translation(), params.eces);
    result.planner = planning::PlanGrasps(result.eces, result.X_WH, options);
    graph_s = result.planner.graph_time_s;
    search_s = result.planner.search_time_s;
  } else {
    ChooseDefaultStart(env, params.eces, options, &result, &graph_s, &search_s, &check_s);
  }
  if (check_s > 0.0) result.timings_s["start_pose_check"] = check_s;
  result.timings_s["extractors"] = Seconds(t0) - graph_s - search_s - check_s;
  result.timings_s["graph"] = graph_s;
  result.timings_s["plans"] = search_s;
  return result;
}

io::PlanFile ToPlanFile(const PlanResult& result, int so3_level,
                        std::vector<io::PlanCollisionCheck> checks) {
  io::PlanFile file;
  file.frame = "world";
  file.pose_world_camera = result.environment.X_WC;
  file.gravity_source = result.environment.gravity_source;
  file.so3_level = so3_level;
  file.hand_pose = result.X_WH;
  file.eces = result.eces;
  io::SetGraph(result.planner.graph, result.planner.start_vertex, &file);
  io::SetPlans(result.planner.search, &file);
  file.collision_checks = std::move(checks);
  file.timings_s = result.timings_s;
  return file;
}

std::vector<io::PlanCollisionCheck> CheckPlanCollisions(const PlanResult& result,
                                                        const control::AutomatonOptions& options) {
  const robot::MotionCollisionChecker checker =
      PlanChecker(result.features.get(), result.environment, options.hand, result.robot);
  std::vector<io::PlanCollisionCheck> checks;
  for (const planning::Plan& plan : result.planner.search.plans) {
    const control::CheckedAutomaton checked = control::BuildCollisionFreeAutomaton(
        plan, result.eces, result.environment.object_W, GravityOf(result.environment), result.X_WH,
        checker.AsCheck(), options);
    io::PlanCollisionCheck c;
    c.free = checked.collision_free;
    c.grasp_orientation = checked.orientation;
    if (!c.free) {
      c.hit = control::DescribeHit(checked.first_hit) + " in mode '" + checked.first_hit.mode + "'";
    }
    checks.push_back(std::move(c));
  }
  return checks;
}

}  // namespace ecgrasp::pipeline
