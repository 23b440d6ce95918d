#include "boundary_edges.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "edge_common.h"

namespace ecgrasp::perception::internal {

namespace {

// What a walk outward from a segment's boundary pixel finds there.
enum class BoundaryVerdict { kNone, kConvex, kShadow };

// Whether beyond the pixel (u, v), on segment A's plane at q and labelled occluding, the first
// pixel with a depth at most `band` steps (du, dv) further on lies across a depth jump (factor
// `jump`) and more than `limit` behind A's plane: then A's surface ends at q, the near side of
// the jump. Missing data is stepped over (the projector's shadow lies beyond an occluding
// contour).
bool FarSideBehindPlane(const SceneFeatures& features, const PlanarSegment& A,
                        const Eigen::Vector3d& q, int u, int v, int du, int dv, int band,
                        double jump, double limit) {
  const int width = features.intrinsics.width;
  const int height = features.intrinsics.height;
  for (int n = 1; n <= band; ++n) {
    const int ur = u + n * du;
    const int vr = v + n * dv;
    if (ur < 0 || vr < 0 || ur >= width || vr >= height) break;
    const Eigen::Vector3f& r = features.points_C[static_cast<size_t>(vr) * width + ur];
    if (std::isnan(r.z())) continue;
    return r.z() > q.z() * (1.0 + jump) && -(A.normal_C.dot(r.cast<double>()) + A.offset_m) > limit;
  }
  return false;
}

// One-segment boundary edges (the paper's "boundaries of planar segments") are where a
// segment's surface ends without a second segment. This walks outward from pixel (u, v), at p
// on the boundary of segment a toward step (du, dv), across the band: another segment ends the
// walk (a crease, found by AddCreases); a pixel on the plane labelled occluding with a surface
// behind the plane beyond it (across missing data too) is the near side of a depth jump
// (convex); otherwise missing data or the far side of a jump first is a shadow edge (rejected),
// a jump between neighbours or a surface bending behind the plane convex. For a convex verdict,
// *last_on_plane is where the edge is.
BoundaryVerdict WalkFromBoundary(const PerceptionParams& params, const SceneFeatures& features,
                                 int band, int a, const Eigen::Vector3d& p, int u, int v, int du,
                                 int dv, Eigen::Vector3d* last_on_plane) {
  const int width = features.intrinsics.width;
  const int height = features.intrinsics.height;
  const double jump = params.depth_discontinuity_factor;
  const PlanarSegment& A = features.segments[static_cast<size_t>(a)];
  // The segment stops up to a normal window short of the real edge (normals blur there): the
  // edge is at the last pixel beyond it still on the segment's plane.
  *last_on_plane = p;
  Eigen::Vector3d previous = p;
  const double limit = ToleranceAtDepth(params.boundary_behind_plane_at_1m_m, p.z());
  for (int m = 1; m <= band; ++m) {
    const int uu = u + m * du;
    const int vv = v + m * dv;
    if (uu < 0 || vv < 0 || uu >= width || vv >= height) break;
    const size_t j = static_cast<size_t>(vv) * width + uu;
    const int b = features.segment_of_pixel[j];
    if (b == a) break;
    // A crease with another main-pass segment: handled by the pair votes. Fine segments are
    // walked over like unsegmented pixels (their creases are AddCreases' business).
    if (b >= 0 && !features.segments[static_cast<size_t>(b)].fine) break;
    const auto e = static_cast<PixelEdge>(features.pixel_edges[j]);
    if (std::isnan(features.points_C[j].z()) || e == PixelEdge::kNanBoundary ||
        e == PixelEdge::kOccluded) {
      return BoundaryVerdict::kShadow;
    }
    const Eigen::Vector3d q = features.points_C[j].cast<double>();
    const double behind = -(A.normal_C.dot(q) + A.offset_m);
    // Still on a's plane and the near side of a depth jump in this direction: a's surface
    // ends here.
    if (e == PixelEdge::kOccluding && std::abs(behind) <= limit &&
        FarSideBehindPlane(features, A, q, uu, vv, du, dv, band, jump, limit)) {
      *last_on_plane = q;
      return BoundaryVerdict::kConvex;
    }
    // Jumps between neighbours, not from p: a surface seen obliquely recedes by more than the
    // jump factor over a few pixels without ending. A jump ends it only when the far point
    // lies behind a's plane: one still on it (a grazing surface far away recedes by about the
    // jump factor per pixel, and the sensor's depth steps there are as large) or in front of it
    // does not.
    if (q.z() > previous.z() * (1.0 + jump) && behind > limit) {
      return BoundaryVerdict::kConvex;  // near side of a jump: the surface ends here
    }
    if (q.z() < previous.z() * (1.0 - jump)) break;  // something in front occludes a
    previous = q;
    if (behind > limit) return BoundaryVerdict::kConvex;
    if (std::abs(behind) <= 0.5 * limit) *last_on_plane = q;
  }
  return BoundaryVerdict::kNone;
}

// Per segment, the boundary votes: where its convex boundary edges are (one point per vote)
// and the boundary pixels of its shadow edges.
struct BoundaryVotes {
  std::vector<std::vector<Eigen::Vector3d>> convex;
  std::vector<std::vector<Eigen::Vector3d>> shadow;
};

// One vote per boundary pixel of a main-pass segment, by a walk (WalkFromBoundary) toward the
// first of its 4-neighbours off the segment. Fine segments get none: a strip of a curved
// surface "bends away" at each of its sides.
BoundaryVotes CollectBoundaryVotes(const PerceptionParams& params, const SceneFeatures& features) {
  const int width = features.intrinsics.width;
  const int height = features.intrinsics.height;
  const int band = Scaled(params.crease_band_px_vga, width);
  const int steps_u[4] = {1, -1, 0, 0};
  const int steps_v[4] = {0, 0, 1, -1};
  BoundaryVotes votes;
  votes.convex.resize(features.segments.size());
  votes.shadow.resize(features.segments.size());
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const size_t i = static_cast<size_t>(v) * width + u;
      const int a = features.segment_of_pixel[i];
      if (a < 0) continue;
      if (features.segments[static_cast<size_t>(a)].fine) continue;
      const Eigen::Vector3d p = features.points_C[i].cast<double>();
      for (int dir = 0; dir < 4; ++dir) {
        const int un = u + steps_u[dir];
        const int vn = v + steps_v[dir];
        if (un < 0 || vn < 0 || un >= width || vn >= height) continue;
        if (features.segment_of_pixel[static_cast<size_t>(vn) * width + un] == a) continue;
        // i is a boundary pixel of a toward dir.
        Eigen::Vector3d last_on_plane;
        const BoundaryVerdict verdict = WalkFromBoundary(
            params, features, band, a, p, u, v, steps_u[dir], steps_v[dir], &last_on_plane);
        if (verdict == BoundaryVerdict::kConvex) {
          votes.convex[static_cast<size_t>(a)].push_back(last_on_plane);
        }
        if (verdict == BoundaryVerdict::kShadow) votes.shadow[static_cast<size_t>(a)].push_back(p);
        break;  // one vote per boundary pixel
      }
    }
  }
  return votes;
}

