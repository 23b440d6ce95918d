#include "creases.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "edge_common.h"

namespace ecgrasp::perception::internal {

void AddCreases(const PerceptionParams& params, SceneFeatures* out) {
  SceneFeatures& features = *out;
  const core::CameraIntrinsics& k = features.intrinsics;
  const int width = k.width;
  const int height = k.height;
  // From the label image: Pixel pairs of two segments at most `band` apart along a
  // row or a column vote for an edge when each point lies near the other's plane and nothing
  // between them is missing data or the far side of a depth jump.
  const int band = Scaled(params.crease_band_px_vga, width);
  const int min_crease_votes = ScaledVotes(params.min_crease_px_vga, width);
  const int min_votes = ScaledVotes(params.min_boundary_px_vga, width);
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
      if (std::isnan(features.points_C[j].z()) || e == PixelEdge::kOccluded ||
          e == PixelEdge::kNanBoundary) {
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
}

}  // namespace ecgrasp::perception::internal
