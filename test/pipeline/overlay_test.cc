// The overlay: the plans' ECEs bright and the others faint by default, every ECE bright with
// all_eces; plans numbered; a legend.
#include "ecgrasp/pipeline/overlay.h"

#include <unistd.h>

#include <algorithm>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "ecgrasp/io/png_image.h"
#include "pipeline/rendered_inputs.h"
#include "scratch_dir.h"

namespace ecgrasp::pipeline {
namespace {

// Pixels of exactly this RGB colour.
long CountColor(const io::PngSamples& png, int r, int g, int b) {
  long count = 0;
  for (std::size_t i = 0; i + 2 < png.samples.size(); i += 3) {
    count += png.samples[i] == r && png.samples[i + 1] == g && png.samples[i + 2] == b;
  }
  return count;
}

TEST(OverlayTest, ThePlansEcesAreBrightTheOthersFaint) {
  const scene::Scene s =
      scene::ReadSceneFile(std::string(ECGRASP_DATA_DIR) + "/scenes/banana/scene.json");
  const PlanInputs inputs = test::InputsOf(s);
  const PlanResult result = PlanFromDepth(inputs);
  ASSERT_FALSE(result.planner.search.plans.empty());
  // Sliding ECEs on no plan exist (the test means something).
  std::set<int> on_plan;
  for (const auto& plan : result.planner.search.plans) {
    on_plan.insert(plan.ece_ids.begin(), plan.ece_ids.end());
  }
  int off_plan_sliding = 0;
  for (const auto& e : result.eces) {
    off_plan_sliding += e.kind == ece::EceKind::kSliding && on_plan.count(e.id) == 0;
  }
  ASSERT_GT(off_plan_sliding, 5);

  const std::string dir = test::ScratchDir() + "/overlay";
  WriteOverlay(inputs, result, dir + "_plans.png");
  OverlayOptions all;
  all.all_eces = true;
  WriteOverlay(inputs, result, dir + "_all.png", all);
  const io::PngSamples plans = io::ReadPng(dir + "_plans.png");
  const io::PngSamples every = io::ReadPng(dir + "_all.png");
  ASSERT_EQ(plans.channels, 3);
  EXPECT_EQ(plans.width, 2 * inputs.depth.width());  // QVGA drawn at twice its size
  // Sliding boxes (RGB 240, 230, 120) at full colour: the plans' only, or all of them.
  const long sliding_plans = CountColor(plans, 240, 230, 120);
  const long sliding_all = CountColor(every, 240, 230, 120);
  EXPECT_GT(sliding_plans, 0);
  EXPECT_GT(sliding_all, 2 * sliding_plans) << sliding_plans << " " << sliding_all;
  // The legend in the top left corner: a darkened panel (most pixels below 100 in every
  // channel) with light text on it (pixels above 200 in every channel).
  for (const io::PngSamples* png : {&plans, &every}) {
    long dark = 0, light = 0;
    for (int v = 8; v < 140; ++v) {
      for (int u = 8; u < 150; ++u) {
        const std::size_t i = 3 * (static_cast<std::size_t>(v) * png->width + u);
        const int lo = std::min({png->samples[i], png->samples[i + 1], png->samples[i + 2]});
        const int hi = std::max({png->samples[i], png->samples[i + 1], png->samples[i + 2]});
        dark += hi < 100;
        light += lo > 200;
      }
    }
    EXPECT_GT(dark, 132 * 142 / 2);
    EXPECT_GT(light, 300);
  }
}

}  // namespace
}  // namespace ecgrasp::pipeline
