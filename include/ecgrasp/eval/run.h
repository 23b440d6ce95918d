#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ecgrasp/eval/evaluate.h"

namespace ecgrasp::eval {

/// Where a run's scenes come from: the clutter generator's scenes 0 … generate−1 for `seed`
/// (scene::GenerateClutterSceneAt), or scene.json files, in order.
struct SceneSet {
  int generate = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> files;

  int count() const { return generate > 0 ? generate : static_cast<int>(files.size()); }
  /// Scene i (generated, or read from files[i]). @throws as the generator and ReadSceneFile.
  scene::Scene At(int i) const;
};

struct RunOptions {
  pipeline::PipelineParams params;
  std::optional<SimOptions> sim;
  /// Scenes are evaluated in this many processes (fork; 1 = in this one).
  int jobs = 1;
  /// This run evaluates scenes i with i mod shard_count = shard − 1 (shard 1 … shard_count).
  int shard = 1;
  int shard_count = 1;
  /// Evaluate scenes again whose result is already in the folder.
  bool force = false;
};

/// run.json: what the run evaluates and how (the scene set, the pipeline parameters, the
/// simulation options, the shard), so that a re-run and the shards of one run can be checked to
/// be the same run.
std::string FormatRunJson(const SceneSet& scenes, const RunOptions& options);

/// Evaluates this shard's scenes into out_dir: run.json first (an existing one must be this
/// run's), then out_dir/scenes/NNNNNN.json per scene (written whole, then renamed into place)
/// and its overlay NNNNNN.png,
/// skipping scenes whose file is there unless options.force, in options.jobs processes.
/// on_scene(done, total, result) is called in this process as scenes finish (done counts the
/// shard's scenes finished so far, resumed ones first). Returns the shard's results in scene
/// order. @throws std::runtime_error naming the scene or file on the first failure (the other
/// processes finish first), std::invalid_argument on invalid options.
std::vector<SceneResult> RunEvaluation(
    const SceneSet& scenes, const RunOptions& options, const std::string& out_dir,
    const std::function<void(int done, int total, const SceneResult& result)>& on_scene = {});

/// Joins the folders of the shards 1 … N of one run (each's run.json must be the same but for
/// the shard, and every shard present once) into the results of the whole run, in scene order.
/// With out_dir, that folder becomes the whole run's (run.json with shard 1/1, every scene's
/// file and overlay copied), as if one run had written it. @throws std::runtime_error naming
/// the folder or file otherwise.
std::vector<SceneResult> MergeShards(const std::vector<std::string>& dirs,
                                     const std::string& out_dir = "");

/// results.json, results.csv, report.md and index.html (with the overlays in
/// out_dir/scenes/NNNNNN.png that are there) in out_dir.
void WriteReport(const std::vector<SceneResult>& results, const std::string& out_dir);

}  // namespace ecgrasp::eval
