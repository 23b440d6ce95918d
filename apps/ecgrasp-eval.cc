// ecgrasp-eval: the paper's Section V measured instead of inspected — scenes generated or given,
// each rendered, planned and every plan's final grasp judged against the ground truth.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "cli.h"
#include "ecgrasp/eval/evaluate.h"
#include "ecgrasp/eval/run.h"
#include "ecgrasp/io/text_file.h"
#include "ecgrasp/robot/robot_model.h"
#include "ecgrasp/scene/scene_generator.h"

namespace {

namespace fs = std::filesystem;
using ecgrasp::ece::EceKind;

void PrintTotals(const std::string& name, const ecgrasp::eval::Totals& t) {
  // "part/whole" of one grasp kind from two per-kind counts.
  auto of = [](const std::map<EceKind, int>& part, const std::map<EceKind, int>& whole, EceKind k) {
    return std::to_string(ecgrasp::eval::CountOf(part, k)) + "/" +
           std::to_string(ecgrasp::eval::CountOf(whole, k));
  };
  auto kind = [&](EceKind k) { return of(t.real_by_kind, t.plans_by_kind, k); };
  std::printf(
      "%-8s %3d scenes, %3d with a plan, %4d plans (%.2f per scene, fewest %d); real: surface "
      "%s, wall %s, edge %s, all %d/%d (%.0f %%); on shadow edges %d\n",
      name.c_str(), t.scenes, t.scenes_with_plan, t.plans,
      t.scenes > 0 ? static_cast<double>(t.plans) / t.scenes : 0.0, t.min_plans,
      kind(EceKind::kSurfaceGrasp).c_str(), kind(EceKind::kWallGrasp).c_str(),
      kind(EceKind::kEdgeGrasp).c_str(), t.real, t.plans,
      t.plans > 0 ? 100.0 * t.real / t.plans : 0.0, t.shadow_edges);
  if (t.simulated == 0) return;
  auto ran = [&](EceKind k) { return of(t.success_by_kind, t.simulated_by_kind, k); };
  std::printf("%-8s simulated: surface %s, wall %s, edge %s, all %d/%d (%.0f %%), %.1f s of work\n",
              "", ran(EceKind::kSurfaceGrasp).c_str(), ran(EceKind::kWallGrasp).c_str(),
              ran(EceKind::kEdgeGrasp).c_str(), t.successes, t.simulated,
              100.0 * t.successes / t.simulated, t.sim_time_s);
  if (t.ranked_scenes > 0) {
    std::printf(
        "%-8s top-ranked plan succeeded in %d of %d scenes (%.0f %%), a random plan in "
        "%.1f (%.0f %%)\n",
        "", t.top_ranked_successes, t.ranked_scenes,
        100.0 * t.top_ranked_successes / t.ranked_scenes, t.random_plan_successes,
        100.0 * t.random_plan_successes / t.ranked_scenes);
  }
  if (t.perturbed_runs > 0) {
    auto perturbed = [&](EceKind k) {
      return of(t.perturbed_successes_by_kind, t.perturbed_runs_by_kind, k);
    };
    std::printf(
        "%-8s perturbed: surface %s, wall %s, edge %s, all %d/%d runs (%.0f %%); %d of %d plans "
        "succeeded in every run\n",
        "", perturbed(EceKind::kSurfaceGrasp).c_str(), perturbed(EceKind::kWallGrasp).c_str(),
        perturbed(EceKind::kEdgeGrasp).c_str(), t.perturbed_successes, t.perturbed_runs,
        100.0 * t.perturbed_successes / t.perturbed_runs, t.robust_plans, t.perturbed_plans);
  }
}

// Prints the totals per scene kind and overall, and writes the report.
void Report(const std::vector<ecgrasp::eval::SceneResult>& results, const std::string& out) {
  ecgrasp::eval::WriteReport(results, out);
  for (const std::string& kind : ecgrasp::eval::SceneKinds(results))
    PrintTotals(kind, ecgrasp::eval::Summarize(results, kind));
  PrintTotals("all", ecgrasp::eval::Summarize(results));
  std::printf("wrote %s/index.html, results.json, results.csv, report.md\n", out.c_str());
}

// "ecgrasp-eval merge --out DIR SHARD_DIR...".
int Merge(int argc, const char* const* argv) {
  ecgrasp::cli::ArgParser args(
      "ecgrasp-eval merge --out REPORT_DIR SHARD_DIR...",
      "Joins the report folders of the shards of one run (ecgrasp-eval --shard I/N, I = 1..N,\n"
      "on one machine or many) into one report, the same in its numbers as a single run's.",
      "Exit status: 0 when merged, 2 when a shard is missing, unfinished, given twice or of\n"
      "another run (the folder named).");
  args.AddOption("--out", "REPORT_DIR", "write results.json, results.csv, report.md here");
  if (const auto code = args.ParseOrExitCode("ecgrasp-eval merge", argc, argv)) return *code;
  if (args.Get("--out").empty() || args.positionals().empty()) {
    std::cerr << "ecgrasp-eval merge: give --out REPORT_DIR and the shard folders (see --help)\n";
    return 2;
  }
  Report(ecgrasp::eval::MergeShards(args.positionals(), args.Get("--out")), args.Get("--out"));
  return 0;
}

// "I/N" with 1 <= I <= N <= 100000.
std::pair<int, int> ParseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  const std::optional<double> i =
      slash == std::string::npos ? std::nullopt : ecgrasp::io::ParseNumber(text.substr(0, slash));
  const std::optional<double> n =
      slash == std::string::npos ? std::nullopt : ecgrasp::io::ParseNumber(text.substr(slash + 1));
  if (!i || !n || *i != std::floor(*i) || *n != std::floor(*n) || *i < 1 || *n > 100000 ||
      *i > *n) {
    throw std::invalid_argument("option --shard: expected I/N with 1 <= I <= N <= 100000, got \"" +
                                text + "\"");
  }
  return {static_cast<int>(*i), static_cast<int>(*n)};
}

