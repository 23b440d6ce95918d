#include "ecgrasp/perception/extract_features.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include <Eigen/Eigenvalues>

#include "boundary_edges.h"
#include "creases.h"
#include "ecgrasp/core/check.h"
#include "edge_common.h"
#include "organized.h"
#include "pcl_backend.h"

namespace ecgrasp::perception {
namespace {

using internal::Scaled;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Fills invalid runs of at most max_run pixels along rows, then columns, by linear
// interpolation between two valid ends whose depths differ by less than factor · z.
void FillHoles(std::vector<float>* depth, int width, int height, int max_run, double factor) {
  auto fill_line = [&](int count, auto at) {
    int last_valid = -1;
    for (int k = 0; k < count; ++k) {
      const float z = at(k);
      if (std::isnan(z)) continue;
      const int gap = k - last_valid - 1;
      if (last_valid >= 0 && gap > 0 && gap <= max_run) {
        const float z0 = at(last_valid);
        if (std::abs(z - z0) < factor * std::min(z, z0)) {
          for (int m = last_valid + 1; m < k; ++m) {
            at(m) =
                z0 + (z - z0) * static_cast<float>(m - last_valid) / static_cast<float>(gap + 1);
          }
        }
      }
      last_valid = k;
    }
  };
  std::vector<float>& d = *depth;
  for (int v = 0; v < height; ++v) {
    fill_line(width, [&](int u) -> float& { return d[static_cast<size_t>(v) * width + u]; });
  }
  for (int u = 0; u < width; ++u) {
    fill_line(height, [&](int v) -> float& { return d[static_cast<size_t>(v) * width + u]; });
  }
}

struct PlaneFit {
  Eigen::Vector3d normal;
  double offset;
  Eigen::Vector3d centroid;
  double rms;
  double thinnest_m;  // standard deviation along the thinner in-plane axis
  Eigen::Matrix3d covariance;
};

// A plane fit per cluster of pixels (cluster_of_pixel: −1 for none), in two row-major passes
// (mean, then covariance about it) instead of one gather per cluster.
std::vector<PlaneFit> FitPlanes(const std::vector<Eigen::Vector3f>& points,
                                const std::vector<std::int32_t>& cluster_of_pixel, int clusters,
                                std::vector<int>* sizes) {
  sizes->clear();
  if (clusters == 0) return {};
  std::vector<Eigen::Vector3d> mean(static_cast<size_t>(clusters), Eigen::Vector3d::Zero());
  sizes->assign(static_cast<size_t>(clusters), 0);
  for (size_t i = 0; i < points.size(); ++i) {
    const int c = cluster_of_pixel[i];
    if (c < 0) continue;
    mean[static_cast<size_t>(c)] += points[i].cast<double>();
    ++(*sizes)[static_cast<size_t>(c)];
  }
  for (int c = 0; c < clusters; ++c) {
    mean[static_cast<size_t>(c)] /= static_cast<double>((*sizes)[static_cast<size_t>(c)]);
  }
  std::vector<Eigen::Matrix3d> covariance(static_cast<size_t>(clusters), Eigen::Matrix3d::Zero());
  for (size_t i = 0; i < points.size(); ++i) {
    const int c = cluster_of_pixel[i];
    if (c < 0) continue;
    const Eigen::Vector3d d = points[i].cast<double>() - mean[static_cast<size_t>(c)];
    covariance[static_cast<size_t>(c)] += d * d.transpose();
  }
  std::vector<PlaneFit> fits;
  fits.reserve(static_cast<size_t>(clusters));
  for (size_t c = 0; c < static_cast<size_t>(clusters); ++c) {
    covariance[c] /= static_cast<double>((*sizes)[c]);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance[c]);
    Eigen::Vector3d n = solver.eigenvectors().col(0);
    if (n.dot(mean[c]) > 0.0) n = -n;  // toward the camera at the origin of C
    fits.push_back({n, -n.dot(mean[c]), mean[c], std::sqrt(std::max(0.0, solver.eigenvalues()[0])),
                    std::sqrt(std::max(0.0, solver.eigenvalues()[1])), covariance[c]});
  }
  return fits;
}

// Clusters of one region-growing pass with the normal window window_px wide: pixels with finite
// normals and curvature, and (when taken is given) no segment yet, on the organized grid or
// through PCL (params.backend). The organized backend's distances to depth discontinuities are
// computed into *distance by the first pass, which must be the widest, and reused by the next.
// Adds the stages' wall-clock seconds to *normals_s and *growing_s.
std::vector<std::int32_t> Cluster(const std::vector<Eigen::Vector3f>& points, int width, int height,
                                  const PerceptionParams& params, double window_px,
                                  const std::vector<std::int32_t>* taken, int min_segment,
                                  std::vector<std::int16_t>* distance, int* count,
                                  double* normals_s, double* growing_s) {
  const double jump = params.depth_discontinuity_factor;
  *count = 0;
  if (params.backend == PerceptionParams::Backend::kOrganized) {
    auto t0 = std::chrono::steady_clock::now();
    const int radius = std::max(1, static_cast<int>(std::lround(window_px / 2)));
    if (distance->empty()) {
      *distance = internal::DistanceToDiscontinuity(points, width, height, radius + 1, jump);
    }
    const internal::OrganizedNormals normals =
        internal::ComputeOrganizedNormals(points, width, height, radius, *distance, taken);
    *normals_s += Seconds(t0);
    t0 = std::chrono::steady_clock::now();
    std::vector<std::int32_t> cluster_of_pixel = internal::GrowOrganizedRegions(
        points, normals, width, height, jump, params.smoothness_deg * M_PI / 180.0,
        params.curvature_threshold, params.max_seed_plane_distance_at_1m_m, min_segment, count);
    *growing_s += Seconds(t0);
    return cluster_of_pixel;
  }
  internal::PclClusterRequest request;
  request.points = &points;
  request.width = width;
  request.height = height;
  request.jump_factor = jump;
  request.window_px = window_px;
  request.taken = taken;
  request.min_segment = min_segment;
  request.smoothness_rad = params.smoothness_deg * M_PI / 180.0;
  request.curvature_threshold = params.curvature_threshold;
  return internal::LoadPclBackend().cluster(request, count, normals_s, growing_s);
}

// 1. Small holes filled, then the organized cloud (NaN where no depth).
void OrganizedPoints(const DepthImage& depth, const PerceptionParams& params,
                     SceneFeatures* features) {
  const core::CameraIntrinsics& k = depth.intrinsics;
  const int width = k.width;
  const int height = k.height;
  const size_t n = depth.depth_m.size();
  std::vector<float> z = depth.depth_m;
  for (float& value : z) {
    if (!(value > 0.0f) || !std::isfinite(value)) value = kNaN;
  }
  FillHoles(&z, width, height, Scaled(params.hole_fill_max_px_vga, width),
            params.depth_discontinuity_factor);
  // Rays x/z and y/z per column and row.
  std::vector<float> ray_x(static_cast<size_t>(width));
  std::vector<float> ray_y(static_cast<size_t>(height));
  for (int u = 0; u < width; ++u)
    ray_x[static_cast<size_t>(u)] = static_cast<float>((u - k.cx) / k.fx);
  for (int v = 0; v < height; ++v)
    ray_y[static_cast<size_t>(v)] = static_cast<float>((v - k.cy) / k.fy);
  features->points_C.resize(n);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const size_t i = static_cast<size_t>(v) * width + u;
      features->points_C[i] = std::isnan(z[i])
                                  ? Eigen::Vector3f::Constant(kNaN)
                                  : Eigen::Vector3f(ray_x[static_cast<size_t>(u)] * z[i],
                                                    ray_y[static_cast<size_t>(v)] * z[i], z[i]);
    }
  }
}

