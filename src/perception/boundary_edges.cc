#include "boundary_edges.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "edge_common.h"

namespace ecgrasp::perception::internal {

void AddBoundaryEdges(const PerceptionParams& params, SceneFeatures* out) {
  SceneFeatures& features = *out;
  const core::CameraIntrinsics& k = features.intrinsics;
  const int width = k.width;
  const int height = k.height;
  const double jump = params.depth_discontinuity_factor;
  const int band = Scaled(params.crease_band_px_vga, width);
  const int min_votes = ScaledVotes(params.min_boundary_px_vga, width);
  // One-segment boundary edges (the paper's "boundaries of planar segments"): where a
  // segment's surface ends without a second segment. Walk outward from each boundary pixel
  // across the band: another segment ends the walk (a crease, found by AddCreases); a pixel on
  // the plane labelled occluding with a surface behind the plane beyond it (across missing
  // data too) is the near side of a depth jump (convex); otherwise missing data or the far
  // side of a jump first is a shadow edge (rejected), a jump between neighbours or a surface
  // bending behind the plane convex.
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
      if (A.fine) continue;  // a strip of a curved surface "bends away" at each of its sides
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
        Eigen::Vector3d previous = p;
        const double limit = ToleranceAtDepth(params.boundary_behind_plane_at_1m_m, p.z());
        for (int m = 1; m <= band && verdict == 0; ++m) {
          const int uu = u + m * steps_u[dir];
          const int vv = v + m * steps_v[dir];
          if (uu < 0 || vv < 0 || uu >= width || vv >= height) break;
          const size_t j = static_cast<size_t>(vv) * width + uu;
          const int b = features.segment_of_pixel[j];
          if (b == a) break;
          // A crease with another main-pass segment: handled by the pair votes. Fine segments
          // are walked over like unsegmented pixels (their creases are AddCreases' business).
          if (b >= 0 && !features.segments[static_cast<size_t>(b)].fine) break;
          const auto e = static_cast<PixelEdge>(features.pixel_edges[j]);
          if (std::isnan(features.points_C[j].z()) || e == PixelEdge::kNanBoundary ||
              e == PixelEdge::kOccluded) {
            verdict = -1;
            break;
          }
          const Eigen::Vector3d q = features.points_C[j].cast<double>();
          const double behind = -(A.normal_C.dot(q) + A.offset_m);
          if (e == PixelEdge::kOccluding && std::abs(behind) <= limit) {
            // Still on a's plane and the near side of a depth jump. When the jump is in this
            // direction, across missing data too (the projector's shadow lies beyond an
            // occluding contour), a's surface ends here.
            for (int n = 1; n <= band; ++n) {
              const int ur = uu + n * steps_u[dir];
              const int vr = vv + n * steps_v[dir];
              if (ur < 0 || vr < 0 || ur >= width || vr >= height) break;
              const Eigen::Vector3f& r = features.points_C[static_cast<size_t>(vr) * width + ur];
              if (std::isnan(r.z())) continue;
              if (r.z() > q.z() * (1.0 + jump) &&
                  -(A.normal_C.dot(r.cast<double>()) + A.offset_m) > limit) {
                verdict = 1;
              }
              break;
            }
            if (verdict == 1) {
              last_on_plane = q;
              break;
            }
          }
          // Jumps between neighbours, not from p: a surface seen obliquely recedes by more than
          // the jump factor over a few pixels without ending. A jump ends it only when the far
          // point lies behind a's plane: one still on it (a grazing surface far away recedes by
          // about the jump factor per pixel, and the sensor's depth steps there are as large)
          // or in front of it does not.
          if (q.z() > previous.z() * (1.0 + jump) && behind > limit) {
            verdict = 1;  // near side of a jump: the surface ends here
            break;
          }
          if (q.z() < previous.z() * (1.0 - jump)) break;  // something in front occludes a
          previous = q;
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
  // Whether q lies within its squared line tolerance of the line through a along unit direction
  // d (squared: no square root in RANSAC's innermost loop).
  auto on_line = [](const Eigen::Vector3d& q, double tolerance2, const Eigen::Vector3d& a,
                    const Eigen::Vector3d& d) {
    const Eigen::Vector3d w = q - a;
    return (w - w.dot(d) * d).squaredNorm() <= tolerance2;
  };
  auto fit_lines = [&](const PlanarSegment& A, std::vector<Eigen::Vector3d> points, auto&& emit) {
    std::vector<double> tolerance2;
    while (static_cast<int>(points.size()) >= min_votes) {
      tolerance2.resize(points.size());
      for (size_t q = 0; q < points.size(); ++q) {
        const double t = ToleranceAtDepth(params.boundary_line_tolerance_at_1m_m, points[q].z());
        tolerance2[q] = t * t;
      }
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
        for (size_t q = 0; q < points.size(); ++q) {
          inliers += on_line(points[q], tolerance2[q], p0, d);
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
      for (size_t q = 0; q < points.size(); ++q) {
        if (on_line(points[q], tolerance2[q], best_a, best_d)) {
          inliers.push_back(points[q]);
          sum += points[q];
        } else {
          rest.push_back(points[q]);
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
      for (const Run& run :
           RunsAlongLine(inliers, center, d, params.max_edge_gap_px_vga, k, min_votes / 2)) {
        emit(center + run.first * d, center + run.last * d, run.votes);
      }
      points.swap(rest);
    }
  };
  for (size_t a = 0; a < features.segments.size(); ++a) {
    const PlanarSegment& A = features.segments[a];
    fit_lines(A, convex_votes[a],
              [&](const Eigen::Vector3d& end0, const Eigen::Vector3d& end1, int votes_on_line) {
                Eigen::Vector3d p0 = end0;
                Eigen::Vector3d p1 = end1;
                TrimOccludedEnds(features, 8.0, &p0, &p1);
                if ((p1 - p0).norm() < params.min_edge_length_m) return;
                // A crease with another segment, or a boundary edge of this one found before,
                // already covers this stretch (parallel within 10°, the middle within 3 cm of
                // that edge's segment): keep that one.
                const Eigen::Vector3d direction = (p1 - p0).normalized();
                for (const SceneEdge& e : features.edges) {
                  if (e.segment_a != static_cast<int>(a) && e.segment_b != static_cast<int>(a))
                    continue;
                  const double length = (e.p1_C - e.p0_C).norm();
                  const Eigen::Vector3d d = (e.p1_C - e.p0_C) / length;
                  const Eigen::Vector3d mid = 0.5 * (p0 + p1) - e.p0_C;
                  const double along = mid.dot(d);
                  if (std::abs(direction.dot(d)) > std::cos(10.0 * M_PI / 180.0) &&
                      (mid - along * d).norm() < 0.03 && along > -0.03 && along < length + 0.03) {
                    return;
                  }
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

}  // namespace ecgrasp::perception::internal
