#pragma once

#include "ecgrasp/perception/perception_params.h"
#include "ecgrasp/perception/scene_features.h"

namespace ecgrasp::perception::internal {

/// Step 5 of ExtractFeatures: creases between two planar segments, from the label image. Pixel
/// pairs of two segments at most crease_band_px apart along a row or a column vote for an edge
/// when the planes' intersection line projects between them and every measured pixel between
/// them has the depth of the plane on its side of it (missing pixels are skipped: a depth jump
/// fails the test on the pixels around it); the edge is the planes' intersection line clipped
/// to the votes, convex or concave as the votes find it (one edge of each kind if both occur),
/// split where the votes leave a gap, its ends pulled back off the far side of a depth jump. A
/// concave run is dropped when pairs failed near its image segment, on a pixel on neither
/// plane's side, more than crease_max_jumps_per_vote times per vote (two faces a gap of about a
/// pixel apart).
/// Candidates voted down across missing data or on measured depths go to rejected_edges (kShadow,
/// kDepthDiscontinuity). Reads segment_of_pixel, pixel_edges, segments and points_C of *features.
/// With first_new > 0, only pairs with a segment numbered first_new or more vote; with convex_only,
/// only convex creases are added and no rejected candidate.
void AddCreases(const PerceptionParams& params, SceneFeatures* features, int first_new = 0,
                bool convex_only = false);

}  // namespace ecgrasp::perception::internal
