#pragma once

// Internal: normals, region growing and depth edges that read the organized grid directly (no
// search structure, no per-point allocation). Same quantities as PCL's covariance-method
// IntegralImageNormalEstimation, RegionGrowing (non-smooth mode) and OrganizedEdgeBase, at a
// fraction of the cost.

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ecgrasp/perception/scene_features.h"

namespace ecgrasp::perception::internal {

/// Per pixel: unit normal toward the camera (NaN if none) and curvature λ0/(λ0+λ1+λ2).
struct OrganizedNormals {
  std::vector<Eigen::Vector3f> normal;
  std::vector<float> curvature;
};

/// Per pixel, the chessboard distance [px] to the nearest invalid pixel or depth discontinuity
/// (|Δz| > jump_factor·z between 4-neighbours; 0 on an invalid pixel, 1 beside one), capped at
/// `cap`. Neighbours outside the image do not count.
std::vector<std::int16_t> DistanceToDiscontinuity(const std::vector<Eigen::Vector3f>& points,
                                                  int width, int height, int cap,
                                                  double jump_factor);

/// Covariance of the valid points in a (2r+1)² window around each pixel, from integral
/// images; the window shrinks so that it never crosses a depth discontinuity or an invalid
/// pixel (r <= distance − 1, distance from DistanceToDiscontinuity capped at radius_px + 1 or
/// more: one transform serves windows of several sizes), and pixels closer than one pixel to
/// one get no normal. The normal is the covariance's null direction, taken as the longest cross
/// product of two of its rows (its adjugate), and the curvature its Rayleigh quotient over the
/// trace. Pixels with taken[i] >= 0 (when given) get none.
OrganizedNormals ComputeOrganizedNormals(const std::vector<Eigen::Vector3f>& points, int width,
                                         int height, int radius_px,
                                         const std::vector<std::int16_t>& distance,
                                         const std::vector<std::int32_t>* taken = nullptr);

/// Region growing over the 8-neighbourhood: seeds in increasing curvature; a neighbour joins
/// when its depth does not jump, its normal is within max_angle of the seed's and it is within
/// max_plane_distance of the seed's tangent plane; it grows the region further only if its
/// curvature is at most max_curvature. Returns a segment id per pixel (−1 none) for segments of
/// at least min_size pixels, ids 0, 1, … in row-major order of their first pixel.
std::vector<std::int32_t> GrowOrganizedRegions(const std::vector<Eigen::Vector3f>& points,
                                               const OrganizedNormals& normals, int width,
                                               int height, double jump_factor, double max_angle_rad,
                                               double max_curvature,
                                               double max_plane_distance_at_1m_m, int min_size,
                                               int* segment_count);

/// PCL's OrganizedEdgeBase with NaN-boundary, occluding and occluded edges, pixel for pixel
/// (PCL allocates a vector per pixel): a PixelEdge per pixel. A valid pixel (not on the image
/// border) whose 8 neighbours are valid is occluded (occluding) when the neighbour depth
/// difference of largest magnitude exceeds jump_factor·z and the pixel is farther (nearer); with
/// invalid neighbours, the first valid pixel within max_search_neighbors steps in their mean
/// direction takes the neighbours' place, and when there is none the pixel is a NaN boundary.
std::vector<std::uint8_t> ClassifyDepthEdges(const std::vector<Eigen::Vector3f>& points, int width,
                                             int height, float jump_factor,
                                             int max_search_neighbors);

}  // namespace ecgrasp::perception::internal
