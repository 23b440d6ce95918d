#include "ecgrasp/eval/evaluate.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <random>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "../io/json_reader.h"
#include "ecgrasp/io/camera_file.h"
#include "ecgrasp/pipeline/overlay.h"
#include "ecgrasp/scene/ground_truth.h"
#include "ecgrasp/scene/render_outputs.h"
#include "ecgrasp/scene/renderer.h"
#include "ecgrasp/sim/run_plans.h"

namespace ecgrasp::eval {
namespace {

using nlohmann::ordered_json;

constexpr ece::EceKind kGraspKinds[] = {ece::EceKind::kSurfaceGrasp, ece::EceKind::kWallGrasp,
                                        ece::EceKind::kEdgeGrasp};

std::string KindOf(const std::string& name) {
  const std::size_t underscore = name.find('_');
  return underscore == std::string::npos ? name : name.substr(0, underscore);
}

std::string Percent(int part, int whole) {
  if (whole == 0) return "–";
  char text[16];
  std::snprintf(text, sizeof text, "%.0f %%", 100.0 * part / whole);
  return text;
}

std::string Fixed(double value, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

// FNV-1a of the text: a seed that is the same on every machine (std::hash is not).
std::uint64_t Fnv1a(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

// A uniform draw in [-1, 1) from the generator's top 53 bits (std::uniform_real_distribution
// differs between standard libraries).
double Symmetric(std::mt19937_64& rng) {
  return 2.0 * static_cast<double>(rng() >> 11) * 0x1.0p-53 - 1.0;
}

// {"surface_grasp": {a_name: a, b_name: b}, ...}: two per-kind counts side by side.
ordered_json ByGraspKind(const char* a_name, const std::map<ece::EceKind, int>& a,
                         const char* b_name, const std::map<ece::EceKind, int>& b) {
  ordered_json kinds = ordered_json::object();
  for (const ece::EceKind kind : kGraspKinds) {
    kinds[std::string(ece::ToString(kind))] = {{a_name, CountOf(a, kind)},
                                               {b_name, CountOf(b, kind)}};
  }
  return kinds;
}

// "part/whole (p %)".
std::string Fraction(int part, int whole) {
  return std::to_string(part) + "/" + std::to_string(whole) + " (" + Percent(part, whole) + ")";
}

ordered_json TotalsJson(const Totals& t) {
  ordered_json j;
  j["scenes"] = t.scenes;
  j["scenes_with_plan"] = t.scenes_with_plan;
  j["plans"] = t.plans;
  j["min_plans"] = t.min_plans;
  j["plans_per_scene"] = t.scenes > 0 ? static_cast<double>(t.plans) / t.scenes : 0.0;
  j["real"] = t.real;
  j["shadow_edges"] = t.shadow_edges;
  j["by_grasp_kind"] = ByGraspKind("plans", t.plans_by_kind, "real", t.real_by_kind);
  j["plan_time_s"] = t.plan_time_s;
  if (t.simulated > 0) {
    ordered_json simulation;
    simulation["plans"] = t.simulated;
    simulation["successes"] = t.successes;
    simulation["by_grasp_kind"] =
        ByGraspKind("plans", t.simulated_by_kind, "successes", t.success_by_kind);
    simulation["outcomes"] = t.outcomes;
    simulation["failure_reasons"] = t.failure_reasons;
    simulation["sim_time_s"] = t.sim_time_s;
    simulation["ranking"] = {{"scenes", t.ranked_scenes},
                             {"top_ranked_successes", t.top_ranked_successes},
                             {"random_plan_successes", t.random_plan_successes}};
    if (t.perturbed_runs > 0) {
      ordered_json perturbed;
      perturbed["runs"] = t.perturbed_runs;
      perturbed["successes"] = t.perturbed_successes;
      perturbed["by_grasp_kind"] =
          ByGraspKind("runs", t.perturbed_runs_by_kind, "successes", t.perturbed_successes_by_kind);
      perturbed["plans"] = t.perturbed_plans;
      perturbed["robust_plans"] = t.robust_plans;
      simulation["perturbed"] = std::move(perturbed);
    }
    j["simulation"] = std::move(simulation);
  }
  return j;
}

// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

void TotalsTable(const std::vector<std::pair<std::string, Totals>>& rows, std::ostream& out) {
  out << "| scenes | with a plan | plans (per scene, fewest) | surface real | wall real | edge "
         "real | all real |\n|---|---|---|---|---|---|---|\n";
  for (const auto& row : rows) {
    const std::string& name = row.first;
    const Totals& t = row.second;
    auto kind = [&](ece::EceKind k) {
      return Fraction(CountOf(t.real_by_kind, k), CountOf(t.plans_by_kind, k));
    };
    out << "| " << name << ": " << t.scenes << " | " << t.scenes_with_plan << " | " << t.plans
        << " (" << Fixed(t.scenes > 0 ? static_cast<double>(t.plans) / t.scenes : 0.0, 2) << ", "
        << t.min_plans << ") | " << kind(ece::EceKind::kSurfaceGrasp) << " | "
        << kind(ece::EceKind::kWallGrasp) << " | " << kind(ece::EceKind::kEdgeGrasp) << " | "
        << Fraction(t.real, t.plans) << " |\n";
  }
}

// A failure's mode and reason with every number replaced by '#' (so that failures of one kind
// count together): "# edge_grasp (ECE #): protrude | the object was not pushed over the edge
// within # s".
std::string FailureKind(const PlanVerdict& v) {
  std::string text = v.failed_mode + " | " + v.sim_reason;
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    if (std::isdigit(static_cast<unsigned char>(text[i])) ||
        (text[i] == '-' && i + 1 < text.size() &&
         std::isdigit(static_cast<unsigned char>(text[i + 1])) &&
         (i == 0 || !std::isalnum(static_cast<unsigned char>(text[i - 1]))))) {
      ++i;
      while (i < text.size() && (std::isalnum(static_cast<unsigned char>(text[i])) ||
                                 text[i] == '.' || (text[i] == '-' && (text[i - 1] == 'e')))) {
        ++i;
      }
      out += '#';
    } else {
      out += text[i++];
    }
  }
  return out;
}

void SimulationTables(const std::vector<std::pair<std::string, Totals>>& rows, std::ostream& out) {
  out << "\n## Simulated\n\n| scenes | surface | wall | edge | all | outcomes | time [s] |\n"
         "|---|---|---|---|---|---|---|\n";
  for (const auto& row : rows) {
    const std::string& name = row.first;
    const Totals& t = row.second;
    auto kind = [&](ece::EceKind k) {
      return Fraction(CountOf(t.success_by_kind, k), CountOf(t.simulated_by_kind, k));
    };
    std::string outcomes;
    for (const auto& [outcome, count] : t.outcomes) {
      outcomes += (outcomes.empty() ? "" : ", ") + outcome + " " + std::to_string(count);
    }
    out << "| " << name << " | " << kind(ece::EceKind::kSurfaceGrasp) << " | "
        << kind(ece::EceKind::kWallGrasp) << " | " << kind(ece::EceKind::kEdgeGrasp) << " | "
        << Fraction(t.successes, t.simulated) << " | " << outcomes << " | "
        << Fixed(t.sim_time_s, 1) << " |\n";
  }
  const Totals& all = rows.back().second;
  out << "\nRanking: the top-ranked plan succeeded in " << all.top_ranked_successes << " of "
      << all.ranked_scenes << " scenes with a plan ("
      << Percent(all.top_ranked_successes, all.ranked_scenes) << "); a plan drawn at random, in "
      << Fixed(all.random_plan_successes, 1) << " expected ("
      << (all.ranked_scenes > 0
              ? Fixed(100.0 * all.random_plan_successes / all.ranked_scenes, 0) + " %"
              : std::string("–"))
      << ").\n";
  if (all.perturbed_runs > 0) {
    auto kind = [&](ece::EceKind k) {
      return std::string(ece::ToString(k)) + " " +
             Fraction(CountOf(all.perturbed_successes_by_kind, k),
                      CountOf(all.perturbed_runs_by_kind, k));
    };
    out << "\nWith the object's pose perturbed: " << all.perturbed_successes << " of "
        << all.perturbed_runs << " runs succeeded ("
        << Percent(all.perturbed_successes, all.perturbed_runs) << "; "
        << kind(ece::EceKind::kSurfaceGrasp) << ", " << kind(ece::EceKind::kWallGrasp) << ", "
        << kind(ece::EceKind::kEdgeGrasp) << "); " << all.robust_plans << " of "
        << all.perturbed_plans << " plans succeeded in every run.\n";
  }
  std::vector<std::pair<int, std::string>> counted;
  for (const auto& [reason, count] : all.failure_reasons) counted.emplace_back(-count, reason);
  std::sort(counted.begin(), counted.end());
  out << "\nWhy the others did not succeed (numbers replaced by #):\n\n";
  for (const auto& [count, reason] : counted) out << "- " << -count << " × " << reason << "\n";
}

ordered_json SceneJson(const SceneResult& r) {
  ordered_json s;
  s["name"] = r.name;
  s["kind"] = r.kind;
  ordered_json eces = ordered_json::object();
  for (const auto& [kind, count] : r.eces) eces[std::string(ece::ToString(kind))] = count;
  s["eces"] = std::move(eces);
  s["graph"] = {{"vertices", r.graph_vertices}, {"edges", r.graph_edges}};
  ordered_json plans = ordered_json::array();
  for (const PlanVerdict& v : r.plans) {
    ordered_json p = {
        {"plan", v.plan},           {"grasp_kind", std::string(ece::ToString(v.grasp_kind))},
        {"grasp_ece", v.grasp_ece}, {"real", v.real},
        {"reason", v.reason},       {"shadow_edge", v.shadow_edge}};
    if (!v.outcome.empty()) {
      p["outcome"] = v.outcome;
      p["sim_reason"] = v.sim_reason;
      p["failed_mode"] = v.failed_mode;
      p["simulated_s"] = v.simulated_s;
      p["sim_wall_s"] = v.sim_wall_s;
      if (v.perturbed_runs > 0) {
        p["perturbed_runs"] = v.perturbed_runs;
        p["perturbed_successes"] = v.perturbed_successes;
      }
    }
    plans.push_back(std::move(p));
  }
  s["plans"] = std::move(plans);
  s["no_plan_reason"] = r.no_plan_reason;
  s["plan_time_s"] = r.plan_time_s;
  s["simulated"] = r.simulated;
  s["sim_time_s"] = r.sim_time_s;
  return s;
}

}  // namespace

bool SimOptions::IsValid(std::string* error) const {
  std::string message;
  if (perturbed_runs < 0 || perturbed_runs > 100) {
    message = "perturbed_runs must be in 0..100, got " + std::to_string(perturbed_runs);
  } else if (!(std::isfinite(perturb_position_m) && perturb_position_m >= 0.0)) {
    message = "perturb_position_m must be a finite number >= 0";
  } else if (!(std::isfinite(perturb_yaw_rad) && perturb_yaw_rad >= 0.0)) {
    message = "perturb_yaw_rad must be a finite number >= 0";
  }
  if (error != nullptr) *error = message;
  return message.empty();
}

scene::Scene PerturbedScene(const scene::Scene& scene, const SimOptions& sim, int plan, int run) {
  std::mt19937_64 rng(Fnv1a(scene.name) ^ (static_cast<std::uint64_t>(plan) << 32) ^
                      static_cast<std::uint64_t>(run));
  Eigen::Vector3d up = -sim.physics.gravity_W;
  up = up.norm() > 0.0 ? Eigen::Vector3d(up.normalized()) : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d a = up.unitOrthogonal();
  const Eigen::Vector3d b = up.cross(a);
  const double da = sim.perturb_position_m * Symmetric(rng);
  const double db = sim.perturb_position_m * Symmetric(rng);
  const double yaw = sim.perturb_yaw_rad * Symmetric(rng);
  scene::Scene moved = scene;
  Eigen::Isometry3d& X = moved.object.X_WO;
  X.linear() = Eigen::AngleAxisd(yaw, up).toRotationMatrix() * X.linear();
  X.translation() += da * a + db * b;
  return moved;
}

SceneResult EvaluateScene(const scene::Scene& scene, const pipeline::PipelineParams& params,
                          const JudgeOptions& judge, const SimOptions* sim,
                          const std::string& overlay_png) {
  std::string error;
  if (sim != nullptr && !sim->IsValid(&error)) {
    throw std::invalid_argument("eval::EvaluateScene: SimOptions." + error);
  }
  SceneResult result;
  result.name = scene.name;
  result.kind = KindOf(scene.name);
  const scene::RenderedFrame frame = scene::Render(scene);
  // The camera.json and object.json ecgrasp-render writes, read back as ecgrasp-plan reads
  // them: the evaluation plans (and with --sim, executes) what the CLI does on the same scene.
  const io::CameraFile camera = io::ReadBack(scene::CameraFileOf(scene));
  const io::ObjectFile object = io::ReadBack(scene::ObjectFileOf(scene));
  pipeline::PlanInputs inputs =
      pipeline::MakePlanInputs(perception::DepthImage::FromUnits(camera.intrinsics, frame.depth),
                               camera, object, scene.name + " camera", scene.name + " object");
  // The robot_base.json ecgrasp-render writes, read back: where the robot stands.
  inputs.robot = pipeline::RobotPlacement{
      sim != nullptr ? sim->urdf_path : robot::DefaultUrdfPath(),
      io::ParsePose(io::FormatPoseFile(scene.X_WRobotBase), scene.name + " robot_base")};
  const auto start = std::chrono::steady_clock::now();
  const pipeline::PlanResult planned = pipeline::PlanFromDepth(inputs, params);
  result.plan_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!overlay_png.empty()) pipeline::WriteOverlay(inputs, planned, overlay_png);
  for (const ece::Ece& e : planned.eces) ++result.eces[e.kind];
  const planning::EceGraph& graph = planned.planner.graph;
  result.graph_vertices = graph.num_vertices();
  result.graph_edges = graph.num_edges();
  result.no_plan_reason = planned.planner.search.plans.empty()
                              ? (planned.planner.start_vertex ? planned.planner.search.reason
                                                              : planned.planner.start_reason)
                              : "";
  const scene::GroundTruth truth = scene::ComputeGroundTruth(scene, frame);
  const JudgeContext context = PrepareJudge(scene, truth, &frame, judge);
  int number = 0;
  for (const planning::Plan& plan : planned.planner.search.plans) {
    const ece::Ece& grasp = graph.ece(*graph.VertexOfId(plan.ece_ids.back()));
    const GraspJudgement j = JudgeGrasp(truth, context, grasp, judge);
    PlanVerdict v;
    v.plan = ++number;
    v.grasp_kind = grasp.kind;
    v.grasp_ece = grasp.id;
    v.real = j.real;
    v.reason = j.reason;
    v.shadow_edge = j.shadow_edge;
    result.plans.push_back(std::move(v));
  }
  if (sim != nullptr && !result.plans.empty()) {
    const auto sim_start = std::chrono::steady_clock::now();
    result.simulated = true;
    // The plans.json ecgrasp-plan would write, read back: the runs are ecgrasp-sim's on that
    // file, to the bit.
    const io::PlanFile file = io::ReadBack(pipeline::ToPlanFile(planned, params.eces.so3_level));
    const robot::RobotModel model = robot::RobotModel::FromUrdfFile(sim->urdf_path);
    std::optional<robot::MotionCollisionChecker> checker;
    if (sim->collision_check) {
      checker.emplace(sim::SceneCollisionChecker(scene, model, sim->urdf_path));
    }
    for (std::size_t k = 0; k < result.plans.size(); ++k) {
      const sim::PlanExecution run =
          sim::RunPlanOfFile(scene, sim->urdf_path, sim->physics, model, file, static_cast<int>(k),
                             {}, checker ? &*checker : nullptr);
      PlanVerdict& v = result.plans[k];
      v.outcome = run.result.outcome;
      v.sim_reason = run.result.reason;
      v.failed_mode = run.result.failed_mode;
      v.simulated_s = run.result.simulated_s;
      v.sim_wall_s = run.result.wall_s;
      // The same plan on the object as it truly is, a little off from what the camera saw.
      for (int i = 0; i < sim->perturbed_runs; ++i) {
        const sim::PlanExecution again =
            sim::RunPlanOfFile(PerturbedScene(scene, *sim, v.plan, i), sim->urdf_path, sim->physics,
                               model, file, static_cast<int>(k), {}, checker ? &*checker : nullptr);
        ++v.perturbed_runs;
        v.perturbed_successes += again.result.success ? 1 : 0;
      }
    }
    result.sim_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - sim_start).count();
  }
  return result;
}

