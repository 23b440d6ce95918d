// The real depth frames in ../shared/real-scenes (not part of the project; the test skips when
// the folder is absent): every frame runs through ecgrasp-plan's pipeline without an error,
// and the gravity estimated from the support under the object agrees with the plane the team
// annotated in support.json (an independent fit) within 5°; the default hand pose starts a
// plan search from a positioning ECE on every frame, and at least five of the seven frames
// (objects 3 to 17 cm tall) get a plan.
#include <filesystem>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include "ecgrasp/io/plan_file.h"
#include "ecgrasp/pipeline/plan_from_depth.h"

namespace ecgrasp::pipeline {
namespace {

namespace fs = std::filesystem;

const fs::path kRealScenes = fs::path(ECGRASP_DATA_DIR) / ".." / ".." / "shared" / "real-scenes";

TEST(RealScenesTest, EveryFrameIsProcessedAndGravityMatchesTheAnnotatedSupport) {
  if (!fs::exists(kRealScenes)) GTEST_SKIP() << kRealScenes << " is absent";
  int frames = 0;
  int with_start = 0;
  int with_plans = 0;
  for (const auto& source : fs::directory_iterator(kRealScenes)) {
    if (!source.is_directory()) continue;
    for (const auto& frame : fs::directory_iterator(source.path())) {
      const std::string dir = frame.path().string();
      if (!fs::exists(dir + "/depth.png")) continue;
      SCOPED_TRACE(dir);
      const PlanInputs inputs = LoadPlanInputs(dir + "/depth.png", dir + "/camera.json",
                                               dir + "/object.json", std::nullopt, std::nullopt);
      PlanResult result;
      ASSERT_NO_THROW(result = PlanFromDepth(inputs));
      ++frames;
      with_plans += !result.planner.search.plans.empty();
      EXPECT_FALSE(result.features->segments.empty());
      // The default hand pose lies in a positioning ECE: visible free space, all of its first
      // free-space box in the image (this failed on frames where the hand came close to the
      // camera near the image border).
      if (result.planner.start_vertex) {
        ++with_start;
        EXPECT_EQ(result.planner.graph.ece(*result.planner.start_vertex).kind,
                  ece::EceKind::kPositioning);
      }
      const auto support = nlohmann::json::parse(io::ReadTextFile(dir + "/support.json"));
      Eigen::Vector3d n_C(support["normal"][0].get<double>(), support["normal"][1].get<double>(),
                          support["normal"][2].get<double>());
      n_C.normalize();
      const Eigen::Vector3d up_C =
          result.environment.X_WC.linear().transpose() * Eigen::Vector3d::UnitZ();
      EXPECT_GT(up_C.dot(n_C), std::cos(5.0 * M_PI / 180.0))
          << "estimated up " << up_C.transpose() << " vs annotated " << n_C.transpose();
    }
  }
  EXPECT_EQ(frames, 7);
  EXPECT_EQ(with_start, 7);
  // Without plans: the 25 cm milk carton and the soap box in a dense tote (see the README).
  EXPECT_GE(with_plans, 5);
}

}  // namespace
}  // namespace ecgrasp::pipeline
