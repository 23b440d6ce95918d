#pragma once

#include "ecgrasp/perception/depth_image.h"
#include "ecgrasp/perception/perception_params.h"
#include "ecgrasp/perception/scene_features.h"

namespace ecgrasp::perception {

/// Depth image → planar segments, creases (convex/concave, shadow edges rejected), pixel edge
/// classes (Section IV of the paper, with PCL):
/// 1. small invalid holes filled (scattered dropouts otherwise shred integral-image normals);
/// 2. pcl::IntegralImageNormalEstimation, covariance method (its default method leaves the
///    curvature NaN), mirrored borders, smoothing window scaled with resolution;
/// 3. pcl::RegionGrowing over the organized 8-neighbourhood (no k-d tree), finite normals only;
///    a plane fit per segment; then 2.–3. once more with a finer window over the pixels left,
///    for faces narrower than the main window (PlanarSegment::fine; they form creases only
///    with main-window segments, and no one-segment boundary edges);
/// 4. pcl::OrganizedEdgeBase: NaN boundaries, occluding and occluded pixels;
/// 5. creases between segments from the label image: pixel pairs of two segments vote where
///    the two planes meet between them and the measured depths between lie on the planes (a
///    depth jump fails; a pair with nothing measured between votes for no crease), convex or
///    concave per vote from which plane is nearer on each side; crease ends beside the far
///    side of a depth jump are trimmed; then the finer pass's segments smaller than
///    min_segment_px (from min_small_segment_px) join, with the convex creases they form;
/// 6. one-segment boundary edges where a segment's surface visibly ends (convex): it bends
///    away behind its plane, or it is the near side of a depth jump (PCL's occluding label,
///    across missing data too); boundaries next to missing data or the far side of a jump are
///    rejected as shadows.
/// The organized backend (the default) computes 2.–4. itself on the organized grid: the same
/// quantities without PCL's per-pixel allocations (4. pixel for pixel as PCL's).
/// @throws std::invalid_argument on inconsistent image sizes or invalid intrinsics.
/// @throws std::runtime_error if params.backend is kPcl and ecgrasp's PCL module
/// (libecgrasp_pcl.so, loaded on first use) cannot be loaded.
SceneFeatures ExtractFeatures(const DepthImage& depth,
                              const PerceptionParams& params = PerceptionParams());

}  // namespace ecgrasp::perception
