#include "ecgrasp/perception/extract_features.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <string>

#include <pcl/features/integral_image_normal.h>
#include <pcl/features/organized_edge_detection.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/search.h>
#include <pcl/segmentation/region_growing.h>
#include <Eigen/Eigenvalues>

#include "ecgrasp/core/check.h"
#include "organized.h"

namespace ecgrasp::perception {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Normals = pcl::PointCloud<pcl::Normal>;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

int Scaled(int vga_px, int width) {
  return std::max(1, static_cast<int>(std::lround(vga_px * width / 640.0)));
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
                    std::sqrt(std::max(0.0, solver.eigenvalues()[1]))});
  }
  return fits;
}

// Splits sorted positions along a line into runs without gaps longer than max_gap, each
// trimmed by 2 % of its votes at both ends: an edge seen on both sides of an occluder is two
// edges, not one drawn behind it. Returns (first, last) position pairs.
std::vector<std::pair<double, double>> Runs(const std::vector<double>& sorted, double max_gap,
                                            int min_votes) {
  std::vector<std::pair<double, double>> runs;
  size_t start = 0;
  for (size_t k = 1; k <= sorted.size(); ++k) {
    if (k < sorted.size() && sorted[k] - sorted[k - 1] <= max_gap) continue;
    const size_t count = k - start;
    if (static_cast<int>(count) >= min_votes) {
      const size_t trim = count / 50;
      runs.emplace_back(sorted[start + trim], sorted[k - 1 - trim]);
    }
    start = k;
  }
  return runs;
}

}  // namespace

