#pragma once

// Tests' and benchmarks' way into the pipeline: a scene rendered through its sensor model as
// PlanFromDepth's input (the camera pose and the true object box given, world frame), and a
// plan result as the plans.json ecgrasp-sim reads.

#include "ecgrasp/io/plan_file.h"
#include "ecgrasp/pipeline/plan_from_depth.h"
#include "ecgrasp/scene/renderer.h"
#include "ecgrasp/scene/scene.h"

namespace ecgrasp::test {

inline pipeline::PlanInputs InputsOf(const scene::Scene& s) {
  const scene::RenderedFrame frame = scene::Render(s);
  pipeline::PlanInputs inputs;
  inputs.depth = perception::DepthImage::FromUnits(frame.intrinsics, frame.depth);
  inputs.X_WC = s.camera.X_WC;
  inputs.object =
      core::Obb(s.object.X_WO.translation(), s.object.X_WO.linear(), 0.5 * s.object.extents_m);
  inputs.object_in_camera_frame = false;
  return inputs;
}

/// The plans.json ecgrasp-plan writes of a result (pipeline::ToPlanFile, default SO(3) level).
inline io::PlanFile PlanFileOf(const pipeline::PlanResult& r) {
  return pipeline::ToPlanFile(r, ece::EceParams().so3_level);
}

}  // namespace ecgrasp::test