// The xorshift64 generator of RANSAC's samples: one fixed seed, so the same features give the
// same edges.
class SampleGenerator {
 public:
  // A sample index in [0, bound).
  size_t Next(size_t bound) {
    state_ ^= state_ << 13;
    state_ ^= state_ >> 7;
    state_ ^= state_ << 17;
    return static_cast<size_t>(state_ % bound);
  }

 private:
  std::uint64_t state_ = 0x2545f4914f6cdd1dULL;
};

// Whether q lies within its squared line tolerance of the line through a along unit direction
// d (squared: no square root in RANSAC's innermost loop).
bool OnLine(const Eigen::Vector3d& q, double tolerance2, const Eigen::Vector3d& a,
            const Eigen::Vector3d& d) {
  const Eigen::Vector3d w = q - a;
  return (w - w.dot(d) * d).squaredNorm() <= tolerance2;
}

// A line through a along unit direction d, and how many points lie on it.
struct LineSample {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d d = Eigen::Vector3d::UnitX();
  size_t inliers = 0;
};

// Of 100 lines in A's plane through two random points (at least 2 cm apart), the one with the
// most points within their squared tolerances tolerance2 (the first of those tied).
LineSample BestSampledLine(const PlanarSegment& A, const std::vector<Eigen::Vector3d>& points,
                           const std::vector<double>& tolerance2, SampleGenerator* random) {
  LineSample best;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const Eigen::Vector3d& p0 = points[random->Next(points.size())];
    const Eigen::Vector3d& p1 = points[random->Next(points.size())];
    Eigen::Vector3d d = p1 - p0;
    d -= d.dot(A.normal_C) * A.normal_C;
    if (d.norm() < 0.02) continue;
    d.normalize();
    size_t inliers = 0;
    for (size_t q = 0; q < points.size(); ++q) {
      inliers += OnLine(points[q], tolerance2[q], p0, d);
    }
    if (inliers > best.inliers) {
      best.inliers = inliers;
      best.a = p0;
      best.d = d;
    }
  }
  return best;
}

