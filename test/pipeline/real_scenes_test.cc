// The real depth frames in ../shared/real-scenes (not part of the project; the test skips when
// the folder is absent): every frame runs through ecgrasp-plan's pipeline without an error,
// and the gravity estimated from the support under the object agrees with the plane the team
// annotated in support.json (an independent fit) within 5°.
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
      EXPECT_FALSE(result.features->segments.empty());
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
}

}  // namespace
}  // namespace ecgrasp::pipeline
