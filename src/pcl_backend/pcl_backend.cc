// libecgrasp_pcl: the PCL perception backend (PerceptionParams::Backend::kPcl), a module that
// libecgrasp loads the first time that backend runs (perception/pcl_backend.h).

#include "perception/pcl_backend.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include <pcl/features/integral_image_normal.h>
#include <pcl/features/organized_edge_detection.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/search.h>
#include <pcl/segmentation/region_growing.h>

#include "ecgrasp/perception/scene_features.h"

namespace ecgrasp::perception::internal {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Normals = pcl::PointCloud<pcl::Normal>;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

std::shared_ptr<Cloud> CloudOf(const std::vector<Eigen::Vector3f>& points, int width, int height) {
  auto cloud = std::make_shared<Cloud>(static_cast<std::uint32_t>(width),
                                       static_cast<std::uint32_t>(height));
  cloud->is_dense = false;
  for (std::size_t i = 0; i < points.size(); ++i) (*cloud)[i].getVector3fMap() = points[i];
  return cloud;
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
std::vector<std::int32_t> Cluster(const PclClusterRequest& request, int* count, double* normals_s,
                                  double* growing_s) {
  auto t0 = std::chrono::steady_clock::now();
  const std::shared_ptr<Cloud> cloud = CloudOf(*request.points, request.width, request.height);
  const std::size_t n = cloud->size();
  auto normals = std::make_shared<Normals>();
  pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal> estimator;
  estimator.setNormalEstimationMethod(estimator.COVARIANCE_MATRIX);
  estimator.setBorderPolicy(estimator.BORDER_POLICY_MIRROR);
  estimator.setMaxDepthChangeFactor(static_cast<float>(request.jump_factor));
  estimator.setNormalSmoothingSize(static_cast<float>(request.window_px));
  estimator.setInputCloud(cloud);
  estimator.compute(*normals);
  *normals_s += Seconds(t0);
  t0 = std::chrono::steady_clock::now();
  auto free = [&](std::size_t i) { return request.taken == nullptr || (*request.taken)[i] < 0; };
  std::vector<char> usable(n, 0);
  auto indices = std::make_shared<pcl::Indices>();
  indices->reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const pcl::Normal& nm = (*normals)[i];
    if (free(i) && std::isfinite(nm.normal_x) && std::isfinite(nm.curvature) &&
        std::isfinite((*cloud)[i].z)) {
      usable[i] = 1;
      indices->push_back(static_cast<pcl::index_t>(i));
    }
  }
  std::vector<std::int32_t> cluster_of_pixel(n, -1);
  *count = 0;
  if (!indices->empty()) {
    OrganizedRegionGrowing growing(request.width, request.height, usable, request.jump_factor);
    growing.setInputCloud(cloud);
    growing.setInputNormals(normals);
    growing.setIndices(indices);
    growing.setSearchMethod(std::make_shared<NoSearch>());
    growing.setNumberOfNeighbours(8);
    growing.setMinClusterSize(request.min_segment);
    growing.setMaxClusterSize(std::numeric_limits<int>::max());
    // Every pixel of a segment within smoothness_deg of its seed's normal: in PCL's smooth
    // mode (neighbour to neighbour) segments leak across the blurred normals of a 120° crease.
    growing.setSmoothModeFlag(false);
    growing.setSmoothnessThreshold(static_cast<float>(request.smoothness_rad));
    growing.setCurvatureTestFlag(true);
    growing.setCurvatureThreshold(static_cast<float>(request.curvature_threshold));
    growing.setResidualTestFlag(false);
    std::vector<pcl::PointIndices> pcl_clusters;
    growing.extract(pcl_clusters);
    for (const pcl::PointIndices& cluster : pcl_clusters) {
      for (pcl::index_t i : cluster.indices) cluster_of_pixel[static_cast<std::size_t>(i)] = *count;
      ++*count;
    }
  }
  *growing_s += Seconds(t0);
  return cluster_of_pixel;
}

std::vector<std::uint8_t> PixelEdges(const std::vector<Eigen::Vector3f>& points, int width,
                                     int height, float jump_factor, int max_search) {
  std::vector<std::uint8_t> pixel_edges(points.size(), static_cast<std::uint8_t>(PixelEdge::kNone));
  pcl::OrganizedEdgeBase<pcl::PointXYZ, pcl::Label> edges;
  edges.setInputCloud(CloudOf(points, width, height));
  edges.setDepthDisconThreshold(jump_factor);
  edges.setMaxSearchNeighbors(max_search);
  edges.setEdgeType(edges.EDGELABEL_NAN_BOUNDARY | edges.EDGELABEL_OCCLUDING |
                    edges.EDGELABEL_OCCLUDED);
  pcl::PointCloud<pcl::Label> labels;
  std::vector<pcl::PointIndices> label_indices;
  edges.compute(labels, label_indices);
  const PixelEdge kinds[] = {PixelEdge::kNanBoundary, PixelEdge::kOccluding, PixelEdge::kOccluded};
  for (std::size_t kind = 0; kind < 3 && kind < label_indices.size(); ++kind) {
    for (pcl::index_t i : label_indices[kind].indices) {
      pixel_edges[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(kinds[kind]);
    }
  }
  return pixel_edges;
}

const PclBackend kBackend = {&Cluster, &PixelEdges};

}  // namespace
}  // namespace ecgrasp::perception::internal

extern "C" const ecgrasp::perception::internal::PclBackend* ecgrasp_pcl_backend() {
  return &ecgrasp::perception::internal::kBackend;
}