SceneFeatures ExtractFeatures(const DepthImage& depth, const PerceptionParams& params) {
  const core::CameraIntrinsics& k = depth.intrinsics;
  std::string error;
  ECGRASP_THROW_UNLESS(k.IsValid(&error), "ExtractFeatures: " << error);
  ECGRASP_THROW_UNLESS(depth.depth_m.size() == static_cast<size_t>(k.width) * k.height,
                       "ExtractFeatures: depth has " << depth.depth_m.size() << " pixels for "
                                                     << k.width << "x" << k.height);
  const int width = k.width;
  const int height = k.height;
  const size_t n = depth.depth_m.size();
  const double jump = params.depth_discontinuity_factor;

  SceneFeatures features;
  features.intrinsics = k;

  // 1. Small holes.
  auto t0 = std::chrono::steady_clock::now();
  std::vector<float> z = depth.depth_m;
  for (float& value : z) {
    if (!(value > 0.0f) || !std::isfinite(value)) value = kNaN;
  }
  FillHoles(&z, width, height, Scaled(params.hole_fill_max_px_vga, width), jump);
  // Rays x/z and y/z per column and row.
  std::vector<float> ray_x(static_cast<size_t>(width));
  std::vector<float> ray_y(static_cast<size_t>(height));
  for (int u = 0; u < width; ++u)
    ray_x[static_cast<size_t>(u)] = static_cast<float>((u - k.cx) / k.fx);
  for (int v = 0; v < height; ++v)
    ray_y[static_cast<size_t>(v)] = static_cast<float>((v - k.cy) / k.fy);
  features.points_C.resize(n);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const size_t i = static_cast<size_t>(v) * width + u;
      features.points_C[i] = std::isnan(z[i])
                                 ? Eigen::Vector3f::Constant(kNaN)
                                 : Eigen::Vector3f(ray_x[static_cast<size_t>(u)] * z[i],
                                                   ray_y[static_cast<size_t>(v)] * z[i], z[i]);
    }
  }
  // A PCL copy of the organized cloud only for the PCL backend.
  std::shared_ptr<Cloud> cloud;
  if (params.backend == PerceptionParams::Backend::kPcl) {
    cloud = std::make_shared<Cloud>(static_cast<std::uint32_t>(width),
                                    static_cast<std::uint32_t>(height));
    cloud->is_dense = false;
    for (size_t i = 0; i < n; ++i) (*cloud)[i].getVector3fMap() = features.points_C[i];
  }
  features.hole_fill_s = Seconds(t0);

  // 2.–3. Normals and region growing over pixels with finite normals and curvature.
  const double smoothing_px = params.normal_smoothing_px_vga * width / 640.0;
  const int min_segment = std::max(
      10, static_cast<int>(params.min_segment_px_vga * (static_cast<double>(n) / (640.0 * 480.0))));
  std::vector<std::int32_t> cluster_of_pixel;
  int cluster_count = 0;
  if (params.backend == PerceptionParams::Backend::kOrganized) {
    t0 = std::chrono::steady_clock::now();
    const internal::OrganizedNormals normals = internal::ComputeOrganizedNormals(
        features.points_C, width, height,
        std::max(1, static_cast<int>(std::lround(smoothing_px / 2))), jump);
    features.normals_s = Seconds(t0);
    t0 = std::chrono::steady_clock::now();
    cluster_of_pixel = internal::GrowOrganizedRegions(
        features.points_C, normals, width, height, jump, params.smoothness_deg * M_PI / 180.0,
        params.curvature_threshold, params.max_seed_plane_distance_at_1m_m, min_segment,
        &cluster_count);
  } else {
    t0 = std::chrono::steady_clock::now();
    auto normals = std::make_shared<Normals>();
    pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal> estimator;
    estimator.setNormalEstimationMethod(estimator.COVARIANCE_MATRIX);
    estimator.setBorderPolicy(estimator.BORDER_POLICY_MIRROR);
    estimator.setMaxDepthChangeFactor(static_cast<float>(jump));
    estimator.setNormalSmoothingSize(static_cast<float>(smoothing_px));
    estimator.setInputCloud(cloud);
    estimator.compute(*normals);
    features.normals_s = Seconds(t0);
    t0 = std::chrono::steady_clock::now();
    std::vector<char> usable(n, 0);
    auto indices = std::make_shared<pcl::Indices>();
    indices->reserve(n);
    for (size_t i = 0; i < n; ++i) {
      const pcl::Normal& nm = (*normals)[i];
      if (std::isfinite(nm.normal_x) && std::isfinite(nm.curvature) &&
          std::isfinite((*cloud)[i].z)) {
        usable[i] = 1;
        indices->push_back(static_cast<pcl::index_t>(i));
      }
    }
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
      cluster_of_pixel.assign(n, -1);
      for (const pcl::PointIndices& cluster : pcl_clusters) {
        for (pcl::index_t i : cluster.indices) {
          cluster_of_pixel[static_cast<size_t>(i)] = cluster_count;
        }
        ++cluster_count;
      }
    }
  }
  features.segment_of_pixel.assign(n, -1);
  const double min_width_px = params.min_segment_width_px_vga * width / 640.0;
  std::vector<int> cluster_sizes;
  const std::vector<PlaneFit> fits =
      FitPlanes(features.points_C, cluster_of_pixel, cluster_count, &cluster_sizes);
  std::vector<int> segment_of_cluster(static_cast<size_t>(cluster_count), -1);
  for (size_t c = 0; c < fits.size(); ++c) {
    const PlaneFit& fit = fits[c];
    const double depth_scale2 = std::max(1.0, fit.centroid.z() * fit.centroid.z());
    if (fit.rms > params.max_plane_rms_at_1m_m * depth_scale2) continue;
    if (2.0 * fit.thinnest_m * k.fx / fit.centroid.z() < min_width_px) continue;
    PlanarSegment segment;
    segment.id = static_cast<int>(features.segments.size());
    segment.normal_C = fit.normal;
    segment.offset_m = fit.offset;
    segment.centroid_C = fit.centroid;
    segment.pixel_count = cluster_sizes[c];
    segment.rms_m = fit.rms;
    segment_of_cluster[c] = segment.id;
    features.segments.push_back(segment);
  }
  for (size_t i = 0; i < n && cluster_count > 0; ++i) {
    const int c = cluster_of_pixel[i];
    if (c >= 0) features.segment_of_pixel[i] = segment_of_cluster[static_cast<size_t>(c)];
  }
  features.segmentation_s = Seconds(t0);

  // 4. PCL's organized edges: NaN boundaries, occluding and occluded pixels.
  t0 = std::chrono::steady_clock::now();
  if (params.backend == PerceptionParams::Backend::kOrganized) {
    features.pixel_edges = internal::ClassifyDepthEdges(
        features.points_C, width, height, static_cast<float>(jump), Scaled(50, width));
  } else {
    features.pixel_edges.assign(n, static_cast<std::uint8_t>(PixelEdge::kNone));
    pcl::OrganizedEdgeBase<pcl::PointXYZ, pcl::Label> edges;
    edges.setInputCloud(cloud);
    edges.setDepthDisconThreshold(static_cast<float>(jump));
    edges.setMaxSearchNeighbors(Scaled(50, width));
    edges.setEdgeType(edges.EDGELABEL_NAN_BOUNDARY | edges.EDGELABEL_OCCLUDING |
                      edges.EDGELABEL_OCCLUDED);
    pcl::PointCloud<pcl::Label> labels;
    std::vector<pcl::PointIndices> label_indices;
    edges.compute(labels, label_indices);
    const PixelEdge kinds[] = {PixelEdge::kNanBoundary, PixelEdge::kOccluding,
                               PixelEdge::kOccluded};
    for (size_t kind = 0; kind < 3 && kind < label_indices.size(); ++kind) {
      for (pcl::index_t i : label_indices[kind].indices) {
        features.pixel_edges[static_cast<size_t>(i)] = static_cast<std::uint8_t>(kinds[kind]);
      }
    }
  }

  // 5. Creases from the label image. Pixel pairs of two segments at most `band` apart along a
  // row or a column vote for an edge when each point lies near the other's plane and nothing
  // between them is missing data or the far side of a depth jump.
  const int band = Scaled(params.crease_band_px_vga, width);
  const int min_crease_votes =
      std::max(4, static_cast<int>(params.min_crease_px_vga * static_cast<double>(width) / 640.0));
  const int min_votes = std::max(
      4, static_cast<int>(params.min_boundary_px_vga * static_cast<double>(width) / 640.0));
  struct Votes {
    int count = 0;
    int shadow = 0;
    int jump = 0;
    Eigen::Vector3d sum_a = Eigen::Vector3d::Zero();
    Eigen::Vector3d sum_b = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector3d> midpoints;
  };
  std::map<std::pair<int, int>, Votes> votes;
  auto blocked = [&](size_t from, size_t step, int count) {
    for (int m = 1; m < count; ++m) {
      const size_t j = from + step * static_cast<size_t>(m);
      const auto e = static_cast<PixelEdge>(features.pixel_edges[j]);
      if (std::isnan(z[j]) || e == PixelEdge::kOccluded || e == PixelEdge::kNanBoundary) {
        return true;
      }
    }
    return false;
  };
  auto vote = [&](size_t i, size_t step, int max_steps) {
    const int a = features.segment_of_pixel[i];
    if (a < 0) return;
    for (int m = 1; m <= max_steps; ++m) {
      const size_t j = i + step * static_cast<size_t>(m);
      const int b = features.segment_of_pixel[j];
      if (b == a) return;  // still inside a: the boundary is further on
      if (b < 0) continue;
      const PlanarSegment& A = features.segments[static_cast<size_t>(a)];
      const PlanarSegment& B = features.segments[static_cast<size_t>(b)];
      const Eigen::Vector3d p = features.points_C[i].cast<double>();
      const Eigen::Vector3d q = features.points_C[j].cast<double>();
      const auto key = std::minmax(a, b);
      Votes& v = votes[{key.first, key.second}];
      if (blocked(i, step, m)) {
        ++v.shadow;
        return;
      }
      const double tolerance = params.crease_plane_distance_m * std::max(1.0, p.z());
      if (std::abs(B.normal_C.dot(p) + B.offset_m) > tolerance ||
          std::abs(A.normal_C.dot(q) + A.offset_m) > tolerance) {
        ++v.jump;
        return;
      }
      ++v.count;
      (a == key.first ? v.sum_a : v.sum_b) += p;
      (a == key.first ? v.sum_b : v.sum_a) += q;
      v.midpoints.push_back(0.5 * (p + q));
      return;
    }
  };
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const size_t i = static_cast<size_t>(v) * width + u;
      vote(i, 1, std::min(band, width - 1 - u));
      vote(i, static_cast<size_t>(width), std::min(band, height - 1 - v));
    }
  }
  for (auto& [key, v] : votes) {
    const PlanarSegment& A = features.segments[static_cast<size_t>(key.first)];
    const PlanarSegment& B = features.segments[static_cast<size_t>(key.second)];
    const Eigen::Vector3d cross = A.normal_C.cross(B.normal_C);
    if (v.count < min_crease_votes || cross.norm() < std::sin(5.0 * M_PI / 180.0)) {
      if (v.shadow >= min_votes && v.shadow > v.count) {
        RejectedEdge r;
        r.segment = key.first;
        r.reason = RejectedEdgeReason::kShadow;
        r.pixel_count = v.shadow;
        features.rejected_edges.push_back(r);
      } else if (v.jump >= min_votes && v.jump > v.count) {
        RejectedEdge r;
        r.segment = key.first;
        r.reason = RejectedEdgeReason::kDepthDiscontinuity;
        r.pixel_count = v.jump;
        features.rejected_edges.push_back(r);
      }
      continue;
    }
    // The planes' intersection line, clipped to the voting midpoints (2 % trimmed).
    const Eigen::Vector3d d = cross.normalized();
    Eigen::Matrix3d N;
    N.row(0) = A.normal_C;
    N.row(1) = B.normal_C;
    N.row(2) = d;
    const Eigen::Vector3d origin =
        N.partialPivLu().solve(Eigen::Vector3d(-A.offset_m, -B.offset_m, d.dot(A.centroid_C)));
    std::vector<double> s;
    s.reserve(v.midpoints.size());
    for (const Eigen::Vector3d& m : v.midpoints) s.push_back((m - origin).dot(d));
    std::sort(s.begin(), s.end());
    const double max_gap = params.max_edge_gap_px_vga * (width / 640.0) * origin.z() / k.fx;
    for (const auto& [s0, s1] : Runs(s, std::max(max_gap, 0.02), min_crease_votes / 2)) {
      if (s1 - s0 < params.min_edge_length_m) continue;
      SceneEdge edge;
      edge.segment_a = key.first;
      edge.segment_b = key.second;
      const Eigen::Vector3d c_a = v.sum_a / v.count;
      const Eigen::Vector3d c_b = v.sum_b / v.count;
      // Across the crease: convex iff b's side lies behind a's surface.
      edge.kind = (c_b - c_a).dot(A.normal_C) < 0.0 ? EdgeKind::kConvex : EdgeKind::kConcave;
      edge.dihedral_rad = M_PI - std::acos(std::clamp(A.normal_C.dot(B.normal_C), -1.0, 1.0));
      edge.p0_C = origin + s0 * d;
      edge.p1_C = origin + s1 * d;
      edge.support_pixels = v.count;
      features.edges.push_back(edge);
    }
  }
  // 6. One-segment boundary edges (the paper's "boundaries of planar segments"): where a
  // segment's surface ends without a second segment. Walk outward from each boundary pixel
  // across the band; the first valid pixel outside decides: another segment (a crease, found
  // above), missing data or the far side of a jump (a shadow edge: rejected), the near side of a
  // jump or a surface bending behind the plane (convex).
  {
    const int steps_u[4] = {1, -1, 0, 0};
    const int steps_v[4] = {0, 0, 1, -1};
    std::vector<std::vector<Eigen::Vector3d>> convex_votes(features.segments.size());
    std::vector<int> shadow_votes(features.segments.size(), 0);
    std::vector<std::vector<Eigen::Vector3d>> shadow_points(features.segments.size());
    for (int v = 0; v < height; ++v) {
      for (int u = 0; u < width; ++u) {
        const size_t i = static_cast<size_t>(v) * width + u;
        const int a = features.segment_of_pixel[i];
        if (a < 0) continue;
        const PlanarSegment& A = features.segments[static_cast<size_t>(a)];
        const Eigen::Vector3d p = features.points_C[i].cast<double>();
        for (int dir = 0; dir < 4; ++dir) {
          const int un = u + steps_u[dir];
          const int vn = v + steps_v[dir];
          if (un < 0 || vn < 0 || un >= width || vn >= height) continue;
          if (features.segment_of_pixel[static_cast<size_t>(vn) * width + un] == a) continue;
          // i is a boundary pixel of a toward dir.
          int verdict = 0;  // 1 convex, −1 shadow, 0 nothing
          // The segment stops up to a normal window short of the real edge (normals blur
          // there): the edge is at the last pixel beyond it still on the segment's plane.
          Eigen::Vector3d last_on_plane = p;
          for (int m = 1; m <= band && verdict == 0; ++m) {
            const int uu = u + m * steps_u[dir];
            const int vv = v + m * steps_v[dir];
            if (uu < 0 || vv < 0 || uu >= width || vv >= height) break;
            const size_t j = static_cast<size_t>(vv) * width + uu;
            const int b = features.segment_of_pixel[j];
            if (b == a) break;
            if (b >= 0) break;  // a crease with another segment: handled by the pair votes
            const auto e = static_cast<PixelEdge>(features.pixel_edges[j]);
            if (std::isnan(z[j]) || e == PixelEdge::kNanBoundary || e == PixelEdge::kOccluded) {
              verdict = -1;
              break;
            }
            const Eigen::Vector3d q = features.points_C[j].cast<double>();
            if (q.z() > p.z() * (1.0 + jump)) {
              verdict = 1;  // near side of a jump: the surface ends here
              break;
            }
            if (q.z() < p.z() * (1.0 - jump)) break;  // something in front occludes a
            const double behind = -(A.normal_C.dot(q) + A.offset_m);
            const double limit =
                params.boundary_behind_plane_at_1m_m * std::max(1.0, p.z() * p.z());
            if (behind > limit) {
              verdict = 1;
            } else if (std::abs(behind) <= 0.5 * limit) {
              last_on_plane = q;
            }
          }
          if (verdict == 1) convex_votes[static_cast<size_t>(a)].push_back(last_on_plane);
          if (verdict == -1) {
            ++shadow_votes[static_cast<size_t>(a)];
            shadow_points[static_cast<size_t>(a)].push_back(p);
          }
          break;  // one vote per boundary pixel
        }
      }
    }
    // Straight runs by deterministic RANSAC on the segment plane.
    std::uint64_t state = 0x2545f4914f6cdd1dULL;
    auto next_random = [&state](size_t bound) {
      state ^= state << 13;
      state ^= state >> 7;
      state ^= state << 17;
      return static_cast<size_t>(state % bound);
    };
    auto fit_lines = [&](const PlanarSegment& A, std::vector<Eigen::Vector3d> points, auto&& emit) {
      while (static_cast<int>(points.size()) >= min_votes) {
        size_t best_inliers = 0;
        Eigen::Vector3d best_a = Eigen::Vector3d::Zero();
        Eigen::Vector3d best_d = Eigen::Vector3d::UnitX();
        for (int iteration = 0; iteration < 100; ++iteration) {
          const Eigen::Vector3d& p0 = points[next_random(points.size())];
          const Eigen::Vector3d& p1 = points[next_random(points.size())];
          Eigen::Vector3d d = p1 - p0;
          d -= d.dot(A.normal_C) * A.normal_C;
          if (d.norm() < 0.02) continue;
          d.normalize();
          size_t inliers = 0;
          for (const Eigen::Vector3d& q : points) {
            const Eigen::Vector3d w = q - p0;
            const double tolerance =
                params.boundary_line_tolerance_at_1m_m * std::max(1.0, q.z() * q.z());
            inliers += (w - w.dot(d) * d).norm() <= tolerance;
          }
          if (inliers > best_inliers) {
            best_inliers = inliers;
            best_a = p0;
            best_d = d;
          }
        }
        if (static_cast<int>(best_inliers) < min_votes) break;
        std::vector<Eigen::Vector3d> rest;
        std::vector<Eigen::Vector3d> inliers;
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (const Eigen::Vector3d& q : points) {
          const Eigen::Vector3d w = q - best_a;
          const double tolerance =
              params.boundary_line_tolerance_at_1m_m * std::max(1.0, q.z() * q.z());
          if ((w - w.dot(best_d) * best_d).norm() <= tolerance) {
            inliers.push_back(q);
            sum += q;
          } else {
            rest.push_back(q);
          }
        }
        // The line refit to its inliers (their principal direction in the plane): the direction
        // of two samples is off by several degrees on a noisy boundary.
        const Eigen::Vector3d center = sum / static_cast<double>(inliers.size());
        Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
        for (const Eigen::Vector3d& q : inliers) {
          Eigen::Vector3d w = q - center;
          w -= w.dot(A.normal_C) * A.normal_C;
          scatter += w * w.transpose();
        }
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
        Eigen::Vector3d d = solver.eigenvectors().col(2);
        d -= d.dot(A.normal_C) * A.normal_C;
        d = d.norm() > 1e-9 ? d.normalized() : best_d;
        std::vector<double> s;
        s.reserve(inliers.size());
        for (const Eigen::Vector3d& q : inliers) s.push_back((q - center).dot(d));
        std::sort(s.begin(), s.end());
        const double max_gap = params.max_edge_gap_px_vga * (width / 640.0) * center.z() / k.fx;
        for (const auto& [s0, s1] : Runs(s, std::max(max_gap, 0.02), min_votes / 2)) {
          emit(center + s0 * d, center + s1 * d, static_cast<int>(s.size()));
        }
        points.swap(rest);
      }
    };
    for (size_t a = 0; a < features.segments.size(); ++a) {
      const PlanarSegment& A = features.segments[a];
      fit_lines(A, convex_votes[a],
                [&](const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, int votes_on_line) {
                  if ((p1 - p0).norm() < params.min_edge_length_m) return;
                  // A crease with another segment already covers this stretch: keep that one.
                  for (const SceneEdge& e : features.edges) {
                    if (e.segment_a != static_cast<int>(a) && e.segment_b != static_cast<int>(a))
                      continue;
                    const Eigen::Vector3d d = (e.p1_C - e.p0_C).normalized();
                    const Eigen::Vector3d mid = 0.5 * (p0 + p1) - e.p0_C;
                    if ((mid - mid.dot(d) * d).norm() < 0.03) return;
                  }
                  SceneEdge edge;
                  edge.segment_a = static_cast<int>(a);
                  edge.segment_b = -1;
                  edge.kind = EdgeKind::kConvex;
                  edge.dihedral_rad = M_PI / 2;
                  edge.p0_C = p0;
                  edge.p1_C = p1;
                  edge.support_pixels = votes_on_line;
                  features.edges.push_back(edge);
                });
      fit_lines(A, shadow_points[a],
                [&](const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, int votes_on_line) {
                  if ((p1 - p0).norm() < params.min_edge_length_m) return;
                  RejectedEdge r;
                  r.segment = static_cast<int>(a);
                  r.reason = RejectedEdgeReason::kShadow;
                  r.pixel_count = votes_on_line;
                  r.p0_C = p0;
                  r.p1_C = p1;
                  features.rejected_edges.push_back(r);
                });
    }
  }
  features.edges_s = Seconds(t0);
  return features;
}

}  // namespace ecgrasp::perception
