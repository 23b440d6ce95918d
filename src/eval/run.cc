// Running an evaluation: per-scene result files (resumable), several processes, shards and
// their merge. Processes, not threads: every scene's work is independent, and Bullet's
// profiler and other libraries' globals are not ours to make thread-safe.
#include "ecgrasp/eval/run.h"

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <map>
#include <set>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "ecgrasp/io/text_file.h"
#include "ecgrasp/scene/scene_generator.h"
#include "ecgrasp/sim/physics_params.h"

namespace ecgrasp::eval {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

std::string SceneFile(const std::string& out_dir, int index) {
  char name[32];
  std::snprintf(name, sizeof name, "%06d", index);
  return (fs::path(out_dir) / "scenes" / (std::string(name) + ".json")).string();
}

std::string OverlayFile(const std::string& out_dir, int index) {
  const std::string json = SceneFile(out_dir, index);
  return json.substr(0, json.size() - 5) + ".png";
}

std::string ErrorFile(const std::string& out_dir, int index) {
  return SceneFile(out_dir, index) + ".error";
}

// Written whole under another name, then renamed: a reader (this process polling, a resumed run)
// never sees half a file.
void WriteAtomically(const std::string& path, const std::string& text) {
  const std::string partial = path + ".partial";
  io::WriteTextFile(partial, text);
  fs::rename(partial, path);
}

// Evaluates scene `index` into its file; a failure goes into its .error file instead.
bool EvaluateInto(const SceneSet& scenes, const RunOptions& options, const std::string& out_dir,
                  int index) {
  try {
    const SceneResult result =
        EvaluateScene(scenes.At(index), options.params, JudgeOptions(),
                      options.sim ? &*options.sim : nullptr, OverlayFile(out_dir, index));
    WriteAtomically(SceneFile(out_dir, index), FormatSceneResultJson(result, index));
    return true;
  } catch (const std::exception& e) {
    const std::string where = scenes.generate > 0 ? "scene " + std::to_string(index)
                                                  : scenes.files[static_cast<std::size_t>(index)];
    WriteAtomically(ErrorFile(out_dir, index), where + ": " + e.what());
    return false;
  }
}

SceneResult ReadScene(const std::string& out_dir, int index) {
  const std::string path = SceneFile(out_dir, index);
  int stored = -1;
  SceneResult result = ParseSceneResultJson(io::ReadTextFile(path), path, &stored);
  if (stored != index) {
    throw std::runtime_error(path + ": index: " + std::to_string(stored) + ", expected " +
                             std::to_string(index));
  }
  return result;
}

// Evaluates the scenes `todo` in `workers` forked processes (worker w takes todo[w],
// todo[w + workers], ...), calling finished(i) here as each scene's file appears, until every
// worker has ended. A scene that fails leaves its .error file and ends its worker.
// @throws std::runtime_error when a worker ends without the files of its scenes.
void EvaluateInProcesses(const SceneSet& scenes, const RunOptions& options,
                         const std::string& out_dir, const std::vector<int>& todo, int workers,
                         const std::function<void(int)>& finished) {
  std::fflush(nullptr);  // nothing buffered is written twice
  std::set<pid_t> running;
  for (int w = 0; w < workers; ++w) {
    const pid_t pid = fork();
    if (pid < 0) {
      for (const pid_t c : running) waitpid(c, nullptr, 0);
      throw std::runtime_error("could not start a worker process (fork failed)");
    }
    if (pid == 0) {
      bool ok = true;
      for (std::size_t k = static_cast<std::size_t>(w); k < todo.size() && ok;
           k += static_cast<std::size_t>(workers)) {
        ok = EvaluateInto(scenes, options, out_dir, todo[k]);
      }
      std::fflush(nullptr);
      _exit(ok ? 0 : 2);
    }
    running.insert(pid);
  }
  std::set<int> waiting(todo.begin(), todo.end());
  while (true) {
    for (auto it = running.begin(); it != running.end();) {
      it = waitpid(*it, nullptr, WNOHANG) == *it ? running.erase(it) : std::next(it);
    }
    for (auto it = waiting.begin(); it != waiting.end();) {
      if (!fs::exists(SceneFile(out_dir, *it))) {
        ++it;
        continue;
      }
      finished(*it);
      it = waiting.erase(it);
    }
    if (running.empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  for (const int i : waiting) {
    if (!fs::exists(ErrorFile(out_dir, i)) && !fs::exists(SceneFile(out_dir, i))) {
      bool failed_before = false;  // a scene after a failed one in its worker is not run
      for (const int j : todo) failed_before |= j < i && fs::exists(ErrorFile(out_dir, j));
      if (!failed_before) {
        throw std::runtime_error("a worker process ended without writing scene " +
                                 std::to_string(i));
      }
    }
  }
}

void CheckOptions(const SceneSet& scenes, const RunOptions& o) {
  if (scenes.count() < 1) throw std::invalid_argument("the run has no scenes");
  if (o.jobs < 1 || o.jobs > 1024) throw std::invalid_argument("jobs must be in [1, 1024]");
  if (std::string error; o.sim && !o.sim->IsValid(&error)) {
    throw std::invalid_argument("sim." + error);
  }
  if (o.shard_count < 1 || o.shard < 1 || o.shard > o.shard_count) {
    throw std::invalid_argument("shard must be I/N with 1 <= I <= N");
  }
}

}  // namespace

scene::Scene SceneSet::At(int i) const {
  if (i < 0 || i >= count()) throw std::invalid_argument("scene index out of range");
  if (generate > 0) {
    // As ecgrasp-gen-scenes writes it and --scenes reads it back: --generate N --seed S and
    // --scenes over ecgrasp-gen-scenes' files evaluate the same digits.
    const scene::Scene generated = scene::GenerateClutterSceneAt(i, seed);
    return scene::ParseScene(scene::FormatScene(generated), generated.name);
  }
  return scene::ReadSceneFile(files[static_cast<std::size_t>(i)]);
}

std::string FormatRunJson(const SceneSet& scenes, const RunOptions& options) {
  ordered_json j;
  j["format"] = "ecgrasp.eval-run";
  j["version"] = 1;
  if (scenes.generate > 0) {
    j["scenes"] = {{"generate", scenes.generate}, {"seed", scenes.seed}};
  } else {
    j["scenes"] = {{"files", scenes.files}};
  }
  j["params"] = ordered_json::parse(pipeline::FormatPipelineParams(options.params));
  if (options.sim) {
    j["sim"] = {{"urdf", options.sim->urdf_path},
                {"collision_check", options.sim->collision_check},
                {"physics", ordered_json::parse(sim::FormatPhysicsParams(options.sim->physics))}};
    if (options.sim->perturbed_runs > 0) {
      j["sim"]["perturbed"] = {{"runs", options.sim->perturbed_runs},
                               {"position_m", options.sim->perturb_position_m},
                               {"yaw_rad", options.sim->perturb_yaw_rad}};
    }
  } else {
    j["sim"] = nullptr;
  }
  j["shard"] = {options.shard, options.shard_count};
  return j.dump(2) + "\n";
}

std::vector<SceneResult> RunEvaluation(
    const SceneSet& scenes, const RunOptions& options, const std::string& out_dir,
    const std::function<void(int, int, const SceneResult&)>& on_scene) {
  CheckOptions(scenes, options);
  fs::create_directories(fs::path(out_dir) / "scenes");
  const std::string run_path = (fs::path(out_dir) / "run.json").string();
  const std::string run_json = FormatRunJson(scenes, options);
  if (fs::exists(run_path) && io::ReadTextFile(run_path) != run_json) {
    throw std::runtime_error(run_path +
                             ": the folder holds another run's results (other scenes, "
                             "parameters, simulation or shard); give another --out");
  }
  io::WriteTextFile(run_path, run_json);

  std::vector<int> mine;  // this shard's scenes
  for (int i = options.shard - 1; i < scenes.count(); i += options.shard_count) mine.push_back(i);
  const int total = static_cast<int>(mine.size());
  std::map<int, SceneResult> done;
  // A scene's result is read back from its file however it got there (resumed, evaluated here
  // or by a worker), so every way of running gives the same numbers.
  auto finished = [&](int i) {
    done.emplace(i, ReadScene(out_dir, i));
    if (on_scene) on_scene(static_cast<int>(done.size()), total, done.at(i));
  };
  std::vector<int> todo;
  for (const int i : mine) {
    fs::remove(ErrorFile(out_dir, i));
    if (!options.force && fs::exists(SceneFile(out_dir, i))) {
      finished(i);
    } else {
      fs::remove(SceneFile(out_dir, i));
      fs::remove(OverlayFile(out_dir, i));
      todo.push_back(i);
    }
  }
  auto fail_if_any = [&] {
    for (const int i : todo) {
      if (fs::exists(ErrorFile(out_dir, i))) {
        throw std::runtime_error(io::ReadTextFile(ErrorFile(out_dir, i)));
      }
    }
  };
  const int workers = std::min(options.jobs, static_cast<int>(todo.size()));
  if (workers <= 1) {
    for (const int i : todo) {
      if (!EvaluateInto(scenes, options, out_dir, i)) fail_if_any();
      finished(i);
    }
  } else {
    EvaluateInProcesses(scenes, options, out_dir, todo, workers, finished);
    fail_if_any();
  }
  std::vector<SceneResult> results;
  for (auto& [i, result] : done) results.push_back(std::move(result));
  return results;
}

std::vector<SceneResult> MergeShards(const std::vector<std::string>& dirs,
                                     const std::string& out_dir) {
  if (dirs.empty()) throw std::runtime_error("merge: no shard folders given");
  std::optional<ordered_json> run;
  std::string first;
  int shard_count = 0;
  std::map<int, std::string> shards;  // shard number: folder
  std::map<int, SceneResult> results;
  for (const std::string& dir : dirs) {
    const std::string run_path = (fs::path(dir) / "run.json").string();
    const std::string text = io::ReadTextFile(run_path);
    const ordered_json j = ordered_json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.contains("shard") || !j["shard"].is_array() ||
        j["shard"].size() != 2 || !j["shard"][0].is_number_integer() ||
        !j["shard"][1].is_number_integer()) {
      throw std::runtime_error(run_path + ": not an ecgrasp-eval run.json (shard: [I, N])");
    }
    const int shard = j["shard"][0].get<int>();
    const int count = j["shard"][1].get<int>();
    ordered_json same = j;  // the run, whichever shard
    same.erase("shard");
    if (!run) {
      run = same;
      first = run_path;
      shard_count = count;
    } else if (same != *run || count != shard_count) {
      throw std::runtime_error(run_path + ": another run than " + first +
                               " (scenes, parameters, simulation or shard count differ)");
    }
    if (!shards.emplace(shard, dir).second) {
      throw std::runtime_error(run_path + ": shard " + std::to_string(shard) + " given twice (" +
                               shards.at(shard) + ")");
    }
    const int scene_count = (*run)["scenes"].contains("generate")
                                ? (*run)["scenes"]["generate"].get<int>()
                                : static_cast<int>((*run)["scenes"]["files"].size());
    for (int i = shard - 1; i < scene_count; i += count) {
      if (!fs::exists(SceneFile(dir, i))) {
        throw std::runtime_error(SceneFile(dir, i) + ": missing (shard " + std::to_string(shard) +
                                 " not finished)");
      }
      results.emplace(i, ReadScene(dir, i));
    }
  }
  for (int s = 1; s <= shard_count; ++s) {
    if (shards.count(s) == 0) {
      throw std::runtime_error("merge: shard " + std::to_string(s) + " of " +
                               std::to_string(shard_count) + " is missing");
    }
  }
  if (!out_dir.empty()) {
    fs::create_directories(fs::path(out_dir) / "scenes");
    ordered_json whole = *run;
    whole["shard"] = {1, 1};
    io::WriteTextFile((fs::path(out_dir) / "run.json").string(), whole.dump(2) + "\n");
    for (const auto& [i, result] : results) {
      const std::string& dir = shards.at(i % shard_count + 1);
      WriteAtomically(SceneFile(out_dir, i), FormatSceneResultJson(result, i));
      if (fs::exists(OverlayFile(dir, i))) {
        fs::copy_file(OverlayFile(dir, i), OverlayFile(out_dir, i),
                      fs::copy_options::overwrite_existing);
      }
    }
  }
  std::vector<SceneResult> all;
  for (auto& [i, result] : results) all.push_back(std::move(result));
  return all;
}

void WriteReport(const std::vector<SceneResult>& results, const std::string& out_dir) {
  fs::create_directories(out_dir);
  io::WriteTextFile((fs::path(out_dir) / "results.json").string(), FormatResultsJson(results));
  io::WriteTextFile((fs::path(out_dir) / "results.csv").string(), FormatResultsCsv(results));
  io::WriteTextFile((fs::path(out_dir) / "report.md").string(), FormatReportMarkdown(results));
  std::vector<std::string> overlays;
  for (const SceneResult& r : results) {
    const bool has = r.index >= 0 && fs::exists(OverlayFile(out_dir, r.index));
    overlays.push_back(has ? fs::relative(OverlayFile(out_dir, r.index), out_dir).string() : "");
  }
  io::WriteTextFile((fs::path(out_dir) / "index.html").string(),
                    FormatReportHtml(results, overlays));
}

}  // namespace ecgrasp::eval
