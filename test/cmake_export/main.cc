// Uses the installed ecgrasp: two ECEs, one transition, one plan; a PCD read through the
// installed PCD module (lib/ecgrasp/libecgrasp_pcd.so, found beside the library); the PCL
// perception backend, the collision checks and an overlay through theirs; the installed URDF.
#include <cstdio>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include "ecgrasp/perception/extract_features.h"
#include "ecgrasp/pipeline/overlay.h"
#include "ecgrasp/pipeline/plan_from_depth.h"
#include "ecgrasp/planning/planner.h"
#include "ecgrasp/robot/collision_check.h"
#include "ecgrasp/robot/robot_model.h"

namespace {

// A 4 x 3 plane 1 m in front of a camera with f = 2 px, centre (1.5, 1), box at its middle.
bool ReadsAPcd() {
  std::ofstream("consumer.pcd") << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                                   "COUNT 1 1 1\nWIDTH 4\nHEIGHT 3\nVIEWPOINT 0 0 0 1 0 0 0\n"
                                   "POINTS 12\nDATA ascii\n";
  std::ofstream pcd("consumer.pcd", std::ios::app);
  for (int v = 0; v < 3; ++v) {
    for (int u = 0; u < 4; ++u) pcd << (u - 1.5) / 2.0 << " " << (v - 1.0) / 2.0 << " 1\n";
  }
  pcd.close();
  std::ofstream("consumer_object.json")
      << R"({"frame": "camera", "center": [0, 0, 0.9], "rotation_quat_wxyz": [1, 0, 0, 0],)"
      << R"( "extents_m": [0.05, 0.05, 0.05]})";
  try {
    ecgrasp::perception::IntrinsicsSource source{};
    const auto inputs = ecgrasp::pipeline::LoadPlanInputsFromCloud(
        "consumer.pcd", std::nullopt, "consumer_object.json", std::nullopt, &source);
    std::printf("consumer: PCD read, fx %.3f\n", inputs.depth.intrinsics.fx);
    return source == ecgrasp::perception::IntrinsicsSource::kEstimatedFromCloud &&
           inputs.depth.intrinsics.fx > 1.999 && inputs.depth.intrinsics.fx < 2.001;
  } catch (const std::exception& e) {
    std::printf("consumer: %s\n", e.what());
    return false;
  }
}

// The PCL perception backend through the installed module (lib/ecgrasp/libecgrasp_pcl.so) on a
// 64 x 48 view of a plane 1 m away: found, loaded and run (a pixel edge label per pixel).
bool RunsThePclBackend() {
  ecgrasp::core::CameraIntrinsics k{64, 48, 60.0, 60.0, 31.5, 23.5, 0.001};
  const std::vector<std::uint16_t> units(64 * 48, 1000);
  ecgrasp::perception::PerceptionParams params;
  params.backend = ecgrasp::perception::PerceptionParams::Backend::kPcl;
  try {
    const auto features = ecgrasp::perception::ExtractFeatures(
        ecgrasp::perception::DepthImage::FromUnits(k, units), params);
    int edges = 0;
    for (std::uint8_t e : features.pixel_edges) edges += e != 0;
    std::printf("consumer: PCL backend, %d edge pixels\n", edges);
    return features.pixel_edges.size() == units.size();
  } catch (const std::exception& e) {
    std::printf("consumer: %s\n", e.what());
    return false;
  }
}

// The collision checks through the installed FCL module (lib/ecgrasp/libecgrasp_fcl.so): a
// sphere of 5 cm around a measured point touches it, one 1 m away does not.
bool RunsTheFclModule() {
  try {
    const auto map = ecgrasp::robot::OccupancyMap::FromPoints({Eigen::Vector3d(0.3, 0.2, 0.1)});
    const bool near = map.CollideSphere(Eigen::Vector3d(0.32, 0.2, 0.1), 0.05).has_value();
    const bool far = map.CollideSphere(Eigen::Vector3d(1.3, 0.2, 0.1), 0.05).has_value();
    std::printf("consumer: FCL module, %zu occupied leaf, near %d, far %d\n",
                map.num_occupied_leaves(), near, far);
    return map.num_occupied_leaves() == 1 && near && !far;
  } catch (const std::exception& e) {
    std::printf("consumer: %s\n", e.what());
    return false;
  }
}

// An overlay drawn through the installed OpenCV module (lib/ecgrasp/libecgrasp_draw.so): the
// plane of ReadsAPcd planned and drawn (a PNG written).
bool DrawsAnOverlay() {
  try {
    ecgrasp::pipeline::PlanInputs inputs = ecgrasp::pipeline::LoadPlanInputsFromCloud(
        "consumer.pcd", std::nullopt, "consumer_object.json", std::nullopt, nullptr);
    const ecgrasp::pipeline::PlanResult result = ecgrasp::pipeline::PlanFromDepth(inputs);
    ecgrasp::pipeline::WriteOverlay(inputs, result, "consumer_overlay.png");
    std::ifstream png("consumer_overlay.png", std::ios::binary);
    char magic[4] = {};
    png.read(magic, 4);
    std::printf("consumer: overlay drawn\n");
    return magic[1] == 'P' && magic[2] == 'N' && magic[3] == 'G';
  } catch (const std::exception& e) {
    std::printf("consumer: %s\n", e.what());
    return false;
  }
}

// The installed URDF (<prefix>/share/ecgrasp/urdf, found from the library's folder), loaded.
bool FindsTheInstalledUrdf(const std::string& prefix) {
  try {
    const std::string urdf = ecgrasp::robot::DefaultUrdfPath();
    const int joints = ecgrasp::robot::RobotModel::FromUrdfFile(urdf).num_joints();
    std::printf("consumer: URDF %s, %d joints\n", urdf.c_str(), joints);
    return urdf.rfind(prefix, 0) == 0 && joints == 7;
  } catch (const std::exception& e) {
    std::printf("consumer: %s\n", e.what());
    return false;
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::printf("usage: consumer INSTALL_PREFIX\n");
    return 2;
  }
  using ecgrasp::core::ContactMode;
  ecgrasp::ece::Ece free_space;
  free_space.id = 0;
  free_space.kind = ecgrasp::ece::EceKind::kCaging;
  free_space.obb = ecgrasp::core::Obb::AxisAligned({0, 0, 0.1}, {0.1, 0.1, 0.1});
  free_space.orientations = ecgrasp::core::OrientationSet::All();
  free_space.modes = {ContactMode::kAway, ContactMode::kCaged};
  ecgrasp::ece::Ece grasp = free_space;
  grasp.id = 1;
  grasp.kind = ecgrasp::ece::EceKind::kSurfaceGrasp;
  grasp.wrench = ecgrasp::core::Wrench::Force({0, 0, 5});
  grasp.modes = {ContactMode::kCaged, ContactMode::kGrasped};
  const auto result =
      ecgrasp::planning::PlanGrasps({free_space, grasp}, Eigen::Isometry3d::Identity());
  const bool ok = result.search.plans.size() == 1 && result.search.plans[0].ece_ids.size() == 2;
  std::printf("consumer: %zu plan(s)\n", result.search.plans.size());
  const bool pcd = ReadsAPcd();
  const bool pcl = RunsThePclBackend();
  const bool fcl = RunsTheFclModule();
  const bool overlay = DrawsAnOverlay();
  const bool urdf = FindsTheInstalledUrdf(argv[1]);
  return ok && pcd && pcl && fcl && overlay && urdf ? 0 : 1;
}
