#pragma once

#include <map>
#include <string>
#include <vector>

#include "ecgrasp/ece/ece.h"
#include "ecgrasp/eval/judge.h"
#include "ecgrasp/pipeline/plan_from_depth.h"
#include "ecgrasp/scene/scene.h"
#include "ecgrasp/sim/physics_params.h"

namespace ecgrasp::eval {

/// One plan's final grasp, judged against the ground truth.
struct PlanVerdict {
  int plan = 0;  ///< 1-based, as ecgrasp-plan lists it
  ece::EceKind grasp_kind = ece::EceKind::kSurfaceGrasp;
  int grasp_ece = 0;  ///< the final ECE's id
  bool real = false;
  std::string reason;
  bool shadow_edge = false;  ///< an edge grasp on a shadow edge (GraspJudgement::shadow_edge)
  /// With simulation: "success", "failure", "unreachable" or "collision" (rejected by the
  /// collision check; not run), why not a success, the mode it happened in, and the simulated
  /// and wall-clock time. Empty outcome: not simulated.
  std::string outcome;
  std::string sim_reason;
  std::string failed_mode;
  double simulated_s = 0.0;
  double sim_wall_s = 0.0;
  /// With SimOptions::perturbed_runs: the runs of the same plan on the object's true pose
  /// perturbed, and how many of them succeeded.
  int perturbed_runs = 0;
  int perturbed_successes = 0;
};

/// A scene rendered, planned and judged.
struct SceneResult {
  /// Its place in the run's scene list (-1: not in a run).
  int index = -1;
  std::string name;
  /// The generator's kind (the name's part before the first '_': desk, shelf, kitchen), or the
  /// whole name.
  std::string kind;
  std::map<ece::EceKind, int> eces;
  int graph_vertices = 0;
  int graph_edges = 0;
  std::vector<PlanVerdict> plans;
  std::string no_plan_reason;  ///< why plans is empty ("" otherwise)
  double plan_time_s = 0.0;    ///< PlanFromDepth, wall clock
  double sim_time_s = 0.0;     ///< every plan's collision check and simulation, wall clock
  bool simulated = false;
};

/// Executing every plan in simulation, as ecgrasp-sim --plans does (the scene's robot, its true
/// geometry).
struct SimOptions {
  std::string urdf_path;
  sim::PhysicsParams physics;
  /// Check the free-space motions against the measured points first (ecgrasp-sim's default).
  bool collision_check = true;
  /// Robustness: each plan also runs this many times on the scene with the object's true pose
  /// perturbed (the plan, made from the unperturbed depth image, stays as it is, as when the
  /// robot's perception of the object is a little off): shifted in the support plane (the
  /// plane normal to gravity) by up to perturb_position_m along each of two axes and turned
  /// about gravity by up to perturb_yaw_rad, uniformly, from a generator seeded by the scene's
  /// name, the plan and the run (the same draws on every machine).
  int perturbed_runs = 0;
  double perturb_position_m = 0.005;
  double perturb_yaw_rad = 0.05;