std::string Clock(double seconds) {
  const int s = static_cast<int>(std::lround(seconds));
  char text[32];
  std::snprintf(text, sizeof text, "%d:%02d", s / 60, s % 60);
  return text;
}

// The run the arguments describe; an exit code when they are bad (the message printed).
std::optional<int> ParseRun(const ecgrasp::cli::ArgParser& args, ecgrasp::eval::SceneSet* scenes,
                            ecgrasp::eval::RunOptions* options, std::string* out_dir) {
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
  *out_dir = args.Get("--out");
  if (out_dir->empty()) {
    std::cerr << "ecgrasp-eval: missing --out REPORT_DIR (see --help)\n";
    return 2;
  }
  if (args.Has("--params")) {
    options->params = ecgrasp::pipeline::ParsePipelineParams(
        ecgrasp::io::ReadTextFile(args.Get("--params")), args.Get("--params"));
  }
  if (args.Has("--all-paths")) options->params.search.all_paths = true;
  if (!args.Has("--sim") &&
      (args.Has("--urdf") || args.Has("--no-collision-check") || args.Has("--perturb") ||
       args.Has("--perturb-m") || args.Has("--perturb-rad"))) {
    std::cerr << "ecgrasp-eval: --urdf, --no-collision-check and --perturb* go with --sim\n";
    return 2;
  }
  if (args.Has("--sim")) {
    options->sim.emplace();
    options->sim->urdf_path = args.Get("--urdf", ecgrasp::robot::DefaultUrdfPath());
    options->sim->collision_check = !args.Has("--no-collision-check");
    options->sim->perturbed_runs = args.GetInt("--perturb", 0, 0, 100);
    options->sim->perturb_position_m =
        args.GetDouble("--perturb-m", options->sim->perturb_position_m, 0.0, 0.1);
    options->sim->perturb_yaw_rad =
        args.GetDouble("--perturb-rad", options->sim->perturb_yaw_rad, 0.0, 3.15);
    ecgrasp::robot::RobotModel::FromUrdfFile(options->sim->urdf_path);  // fails before any work
  }
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  options->jobs = args.GetInt("--jobs", cores, 1, 1024);
  if (args.Has("--shard")) {
    std::tie(options->shard, options->shard_count) = ParseShard(args.Get("--shard"));
  }
  options->force = args.Has("--force");

  if (generate) {
    scenes->generate = args.GetInt("--generate", 0, 1, 100000);
    if (args.Has("--seed")) scenes->seed = ecgrasp::cli::ParseSeed("--seed", args.Get("--seed"));
  } else {
    for (const std::string& path : given) {
      const std::string file =
          fs::is_directory(path) ? (fs::path(path) / "scene.json").string() : path;
      ecgrasp::scene::ReadSceneFile(file);  // the first bad file is named before any work
      scenes->files.push_back(file);
    }
  }
  return std::nullopt;
}