// The line refit to its inliers: their principal direction in A's plane about their center
// (the direction of two samples is off by several degrees on a noisy boundary), or `fallback`
// where that is degenerate.
Eigen::Vector3d RefitDirection(const PlanarSegment& A, const std::vector<Eigen::Vector3d>& inliers,
                               const Eigen::Vector3d& center, const Eigen::Vector3d& fallback) {
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& q : inliers) {
    Eigen::Vector3d w = q - center;
    w -= w.dot(A.normal_C) * A.normal_C;
    scatter += w * w.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
  Eigen::Vector3d d = solver.eigenvectors().col(2);
  d -= d.dot(A.normal_C) * A.normal_C;
  return d.norm() > 1e-9 ? d.normalized() : fallback;
}

// Straight runs of `points` on segment A's plane, by deterministic RANSAC: line after line,
// each taking its inliers out of the points, until one has fewer than min_votes;
// emit(end0, end1, votes) gets each run (RunsAlongLine) of each line.
template <typename Emit>
void FitLines(const PerceptionParams& params, const core::CameraIntrinsics& k, int min_votes,
              const PlanarSegment& A, std::vector<Eigen::Vector3d> points, SampleGenerator* random,
              Emit&& emit) {
  std::vector<double> tolerance2;
  while (static_cast<int>(points.size()) >= min_votes) {
    tolerance2.resize(points.size());
    for (size_t q = 0; q < points.size(); ++q) {
      const double t = ToleranceAtDepth(params.boundary_line_tolerance_at_1m_m, points[q].z());
      tolerance2[q] = t * t;
    }
    const LineSample best = BestSampledLine(A, points, tolerance2, random);
    if (static_cast<int>(best.inliers) < min_votes) break;
    std::vector<Eigen::Vector3d> rest;
    std::vector<Eigen::Vector3d> inliers;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (size_t q = 0; q < points.size(); ++q) {
      if (OnLine(points[q], tolerance2[q], best.a, best.d)) {
        inliers.push_back(points[q]);
        sum += points[q];
      } else {
        rest.push_back(points[q]);
      }
    }
    const Eigen::Vector3d center = sum / static_cast<double>(inliers.size());
    const Eigen::Vector3d d = RefitDirection(A, inliers, center, best.d);
    for (const Run& run :
         RunsAlongLine(inliers, center, d, params.max_edge_gap_px_vga, k, min_votes / 2)) {
      emit(center + run.first * d, center + run.last * d, run.votes);
    }
    points.swap(rest);
  }
}

