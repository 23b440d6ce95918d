#include "ecgrasp/eval/run.h"

#include <filesystem>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "ecgrasp/io/text_file.h"
#include "ecgrasp/robot/robot_model.h"
#include "ecgrasp/scene/scene.h"
#include "ecgrasp/scene/scene_generator.h"
#include "scratch_dir.h"

namespace ecgrasp::eval {
namespace {

namespace fs = std::filesystem;

SceneSet Generated(int count) {
  SceneSet s;
  s.generate = count;
  s.seed = 1;
  return s;
}

std::string Dir(const std::string& name) {
  const std::string d = test::ScratchDir() + "/run_" + name;
  fs::remove_all(d);
  return d;
}

// Two processes, three shards merged, or one process: the same results (the report's files
// but for wall-clock times: results.csv byte for byte).
TEST(RunEvaluationTest, ProcessesAndShardsGiveTheResultsOfOneRun) {
  const SceneSet scenes = Generated(5);
  RunOptions one;
  const std::string single = Dir("single");
  const std::vector<SceneResult> reference = RunEvaluation(scenes, one, single);
  ASSERT_EQ(reference.size(), 5u);
  EXPECT_EQ(reference[0].name, "desk_000");
  EXPECT_EQ(reference[4].name, "shelf_004");

  RunOptions two = one;
  two.jobs = 2;
  int calls = 0, last_done = 0;
  const std::vector<SceneResult> parallel =
      RunEvaluation(scenes, two, Dir("parallel"), [&](int done, int total, const SceneResult&) {
        ++calls;
        EXPECT_EQ(total, 5);
        EXPECT_EQ(done, last_done + 1);
        last_done = done;
      });
  EXPECT_EQ(calls, 5);
  EXPECT_EQ(FormatResultsCsv(parallel), FormatResultsCsv(reference));

  std::vector<std::string> shard_dirs;
  for (int shard = 1; shard <= 3; ++shard) {
    RunOptions o = one;
    o.shard = shard;
    o.shard_count = 3;
    shard_dirs.push_back(Dir("shard" + std::to_string(shard)));
    const std::vector<SceneResult> part = RunEvaluation(scenes, o, shard_dirs.back());
    EXPECT_EQ(part.size(), shard == 3 ? 1u : 2u);
    EXPECT_EQ(part[0].name, reference[static_cast<size_t>(shard - 1)].name);
  }
  const std::vector<SceneResult> merged =
      MergeShards({shard_dirs[2], shard_dirs[0], shard_dirs[1]});
  EXPECT_EQ(FormatResultsCsv(merged), FormatResultsCsv(reference));
  const std::string out = Dir("merged");
  const std::vector<SceneResult> whole = MergeShards(shard_dirs, out);
  WriteReport(whole, out);
  WriteReport(reference, single);
  EXPECT_EQ(io::ReadTextFile(out + "/results.csv"), io::ReadTextFile(single + "/results.csv"));
  // The merged folder is the whole run's: every scene's file and overlay, run.json of shard 1/1,
  // so that it resumes as the single run, and index.html shows each scene's overlay.
  RunOptions whole_run = one;
  EXPECT_EQ(io::ReadTextFile(out + "/run.json"), FormatRunJson(scenes, whole_run));
  const std::string html = io::ReadTextFile(out + "/index.html");
  for (int i = 0; i < 5; ++i) {
    const std::string png = "scenes/00000" + std::to_string(i) + ".png";
    EXPECT_GT(fs::file_size(out + "/" + png), 1000u) << png;
    EXPECT_NE(html.find("<img src='" + png + "'"), std::string::npos) << png;
  }
  EXPECT_EQ(FormatResultsCsv(RunEvaluation(scenes, whole_run, out)), FormatResultsCsv(reference));

  // A shard missing, given twice, or of another run.
  EXPECT_THROW(MergeShards({shard_dirs[0], shard_dirs[1]}), std::runtime_error);
  EXPECT_THROW(MergeShards({shard_dirs[0], shard_dirs[0], shard_dirs[1], shard_dirs[2]}),
               std::runtime_error);
  try {
    MergeShards({shard_dirs[0], shard_dirs[1], single});
    ADD_FAILURE() << "a single run merged with shards";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(single + "/run.json"), std::string::npos) << e.what();
  }
  fs::remove(shard_dirs[1] + "/scenes/000004.json");
  try {
    MergeShards(shard_dirs);
    ADD_FAILURE() << "an unfinished shard merged";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("000004.json: missing"), std::string::npos) << e.what();
  }
}

