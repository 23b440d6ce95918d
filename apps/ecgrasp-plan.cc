// ecgrasp-plan: one depth image + camera + object box → every grasp plan that exploits the
// environment (Eppner & Brock 2015): plans.json, a Graphviz graph, an overlay image.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli.h"
#include "ecgrasp/io/graphviz.h"
#include "ecgrasp/io/plan_file.h"
#include "ecgrasp/pipeline/overlay.h"
#include "ecgrasp/pipeline/plan_from_depth.h"
#include "ecgrasp/planning/ece_graph.h"
#include "ecgrasp/robot/robot_model.h"

namespace {

using ecgrasp::ece::EceKind;

std::string CountByKind(const std::map<EceKind, int>& counts) {
  std::string text;
  for (EceKind kind : ecgrasp::ece::kAllEceKinds) {
    const auto it = counts.find(kind);
    if (it == counts.end()) continue;
    text += (text.empty() ? "" : ", ") + std::string(ecgrasp::ece::ToString(kind)) + " " +
            std::to_string(it->second);
  }
  return text.empty() ? "none" : text;
}

// The command line: usage, description, every option and the epilog --help prints.
ecgrasp::cli::ArgParser MakeArgParser() {
  ecgrasp::cli::ArgParser args(
      "ecgrasp-plan (SCENE_DIR | --depth D.png --camera C.json --object O.json |\n"
      "              --cloud C.pcd [--camera C.json] --object O.json) [options]",
      "Plans grasps that exploit environmental constraints from one depth image: planar\n"
      "segments and convex/concave edges (shadow edges rejected), the six EC exploitations\n"
      "(positioning, caging, sliding, surface, wall and edge grasps), their transition graph\n"
      "and plans from the current hand pose to a grasp: one per final grasp, its path with\n"
      "the fewest ECEs (--all-paths: every path). SCENE_DIR holds depth.png, camera.json and\n"
      "object.json, and optionally robot_base.json (as ecgrasp-render writes them). Instead\n"
      "of a depth image, --cloud takes an organized PCD (PCL's format: ascii, binary or\n"
      "binary_compressed).",
      "Frames: with pose_world_camera in camera.json everything is in that world frame;\n"
      "otherwise gravity is taken from the support plane under the object (the summary says\n"
      "which). Exit status: 0 on success (also with no plan: the summary says why), 2 on bad\n"
      "arguments or input.\n\n"
      "Example:\n"
      "  ecgrasp-render --scene data/scenes/banana/scene.json --out build/banana\n"
      "  ecgrasp-plan build/banana --out plans.json --overlay overlay.png --graph graph.dot");
  args.AddOption("--depth", "FILE",
                 "depth image: 16-bit PNG (units of depth_scale) or 32-bit float (m)");
  args.AddOption("--cloud", "FILE",
                 "organized point cloud (PCD, x y z in metres, camera frame unless its "
                 "VIEWPOINT says otherwise) instead of --depth");
  args.AddOption("--camera", "FILE",
                 "camera.json or a ROS camera_info YAML (with --cloud optional: the intrinsics "
                 "are then fitted to the points)");
  args.AddOption("--object", "FILE", "object.json: the box to grasp, camera or world frame");
  args.AddOption("--depth-scale", "M", "metres per depth unit (default: camera.json, else 0.001)");
  args.AddOption(
      "--hand-pose", "FILE",
      "current hand pose in the world frame (default: palm down at the highest free point up "
      "to 0.3 m above the object's top, beside it over its support, or straight above it when "
      "no plan starts beside it; with --robot-base lower, or on another side, when no plan "
      "starts free there for the hand and the arm)");
  args.AddOption("--robot-base", "FILE",
                 "the robot's base pose in the world frame, a pose file (default: "
                 "SCENE_DIR/robot_base.json when there): the default hand pose and "
                 "--check-collisions then check the arm too; needs pose_world_camera");
  args.AddOption("--urdf", "FILE",
                 "with --robot-base: the robot URDF (default: the installed/bundled "
                 "wam7_bh262.urdf)");
  args.AddOption("--out", "FILE", "write plans.json");
  args.AddOption("--overlay", "FILE",
                 "write an overlay PNG (segments, edges, the plans' ECE boxes, plans numbered, "
                 "a legend)");
  args.AddFlag("--overlay-all", "with --overlay: draw every ECE box bright, not only the plans'");
  args.AddOption("--graph", "FILE", "write the ECE graph as Graphviz DOT");
  args.AddOption("--params", "FILE", "parameters JSON (see --print-params)");
  args.AddFlag("--check-collisions",
               "check every plan's free-space hand motions (and the arm's, with --robot-base) "
               "against the measured points and mark each plan in the listing and in plans.json "
               "(collision_check)");
  args.AddFlag("--all-paths",
               "list every path to every grasp (the paper's enumeration; search.all_paths), not "
               "one plan per final grasp (its fewest ECEs)");
  args.AddFlag("--print-params", "print the parameters in use as JSON and exit");
  args.AddFlag("--explain",
               "list every pair of ECEs that is not connected, with the failing terms");
  return args;
}

// The parameters in use: the defaults, or --params, with --all-paths on top (so that
// --print-params shows what the search will do).
ecgrasp::pipeline::PipelineParams ReadParams(const ecgrasp::cli::ArgParser& args) {
  ecgrasp::pipeline::PipelineParams params;
  if (args.Has("--params")) {
    params = ecgrasp::pipeline::ParsePipelineParams(ecgrasp::io::ReadTextFile(args.Get("--params")),
                                                    args.Get("--params"));
  }
  if (args.Has("--all-paths")) params.search.all_paths = true;
  return params;
}

// The input files named on the command line. `cloud` is empty for a depth image; `camera` may
// be empty with a cloud (the intrinsics are then fitted to its points).
struct InputPaths {
  std::string depth;
  std::string camera;
  std::string object;
  std::string cloud;
  std::string robot_base;  // empty: the robot is not known
};

// The input files of SCENE_DIR, of --depth/--camera/--object or of --cloud/--object. A mix of
// the ways, or one given incompletely, is a usage error: it is printed to stderr and nullopt
// returned, so that the caller exits 2 before the depth image or cloud is read.
std::optional<InputPaths> ResolveInputPaths(const ecgrasp::cli::ArgParser& args) {
  InputPaths paths{args.Get("--depth"), args.Get("--camera"), args.Get("--object"),
                   args.Get("--cloud"), args.Get("--robot-base")};
  if (!paths.cloud.empty() && (!paths.depth.empty() || args.Has("--depth-scale") ||
                               !args.positionals().empty() || paths.object.empty())) {
    std::cerr << "ecgrasp-plan: --cloud takes --object (and optionally --camera), not SCENE_DIR, "
                 "--depth or --depth-scale (see --help)\n";
    return std::nullopt;
  }
  if (paths.cloud.empty() && args.positionals().size() == 1) {
    const std::string dir = args.positionals()[0];
    if (paths.depth.empty()) paths.depth = dir + "/depth.png";
    if (paths.camera.empty()) paths.camera = dir + "/camera.json";
    if (paths.object.empty()) paths.object = dir + "/object.json";
    if (paths.robot_base.empty() && std::filesystem::exists(dir + "/robot_base.json")) {
      paths.robot_base = dir + "/robot_base.json";
    }
  } else if (paths.cloud.empty() && (!args.positionals().empty() || paths.depth.empty() ||
                                     paths.camera.empty() || paths.object.empty())) {
    std::cerr << "ecgrasp-plan: give SCENE_DIR, --depth, --camera and --object, or --cloud and "
                 "--object (see --help)\n";
    return std::nullopt;
  }
  if (args.Has("--urdf") && paths.robot_base.empty()) {
    std::cerr << "ecgrasp-plan: --urdf goes with --robot-base (or SCENE_DIR/robot_base.json)\n";
    return std::nullopt;
  }
  return paths;
}

// The depth image (or cloud), camera, object and hand pose. For a cloud the camera in use is
// printed, since its intrinsics may have been fitted rather than read.
ecgrasp::pipeline::PlanInputs LoadSensorInputs(const ecgrasp::cli::ArgParser& args,
                                               const InputPaths& paths) {
  std::optional<double> depth_scale;
  if (args.Has("--depth-scale")) depth_scale = args.GetDouble("--depth-scale", 0.0, 1e-7, 10.0);
  std::optional<std::string> hand_pose;
  if (args.Has("--hand-pose")) hand_pose = args.Get("--hand-pose");
  if (paths.cloud.empty()) {
    return ecgrasp::pipeline::LoadPlanInputs(paths.depth, paths.camera, paths.object, depth_scale,
                                             hand_pose);
  }
  ecgrasp::perception::IntrinsicsSource source{};
  ecgrasp::pipeline::PlanInputs inputs = ecgrasp::pipeline::LoadPlanInputsFromCloud(
      paths.cloud, paths.camera.empty() ? std::nullopt : std::optional<std::string>(paths.camera),
      paths.object, hand_pose, &source);
  const auto& k = inputs.depth.intrinsics;
  std::printf("camera: %dx%d, fx %.2f fy %.2f cx %.2f cy %.2f px, %s\n", k.width, k.height, k.fx,
              k.fy, k.cx, k.cy,
              source == ecgrasp::perception::IntrinsicsSource::kGiven
                  ? ("from " + paths.camera).c_str()
                  : "fitted to the cloud's points (no --camera)");
  return inputs;
}

// The robot's placement of --robot-base (or SCENE_DIR/robot_base.json) and --urdf.
void LoadRobot(const ecgrasp::cli::ArgParser& args, const InputPaths& paths,
               ecgrasp::pipeline::PlanInputs* inputs) {
  if (paths.robot_base.empty()) return;
  if (!inputs->X_WC) {
    throw std::runtime_error(paths.robot_base +
                             ": the robot's base is in the world frame, but the camera's pose in "
                             "it is not known (give pose_world_camera in camera.json)");
  }
  const std::string urdf = args.Get("--urdf", ecgrasp::robot::DefaultUrdfPath());
  ecgrasp::robot::RobotModel::FromUrdfFile(urdf);  // a bad URDF fails before any work
  inputs->robot =
      ecgrasp::pipeline::RobotPlacement{urdf, ecgrasp::io::ReadPoseFile(paths.robot_base)};
}

// The depth image (or cloud), camera, object, hand pose and robot. For a cloud the camera in
// use is printed, since its intrinsics may have been fitted rather than read.
ecgrasp::pipeline::PlanInputs LoadInputs(const ecgrasp::cli::ArgParser& args,
                                         const InputPaths& paths) {
  ecgrasp::pipeline::PlanInputs inputs = LoadSensorInputs(args, paths);
  LoadRobot(args, paths, &inputs);
  return inputs;
}

// What perception, the ECE extraction, the graph and the search found, one line each (and a
// note when the search was cut short).
void PrintSummary(const ecgrasp::pipeline::PlanResult& result) {
  const auto& graph = result.planner.graph;
  const auto& f = *result.features;
  int concave = 0, convex = 0;
  for (const auto& e : f.edges)
    (e.kind == ecgrasp::perception::EdgeKind::kConcave ? concave : convex)++;
  std::printf(
      "perception: %zu planar segments, %d concave + %d convex edges, %zu rejected (shadow / depth "
      "jump)\n",
      f.segments.size(), concave, convex, f.rejected_edges.size());
  std::printf("frame: world from %s\n", result.environment.gravity_source.c_str());
  if (result.robot) {
    const Eigen::Vector3d& p = result.robot->X_WBase.translation();
    std::printf(
        "robot: base at (%.3f, %.3f, %.3f) m: the arm is checked (default start pose, "
        "--check-collisions)\n",
        p.x(), p.y(), p.z());
  }
  std::map<EceKind, int> ece_counts;
  for (const auto& e : result.eces) ++ece_counts[e.kind];
  std::printf("ECEs: %zu (%s)\n", result.eces.size(), CountByKind(ece_counts).c_str());
  std::printf("graph: %d vertices, %d edges, %zu goals, start: ", graph.num_vertices(),
              graph.num_edges(), graph.Goals().size());
  if (result.planner.start_vertex) {
    const auto& s = graph.ece(*result.planner.start_vertex);
    std::printf("ECE %d (%s)\n", s.id, std::string(ecgrasp::ece::ToString(s.kind)).c_str());
  } else {
    std::printf("none (%s)\n", result.planner.start_reason.c_str());
  }
  std::map<EceKind, int> plan_counts;
  for (const auto& p : result.planner.search.plans) ++plan_counts[p.grasp_kind];
  const auto& search = result.planner.search;
  std::printf("plans: %zu (%s)%s%s%s\n", search.plans.size(), CountByKind(plan_counts).c_str(),
              search.all_paths       ? ", every path"
              : search.plans.empty() ? ""
                                     : ", one per final grasp (--all-paths for every path)",
              search.reason.empty() ? "" : " — ", search.reason.c_str());
  if (result.planner.search.expansion_limit_hit) {
    std::printf(
        "  note: the search stopped at its step limit (search.max_expansions); more "
        "plans may exist\n");
  }
}

// Every plan's collision check, and in *seconds how long the checks took: they run after
// PlanFromDepth, so result.timings_s does not hold their time.
std::vector<ecgrasp::io::PlanCollisionCheck> CheckCollisionsTimed(
    const ecgrasp::pipeline::PlanResult& result, double* seconds) {
  const auto check_start = std::chrono::steady_clock::now();
  std::vector<ecgrasp::io::PlanCollisionCheck> checks =
      ecgrasp::pipeline::CheckPlanCollisions(result);
  *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - check_start).count();
  return checks;
}