// Progress as scenes finish: on a terminal a bar with the time left, otherwise one line per
// scene; nothing with --quiet.
class Progress {
 public:
  explicit Progress(bool quiet)
      : quiet_(quiet),
        bar_(!quiet && isatty(STDOUT_FILENO)),
        start_(std::chrono::steady_clock::now()) {}

  void operator()(int done, int total, const ecgrasp::eval::SceneResult& r) {
    if (quiet_) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (resumed_ < 0 && elapsed > 0.5) resumed_ = done - 1;  // read back, not evaluated
    if (bar_) {
      const int width = 30;
      const int filled = width * done / total;
      const int fresh = done - std::max(resumed_, 0);
      const std::string eta =
          fresh > 0 && done < total ? ", " + Clock(elapsed / fresh * (total - done)) + " left" : "";
      std::printf("\r[%s%s] %d/%d scenes, %s%s   ", std::string(filled, '#').c_str(),
                  std::string(width - filled, ' ').c_str(), done, total, Clock(elapsed).c_str(),
                  eta.c_str());
      if (done == total) std::printf("\n");
    } else {
      int real = 0, succeeded = 0;
      for (const auto& v : r.plans) {
        real += v.real ? 1 : 0;
        succeeded += v.outcome == "success" ? 1 : 0;
      }
      const std::string simulated =
          r.simulated ? ", " + std::to_string(succeeded) + " succeeded in simulation" : "";
      std::printf("[%d/%d] %s: %zu plans, %d real%s%s%s (%.0f ms)\n", done, total, r.name.c_str(),
                  r.plans.size(), real, simulated.c_str(), r.plans.empty() ? " — " : "",
                  r.no_plan_reason.c_str(), 1e3 * (r.plan_time_s + r.sim_time_s));
    }
    std::fflush(stdout);
  }

 private:
  bool quiet_;
  bool bar_;
  std::chrono::steady_clock::time_point start_;
  int resumed_ = -1;  // scenes found done before the first one was evaluated
};