  /// perturbed_runs in 0..100, the amplitudes finite and >= 0; otherwise *error names the field.
  bool IsValid(std::string* error = nullptr) const;
};

/// The scene with its object moved as the perturbed run `run` (0-based) of plan `plan`
/// (1-based) draws it (SimOptions).
scene::Scene PerturbedScene(const scene::Scene& scene, const SimOptions& sim, int plan, int run);

/// Renders `scene` (its sensor model), plans on the depth image with `params` (the default hand
/// pose, as ecgrasp-plan), and judges every plan's final grasp with JudgeGrasp on the scene's
/// ground truth; with `sim`, executes every plan (sim::RunPlanOfFile). @throws
/// std::invalid_argument on invalid parameters, std::runtime_error as the renderer and the
/// simulator do.
/// With `overlay_png`, also writes the plan overlay there (pipeline::WriteOverlay: the paper's
/// Fig. 6 for this scene).
SceneResult EvaluateScene(const scene::Scene& scene, const pipeline::PipelineParams& params = {},
                          const JudgeOptions& judge = {}, const SimOptions* sim = nullptr,
                          const std::string& overlay_png = "");

/// Counts over scenes (all of them, or one kind).
struct Totals {
  int scenes = 0;
  int scenes_with_plan = 0;
  int plans = 0;
  int min_plans = 0;  ///< fewest plans in a scene
  std::map<ece::EceKind, int> plans_by_kind;
  std::map<ece::EceKind, int> real_by_kind;
  int real = 0;
  int shadow_edges = 0;  ///< edge grasps on shadow edges (the paper's most common infeasible plan)
  double plan_time_s = 0.0;
  /// Simulation (plans of simulated scenes): plans run or rejected, successes, per grasp kind;
  /// outcomes counted; the reasons of the others with numbers replaced by '#', counted.
  int simulated = 0;
  int successes = 0;
  std::map<ece::EceKind, int> simulated_by_kind;
  std::map<ece::EceKind, int> success_by_kind;
  std::map<std::string, int> outcomes;
  std::map<std::string, int> failure_reasons;
  double sim_time_s = 0.0;
  /// Robustness (plans run perturbed): the perturbed runs and their successes, per grasp kind;
  /// the plans that succeeded in the nominal run and in every perturbed one.
  int perturbed_runs = 0;
  int perturbed_successes = 0;
  std::map<ece::EceKind, int> perturbed_runs_by_kind;
  std::map<ece::EceKind, int> perturbed_successes_by_kind;
  int perturbed_plans = 0;
  int robust_plans = 0;
  /// Ranking (simulated scenes with a plan): scenes whose top-ranked plan (plan 1) succeeded,
  /// and the number expected of a plan drawn at random per scene (the sum over those scenes of
  /// the share of their plans that succeeded).
  int ranked_scenes = 0;
  int top_ranked_successes = 0;
  double random_plan_successes = 0.0;
};

Totals Summarize(const std::vector<SceneResult>& results, const std::string& kind = "");

/// One grasp kind's entry of a per-kind count of Totals (plans_by_kind, success_by_kind, ...),
/// 0 where the kind has none.
int CountOf(const std::map<ece::EceKind, int>& counts, ece::EceKind kind);

/// The scene kinds of `results`, in the order they first appear.
std::vector<std::string> SceneKinds(const std::vector<SceneResult>& results);

/// results.json (format "ecgrasp.eval"): every scene with its counts and verdicts, and the totals
/// overall and per kind.
std::string FormatResultsJson(const std::vector<SceneResult>& results);
/// One scene's result as JSON (format "ecgrasp.eval-scene": results.json's entry for the scene,
/// with `index`, its place in the run), and back. @throws std::runtime_error naming `source` and
/// the field on a malformed file.
std::string FormatSceneResultJson(const SceneResult& result, int index);
SceneResult ParseSceneResultJson(const std::string& text, const std::string& source,
                                 int* index = nullptr);

/// results.csv: one row per plan (scene, kind, plan, grasp_kind, grasp_ece, real, reason), and
/// a row with plan 0 for a scene without plans.
std::string FormatResultsCsv(const std::vector<SceneResult>& results);
/// index.html: the paper's Section V numbers beside ours, charts as inline SVG (final grasp
/// kinds against the paper's 64/27/9 %, simulated success per kind, time per scene), the totals
/// per scene kind, and per scene its overlay (`overlays[i]`, a path relative to the page, or
/// "" for none) and its plans with their verdicts.
std::string FormatReportHtml(const std::vector<SceneResult>& results,
                             const std::vector<std::string>& overlays);
/// report.md: the totals per scene kind and overall (plans per scene, scenes with a plan,
/// final grasps by kind and the share on a real feature the object can reach), a table per
/// scene, and the reasons of the grasps judged not real, counted.
std::string FormatReportMarkdown(const std::vector<SceneResult>& results);

}  // namespace ecgrasp::eval