// One line per plan, numbered from 1 (the numbers ecgrasp-sim --plan takes): its ECEs and,
// when `checks` is not empty, whether its motions are free.
void PrintPlans(const ecgrasp::pipeline::PlanResult& result,
                const std::vector<ecgrasp::io::PlanCollisionCheck>& checks) {
  const auto& graph = result.planner.graph;
  for (size_t i = 0; i < result.planner.search.plans.size(); ++i) {
    const auto& plan = result.planner.search.plans[i];
    std::printf("  %zu:", i + 1);
    for (size_t k = 0; k < plan.ece_ids.size(); ++k) {
      const auto& e = graph.ece(*graph.VertexOfId(plan.ece_ids[k]));
      std::printf("%s%d %s", k == 0 ? " " : " -> ", e.id,
                  std::string(ecgrasp::ece::ToString(e.kind)).c_str());
    }
    if (!checks.empty()) {
      std::printf(checks[i].free ? "  [collision-free]" : "  [collides: %s]",
                  checks[i].hit.c_str());
    }
    std::printf("\n");
  }
}

// How many plans the collision check found free, and how long it took.
void PrintCollisionSummary(const std::vector<ecgrasp::io::PlanCollisionCheck>& checks,
                           double check_s) {
  int free = 0;
  for (const auto& c : checks) free += c.free ? 1 : 0;
  std::printf("collision check: %d of %zu plans free (%.1f ms)\n", free, checks.size(),
              1e3 * check_s);
}

