// ecgrasp-sim: a scene.json in the Bullet simulator with the WAM + BarrettHand: check that the
// scene rests in physics as it claims, or run a top grasp of its object, and report the F/T
// sensor and the speed.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include "cli.h"
#include "ecgrasp/io/automaton_file.h"
#include "ecgrasp/io/automaton_xml.h"
#include "ecgrasp/io/plan_file.h"
#include "ecgrasp/io/text_file.h"
#include "ecgrasp/robot/robot_model.h"
#include "ecgrasp/scene/scene.h"
#include "ecgrasp/sim/arm_controller.h"
#include "ecgrasp/sim/execution_frames.h"
#include "ecgrasp/sim/hand_controller.h"
#include "ecgrasp/sim/run_plans.h"
#include "ecgrasp/sim/top_grasp.h"
#include "ecgrasp/sim/world.h"

namespace {

Eigen::VectorXd ParseJoints(const std::string& text) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const std::optional<double> value = ecgrasp::io::ParseNumber(item);
    if (!value) throw std::invalid_argument("--arm-q: '" + item + "' is not a number");
    values.push_back(*value);
  }
  if (values.size() != 7) {
    throw std::invalid_argument("--arm-q: expected 7 comma-separated joint angles [rad], got " +
                                std::to_string(values.size()));
  }
  return Eigen::Map<const Eigen::VectorXd>(values.data(), 7);
}

// FILE for one plan, FILE with ".K" before its extension for plan K of several.
std::string PerPlanPath(const std::string& path, int plan, bool several) {
  if (!several) return path;
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  const bool has_extension =
      dot != std::string::npos && (slash == std::string::npos || dot > slash);
  const std::string k = "." + std::to_string(plan);
  return has_extension ? path.substr(0, dot) + k + path.substr(dot) : path + k;
}

// --plans: every selected plan built into an automaton and executed, one line each.
int RunPlans(const ecgrasp::cli::ArgParser& args, const ecgrasp::scene::Scene& scene,
             const ecgrasp::sim::PhysicsParams& params, const std::string& urdf) {
  const ecgrasp::io::PlanFile plans = ecgrasp::io::ReadPlanFile(args.Get("--plans"));
  if (plans.plans.empty()) {
    throw std::invalid_argument(
        args.Get("--plans") + ": has no plans" +
        (plans.no_plan_reason.empty() ? std::string() : " (" + plans.no_plan_reason + ")"));
  }
  const int count = static_cast<int>(plans.plans.size());
  std::vector<int> selected;
  if (args.Has("--plan") && args.Has("--all")) {
    throw std::invalid_argument("--plan and --all exclude each other");
  }
  if (args.Has("--plan")) {
    selected.push_back(args.GetInt("--plan", 1, 1, count) - 1);  // numbered from 1
  } else {
    for (int k = 0; k < count; ++k) selected.push_back(k);
  }
  ecgrasp::control::AutomatonOptions automaton_options;
  automaton_options.grasp_torque_limit_Nm =
      args.GetDouble("--torque", automaton_options.grasp_torque_limit_Nm, 1e-3, 100.0);
  const ecgrasp::robot::RobotModel model = ecgrasp::robot::RobotModel::FromUrdfFile(urdf);
  const bool several = selected.size() > 1;
  const bool check = !args.Has("--no-collision-check");
  std::optional<ecgrasp::robot::MotionCollisionChecker> checker;
  if (check) checker.emplace(ecgrasp::sim::SceneCollisionChecker(scene, model, urdf));
  std::vector<ecgrasp::sim::PlanExecution> runs;
  int rejected = 0;
  for (const int k : selected) {
    ecgrasp::sim::ExecutionOptions options;
    std::optional<ecgrasp::sim::FrameRecorder> frames;
    if (args.Has("--frames")) {
      frames.emplace(scene, args.Get("--frames"), "plan_" + std::to_string(k + 1) + "_");
      options.on_frame = frames->AsCallback();
    }
    ecgrasp::control::CheckedAutomaton checked;
    try {
      runs.push_back(ecgrasp::sim::RunPlanOfFile(scene, urdf, params, model, plans, k,
                                                 automaton_options, checker ? &*checker : nullptr,
                                                 options, &checked));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(args.Get("--plans") + ": plan " + std::to_string(k + 1) + ": " +
                                  e.what());
    }
    if (args.Has("--automaton")) {
      const std::string path = PerPlanPath(args.Get("--automaton"), k + 1, several);
      ecgrasp::io::WriteAutomatonFile(checked.automaton, path);
      std::printf("wrote %s\n", path.c_str());
    }
    if (args.Has("--automaton-xml")) {
      const std::string path = PerPlanPath(args.Get("--automaton-xml"), k + 1, several);
      ecgrasp::io::WriteAutomatonXmlFile(checked.automaton, path);
      std::printf("wrote %s\n", path.c_str());
    }
    if (runs.back().result.outcome == "collision") {
      ++rejected;
    } else if (frames) {
      std::printf("wrote %zu frames %s/plan_%d_*.png\n", frames->paths().size(),
                  args.Get("--frames").c_str(), k + 1);
    }
    std::printf("%s\n", ecgrasp::sim::DescribeExecution(runs.back()).c_str());
    std::fflush(stdout);
  }
  int successes = 0;
  for (const auto& run : runs) successes += run.result.success ? 1 : 0;
  std::printf("%d of %zu plans succeeded", successes, runs.size());
  if (check) std::printf(", %d rejected by the collision check", rejected);
  std::printf("\n");
  if (args.Has("--report")) {
    ecgrasp::io::WriteTextFile(args.Get("--report"),
                               ecgrasp::sim::FormatExecutionReport(scene.name, runs));
    std::printf("wrote %s\n", args.Get("--report").c_str());
  }
  return 0;
}