// One pass's clusters of min_px to max_px (excluded) pixels with their plane fits: those planar
// and wide enough become segments (their pixels labelled with them).
void AddPlanarSegments(const PerceptionParams& params, const std::vector<std::int32_t>& clusters,
                       const std::vector<PlaneFit>& fits, const std::vector<int>& sizes,
                       double min_width_px, bool fine, int min_px, int max_px,
                       SceneFeatures* features) {
  const double fx = features->intrinsics.fx;
  std::vector<int> segment_of_cluster(fits.size(), -1);
  for (size_t c = 0; c < fits.size(); ++c) {
    const PlaneFit& fit = fits[c];
    if (sizes[c] < min_px || sizes[c] >= max_px) continue;
    if (fit.rms > internal::ToleranceAtDepth(params.max_plane_rms_at_1m_m, fit.centroid.z()))
      continue;
    if (2.0 * fit.thinnest_m * fx / fit.centroid.z() < min_width_px) continue;
    PlanarSegment segment;
    segment.id = static_cast<int>(features->segments.size());
    segment.normal_C = fit.normal;
    segment.offset_m = fit.offset;
    segment.centroid_C = fit.centroid;
    segment.pixel_count = sizes[c];
    segment.rms_m = fit.rms;
    segment.covariance_C = fit.covariance;
    segment.fine = fine;
    segment_of_cluster[c] = segment.id;
    features->segments.push_back(segment);
  }
  for (size_t i = 0; i < clusters.size() && !fits.empty(); ++i) {
    const int c = clusters[i];
    if (c >= 0 && segment_of_cluster[static_cast<size_t>(c)] >= 0) {
      features->segment_of_pixel[i] = segment_of_cluster[static_cast<size_t>(c)];
    }
  }
}

