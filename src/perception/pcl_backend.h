#pragma once

// The PCL perception backend (PerceptionParams::Backend::kPcl: PCL's integral-image normals,
// region growing and organized edges), in a module of its own, libecgrasp_pcl.so
// (src/pcl_backend): linked, PCL's feature, segmentation and search libraries cost every
// process ~0.1 s of symbol binding at start, though the default backend does not use them.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace ecgrasp::perception::internal {

/// One region-growing pass: PCL's IntegralImageNormalEstimation (covariance, mirrored borders)
/// with the window window_px wide, then pcl::RegionGrowing over the organized 8-neighbourhood
/// of the pixels with finite normals and curvature and (when taken is given) no segment yet.
struct PclClusterRequest {
  const std::vector<Eigen::Vector3f>* points = nullptr;  ///< row-major, NaN where invalid
  int width = 0, height = 0;
  double jump_factor = 0.0;  ///< depth discontinuity, relative to depth
  double window_px = 0.0;
  const std::vector<std::int32_t>* taken = nullptr;  ///< segment per pixel, −1 for none
  int min_segment = 0;
  double smoothness_rad = 0.0;
  double curvature_threshold = 0.0;
};

struct PclBackend {
  /// The cluster of every pixel (−1 for none) and *count clusters; adds the stages' seconds
  /// to *normals_s and *growing_s.
  std::vector<std::int32_t> (*cluster)(const PclClusterRequest& request, int* count,
                                       double* normals_s, double* growing_s);
  /// pcl::OrganizedEdgeBase's NaN boundaries, occluding and occluded pixels, as PixelEdge values.
  std::vector<std::uint8_t> (*pixel_edges)(const std::vector<Eigen::Vector3f>& points, int width,
                                           int height, float jump_factor, int max_search);
};

/// The backend, loaded on the first call (from $ECGRASP_PCL_MODULE, else ecgrasp/ beside
/// libecgrasp, else the install prefix). @throws std::runtime_error if it cannot be loaded.
const PclBackend& LoadPclBackend();

}  // namespace ecgrasp::perception::internal

/// The module's one entry point.
extern "C" const ecgrasp::perception::internal::PclBackend* ecgrasp_pcl_backend();
