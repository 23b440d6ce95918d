#pragma once

#include "ecgrasp/perception/perception_params.h"
#include "ecgrasp/perception/scene_features.h"

namespace ecgrasp::perception::internal {

/// Step 5 of ExtractFeatures: creases between two planar segments, from the label image. Pixel
/// pairs of two segments at most crease_band_px apart along a row or a column vote for an edge
/// when each point lies near the other's plane and nothing between them is missing data or the
/// far side of a depth jump; the edge is the planes' intersection line clipped to the votes,
/// convex or concave across the crease. Candidates voted down by shadows or depth jumps go to
/// rejected_edges. Reads segment_of_pixel, pixel_edges, segments and points_C of *features.
void AddCreases(const PerceptionParams& params, SceneFeatures* features);

}  // namespace ecgrasp::perception::internal