// The command line: usage, description, every option and the epilog --help prints.
ecgrasp::cli::ArgParser MakeArgParser() {
  ecgrasp::cli::ArgParser args(
      "ecgrasp-sim --scene SCENE.json [--plans PLANS.json [--plan K | --all] | --grasp] [options]",
      "Builds the Bullet world of a scene (every primitive static, the target box dynamic) with\n"
      "the Barrett WAM + BarrettHand BH-262 from URDF on its fixed base at the scene's\n"
      "robot_base pose, and simulates it.\n"
      "With --plans it executes plans that ecgrasp-plan made from a depth image of this scene\n"
      "(all of them, or --plan K): each plan becomes a hybrid automaton of hybrid\n"
      "position/force controllers switched by contact (approach, positioning, sliding, caging,\n"
      "the grasp, lift 15 cm, hold 2 s), run on the scene's true geometry in a fresh world.\n"
      "One line per plan: its grasp kind, success (the object rose >= 10 cm, touched by >= 2\n"
      "fingers, slipped < 1 cm in the hold, no arm link touched the scene) or the failure, the\n"
      "mode it happened in and why. Before running, the free-space motions are checked with\n"
      "FCL against an OctoMap octree (5 mm) of the points the scene's camera measures: the\n"
      "hand, and the arm's links at the inverse kinematics along each straight motion. The\n"
      "first pre-grasp orientation that is free is used; a plan with none is reported as\n"
      "'collision', naming the hand part or arm link, the mode and the place.\n"
      "With --grasp it grasps the object from above (palm along gravity, fingers across its\n"
      "shorter side), lifts it 10 cm and holds it 2 s, and reports lift, slip and the F/T.\n"
      "Otherwise the arm holds --arm-q under joint PD with gravity compensation for --duration\n"
      "seconds and the tool reports how far the object moved (a stable scene should not move\n"
      "it).",
      "Exit status: 0 when it ran (with --plans even if plans failed; with --grasp only if the\n"
      "object was held), 1 if --grasp did not hold the object or could not reach it, 2 on bad\n"
      "arguments or a bad input file.\n\n"
      "Examples:\n"
      "  ecgrasp-render --scene data/scenes/table_edge/scene.json --out /tmp/edge\n"
      "  ecgrasp-plan /tmp/edge --out /tmp/edge/plans.json\n"
      "  ecgrasp-sim --scene data/scenes/table_edge/scene.json --plans /tmp/edge/plans.json \\\n"
      "      --report /tmp/edge/report.json\n"
      "  ecgrasp-sim --scene data/scenes/table_edge/scene.json --plans /tmp/edge/plans.json \\\n"
      "      --plan 7 --frames /tmp/edge/frames\n"
      "  ecgrasp-sim --scene data/scenes/table_open/scene.json --duration 2\n"
      "  ecgrasp-sim --scene data/scenes/table_edge/scene.json --grasp --torque 2.0");
  args.AddOption("--scene", "FILE", "scene.json (required)");
  args.AddOption("--urdf", "FILE", "robot URDF (default: the installed/bundled wam7_bh262.urdf)");
  args.AddOption("--params", "FILE", "physics parameters JSON (see --print-params)");
  args.AddFlag("--print-params", "print the physics parameters in use as JSON and exit");
  args.AddOption("--duration", "S", "seconds to simulate without --grasp, at most 300 (default 2)");
  args.AddOption("--arm-q", "Q1,...,Q7",
                 "arm configuration [rad] held without --grasp (default 0,-1.5,0,2.9,0,0,0: "
                 "folded up, away from the table)");
  args.AddOption("--plans", "FILE", "plans.json of ecgrasp-plan on a depth image of the scene");
  args.AddOption("--plan", "K",
                 "with --plans: execute only plan K (numbered from 1 as ecgrasp-plan prints them; "
                 "default all)");
  args.AddFlag("--all", "with --plans: execute every plan (the default)");
  args.AddOption("--report", "FILE", "with --plans: write every run's mode log as JSON");
  args.AddOption("--frames", "DIR",
                 "with --plans: write a picture every 0.1 s of simulated time, from the scene's "
                 "camera with the robot drawn in, the object and contacts highlighted "
                 "(DIR/plan_K_NNNN.png)");
  args.AddOption("--automaton", "FILE",
                 "with --plans: write each plan's hybrid automaton as JSON (FILE.K.json for "
                 "plan K when several run)");
  args.AddOption("--automaton-xml", "FILE",
                 "with --plans: write each plan's hybrid automaton as XML of the hybrid "
                 "automaton library (tu-rbo/hybrid-automaton-library; FILE.K.xml as above)");
  args.AddFlag("--no-collision-check",
               "with --plans: run plans whose free-space motions hit a measured point (by "
               "default they are reported and not run)");
  args.AddFlag("--grasp", "grasp the object from above, lift 10 cm, hold 2 s");
  args.AddOption("--torque", "NM", "finger torque limit of the grasp [N m] (default 2.0)");
  return args;
}

