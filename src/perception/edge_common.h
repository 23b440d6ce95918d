#pragma once

// Internal: what the crease and boundary-edge steps of ExtractFeatures share.

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ecgrasp/perception/scene_features.h"

namespace ecgrasp::perception::internal {

/// A length in pixels given at VGA, scaled to an image `width` pixels wide (at least 1).
inline int Scaled(int vga_px, int width) {
  return std::max(1, static_cast<int>(std::lround(static_cast<double>(vga_px) * width / 640.0)));
}

/// A tolerance given at 1 m depth, grown with depth squared beyond 1 m (as depth noise is) [m].
inline double ToleranceAtDepth(double at_1m_m, double z) { return at_1m_m * std::max(1.0, z * z); }

/// A vote count given at VGA, scaled to the image width (at least 4).
inline int ScaledVotes(int vga_votes, int width) {
  return std::max(4, static_cast<int>(vga_votes * static_cast<double>(width) / 640.0));
}

// A run of votes along a line: its first and last positions (the 2 % trimmed off each end left
// out) and how many votes it has (those trimmed ones included).
struct Run {
  double first = 0.0;
  double last = 0.0;
  int votes = 0;
};

// Splits sorted positions along a line into runs without gaps longer than max_gap, each
// trimmed by 2 % of its votes at both ends: an edge seen on both sides of an occluder is two
// edges, not one drawn behind it.
inline std::vector<Run> Runs(const std::vector<double>& sorted, double max_gap, int min_votes) {
  std::vector<Run> runs;
  size_t start = 0;
  for (size_t k = 1; k <= sorted.size(); ++k) {
    if (k < sorted.size() && sorted[k] - sorted[k - 1] <= max_gap) continue;
    const size_t count = k - start;
    if (static_cast<int>(count) >= min_votes) {
      const size_t trim = count / 50;
      runs.push_back({sorted[start + trim], sorted[k - 1 - trim], static_cast<int>(count)});
    }
    start = k;
  }
  return runs;
}

// The runs of `points` along the line through `origin` with unit direction d: their positions
// along it, sorted and split where a gap exceeds max_gap_px_vga pixels at VGA (seen at origin's
// depth, at least 2 cm), as Runs does.
inline std::vector<Run> RunsAlongLine(const std::vector<Eigen::Vector3d>& points,
                                      const Eigen::Vector3d& origin, const Eigen::Vector3d& d,
                                      double max_gap_px_vga, const core::CameraIntrinsics& k,
                                      int min_votes) {
  std::vector<double> s;
  s.reserve(points.size());
  for (const Eigen::Vector3d& p : points) s.push_back((p - origin).dot(d));
  std::sort(s.begin(), s.end());
  const double max_gap = max_gap_px_vga * (k.width / 640.0) * origin.z() / k.fx;
  return Runs(s, std::max(max_gap, 0.02), min_votes);
}

// Whether the pixel where x projects, or one of its 8 neighbours, is labelled the far side of a
// depth jump at about x's depth.
inline bool BesideOccluded(const SceneFeatures& features, const Eigen::Vector3d& x) {
  const core::CameraIntrinsics& k = features.intrinsics;
  const std::optional<Eigen::Vector2d> uv = k.Project(x);
  // Not in front of the camera, or no neighbour inside the image (and no int overflow).
  if (!uv || !((*uv)[0] > -2.0 && (*uv)[0] < k.width + 1.0 && (*uv)[1] > -2.0 &&
               (*uv)[1] < k.height + 1.0)) {
    return false;
  }
  const auto u0 = static_cast<int>(std::lround((*uv)[0]));
  const auto v0 = static_cast<int>(std::lround((*uv)[1]));
  for (int v = v0 - 1; v <= v0 + 1; ++v) {
    for (int u = u0 - 1; u <= u0 + 1; ++u) {
      if (u < 0 || v < 0 || u >= k.width || v >= k.height) continue;
      const size_t i = static_cast<size_t>(v) * k.width + u;
      if (static_cast<PixelEdge>(features.pixel_edges[i]) == PixelEdge::kOccluded &&
          std::abs(features.points_C[i].z() - x.z()) < 0.05 * x.z()) {
        return true;
      }
    }
  }
  return false;
}

// Pulls the ends of the edge p0–p1 in, half a pixel at a time and at most max_px pixels each,
// while they lie beside the far side of a depth jump (an edge running behind an occluder).
inline void TrimOccludedEnds(const SceneFeatures& features, double max_px, Eigen::Vector3d* p0,
                             Eigen::Vector3d* p1) {
  const double length = (*p1 - *p0).norm();
  if (length <= 0.0) return;
  const Eigen::Vector3d d = (*p1 - *p0) / length;
  double s0 = 0.0;
  double s1 = length;
  const int steps = static_cast<int>(2.0 * max_px);
  const double half_pixel0 = 0.5 * p0->z() / features.intrinsics.fx;
  const double half_pixel1 = 0.5 * p1->z() / features.intrinsics.fx;
  for (int t = 0; t < steps && s0 < s1 && BesideOccluded(features, *p0 + s0 * d); ++t) {
    s0 += half_pixel0;
  }
  for (int t = 0; t < steps && s1 > s0 && BesideOccluded(features, *p0 + s1 * d); ++t) {
    s1 -= half_pixel1;
  }
  const Eigen::Vector3d start = *p0;
  *p0 = start + s0 * d;
  *p1 = start + std::max(s0, s1) * d;
}

}  // namespace ecgrasp::perception::internal