int Run(int argc, const char* const* argv) {
  if (argc >= 2 && std::string(argv[1]) == "merge") return Merge(argc - 1, argv + 1);
  ecgrasp::cli::ArgParser args(
      "ecgrasp-eval (--generate N [--seed S] | --scenes PATH...) --out REPORT_DIR [options]\n"
      "       ecgrasp-eval merge --out REPORT_DIR SHARD_DIR...",
      "Evaluates the planner on many scenes: each is rendered through its sensor model, planned\n"
      "as ecgrasp-plan plans it, and every plan's final grasp is judged against the renderer's\n"
      "ground truth: real when it uses a true feature the object can be pushed to (a surface\n"
      "grasp on the true face the object stands on; an edge grasp on a true convex rim, a wall\n"
      "grasp on a true concave edge, of a face level with that support; see README).\n"
      "Scenes come from the clutter generator (--generate, desk/shelf/kitchen in turn, as\n"
      "ecgrasp-gen-scenes makes them) or from scene.json files (--scenes FILE or DIR holding\n"
      "scene.json). With --sim every plan is also executed on the simulated WAM + BH-262.\n"
      "Each scene's result is kept in REPORT_DIR/scenes/: a re-run of the same run skips the\n"
      "scenes done (--force: all again). --shard I/N evaluates every N-th scene, so that a\n"
      "scheduler (a Slurm job array, GNU parallel over ssh, Kubernetes Indexed Jobs) spreads\n"
      "a run over machines; 'ecgrasp-eval merge' joins the shards' folders.",
      "Writes REPORT_DIR/index.html (the paper's numbers beside ours, charts, every scene's\n"
      "overlay and verdicts), results.json, results.csv and report.md, and prints the totals per\n"
      "scene kind and overall; on a terminal a progress bar, otherwise one line per scene.\n"
      "Exit status: 0 when every scene was evaluated (also with plans judged not real or\n"
      "failing in simulation), 2 on bad arguments or input (the file named).\n\n"
      "Example:\n"
      "  ecgrasp-eval --generate 30 --seed 1 --out build/eval\n"
      "  ecgrasp-eval --scenes data/scenes/*/ --sim --out build/eval-shipped");
  args.AddOption("--generate", "N", "evaluate N generated clutter scenes, 1..100000");
  args.AddOption("--seed", "S", "the generator's seed, an integer >= 0 (default 0)");
  args.AddOption("--scenes", "PATH",
                 "a scene.json, or a folder holding one; more may follow (--scenes A B C) or the "
                 "option be repeated; instead of --generate",
                 true);
  args.AddOption("--out", "REPORT_DIR",
                 "write index.html, results.json, results.csv, report.md and scenes/ here");
  args.AddOption("--params", "FILE", "pipeline parameters JSON, as ecgrasp-plan --params");
  args.AddFlag("--all-paths", "judge every path to every grasp, not one plan per final grasp");
  args.AddFlag("--sim",
               "also execute every plan in simulation, as ecgrasp-sim --plans does (the scene's "
               "robot on its true geometry; ~0.5 s per plan)");
  args.AddOption("--urdf", "FILE",
                 "with --sim: robot URDF (default: the installed/bundled wam7_bh262.urdf)");
  args.AddFlag("--no-collision-check",
               "with --sim: run plans whose free-space motions hit the measured points too");
  args.AddOption("--perturb", "K",
                 "with --sim: run each plan K more times (0..100, default 0) with the object's "
                 "true pose a little off from what the camera saw (the plan unchanged), and "
                 "report the success of those runs and the plans that succeed in all of them");
  args.AddOption("--perturb-m", "M",
                 "with --perturb: shift the object by up to M metres along each axis of its "
                 "support plane, 0..0.1 (default 0.005)");
  args.AddOption("--perturb-rad", "R",
                 "with --perturb: turn the object about gravity by up to R rad, 0..3.15 (default "
                 "0.05)");
  args.AddOption("--jobs", "N", "scenes evaluated at once, in N processes (default: all cores)");
  args.AddOption("--shard", "I/N", "evaluate scenes I-1, I-1+N, I-1+2N, ... only (1 <= I <= N)");
  args.AddFlag("--force", "evaluate every scene again, also those REPORT_DIR holds");
  args.AddFlag("--quiet", "print only the totals: no progress");
  if (const auto code = args.ParseOrExitCode("ecgrasp-eval", argc, argv)) return *code;
  ecgrasp::eval::SceneSet scenes;
  ecgrasp::eval::RunOptions options;
  std::string out;
  if (const auto code = ParseRun(args, &scenes, &options, &out)) return *code;
  Progress progress(args.Has("--quiet"));
  Report(ecgrasp::eval::RunEvaluation(scenes, options, out, std::ref(progress)), out);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return ecgrasp::cli::Main("ecgrasp-eval", argc, argv, Run); }
