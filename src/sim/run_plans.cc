#include "ecgrasp/sim/run_plans.h"

#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>

#include "ecgrasp/core/check.h"
#include "ecgrasp/scene/renderer.h"
#include "io/json_reader.h"

namespace ecgrasp::sim {
namespace {

using io::internal::ordered_json;
using io::internal::Vector3Json;
using io::internal::WrenchJson;

ordered_json ModeJson(const ModeRecord& m) {
  ordered_json j;
  j["mode"] = m.name;
  j["entry_time_s"] = m.entry_time_s;
  j["exit_time_s"] = m.exit_time_s;
  j["ended_by"] = m.ended_by;
  j["condition"] = m.condition;
  j["wrench_at_switch_W"] = WrenchJson(m.wrench_at_switch_W);
  j["hand_object_contacts"] = m.hand_object_contacts;
  j["hand_environment_contacts"] = m.hand_environment_contacts;
  j["palm_position_entry_m"] = Vector3Json(m.X_WH_entry.translation());
  j["palm_position_exit_m"] = Vector3Json(m.X_WH_exit.translation());
  j["object_position_exit_m"] = Vector3Json(m.p_WO_exit);
  return j;
}

// Plan `plan_index` of the file. @throws std::invalid_argument if there is none.
const planning::Plan& PlanAt(const io::PlanFile& plans, int plan_index) {
  ECGRASP_THROW_UNLESS(
      plan_index >= 0 && plan_index < static_cast<int>(plans.plans.size()),
      "plan " << plan_index << " does not exist (the file has " << plans.plans.size() << " plans)");
  return plans.plans[static_cast<std::size_t>(plan_index)];
}

// A run of that plan, its result still to be filled in.
PlanExecution RunOf(const io::PlanFile& plans, int plan_index) {
  const planning::Plan& plan = PlanAt(plans, plan_index);
  PlanExecution run;
  run.plan_index = plan_index;
  run.ece_ids = plan.ece_ids;
  run.grasp_kind = ece::ToString(plan.grasp_kind);
  return run;
}

}  // namespace

std::vector<Eigen::Vector3d> MeasuredPoints(const scene::Scene& scene) {
  const scene::RenderedFrame frame = scene::Render(scene);
  const core::CameraIntrinsics& k = frame.intrinsics;
  std::vector<Eigen::Vector3d> points;
  points.reserve(frame.depth.size());
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const std::uint16_t d = frame.depth[static_cast<std::size_t>(v) * k.width + u];
      if (d == 0) continue;
      points.push_back(frame.X_WC * (d * k.depth_scale * k.Ray(u, v)));
    }
  }
  return points;
}

robot::MotionCollisionChecker SceneCollisionChecker(const scene::Scene& scene,
                                                    const robot::RobotModel& model,
                                                    const std::string& urdf_path,
                                                    double resolution_m) {
  const core::Obb object_W(scene.object.X_WO.translation(), scene.object.X_WO.linear(),
                           0.5 * scene.object.extents_m);
  return robot::MotionCollisionChecker(
      robot::OccupancyMap::FromPoints(MeasuredPoints(scene), resolution_m, object_W, 0.01),
      control::HandGeometry{}, model, urdf_path, scene.X_WRobotBase);
}

control::CheckedAutomaton AutomatonForPlan(const scene::Scene& scene, const io::PlanFile& plans,
                                           int plan_index, const PhysicsParams& physics,
                                           const control::AutomatonOptions& options,
                                           const robot::MotionCollisionChecker* checker) {
  const planning::Plan& plan = PlanAt(plans, plan_index);
  ECGRASP_THROW_UNLESS(plans.frame == "world" && plans.gravity_source == "camera pose",
                       "the plans are not in the scene's world frame (frame '"
                           << plans.frame << "', gravity from '" << plans.gravity_source
                           << "'): plan on a depth image whose camera.json gives the pose");
  ECGRASP_THROW_UNLESS(plans.hand_pose.has_value(), "the plan file has no hand_pose");
  const core::Obb object_W(scene.object.X_WO.translation(), scene.object.X_WO.linear(),
                           0.5 * scene.object.extents_m);
  if (checker != nullptr) {
    return control::BuildCollisionFreeAutomaton(plan, plans.eces, object_W, physics.gravity_W,
                                                *plans.hand_pose, checker->AsCheck(), options);
  }
  control::CheckedAutomaton result;
  result.automaton = control::BuildAutomaton(plan, plans.eces, object_W, physics.gravity_W,
                                             *plans.hand_pose, options);
  result.orientation = options.grasp_orientation;
  return result;
}