// Whether an edge of segment a found before (a crease with another segment, or a boundary
// edge of a) already covers the stretch p0–p1: parallel within 10°, the middle within 3 cm of
// that edge's segment.
bool CoveredByEdgeFound(const SceneFeatures& features, int a, const Eigen::Vector3d& p0,
                        const Eigen::Vector3d& p1) {
  const Eigen::Vector3d direction = (p1 - p0).normalized();
  for (const SceneEdge& e : features.edges) {
    if (e.segment_a != a && e.segment_b != a) continue;
    const double length = (e.p1_C - e.p0_C).norm();
    const Eigen::Vector3d d = (e.p1_C - e.p0_C) / length;
    const Eigen::Vector3d mid = 0.5 * (p0 + p1) - e.p0_C;
    const double along = mid.dot(d);
    if (std::abs(direction.dot(d)) > std::cos(10.0 * M_PI / 180.0) &&
        (mid - along * d).norm() < 0.03 && along > -0.03 && along < length + 0.03) {
      return true;
    }
  }
  return false;
}

// A convex boundary edge of segment a along the run end0–end1 with votes_on_line votes, its
// ends pulled back off the far side of a depth jump: added to features->edges unless it is
// shorter than min_edge_length_m or an edge found before covers it.
void AddConvexBoundaryEdge(const PerceptionParams& params, int a, const Eigen::Vector3d& end0,
                           const Eigen::Vector3d& end1, int votes_on_line,
                           SceneFeatures* features) {
  Eigen::Vector3d p0 = end0;
  Eigen::Vector3d p1 = end1;
  TrimOccludedEnds(*features, 8.0, &p0, &p1);
  if ((p1 - p0).norm() < params.min_edge_length_m) return;
  if (CoveredByEdgeFound(*features, a, p0, p1)) return;
  SceneEdge edge;
  edge.segment_a = a;
  edge.segment_b = -1;
  edge.kind = EdgeKind::kConvex;
  edge.dihedral_rad = M_PI / 2;
  edge.p0_C = p0;
  edge.p1_C = p1;
  edge.support_pixels = votes_on_line;
  features->edges.push_back(edge);
}

// A shadow edge of segment a along the run p0–p1 with votes_on_line votes: added to
// features->rejected_edges unless it is shorter than min_edge_length_m.
void AddShadowEdge(const PerceptionParams& params, int a, const Eigen::Vector3d& p0,
                   const Eigen::Vector3d& p1, int votes_on_line, SceneFeatures* features) {
  if ((p1 - p0).norm() < params.min_edge_length_m) return;
  RejectedEdge r;
  r.segment = a;
  r.reason = RejectedEdgeReason::kShadow;
  r.pixel_count = votes_on_line;
  r.p0_C = p0;
  r.p1_C = p1;
  features->rejected_edges.push_back(r);
}

}  // namespace

void AddBoundaryEdges(const PerceptionParams& params, SceneFeatures* out) {
  SceneFeatures& features = *out;
  const int min_votes = ScaledVotes(params.min_boundary_px_vga, features.intrinsics.width);
  BoundaryVotes votes = CollectBoundaryVotes(params, features);
  // Straight runs by deterministic RANSAC on the segment plane: one generator for every
  // segment's convex runs, then its shadow runs, segment by segment.
  SampleGenerator random;
  for (size_t a = 0; a < features.segments.size(); ++a) {
    const PlanarSegment& A = features.segments[a];
    const int segment = static_cast<int>(a);
    FitLines(params, features.intrinsics, min_votes, A, std::move(votes.convex[a]), &random,
             [&](const Eigen::Vector3d& end0, const Eigen::Vector3d& end1, int votes_on_line) {
               AddConvexBoundaryEdge(params, segment, end0, end1, votes_on_line, &features);
             });
    FitLines(params, features.intrinsics, min_votes, A, std::move(votes.shadow[a]), &random,
             [&](const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, int votes_on_line) {
               AddShadowEdge(params, segment, p0, p1, votes_on_line, &features);
             });
  }
}

}  // namespace ecgrasp::perception::internal