// How long each stage of PlanFromDepth took, in ms.
void PrintTimings(const ecgrasp::pipeline::PlanResult& result) {
  std::printf("time [ms]:");
  for (const auto& [stage, seconds] : result.timings_s)
    std::printf(" %s %.1f", stage.c_str(), 1e3 * seconds);
  std::printf("\n");
}

// --explain: every ordered pair of ECEs without an edge, with the transition terms that fail.
void PrintUnconnectedPairs(const ecgrasp::planning::EceGraph& graph) {
  std::printf("not connected:\n");
  for (int i = 0; i < graph.num_vertices(); ++i) {
    for (int j = 0; j < graph.num_vertices(); ++j) {
      if (i == j || graph.HasEdge(i, j)) continue;
      const auto terms = graph.rule().Explain(graph.ece(i), graph.ece(j));
      std::printf("  %d %s -> %d %s: %s\n", graph.ece(i).id,
                  std::string(ecgrasp::ece::ToString(graph.ece(i).kind)).c_str(), graph.ece(j).id,
                  std::string(ecgrasp::ece::ToString(graph.ece(j).kind)).c_str(),
                  terms.DescribeFailures().c_str());
    }
  }
}

// The files asked for (--out, --graph, --overlay), each announced once written.
void WriteOutputs(const ecgrasp::cli::ArgParser& args, const ecgrasp::pipeline::PlanInputs& inputs,
                  const ecgrasp::pipeline::PipelineParams& params,
                  const ecgrasp::pipeline::PlanResult& result,
                  const std::vector<ecgrasp::io::PlanCollisionCheck>& checks) {
  if (args.Has("--out")) {
    ecgrasp::io::WritePlanFile(ecgrasp::pipeline::ToPlanFile(result, params.eces.so3_level, checks),
                               args.Get("--out"));
    std::printf("wrote %s\n", args.Get("--out").c_str());
  }
  if (args.Has("--graph")) {
    std::ofstream dot(args.Get("--graph"));
    if (!dot) throw std::runtime_error(args.Get("--graph") + ": cannot open file for writing");
    ecgrasp::io::WriteGraphviz(dot, result.planner.graph, result.planner.start_vertex,
                               result.planner.search.plans);
    std::printf("wrote %s\n", args.Get("--graph").c_str());
  }
  if (args.Has("--overlay")) {
    ecgrasp::pipeline::OverlayOptions overlay;
    overlay.all_eces = args.Has("--overlay-all");
    ecgrasp::pipeline::WriteOverlay(inputs, result, args.Get("--overlay"), overlay);
    std::printf("wrote %s\n", args.Get("--overlay").c_str());
  }
}