// The options that only --plans uses are refused without it: ignored, a forgotten --plans
// would run the hold or the grasp instead and write none of the files asked for.
void RejectPlanOptionsWithoutPlans(const ecgrasp::cli::ArgParser& args) {
  for (const char* option : {"--plan", "--all", "--report", "--frames", "--automaton",
                             "--automaton-xml", "--no-collision-check"}) {
    if (args.Has(option)) throw std::invalid_argument(std::string(option) + " needs --plans");
  }
}

// What the world was built with: the scene's primitives and box, the step and the solver.
void PrintWorldSummary(const ecgrasp::scene::Scene& scene, const ecgrasp::sim::World& world,
                       const ecgrasp::sim::PhysicsParams& params) {
  std::printf(
      "%s: %d static primitives, target box %.3f x %.3f x %.3f m %.3f kg; step %.4f s, "
      "%d solver iterations\n",
      scene.name.c_str(), world.num_static_objects(), scene.object.extents_m.x(),
      scene.object.extents_m.y(), scene.object.extents_m.z(), scene.object.mass_kg,
      params.time_step_s, params.solver_iterations);
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// --grasp: the top grasp, lift and hold, reported. Returns the exit status: 0 if the object
// was held, 1 if it was not or could not be reached.
int GraspFromAbove(ecgrasp::sim::World& world, const std::string& urdf, double torque_Nm) {
  const auto start = std::chrono::steady_clock::now();
  ecgrasp::sim::TopGraspOptions options;
  options.torque_limit_Nm = torque_Nm;
  const ecgrasp::sim::TopGraspResult r =
      ecgrasp::sim::RunTopGrasp(world, ecgrasp::robot::RobotModel::FromUrdfFile(urdf), options);
  const double wall = SecondsSince(start);
  if (!r.reachable) {
    std::printf("grasp: not held: %s\n", r.reason.c_str());
    return 1;
  }
  std::printf("grasp: palm at (%.3f, %.3f, %.3f) m, %d hand-object contacts after closing\n",
              r.X_WPalm_grasp.translation().x(), r.X_WPalm_grasp.translation().y(),
              r.X_WPalm_grasp.translation().z(), r.contacts_after_closing);
  std::printf(
      "palm lifted %.1f mm, object %.1f mm; slip %.1f mm while lifting, %.1f mm while "
      "holding\n",
      1e3 * r.palm_lifted_m, 1e3 * r.lifted_m, 1e3 * r.slip_lift_m, 1e3 * r.slip_hold_m);
  std::printf("F/T force while holding (world) %.3f %.3f %.3f N; object weight %.3f N\n",
              r.mean_force_W_N.x(), r.mean_force_W_N.y(), r.mean_force_W_N.z(), r.weight_N);
  std::printf("%s; simulated %.2f s in %.2f s wall (%.1fx real time)\n",
              r.held ? "held" : ("not held: " + r.reason).c_str(), r.simulated_s, wall,
              r.simulated_s / wall);
  return r.held ? 0 : 1;
}

// Without --plans or --grasp: the arm held at q_hold (clamped to its joint limits) for
// duration_s, and how far the object moved, which a scene that rests as it claims keeps near 0.
void HoldArm(ecgrasp::sim::World& world, const ecgrasp::sim::PhysicsParams& params,
             const Eigen::VectorXd& q_hold, double duration_s) {
  const auto start = std::chrono::steady_clock::now();
  world.ResetArm(world.ArmLowerLimits().cwiseMax(q_hold).cwiseMin(world.ArmUpperLimits()));
  ecgrasp::sim::ArmController arm;
  arm.SetJointTarget(world.ArmPositions());
  ecgrasp::sim::HandController hand;
  const Eigen::Vector3d p_WO_start = world.ObjectPose().translation();
  const int steps = static_cast<int>(std::lround(duration_s / params.time_step_s));
  int max_contacts = 0;
  for (int i = 0; i < steps; ++i) {
    arm.Update(world);
    hand.Update(world);
    world.Step();
    max_contacts = std::max(max_contacts, world.num_solved_contact_points());
  }
  const double wall = SecondsSince(start);
  const Eigen::Vector3d moved = world.ObjectPose().translation() - p_WO_start;
  const Eigen::Isometry3d X_WPalm = world.PalmPose();
  const ecgrasp::sim::Wrench ft = world.SensorWrench();
  std::printf("simulated %.2f s in %.3f s wall (%.1fx real time), up to %d contact points\n",
              world.time_s(), wall, world.time_s() / std::max(wall, 1e-9), max_contacts);
  std::printf(
      "object moved %.2f mm (%.2f, %.2f, %.2f); palm at (%.3f, %.3f, %.3f) m; F/T "
      "force %.2f %.2f %.2f N\n",
      1e3 * moved.norm(), 1e3 * moved.x(), 1e3 * moved.y(), 1e3 * moved.z(),
      X_WPalm.translation().x(), X_WPalm.translation().y(), X_WPalm.translation().z(),
      ft.force_N.x(), ft.force_N.y(), ft.force_N.z());
}

int Run(int argc, const char* const* argv) {
  ecgrasp::cli::ArgParser args = MakeArgParser();
  if (const auto code = args.ParseOrExitCode("ecgrasp-sim", argc, argv)) return *code;
  ecgrasp::sim::PhysicsParams params;
  if (args.Has("--params")) params = ecgrasp::sim::ReadPhysicsParamsFile(args.Get("--params"));
  if (args.Has("--print-params")) {
    std::cout << ecgrasp::sim::FormatPhysicsParams(params);
    return 0;
  }
  if (!args.positionals().empty() || !args.Has("--scene")) {
    std::cerr << "ecgrasp-sim: expected --scene FILE (see --help)\n";
    return 2;
  }
  const double duration_s = args.GetDouble("--duration", 2.0, 0.0, 300.0);
  const double torque_Nm = args.GetDouble("--torque", 2.0, 1e-3, 100.0);
  const Eigen::VectorXd q_hold =
      args.Has("--arm-q") ? ParseJoints(args.Get("--arm-q"))
                          : (Eigen::VectorXd(7) << 0.0, -1.5, 0.0, 2.9, 0.0, 0.0, 0.0).finished();
  const std::string urdf = args.Get("--urdf", ecgrasp::robot::DefaultUrdfPath());

  const ecgrasp::scene::Scene scene = ecgrasp::scene::ReadSceneFile(args.Get("--scene"));
  if (args.Has("--plans")) {
    if (args.Has("--grasp")) throw std::invalid_argument("--plans and --grasp exclude each other");
    return RunPlans(args, scene, params, urdf);
  }
  RejectPlanOptionsWithoutPlans(args);
  const auto world = ecgrasp::sim::World::Create(scene, urdf, params);
  PrintWorldSummary(scene, *world, params);
  if (args.Has("--grasp")) return GraspFromAbove(*world, urdf, torque_Nm);
  HoldArm(*world, params, q_hold, duration_s);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return ecgrasp::cli::Main("ecgrasp-sim", argc, argv, Run); }
