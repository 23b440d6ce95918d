#include "ecgrasp/eval/evaluate.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ecgrasp/scene/ground_truth.h"
#include "ecgrasp/scene/renderer.h"

namespace ecgrasp::eval {
namespace {

using nlohmann::ordered_json;

constexpr ece::EceKind kGraspKinds[] = {ece::EceKind::kSurfaceGrasp, ece::EceKind::kWallGrasp,
                                        ece::EceKind::kEdgeGrasp};

std::string KindOf(const std::string& name) {
  const std::size_t underscore = name.find('_');
  return underscore == std::string::npos ? name : name.substr(0, underscore);
}

// The kinds present, in first-seen order.
std::vector<std::string> Kinds(const std::vector<SceneResult>& results) {
  std::vector<std::string> kinds;
  for (const SceneResult& r : results) {
    if (std::find(kinds.begin(), kinds.end(), r.kind) == kinds.end()) kinds.push_back(r.kind);
  }
  return kinds;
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

ordered_json TotalsJson(const Totals& t) {
  ordered_json j;
  j["scenes"] = t.scenes;
  j["scenes_with_plan"] = t.scenes_with_plan;
  j["plans"] = t.plans;
  j["min_plans"] = t.min_plans;
  j["plans_per_scene"] = t.scenes > 0 ? static_cast<double>(t.plans) / t.scenes : 0.0;
  j["real"] = t.real;
  ordered_json by_kind = ordered_json::object();
  for (const ece::EceKind kind : kGraspKinds) {
    const auto plans = t.plans_by_kind.find(kind);
    const auto real = t.real_by_kind.find(kind);
    by_kind[std::string(ece::ToString(kind))] = {
        {"plans", plans == t.plans_by_kind.end() ? 0 : plans->second},
        {"real", real == t.real_by_kind.end() ? 0 : real->second}};
  }
  j["by_grasp_kind"] = std::move(by_kind);
  j["plan_time_s"] = t.plan_time_s;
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
  for (const auto& [name, t] : rows) {
    auto kind = [&](ece::EceKind k) {
      const int plans = t.plans_by_kind.count(k) ? t.plans_by_kind.at(k) : 0;
      const int real = t.real_by_kind.count(k) ? t.real_by_kind.at(k) : 0;
      return std::to_string(real) + "/" + std::to_string(plans) + " (" + Percent(real, plans) + ")";
    };
    out << "| " << name << ": " << t.scenes << " | " << t.scenes_with_plan << " | " << t.plans
        << " (" << Fixed(t.scenes > 0 ? static_cast<double>(t.plans) / t.scenes : 0.0, 2) << ", "
        << t.min_plans << ") | " << kind(ece::EceKind::kSurfaceGrasp) << " | "
        << kind(ece::EceKind::kWallGrasp) << " | " << kind(ece::EceKind::kEdgeGrasp) << " | "
        << t.real << "/" << t.plans << " (" << Percent(t.real, t.plans) << ") |\n";
  }
}

}  // namespace

SceneResult EvaluateScene(const scene::Scene& scene, const pipeline::PipelineParams& params,
                          const JudgeOptions& judge) {
  SceneResult result;
  result.name = scene.name;
  result.kind = KindOf(scene.name);
  const scene::RenderedFrame frame = scene::Render(scene);
  pipeline::PlanInputs inputs;
  inputs.depth = perception::DepthImage::FromUnits(frame.intrinsics, frame.depth);
  inputs.X_WC = scene.camera.X_WC;
  inputs.object = core::Obb(scene.object.X_WO.translation(), scene.object.X_WO.linear(),
                            0.5 * scene.object.extents_m);
  inputs.object_in_camera_frame = false;
  const auto start = std::chrono::steady_clock::now();
  const pipeline::PlanResult planned = pipeline::PlanFromDepth(inputs, params);
  result.plan_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const ece::Ece& e : planned.eces) ++result.eces[e.kind];
  const planning::EceGraph& graph = planned.planner.graph;
  result.graph_vertices = graph.num_vertices();
  result.graph_edges = graph.num_edges();
  result.no_plan_reason = planned.planner.search.plans.empty()
                              ? (planned.planner.start_vertex ? planned.planner.search.reason
                                                              : planned.planner.start_reason)
                              : "";
  const scene::GroundTruth truth = scene::ComputeGroundTruth(scene, frame);
  const JudgeContext context = PrepareJudge(scene, truth, judge);
  int number = 0;
  for (const planning::Plan& plan : planned.planner.search.plans) {
    const ece::Ece& grasp = graph.ece(*graph.VertexOfId(plan.ece_ids.back()));
    const GraspJudgement j = JudgeGrasp(truth, context, grasp, judge);
    result.plans.push_back({++number, grasp.kind, grasp.id, j.real, j.reason});
  }
  return result;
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
    for (const PlanVerdict& v : r.plans) {
      ++t.plans_by_kind[v.grasp_kind];
      if (v.real) {
        ++t.real_by_kind[v.grasp_kind];
        ++t.real;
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
  for (const std::string& kind : Kinds(results))
    per_kind[kind] = TotalsJson(Summarize(results, kind));
  root["totals_by_scene_kind"] = std::move(per_kind);
  ordered_json scenes = ordered_json::array();
  for (const SceneResult& r : results) {
    ordered_json s;
    s["name"] = r.name;
    s["kind"] = r.kind;
    ordered_json eces = ordered_json::object();
    for (const auto& [kind, count] : r.eces) eces[std::string(ece::ToString(kind))] = count;
    s["eces"] = std::move(eces);
    s["graph"] = {{"vertices", r.graph_vertices}, {"edges", r.graph_edges}};
    ordered_json plans = ordered_json::array();
    for (const PlanVerdict& v : r.plans) {
      plans.push_back({{"plan", v.plan},
                       {"grasp_kind", std::string(ece::ToString(v.grasp_kind))},
                       {"grasp_ece", v.grasp_ece},
                       {"real", v.real},
                       {"reason", v.reason}});
    }
    s["plans"] = std::move(plans);
    s["no_plan_reason"] = r.no_plan_reason;
    s["plan_time_s"] = r.plan_time_s;
    scenes.push_back(std::move(s));
  }
  root["scenes"] = std::move(scenes);
  return root.dump(2) + "\n";
}

std::string FormatResultsCsv(const std::vector<SceneResult>& results) {
  std::ostringstream out;
  out << "scene,kind,plan,grasp_kind,grasp_ece,real,reason\n";
  for (const SceneResult& r : results) {
    if (r.plans.empty()) {
      out << CsvField(r.name) << "," << CsvField(r.kind) << ",0,,,," << CsvField(r.no_plan_reason)
          << "\n";
    }
    for (const PlanVerdict& v : r.plans) {
      out << CsvField(r.name) << "," << CsvField(r.kind) << "," << v.plan << ","
          << ece::ToString(v.grasp_kind) << "," << v.grasp_ece << "," << (v.real ? 1 : 0) << ","
          << CsvField(v.reason) << "\n";
    }
  }
  return out.str();
}

std::string FormatReportMarkdown(const std::vector<SceneResult>& results) {
  std::ostringstream out;
  out << "# ecgrasp-eval\n\nFinal grasps judged against the renderer's ground truth: real when "
         "the grasp uses a true feature the object can be pushed to (README, ecgrasp-eval).\n\n";
  std::vector<std::pair<std::string, Totals>> rows;
  for (const std::string& kind : Kinds(results)) rows.emplace_back(kind, Summarize(results, kind));
  rows.emplace_back("all", Summarize(results));
  TotalsTable(rows, out);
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

}  // namespace ecgrasp::eval