int Run(int argc, const char* const* argv) {
  ecgrasp::cli::ArgParser args = MakeArgParser();
  if (const auto code = args.ParseOrExitCode("ecgrasp-plan", argc, argv)) return *code;
  const ecgrasp::pipeline::PipelineParams params = ReadParams(args);
  if (args.Has("--print-params")) {
    std::cout << ecgrasp::pipeline::FormatPipelineParams(params);
    return 0;
  }
  const std::optional<InputPaths> paths = ResolveInputPaths(args);
  if (!paths) return 2;
  const ecgrasp::pipeline::PlanInputs inputs = LoadInputs(args, *paths);
  const ecgrasp::pipeline::PlanResult result = ecgrasp::pipeline::PlanFromDepth(inputs, params);

  PrintSummary(result);
  std::vector<ecgrasp::io::PlanCollisionCheck> checks;
  double check_s = 0.0;
  if (args.Has("--check-collisions")) checks = CheckCollisionsTimed(result, &check_s);
  PrintPlans(result, checks);
  if (args.Has("--check-collisions")) PrintCollisionSummary(checks, check_s);
  PrintTimings(result);
  if (args.Has("--explain")) PrintUnconnectedPairs(result.planner.graph);
  WriteOutputs(args, inputs, params, result, checks);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return ecgrasp::cli::Main("ecgrasp-plan", argc, argv, Run); }