PlanExecution SimulatePlan(const scene::Scene& scene, const std::string& urdf_path,
                           const PhysicsParams& physics, const robot::RobotModel& model,
                           const io::PlanFile& plans, int plan_index,
                           const control::HybridAutomaton& automaton,
                           const ExecutionOptions& options) {
  PlanExecution run = RunOf(plans, plan_index);
  const std::unique_ptr<World> world = World::Create(scene, urdf_path, physics);
  run.result = ExecutePlan(*world, model, automaton, options);
  return run;
}

PlanExecution RejectedByCollisionCheck(const io::PlanFile& plans, int plan_index,
                                       const control::MotionHit& hit) {
  PlanExecution run = RunOf(plans, plan_index);
  run.result.outcome = "collision";
  run.result.failed_mode = hit.mode;
  run.result.reason = control::DescribeHit(hit) + ", in every pre-grasp orientation; not run";
  return run;
}

PlanExecution RunPlanOfFile(const scene::Scene& scene, const std::string& urdf_path,
                            const PhysicsParams& physics, const robot::RobotModel& model,
                            const io::PlanFile& plans, int plan_index,
                            const control::AutomatonOptions& automaton_options,
                            const robot::MotionCollisionChecker* checker,
                            const ExecutionOptions& options, control::CheckedAutomaton* automaton) {
  const control::CheckedAutomaton checked =
      AutomatonForPlan(scene, plans, plan_index, physics, automaton_options, checker);
  if (automaton != nullptr) *automaton = checked;
  if (checker != nullptr && !checked.collision_free) {
    return RejectedByCollisionCheck(plans, plan_index, checked.first_hit);
  }
  // The arm branch the check found free.
  ExecutionOptions run_options = options;
  run_options.arm_branch = checker != nullptr ? checked.arm_branch : options.arm_branch;
  return SimulatePlan(scene, urdf_path, physics, model, plans, plan_index, checked.automaton,
                      run_options);
}

std::string FormatExecutionReport(const std::string& scene_name,
                                  const std::vector<PlanExecution>& runs) {
  ordered_json j;
  j["format"] = "ecgrasp.execution";
  j["version"] = 1;
  j["scene"] = scene_name;
  ordered_json plans = ordered_json::array();
  // Outcome counts per grasp kind, in a fixed (sorted) order.
  std::map<std::string, std::map<std::string, int>> counts;
  for (const PlanExecution& run : runs) {
    const ExecutionResult& r = run.result;
    ordered_json p;
    p["plan"] = run.plan_index + 1;  // as ecgrasp-plan numbers them
    p["ece_ids"] = run.ece_ids;
    p["grasp_kind"] = run.grasp_kind;
    p["outcome"] = r.outcome;
    p["reason"] = r.reason;
    p["failed_mode"] = r.failed_mode;
    p["object_rise_m"] = r.object_rise_m;
    p["slip_hold_m"] = r.slip_hold_m;
    p["finger_contacts"] = r.finger_contacts;
    p["arm_contact"] = r.arm_contact;
    p["simulated_s"] = r.simulated_s;
    p["wall_s"] = r.wall_s;
    ordered_json modes = ordered_json::array();
    for (const ModeRecord& m : r.modes) modes.push_back(ModeJson(m));
    p["modes"] = std::move(modes);
    plans.push_back(std::move(p));
    ++counts[run.grasp_kind][r.outcome];
    ++counts["all"][r.outcome];
  }
  j["plans"] = std::move(plans);
  ordered_json summary = ordered_json::object();
  for (const auto& [kind, by_outcome] : counts) {
    ordered_json k;
    for (const char* outcome : {"success", "failure", "unreachable", "collision"}) {
      const auto it = by_outcome.find(outcome);
      k[outcome] = it == by_outcome.end() ? 0 : it->second;
    }
    summary[kind] = std::move(k);
  }
  j["summary"] = std::move(summary);
  return j.dump(2) + "\n";
}

std::string DescribeExecution(const PlanExecution& run) {
  const ExecutionResult& r = run.result;
  char timing[96];
  std::snprintf(timing, sizeof(timing), "%.1f s simulated in %.1f s", r.simulated_s, r.wall_s);
  std::string line = "plan " + std::to_string(run.plan_index + 1) + " [" + run.grasp_kind + "] ";
  if (r.success) {
    char rise[64];
    std::snprintf(rise, sizeof(rise), "success: object rose %.3f m, ", r.object_rise_m);
    return line + rise + timing;
  }
  line += r.outcome;
  if (!r.failed_mode.empty()) line += " in '" + r.failed_mode + "'";
  return line + ": " + r.reason + " (" + timing + ")";
}

}  // namespace ecgrasp::sim