std::vector<std::string> SceneKinds(const std::vector<SceneResult>& results) {
  std::vector<std::string> kinds;
  for (const SceneResult& r : results) {
    if (std::find(kinds.begin(), kinds.end(), r.kind) == kinds.end()) kinds.push_back(r.kind);
  }
  return kinds;
}

int CountOf(const std::map<ece::EceKind, int>& counts, ece::EceKind kind) {
  const auto it = counts.find(kind);
  return it == counts.end() ? 0 : it->second;
}

Totals Summarize(const std::vector<SceneResult>& results, const std::string& kind) {
  Totals t;
  bool first = true;
  for (const SceneResult& r : results) {
    if (!kind.empty() && r.kind != kind) continue;
    ++t.scenes;
    const int plans = static_cast<int>(r.plans.size());
    t.scenes_with_plan += plans > 0 ? 1 : 0;
    t.plans += plans;
    t.min_plans = first ? plans : std::min(t.min_plans, plans);
    first = false;
    t.plan_time_s += r.plan_time_s;
    t.sim_time_s += r.sim_time_s;
    if (r.simulated && plans > 0) {
      int succeeded = 0;
      for (const PlanVerdict& v : r.plans) succeeded += v.outcome == "success" ? 1 : 0;
      ++t.ranked_scenes;
      t.top_ranked_successes += r.plans.front().outcome == "success" ? 1 : 0;
      t.random_plan_successes += static_cast<double>(succeeded) / plans;
    }
    for (const PlanVerdict& v : r.plans) {
      ++t.plans_by_kind[v.grasp_kind];
      if (v.real) {
        ++t.real_by_kind[v.grasp_kind];
        ++t.real;
      }
      t.shadow_edges += v.shadow_edge ? 1 : 0;
      if (v.outcome.empty()) continue;
      ++t.simulated;
      ++t.simulated_by_kind[v.grasp_kind];
      ++t.outcomes[v.outcome];
      if (v.outcome == "success") {
        ++t.successes;
        ++t.success_by_kind[v.grasp_kind];
      } else {
        ++t.failure_reasons[v.outcome + " | " + FailureKind(v)];
      }
      if (v.perturbed_runs > 0) {
        t.perturbed_runs += v.perturbed_runs;
        t.perturbed_successes += v.perturbed_successes;
        t.perturbed_runs_by_kind[v.grasp_kind] += v.perturbed_runs;
        t.perturbed_successes_by_kind[v.grasp_kind] += v.perturbed_successes;
        ++t.perturbed_plans;
        t.robust_plans +=
            v.outcome == "success" && v.perturbed_successes == v.perturbed_runs ? 1 : 0;
      }
    }
  }
  return t;
}

