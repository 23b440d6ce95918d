#pragma once

#include "ecgrasp/perception/perception_params.h"
#include "ecgrasp/perception/scene_features.h"

namespace ecgrasp::perception::internal {

/// Step 6 of ExtractFeatures: one-segment boundary edges (the paper's "boundaries of planar
/// segments"), where a segment's surface ends without a second segment: convex where it bends
/// away behind its plane or is the near side of a depth jump between neighbouring pixels,
/// straight runs found by RANSAC on the segment's plane, their ends pulled back off the far side
/// of a depth jump; runs along missing data or the far side of a jump go to rejected_edges as
/// shadow edges. Stretches that a crease of the same segment already covers are left out, so it
/// runs after AddCreases.
void AddBoundaryEdges(const PerceptionParams& params, SceneFeatures* features);

}  // namespace ecgrasp::perception::internal
