#include "ecgrasp/perception/extract_features.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include <pcl/features/integral_image_normal.h>
#include <pcl/features/organized_edge_detection.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/search.h>
#include <pcl/segmentation/region_growing.h>
#include <Eigen/Eigenvalues>

#include "boundary_edges.h"
#include "creases.h"
#include "ecgrasp/core/check.h"
#include "edge_common.h"
#include "organized.h"

namespace ecgrasp::perception {
namespace {

using internal::Scaled;

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Normals = pcl::PointCloud<pcl::Normal>;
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

// A search object that is never asked anything: OrganizedRegionGrowing reads the organized
// grid directly, but pcl::RegionGrowing insists on having a search method.
class NoSearch : public pcl::search::Search<pcl::PointXYZ> {
 public:
  NoSearch() : pcl::search::Search<pcl::PointXYZ>("NoSearch", false) {}
  int nearestKSearch(const pcl::PointXYZ&, int, pcl::Indices&, std::vector<float>&) const override {
    throw std::logic_error("NoSearch::nearestKSearch");
  }
  int radiusSearch(const pcl::PointXYZ&, double, pcl::Indices&, std::vector<float>&,
                   unsigned int) const override {
    throw std::logic_error("NoSearch::radiusSearch");
  }
};

// pcl::RegionGrowing fed the organized 8-neighbourhood: the neighbours of a pixel are the
// usable pixels around it whose depth does not jump, found in O(1) without any search.
class OrganizedRegionGrowing : public pcl::RegionGrowing<pcl::PointXYZ, pcl::Normal> {
 public:
  OrganizedRegionGrowing(int width, int height, const std::vector<char>& usable, double jump_factor)
      : width_(width), height_(height), usable_(usable), jump_factor_(jump_factor) {}

 protected:
  void findPointNeighbours() override {
    point_neighbours_.assign(input_->size(), pcl::Indices());
    for (const pcl::index_t i : *indices_) {
      const int u = static_cast<int>(i % width_);
      const int v = static_cast<int>(i / width_);
      const float z = (*input_)[i].z;
      pcl::Indices& neighbours = point_neighbours_[static_cast<size_t>(i)];
      neighbours.reserve(8);
      for (int dv = -1; dv <= 1; ++dv) {
        for (int du = -1; du <= 1; ++du) {
          if ((du == 0 && dv == 0) || u + du < 0 || v + dv < 0 || u + du >= width_ ||
              v + dv >= height_) {
            continue;
          }
          const int j = (v + dv) * width_ + u + du;
          if (!usable_[static_cast<size_t>(j)]) continue;
          if (std::abs((*input_)[j].z - z) > jump_factor_ * z) continue;
          neighbours.push_back(j);
        }
      }
    }
  }

 private:
  int width_;
  int height_;
  const std::vector<char>& usable_;
  double jump_factor_;
};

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
std::vector<std::int32_t> Cluster(const std::vector<Eigen::Vector3f>& points,
                                  const std::shared_ptr<Cloud>& cloud, int width, int height,
                                  const PerceptionParams& params, double window_px,
                                  const std::vector<std::int32_t>* taken, int min_segment,
                                  std::vector<std::int16_t>* distance, int* count,
                                  double* normals_s, double* growing_s) {
  const size_t n = points.size();
  const double jump = params.depth_discontinuity_factor;
  auto free = [&](size_t i) { return taken == nullptr || (*taken)[i] < 0; };
  std::vector<std::int32_t> cluster_of_pixel;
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
    cluster_of_pixel = internal::GrowOrganizedRegions(
        points, normals, width, height, jump, params.smoothness_deg * M_PI / 180.0,
        params.curvature_threshold, params.max_seed_plane_distance_at_1m_m, min_segment, count);
    *growing_s += Seconds(t0);
    return cluster_of_pixel;
  }
  auto t0 = std::chrono::steady_clock::now();
  auto normals = std::make_shared<Normals>();
  pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal> estimator;
  estimator.setNormalEstimationMethod(estimator.COVARIANCE_MATRIX);
  estimator.setBorderPolicy(estimator.BORDER_POLICY_MIRROR);
  estimator.setMaxDepthChangeFactor(static_cast<float>(jump));
  estimator.setNormalSmoothingSize(static_cast<float>(window_px));
  estimator.setInputCloud(cloud);
  estimator.compute(*normals);
  *normals_s += Seconds(t0);
  t0 = std::chrono::steady_clock::now();
  std::vector<char> usable(n, 0);
  auto indices = std::make_shared<pcl::Indices>();
  indices->reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const pcl::Normal& nm = (*normals)[i];
    if (free(i) && std::isfinite(nm.normal_x) && std::isfinite(nm.curvature) &&
        std::isfinite((*cloud)[i].z)) {
      usable[i] = 1;
      indices->push_back(static_cast<pcl::index_t>(i));
    }
  }
  cluster_of_pixel.assign(n, -1);
  if (!indices->empty()) {
    OrganizedRegionGrowing growing(width, height, usable, jump);
    growing.setInputCloud(cloud);
    growing.setInputNormals(normals);
    growing.setIndices(indices);
    growing.setSearchMethod(std::make_shared<NoSearch>());
    growing.setNumberOfNeighbours(8);
    growing.setMinClusterSize(min_segment);
    growing.setMaxClusterSize(std::numeric_limits<int>::max());
    // Every pixel of a segment within smoothness_deg of its seed's normal: in PCL's smooth
    // mode (neighbour to neighbour) segments leak across the blurred normals of a 120° crease.
    growing.setSmoothModeFlag(false);
    growing.setSmoothnessThreshold(static_cast<float>(params.smoothness_deg * M_PI / 180.0));
    growing.setCurvatureTestFlag(true);
    growing.setCurvatureThreshold(static_cast<float>(params.curvature_threshold));
    growing.setResidualTestFlag(false);
    std::vector<pcl::PointIndices> pcl_clusters;
    growing.extract(pcl_clusters);
    for (const pcl::PointIndices& cluster : pcl_clusters) {
      for (pcl::index_t i : cluster.indices) cluster_of_pixel[static_cast<size_t>(i)] = *count;
      ++*count;
    }
  }
  *growing_s += Seconds(t0);
  return cluster_of_pixel;
}