std::string FormatResultsJson(const std::vector<SceneResult>& results) {
  ordered_json root;
  root["format"] = "ecgrasp.eval";
  root["version"] = 1;
  root["totals"] = TotalsJson(Summarize(results));
  ordered_json per_kind = ordered_json::object();
  for (const std::string& kind : SceneKinds(results))
    per_kind[kind] = TotalsJson(Summarize(results, kind));
  root["totals_by_scene_kind"] = std::move(per_kind);
  ordered_json scenes = ordered_json::array();
  for (const SceneResult& r : results) scenes.push_back(SceneJson(r));
  root["scenes"] = std::move(scenes);
  return root.dump(2) + "\n";
}

std::string FormatResultsCsv(const std::vector<SceneResult>& results) {
  std::ostringstream out;
  out << "scene,kind,plan,grasp_kind,grasp_ece,real,reason,outcome,failed_mode,sim_reason,"
         "simulated_s,perturbed_runs,perturbed_successes\n";
  for (const SceneResult& r : results) {
    if (r.plans.empty()) {
      out << CsvField(r.name) << "," << CsvField(r.kind) << ",0,,,," << CsvField(r.no_plan_reason)
          << ",,,,,,\n";
    }
    for (const PlanVerdict& v : r.plans) {
      out << CsvField(r.name) << "," << CsvField(r.kind) << "," << v.plan << ","
          << ece::ToString(v.grasp_kind) << "," << v.grasp_ece << "," << (v.real ? 1 : 0) << ","
          << CsvField(v.reason) << "," << v.outcome << "," << CsvField(v.failed_mode) << ","
          << CsvField(v.sim_reason) << ","
          << (v.outcome.empty() ? std::string() : Fixed(v.simulated_s, 2)) << ","
          << (v.perturbed_runs > 0 ? std::to_string(v.perturbed_runs) : std::string()) << ","
          << (v.perturbed_runs > 0 ? std::to_string(v.perturbed_successes) : std::string()) << "\n";
    }
  }
  return out.str();
}