// --generate evaluates the digits ecgrasp-gen-scenes writes: the same scenes given as those
// files (--scenes) give the same results, simulated too (contacts depend on the last digits).
TEST(RunEvaluationTest, GeneratedScenesAreEvaluatedAsTheirFiles) {
  const SceneSet generated = Generated(2);
  SceneSet files;
  const std::string dir = Dir("files");
  for (int i = 0; i < generated.count(); ++i) {
    const scene::Scene s = scene::GenerateClutterSceneAt(i, generated.seed);
    fs::create_directories(dir + "/" + s.name);
    files.files.push_back(dir + "/" + s.name + "/scene.json");
    scene::WriteSceneFile(s, files.files.back());
  }
  RunOptions options;
  options.sim.emplace();
  options.sim->urdf_path = robot::DefaultUrdfPath();
  const std::vector<SceneResult> a = RunEvaluation(generated, options, Dir("generated"));
  const std::vector<SceneResult> b = RunEvaluation(files, options, Dir("from_files"));
  ASSERT_EQ(a.size(), 2u);
  int simulated = 0;
  for (const SceneResult& r : a) simulated += static_cast<int>(r.plans.size());
  EXPECT_GT(simulated, 0);
  EXPECT_EQ(FormatResultsCsv(a), FormatResultsCsv(b));
}

// A re-run skips the scenes done (their files are read, not evaluated: a file changed by hand
// is what comes back), --force evaluates them again, another run's folder is refused.
TEST(RunEvaluationTest, ARerunResumesAndAnotherRunIsRefused) {
  const SceneSet scenes = Generated(2);
  const std::string dir = Dir("resume");
  RunOptions o;
  const std::vector<SceneResult> first = RunEvaluation(scenes, o, dir);
  SceneResult edited = first[1];
  edited.no_plan_reason = "edited";
  io::WriteTextFile(dir + "/scenes/000001.json", FormatSceneResultJson(edited, 1));
  EXPECT_EQ(RunEvaluation(scenes, o, dir)[1].no_plan_reason, "edited");
  o.force = true;
  EXPECT_EQ(RunEvaluation(scenes, o, dir)[1].no_plan_reason, first[1].no_plan_reason);
  o.force = false;
  o.params.search.all_paths = true;
  try {
    RunEvaluation(scenes, o, dir);
    ADD_FAILURE() << "another run's folder reused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("holds another run's results"), std::string::npos)
        << e.what();
  }
}

// A scene that fails (here a file that is not there) stops the run with its message, after the
// other processes finished theirs.
TEST(RunEvaluationTest, AFailingSceneIsNamed) {
  SceneSet scenes;
  const std::string shipped = std::string(ECGRASP_DATA_DIR) + "/scenes/";
  scenes.files = {shipped + "table_open/scene.json", shipped + "nowhere/scene.json",
                  shipped + "table_edge/scene.json"};
  for (const int jobs : {1, 2}) {
    RunOptions o;
    o.jobs = jobs;
    const std::string dir = Dir("failing" + std::to_string(jobs));
    try {
      RunEvaluation(scenes, o, dir);
      ADD_FAILURE() << "a missing scene file went unnoticed";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(shipped + "nowhere/scene.json"), std::string::npos)
          << e.what();
    }
    EXPECT_TRUE(fs::exists(dir + "/scenes/000000.json"));
  }
  RunOptions bad;
  bad.shard = 3;
  bad.shard_count = 2;
  EXPECT_THROW(RunEvaluation(scenes, bad, Dir("bad")), std::invalid_argument);
  bad = RunOptions();
  bad.jobs = 0;
  EXPECT_THROW(RunEvaluation(scenes, bad, Dir("bad")), std::invalid_argument);
}

}  // namespace
}  // namespace ecgrasp::eval
