// ecgrasp-eval: the paper's Section V measured instead of inspected — scenes generated or given,
// each rendered, planned and every plan's final grasp judged against the ground truth.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "cli.h"
#include "ecgrasp/eval/evaluate.h"
#include "ecgrasp/io/text_file.h"
#include "ecgrasp/robot/robot_model.h"
#include "ecgrasp/scene/scene_generator.h"

namespace {

namespace fs = std::filesystem;
using ecgrasp::ece::EceKind;

void PrintTotals(const std::string& name, const ecgrasp::eval::Totals& t) {
  auto kind = [&](EceKind k) {
    const int plans = t.plans_by_kind.count(k) ? t.plans_by_kind.at(k) : 0;
    const int real = t.real_by_kind.count(k) ? t.real_by_kind.at(k) : 0;
    return std::to_string(real) + "/" + std::to_string(plans);
  };
  std::printf(
      "%-8s %3d scenes, %3d with a plan, %4d plans (%.2f per scene, fewest %d); real: surface "
      "%s, wall %s, edge %s, all %d/%d (%.0f %%)\n",
      name.c_str(), t.scenes, t.scenes_with_plan, t.plans,
      t.scenes > 0 ? static_cast<double>(t.plans) / t.scenes : 0.0, t.min_plans,
      kind(EceKind::kSurfaceGrasp).c_str(), kind(EceKind::kWallGrasp).c_str(),
      kind(EceKind::kEdgeGrasp).c_str(), t.real, t.plans,
      t.plans > 0 ? 100.0 * t.real / t.plans : 0.0);
  if (t.simulated == 0) return;
  auto ran = [&](EceKind k) {
    const int run = t.simulated_by_kind.count(k) ? t.simulated_by_kind.at(k) : 0;
    const int ok = t.success_by_kind.count(k) ? t.success_by_kind.at(k) : 0;
    return std::to_string(ok) + "/" + std::to_string(run);
  };
  std::printf("%-8s simulated: surface %s, wall %s, edge %s, all %d/%d (%.0f %%) in %.1f s\n", "",
              ran(EceKind::kSurfaceGrasp).c_str(), ran(EceKind::kWallGrasp).c_str(),
              ran(EceKind::kEdgeGrasp).c_str(), t.successes, t.simulated,
              100.0 * t.successes / t.simulated, t.sim_time_s);
}

int Run(int argc, const char* const* argv) {
  ecgrasp::cli::ArgParser args(
      "ecgrasp-eval (--generate N [--seed S] | --scenes SCENE_JSON_OR_DIR...) --out REPORT_DIR "
      "[options]",
      "Evaluates the planner on many scenes: each is rendered through its sensor model, planned\n"
      "as ecgrasp-plan plans it, and every plan's final grasp is judged against the renderer's\n"
      "ground truth: real when it uses a true feature the object can be pushed to (a surface\n"
      "grasp on the true face the object stands on; an edge grasp on a true convex rim, a wall\n"
      "grasp on a true concave edge, of a face level with that support; see README).\n"
      "Scenes come from the clutter generator (--generate, desk/shelf/kitchen in turn, as\n"
      "ecgrasp-gen-scenes makes them) or from scene.json files (--scenes FILE or DIR holding\n"
      "scene.json). With --sim every plan is also executed on the simulated WAM + BH-262.",
      "Writes REPORT_DIR/results.json, results.csv and report.md, and prints the totals per\n"
      "scene kind and overall. Exit status: 0 when every scene was evaluated (also with plans\n"
      "judged not real), 2 on bad arguments or input (the file named).\n\n"
      "Example:\n"
      "  ecgrasp-eval --generate 30 --seed 1 --out build/eval\n"
      "  ecgrasp-eval --scenes data/scenes/banana data/scenes/table_wall --out build/eval-shipped");
  args.AddOption("--generate", "N", "evaluate N generated clutter scenes, 1..100000");
  args.AddOption("--seed", "S", "the generator's seed, an integer >= 0 (default 0)");
  args.AddOption("--scenes", "PATH",
                 "a scene.json, or a folder holding one; more may follow (--scenes A B C) or the "
                 "option be repeated; instead of --generate",
                 true);
  args.AddOption("--out", "REPORT_DIR", "write results.json, results.csv, report.md here");
  args.AddOption("--params", "FILE", "pipeline parameters JSON, as ecgrasp-plan --params");
  args.AddFlag("--all-paths", "judge every path to every grasp, not one plan per final grasp");
  args.AddFlag("--sim",
               "also execute every plan in simulation, as ecgrasp-sim --plans does (the scene's "
               "robot on its true geometry; ~0.5 s per plan)");
  args.AddOption("--urdf", "FILE",
                 "with --sim: robot URDF (default: the installed/bundled wam7_bh262.urdf)");
  args.AddFlag("--no-collision-check",
               "with --sim: run plans whose free-space motions hit the measured points too");
  args.AddFlag("--quiet", "print only the totals, not one line per scene");
  if (const auto code = args.ParseOrExitCode("ecgrasp-eval", argc, argv)) return *code;

  const bool generate = args.Has("--generate");
  // --scenes A B C: the option takes A, the rest are positionals; both are scenes.
  std::vector<std::string> given = args.GetAll("--scenes");
  if (!given.empty()) {
    given.insert(given.end(), args.positionals().begin(), args.positionals().end());
  }
  if (generate == !given.empty() || (given.empty() && !args.positionals().empty())) {
    std::cerr << "ecgrasp-eval: give --generate N or --scenes PATH... (see --help)\n";
    return 2;
  }
  if (!generate && args.Has("--seed")) {
    std::cerr << "ecgrasp-eval: --seed goes with --generate\n";
    return 2;
  }
  const std::string out = args.Get("--out");
  if (out.empty()) {
    std::cerr << "ecgrasp-eval: missing --out REPORT_DIR (see --help)\n";
    return 2;
  }
  ecgrasp::pipeline::PipelineParams params;
  if (args.Has("--params")) {
    params = ecgrasp::pipeline::ParsePipelineParams(ecgrasp::io::ReadTextFile(args.Get("--params")),
                                                    args.Get("--params"));
  }
  if (args.Has("--all-paths")) params.search.all_paths = true;
  if (!args.Has("--sim") && (args.Has("--urdf") || args.Has("--no-collision-check"))) {
    std::cerr << "ecgrasp-eval: --urdf and --no-collision-check go with --sim\n";
    return 2;
  }
  std::optional<ecgrasp::eval::SimOptions> sim;
  if (args.Has("--sim")) {
    sim.emplace();
    sim->urdf_path = args.Get("--urdf", ecgrasp::cli::DefaultUrdf());
    sim->collision_check = !args.Has("--no-collision-check");
    ecgrasp::robot::RobotModel::FromUrdfFile(sim->urdf_path);  // a bad URDF fails before any work
  }

  // Scenes are read (and generated) one at a time, so the first bad file is named before any
  // work and a long run holds one scene at a time.
  std::vector<std::string> files;
  for (const std::string& path : given) {
    files.push_back(fs::is_directory(path) ? (fs::path(path) / "scene.json").string() : path);
  }
  const int count =
      generate ? args.GetInt("--generate", 0, 1, 100000) : static_cast<int>(files.size());
  const std::uint64_t seed =
      args.Has("--seed") ? ecgrasp::cli::ParseSeed("--seed", args.Get("--seed")) : 0;
  std::vector<ecgrasp::scene::Scene> read;
  for (const std::string& file : files) read.push_back(ecgrasp::scene::ReadSceneFile(file));

  fs::create_directories(out);
  std::vector<ecgrasp::eval::SceneResult> results;
  for (int i = 0; i < count; ++i) {
    const ecgrasp::scene::Scene scene =
        generate ? ecgrasp::scene::GenerateClutterSceneAt(i, seed) : read[static_cast<size_t>(i)];
    results.push_back(ecgrasp::eval::EvaluateScene(scene, params, {}, sim ? &*sim : nullptr));
    const ecgrasp::eval::SceneResult& r = results.back();
    if (!args.Has("--quiet")) {
      int real = 0, succeeded = 0;
      for (const auto& v : r.plans) {
        real += v.real ? 1 : 0;
        succeeded += v.outcome == "success" ? 1 : 0;
      }
      const std::string simulated =
          r.simulated ? ", " + std::to_string(succeeded) + " succeeded in simulation" : "";
      std::printf("[%d/%d] %s: %zu plans, %d real%s%s%s (%.0f ms)\n", i + 1, count, r.name.c_str(),
                  r.plans.size(), real, simulated.c_str(), r.plans.empty() ? " — " : "",
                  r.no_plan_reason.c_str(), 1e3 * (r.plan_time_s + r.sim_time_s));
      std::fflush(stdout);
    }
  }
  ecgrasp::io::WriteTextFile((fs::path(out) / "results.json").string(),
                             ecgrasp::eval::FormatResultsJson(results));
  ecgrasp::io::WriteTextFile((fs::path(out) / "results.csv").string(),
                             ecgrasp::eval::FormatResultsCsv(results));
  ecgrasp::io::WriteTextFile((fs::path(out) / "report.md").string(),
                             ecgrasp::eval::FormatReportMarkdown(results));
  std::vector<std::string> kinds;
  for (const auto& r : results) {
    if (std::find(kinds.begin(), kinds.end(), r.kind) == kinds.end()) kinds.push_back(r.kind);
  }
  for (const std::string& kind : kinds) PrintTotals(kind, ecgrasp::eval::Summarize(results, kind));
  PrintTotals("all", ecgrasp::eval::Summarize(results));
  std::printf("wrote %s/results.json, results.csv, report.md\n", out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return ecgrasp::cli::Main("ecgrasp-eval", argc, argv, Run); }