// 4. Depth edges: NaN boundaries, occluding and occluded pixels (ours, or PCL's organized edges).
std::vector<std::uint8_t> PixelEdges(const SceneFeatures& features,
                                     const PerceptionParams& params) {
  const int width = features.intrinsics.width;
  const int height = features.intrinsics.height;
  const float jump = static_cast<float>(params.depth_discontinuity_factor);
  if (params.backend == PerceptionParams::Backend::kOrganized) {
    return internal::ClassifyDepthEdges(features.points_C, width, height, jump, Scaled(50, width));
  }
  return internal::LoadPclBackend().pixel_edges(features.points_C, width, height, jump,
                                                Scaled(50, width));
}

}  // namespace

SceneFeatures ExtractFeatures(const DepthImage& depth, const PerceptionParams& params) {
  const core::CameraIntrinsics& k = depth.intrinsics;
  std::string error;
  ECGRASP_THROW_UNLESS(k.IsValid(&error), "ExtractFeatures: " << error);
  ECGRASP_THROW_UNLESS(params.IsValid(&error), "ExtractFeatures: PerceptionParams: " << error);
  ECGRASP_THROW_UNLESS(depth.depth_m.size() == static_cast<size_t>(k.width) * k.height,
                       "ExtractFeatures: depth has " << depth.depth_m.size() << " pixels for "
                                                     << k.width << "x" << k.height);
  const int width = k.width;
  const int height = k.height;
  const size_t n = depth.depth_m.size();

  SceneFeatures features;
  features.intrinsics = k;
  auto t0 = std::chrono::steady_clock::now();
  OrganizedPoints(depth, params, &features);
  features.hole_fill_s = Seconds(t0);

  // 2.–3. Normals and region growing over pixels with finite normals and curvature, then a
  // finer pass over the pixels no segment took.
  auto area_scaled = [n](int px_vga) {  // a pixel count at VGA, at this image's size
    return std::max(10, static_cast<int>(px_vga * (static_cast<double>(n) / (640.0 * 480.0))));
  };
  const int min_segment = area_scaled(params.min_segment_px_vga);
  features.segment_of_pixel.assign(n, -1);
  features.normals_s = 0.0;
  features.segmentation_s = 0.0;
  const double main_window_px = params.normal_smoothing_px_vga * width / 640.0;
  const double min_width_px = params.min_segment_width_px_vga * width / 640.0;
  const double fine_window_px = params.fine_normal_smoothing_px_vga * width / 640.0;
  const double fine_min_width_px = min_width_px * fine_window_px / main_window_px;
  constexpr int kNoMax = std::numeric_limits<int>::max();
  int count = 0;
  std::vector<std::int16_t> distance;  // to depth discontinuities, shared by the two passes
  std::vector<int> sizes;
  std::vector<std::int32_t> clusters =
      Cluster(features.points_C, width, height, params, main_window_px, nullptr, min_segment,
              &distance, &count, &features.normals_s, &features.segmentation_s);
  t0 = std::chrono::steady_clock::now();
  std::vector<PlaneFit> fits = FitPlanes(features.points_C, clusters, count, &sizes);
  AddPlanarSegments(params, clusters, fits, sizes, min_width_px, false, 0, kNoMax, &features);
  features.segmentation_s += Seconds(t0);
  // The fine pass keeps clusters from min_small_segment_px up. Those smaller than min_segment
  // (a small box's top) join the segments only after the creases between the others are found
  // (see below).
  const int small_segment = std::min(min_segment, area_scaled(params.min_small_segment_px_vga));
  fits.clear();  // from here on the fine pass's, none without it
  if (params.fine_normal_smoothing_px_vga > 0.0) {
    clusters = Cluster(features.points_C, width, height, params, fine_window_px,
                       &features.segment_of_pixel, small_segment, &distance, &count,
                       &features.normals_s, &features.segmentation_s);
    t0 = std::chrono::steady_clock::now();
    fits = FitPlanes(features.points_C, clusters, count, &sizes);
    AddPlanarSegments(params, clusters, fits, sizes, fine_min_width_px, true, min_segment, kNoMax,
                      &features);
    features.segmentation_s += Seconds(t0);
  }

  t0 = std::chrono::steady_clock::now();
  features.pixel_edges = PixelEdges(features, params);

  // 5. Creases between the segments; then the small fine-pass segments join, and the convex
  // creases they form are added. Among the labels before the first creases, they would take the
  // votes between the larger faces around them; and the concave creases they would form are
  // mostly a box a few millimetres off a wall, closer than the sensor resolves.
  internal::AddCreases(params, &features);
  const int first_small = static_cast<int>(features.segments.size());
  const auto t_small = std::chrono::steady_clock::now();
  AddPlanarSegments(params, clusters, fits, sizes, fine_min_width_px, true, small_segment,
                    min_segment, &features);
  const double small_segments_s = Seconds(t_small);
  features.segmentation_s += small_segments_s;
  if (static_cast<int>(features.segments.size()) > first_small) {
    internal::AddCreases(params, &features, first_small, /*convex_only=*/true);
  }
  internal::AddBoundaryEdges(params, &features);
  features.edges_s = Seconds(t0) - small_segments_s;
  return features;
}

}  // namespace ecgrasp::perception