std::string FormatReportMarkdown(const std::vector<SceneResult>& results) {
  std::ostringstream out;
  out << "# ecgrasp-eval\n\nFinal grasps judged against the renderer's ground truth: real when "
         "the grasp uses a true feature the object can be pushed to (README, ecgrasp-eval).\n\n";
  std::vector<std::pair<std::string, Totals>> rows;
  for (const std::string& kind : SceneKinds(results))
    rows.emplace_back(kind, Summarize(results, kind));
  rows.emplace_back("all", Summarize(results));
  TotalsTable(rows, out);
  out << "\nEdge grasps on shadow edges: " << Summarize(results).shadow_edges << ".\n";
  if (Summarize(results).simulated > 0) SimulationTables(rows, out);
  out << "\n## Scenes\n\n| scene | ECEs | plans | real | not real |\n|---|---|---|---|---|\n";
  std::map<std::string, int> reasons;
  for (const SceneResult& r : results) {
    int ece_count = 0;
    for (const auto& [kind, count] : r.eces) ece_count += count;
    int real = 0;
    std::string not_real;
    for (const PlanVerdict& v : r.plans) {
      real += v.real ? 1 : 0;
      if (!v.real) {
        not_real += (not_real.empty() ? "" : "; ") + std::to_string(v.plan) + " " +
                    std::string(ece::ToString(v.grasp_kind)) + ": " + v.reason;
        ++reasons[std::string(ece::ToString(v.grasp_kind)) + ": " + v.reason];
      }
    }
    if (r.plans.empty()) not_real = "no plan: " + r.no_plan_reason;
    out << "| " << r.name << " | " << ece_count << " | " << r.plans.size() << " | " << real << " | "
        << not_real << " |\n";
  }
  if (!reasons.empty()) {
    std::vector<std::pair<int, std::string>> counted;
    for (const auto& [reason, count] : reasons) counted.emplace_back(-count, reason);
    std::sort(counted.begin(), counted.end());
    out << "\n## Grasps judged not real\n\n";
    for (const auto& [count, reason] : counted) out << "- " << -count << " × " << reason << "\n";
  }
  return out.str();
}

