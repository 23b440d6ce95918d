#pragma once

#include <string>
#include <vector>

#include "ecgrasp/control/build_automaton.h"
#include "ecgrasp/control/motion_check.h"
#include "ecgrasp/io/plan_file.h"
#include "ecgrasp/robot/collision_check.h"
#include "ecgrasp/scene/scene.h"
#include "ecgrasp/sim/execute_plan.h"
#include "ecgrasp/sim/physics_params.h"

namespace ecgrasp::sim {

/// One plan's run, for a report: which plan of the file, its ECE ids and final grasp kind.
struct PlanExecution {
  int plan_index = 0;  ///< into the file's plans (reports and lines number plans from 1)
  std::vector<int> ece_ids;
  std::string grasp_kind;
  ExecutionResult result;
};

/// The points a depth camera at the scene's camera measures, in W: the renderer's frame with
/// its sensor model (what ecgrasp-render writes and ecgrasp-plan reads), deprojected.
std::vector<Eigen::Vector3d> MeasuredPoints(const scene::Scene& scene);

/// What the robot of the scene knows before it moves: MeasuredPoints(scene) as an occupancy
/// octree of `resolution_m` leaves (the object box, grown by 1 cm, left out), checked against
/// the hand and the arm (`model`, link shapes from `urdf_path`, base at scene.X_WRobotBase).
/// @throws as robot::MotionCollisionChecker.
robot::MotionCollisionChecker SceneCollisionChecker(const scene::Scene& scene,
                                                    const robot::RobotModel& model,
                                                    const std::string& urdf_path,
                                                    double resolution_m = 0.005);

/// The automaton of plan `plan_index` of `plans` (a plans.json planned on a depth image of
/// `scene`, in the scene's world frame): the scene's object box, gravity from `physics`, the
/// file's hand pose as the start. With a `checker` (SceneCollisionChecker) the first pre-grasp
/// orientation whose free-space motions it finds free (control::BuildCollisionFreeAutomaton);
/// without, options.grasp_orientation's (collision_free then false, first_hit empty).
/// @throws std::invalid_argument if the index is out of range, the file's frame is not the
///   scene's world (planned without a camera pose) or it has no hand pose.
control::CheckedAutomaton AutomatonForPlan(const scene::Scene& scene, const io::PlanFile& plans,
                                           int plan_index, const PhysicsParams& physics,
                                           const control::AutomatonOptions& options = {},
                                           const robot::MotionCollisionChecker* checker = nullptr);

/// Executes `automaton` (of plan `plan_index` of `plans`) in a fresh World of `scene` with the
/// robot of `urdf_path` (`model` its arm chain, wam_base to bh_palm).
/// @throws as World::Create and ExecutePlan.
PlanExecution SimulatePlan(const scene::Scene& scene, const std::string& urdf_path,
                           const PhysicsParams& physics, const robot::RobotModel& model,
                           const io::PlanFile& plans, int plan_index,
                           const control::HybridAutomaton& automaton,
                           const ExecutionOptions& options = {});

/// A plan not run: every pre-grasp orientation's free-space motion hits a measured point
/// (outcome "collision", the reason naming the hand part or arm link, the mode and the place).
PlanExecution RejectedByCollisionCheck(const io::PlanFile& plans, int plan_index,
                                       const control::MotionHit& hit);

/// Plan `plan_index` of `plans` as ecgrasp-sim runs it: its automaton (AutomatonForPlan, with
/// the `checker` when given), then rejected by the collision check when no pre-grasp
/// orientation is free, else simulated (SimulatePlan) on the arm branch the check found free
/// (control::CheckedAutomaton::arm_branch; without a checker, options.arm_branch). *automaton
/// (if given) receives the
/// automaton built. @throws as AutomatonForPlan and SimulatePlan.
PlanExecution RunPlanOfFile(const scene::Scene& scene, const std::string& urdf_path,
                            const PhysicsParams& physics, const robot::RobotModel& model,
                            const io::PlanFile& plans, int plan_index,
                            const control::AutomatonOptions& automaton_options,
                            const robot::MotionCollisionChecker* checker,
                            const ExecutionOptions& options = {},
                            control::CheckedAutomaton* automaton = nullptr);

/// The runs as JSON ("format": "ecgrasp.execution", "version": 1; README.md, "File formats"):
/// per plan its outcome, reason, failed mode, object rise, hold slip, finger contacts, the arm's
/// first environment contact, simulated and wall time, and every mode entered (name, entry and
/// exit time, the switch that ended it and what it measured, the filtered F/T wrench then, the
/// palm and object positions); then the counts of outcomes per grasp kind.
std::string FormatExecutionReport(const std::string& scene_name,
                                  const std::vector<PlanExecution>& runs);

/// One line (plans numbered from 1, as ecgrasp-plan prints them): "plan 3 [edge_grasp] success:
/// object rose 0.138 m, 19.2 s simulated in 1.1 s" or "plan 1 [surface_grasp] failure in
/// 'positioning': <reason>".
std::string DescribeExecution(const PlanExecution& run);

}  // namespace ecgrasp::sim