// 1. Small holes filled, then the organized cloud (NaN where no depth); a PCL copy of it only
// for the PCL backend (nullptr otherwise).
std::shared_ptr<Cloud> OrganizedPoints(const DepthImage& depth, const PerceptionParams& params,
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
  if (params.backend != PerceptionParams::Backend::kPcl) return nullptr;
  auto cloud = std::make_shared<Cloud>(static_cast<std::uint32_t>(width),
                                       static_cast<std::uint32_t>(height));
  cloud->is_dense = false;
  for (size_t i = 0; i < n; ++i) (*cloud)[i].getVector3fMap() = features->points_C[i];
  return cloud;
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
                                     const std::shared_ptr<Cloud>& cloud,
                                     const PerceptionParams& params) {
  const int width = features.intrinsics.width;
  const int height = features.intrinsics.height;
  const float jump = static_cast<float>(params.depth_discontinuity_factor);
  if (params.backend == PerceptionParams::Backend::kOrganized) {
    return internal::ClassifyDepthEdges(features.points_C, width, height, jump, Scaled(50, width));
  }
  std::vector<std::uint8_t> pixel_edges(features.points_C.size(),
                                        static_cast<std::uint8_t>(PixelEdge::kNone));
  pcl::OrganizedEdgeBase<pcl::PointXYZ, pcl::Label> edges;
  edges.setInputCloud(cloud);
  edges.setDepthDisconThreshold(jump);
  edges.setMaxSearchNeighbors(Scaled(50, width));
  edges.setEdgeType(edges.EDGELABEL_NAN_BOUNDARY | edges.EDGELABEL_OCCLUDING |
                    edges.EDGELABEL_OCCLUDED);
  pcl::PointCloud<pcl::Label> labels;
  std::vector<pcl::PointIndices> label_indices;
  edges.compute(labels, label_indices);
  const PixelEdge kinds[] = {PixelEdge::kNanBoundary, PixelEdge::kOccluding, PixelEdge::kOccluded};
  for (size_t kind = 0; kind < 3 && kind < label_indices.size(); ++kind) {
    for (pcl::index_t i : label_indices[kind].indices) {
      pixel_edges[static_cast<size_t>(i)] = static_cast<std::uint8_t>(kinds[kind]);
    }
  }
  return pixel_edges;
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
  const std::shared_ptr<Cloud> cloud = OrganizedPoints(depth, params, &features);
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
      Cluster(features.points_C, cloud, width, height, params, main_window_px, nullptr, min_segment,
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
    clusters = Cluster(features.points_C, cloud, width, height, params, fine_window_px,
                       &features.segment_of_pixel, small_segment, &distance, &count,
                       &features.normals_s, &features.segmentation_s);
    t0 = std::chrono::steady_clock::now();
    fits = FitPlanes(features.points_C, clusters, count, &sizes);
    AddPlanarSegments(params, clusters, fits, sizes, fine_min_width_px, true, min_segment, kNoMax,
                      &features);
    features.segmentation_s += Seconds(t0);
  }

  t0 = std::chrono::steady_clock::now();
  features.pixel_edges = PixelEdges(features, cloud, params);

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