std::string FormatSceneResultJson(const SceneResult& result, int index) {
  ordered_json j;
  j["format"] = "ecgrasp.eval-scene";
  j["version"] = 1;
  j["index"] = index;
  j.update(SceneJson(result));
  return j.dump(2) + "\n";
}

SceneResult ParseSceneResultJson(const std::string& text, const std::string& source, int* index) {
  using io::internal::json;
  using io::internal::Reader;
  const Reader r(source);
  const json root = io::internal::ParseObject(r, text, source);
  if (r.String(r.Get(root, "", "format"), "format") != "ecgrasp.eval-scene") {
    r.Fail("format", "expected \"ecgrasp.eval-scene\"");
  }
  if (r.Integer(r.Get(root, "", "version"), "version") != 1) r.Fail("version", "expected 1");
  const int at = r.Integer(r.Get(root, "", "index"), "index");
  if (at < 0) r.Fail("index", "must be >= 0");
  if (index != nullptr) *index = at;
  SceneResult result;
  result.index = at;
  result.name = r.String(r.Get(root, "", "name"), "name");
  result.kind = r.String(r.Get(root, "", "kind"), "kind");
  const json& eces = r.Get(root, "", "eces");
  r.ExpectObject(eces, "eces");
  for (const auto& [kind, count] : eces.items()) {
    const std::string path = "eces." + kind;
    try {
      result.eces[ece::EceKindFromString(kind)] = r.Integer(count, path);
    } catch (const std::invalid_argument&) {
      r.Fail(path, "not an ECE kind");
    }
  }
  const json& graph = r.Get(root, "", "graph");
  result.graph_vertices = r.Integer(r.Get(graph, "graph", "vertices"), "graph.vertices");
  result.graph_edges = r.Integer(r.Get(graph, "graph", "edges"), "graph.edges");
  const json& plans = r.Array(r.Get(root, "", "plans"), "plans");
  for (std::size_t i = 0; i < plans.size(); ++i) {
    const std::string path = Reader::Index("plans", i);
    const json& p = plans[i];
    PlanVerdict v;
    v.plan = r.Integer(r.Get(p, path, "plan"), Reader::Join(path, "plan"));
    const std::string kind =
        r.String(r.Get(p, path, "grasp_kind"), Reader::Join(path, "grasp_kind"));
    try {
      v.grasp_kind = ece::EceKindFromString(kind);
    } catch (const std::invalid_argument&) {
      r.Fail(Reader::Join(path, "grasp_kind"), "not an ECE kind");
    }
    v.grasp_ece = r.Integer(r.Get(p, path, "grasp_ece"), Reader::Join(path, "grasp_ece"));
    v.real = r.Boolean(r.Get(p, path, "real"), Reader::Join(path, "real"));
    v.reason = r.String(r.Get(p, path, "reason"), Reader::Join(path, "reason"));
    v.shadow_edge = r.Boolean(r.Get(p, path, "shadow_edge"), Reader::Join(path, "shadow_edge"));
    if (const json* outcome = r.Find(p, path, "outcome")) {
      v.outcome = r.String(*outcome, Reader::Join(path, "outcome"));
      v.sim_reason = r.String(r.Get(p, path, "sim_reason"), Reader::Join(path, "sim_reason"));
      v.failed_mode = r.String(r.Get(p, path, "failed_mode"), Reader::Join(path, "failed_mode"));
      v.simulated_s = r.Number(r.Get(p, path, "simulated_s"), Reader::Join(path, "simulated_s"));
      v.sim_wall_s = r.Number(r.Get(p, path, "sim_wall_s"), Reader::Join(path, "sim_wall_s"));
      if (const json* runs = r.Find(p, path, "perturbed_runs")) {
        v.perturbed_runs = r.Integer(*runs, Reader::Join(path, "perturbed_runs"));
        v.perturbed_successes = r.Integer(r.Get(p, path, "perturbed_successes"),
                                          Reader::Join(path, "perturbed_successes"));
        if (v.perturbed_runs < 0 || v.perturbed_successes < 0 ||
            v.perturbed_successes > v.perturbed_runs) {
          r.Fail(Reader::Join(path, "perturbed_successes"),
                 "must be in 0..perturbed_runs, and perturbed_runs >= 0");
        }
      }
    }
    result.plans.push_back(std::move(v));
  }
  result.no_plan_reason = r.String(r.Get(root, "", "no_plan_reason"), "no_plan_reason");
  result.plan_time_s = r.Number(r.Get(root, "", "plan_time_s"), "plan_time_s");
  result.simulated = r.Boolean(r.Get(root, "", "simulated"), "simulated");
  result.sim_time_s = r.Number(r.Get(root, "", "sim_time_s"), "sim_time_s");
  return result;
}

}  // namespace ecgrasp::eval
