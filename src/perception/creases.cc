#include "creases.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "edge_common.h"

namespace ecgrasp::perception::internal {

namespace {

// Whether the smaller of segments a and b (by pixel count) fits the larger one's plane within
// twice its own plane's RMS distance, plus 1 mm (from its covariance: no pass over its pixels).
bool OneSurface(const PlanarSegment& a, const PlanarSegment& b) {
  const PlanarSegment& smaller = a.pixel_count < b.pixel_count ? a : b;
  const PlanarSegment& larger = a.pixel_count < b.pixel_count ? b : a;
  const double off = larger.normal_C.dot(smaller.centroid_C) + larger.offset_m;
  const double rms2 = off * off + larger.normal_C.dot(smaller.covariance_C * larger.normal_C);
  return std::sqrt(std::max(0.0, rms2)) <= 2.0 * smaller.rms_m + 0.001;
}

// How near a concave run's image segment a failing pixel counts against it [px at VGA].
constexpr double kJumpNearCreasePxVga = 4.0;

// How many of the image points lie within radius [px] of the segment q0–q1.
int PointsNearSegment(const std::vector<Eigen::Vector2f>& points, const Eigen::Vector2d& q0,
                      const Eigen::Vector2d& q1, double radius) {
  const Eigen::Vector2d along = q1 - q0;
  const double length2 = along.squaredNorm();
  int near = 0;
  for (const Eigen::Vector2f& p : points) {
    const Eigen::Vector2d q = p.cast<double>();
    const double t = length2 > 0.0 ? std::clamp((q - q0).dot(along) / length2, 0.0, 1.0) : 0.0;
    near += (q - (q0 + t * along)).squaredNorm() <= radius * radius;
  }
  return near;
}

}  // namespace

void AddCreases(const PerceptionParams& params, SceneFeatures* out, int first_new,
                bool convex_only) {
  SceneFeatures& features = *out;
  const core::CameraIntrinsics& k = features.intrinsics;
  const int width = k.width;
  const int height = k.height;
  // From the label image: pixel pairs of two segments at most `band` apart along a row or a
  // column vote for a crease when the depths between them are those of the two planes meeting
  // on the way: the planes' intersection line projects between the pair, and every measured
  // pixel before it lies on the first plane and every one after it on the second. A depth jump
  // fails that test wherever it is (the intersection line then lies beyond the pair, or the
  // pixels across the jump lie on neither plane), so missing data and occluded labels in
  // between need not block the vote (at a concave crease they are often a projector shadow or
  // a grazing-angle band of the crease itself), as long as some pixel between has a depth.
  const int band = Scaled(params.crease_band_px_vga, width);
  const int min_crease_votes = ScaledVotes(params.min_crease_px_vga, width);
  const int min_votes = ScaledVotes(params.min_boundary_px_vga, width);
  struct Votes {
    int count = 0;
    int shadow = 0;  // failed across missing data
    int jump = 0;    // failed on measured depths
    // Per EdgeKind (convex, concave): the points where the crossing pairs meet the crease.
    std::vector<Eigen::Vector3d> crease_points[2];
    // Where pairs with no pixel between them missing failed on a measured pixel that is on
    // neither plane on that plane's side of the crossing: the image position of that pixel.
    std::vector<Eigen::Vector2f> jump_points;
  };
  std::map<std::pair<int, int>, Votes> votes;
  const double cos_fine_bend = std::cos(params.fine_crease_min_bend_deg * M_PI / 180.0);
  auto vote = [&](int u, int v, int du, int dv, int max_steps) {
    const size_t i = static_cast<size_t>(v) * width + u;
    const auto step = static_cast<size_t>(dv * width + du);
    const int a = features.segment_of_pixel[i];
    if (a < 0) return;
    for (int m = 1; m <= max_steps; ++m) {
      const size_t j = i + step * static_cast<size_t>(m);
      const int b = features.segment_of_pixel[j];
      if (b == a) return;  // still inside a: the boundary is further on
      if (b < 0) continue;
      if (a < first_new && b < first_new) return;
      const PlanarSegment& A = features.segments[static_cast<size_t>(a)];
      const PlanarSegment& B = features.segments[static_cast<size_t>(b)];
      // Two faces both narrower than the main normal window: a crease only when they bend
      // sharply (a small box's corner); the fine window cuts a curved surface (a cylinder's
      // side) into strips whose normals differ less.
      if (A.fine && B.fine && A.normal_C.dot(B.normal_C) > cos_fine_bend) return;
      const auto key = std::minmax(a, b);
      Votes& pair = votes[{key.first, key.second}];
      // The ray through the pixel l steps on from i, and a plane's inverse depth along it, which
      // is linear in l: the planes meet on the ray where their inverse depths agree.
      auto ray = [&](double l) {
        return Eigen::Vector3d((u + l * du - k.cx) / k.fx, (v + l * dv - k.cy) / k.fy, 1.0);
      };
      auto inverse_depth = [&](const PlanarSegment& S, double l) {
        return -S.normal_C.dot(ray(l)) / S.offset_m;
      };
      const double h0 = inverse_depth(A, 0) - inverse_depth(B, 0);
      const double hm = inverse_depth(A, m) - inverse_depth(B, m);
      const double crossing = h0 != hm ? m * h0 / (h0 - hm) : -2.0;
      int measured = 0;  // pixels between the pair with a depth
      for (int l = 1; l < m; ++l) {
        measured += !std::isnan(features.points_C[i + step * static_cast<size_t>(l)].z());
      }
      const bool missing = measured < m - 1;
      auto fail = [&] { ++(missing ? pair.shadow : pair.jump); };
      // Within a pixel of the pair (and not NaN); and some depth between a pair more than two
      // pixels apart: across missing data alone (a box's side beside a wall, the projector
      // shadow between them) two planes can meet without any measurement saying they do.
      if (!(crossing >= -1.0 && crossing <= m + 1.0) || (m > 2 && measured == 0)) {
        fail();
        return;
      }
      auto on = [&](const PlanarSegment& S, double z, int l) {
        const double tolerance = ToleranceAtDepth(params.crease_depth_tolerance_at_1m_m, z);
        return std::abs(z * inverse_depth(S, l) - 1.0) * z <= tolerance;
      };
      // Missing pixels are skipped; one within a pixel of the crossing may lie on either plane.
      for (int l = 1; l < m; ++l) {
        const double z = features.points_C[i + step * static_cast<size_t>(l)].z();
        if (std::isnan(z)) continue;
        if (!(l <= crossing + 1.0 && on(A, z, l)) && !(l >= crossing - 1.0 && on(B, z, l))) {
          fail();
          if (!missing && !convex_only) {
            pair.jump_points.emplace_back(static_cast<float>(u + l * du),
                                          static_cast<float>(v + l * dv));
          }
          return;
        }
      }
      ++pair.count;
      // Concave when each plane is the nearer one on its own side of the crossing.
      const EdgeKind kind = h0 > hm ? EdgeKind::kConcave : EdgeKind::kConvex;
      const double l = std::clamp(crossing, 0.0, static_cast<double>(m));
      pair.crease_points[static_cast<int>(kind)].push_back(ray(l) / inverse_depth(A, l));
      return;
    }
  };
  // With first_new > 0, only the rays that can meet a new segment: those starting on one, or at
  // most band pixels before one along the ray's row (starts_row) or column (starts_column).
  std::vector<char> starts_row, starts_column;
  if (first_new > 0) {
    starts_row.assign(features.segment_of_pixel.size(), 0);
    starts_column.assign(features.segment_of_pixel.size(), 0);
    for (int v = 0; v < height; ++v) {
      for (int u = 0; u < width; ++u) {
        const size_t i = static_cast<size_t>(v) * width + u;
        if (features.segment_of_pixel[i] < first_new) continue;
        for (int m = 0; m <= band && m <= u; ++m) starts_row[i - m] = 1;
        for (int m = 0; m <= band && m <= v; ++m) starts_column[i - m * width] = 1;
      }
    }
  }
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const size_t i = static_cast<size_t>(v) * width + u;
      if (first_new == 0 || starts_row[i]) vote(u, v, 1, 0, std::min(band, width - 1 - u));
      if (first_new == 0 || starts_column[i]) vote(u, v, 0, 1, std::min(band, height - 1 - v));
    }
  }
  for (auto& [key, v] : votes) {
    const PlanarSegment& A = features.segments[static_cast<size_t>(key.first)];
    const PlanarSegment& B = features.segments[static_cast<size_t>(key.second)];
    const Eigen::Vector3d cross = A.normal_C.cross(B.normal_C);
    // One surface split in two (by a blurred band, or by the fine pass taking a strip of it): the
    // smaller segment's points fit the larger one's plane about as well as their own, at most
    // twice the RMS distance (plus 1 mm for noiseless depth). A small piece's own plane is
    // poorly determined (a strip along the image border, 5 px tall, fits a plane 13° off the
    // floor it lies on), the larger one's well. A real bend moves the smaller face off the other
    // plane by far more than its noise. Neither a crease nor a rejected candidate.
    const bool crease = v.count >= min_crease_votes && cross.norm() >= std::sin(5.0 * M_PI / 180.0);
    const bool shadow = v.shadow >= min_votes && v.shadow > v.count;
    const bool jump = v.jump >= min_votes && v.jump > v.count;
    if (!crease && !shadow && !jump) continue;
    if (convex_only && !crease) continue;
    if (OneSurface(A, B)) continue;
    if (!crease) {
      RejectedEdge r;
      r.segment = key.first;
      r.reason = shadow ? RejectedEdgeReason::kShadow : RejectedEdgeReason::kDepthDiscontinuity;
      r.pixel_count = shadow ? v.shadow : v.jump;
      features.rejected_edges.push_back(r);
      continue;
    }
    // The planes' intersection line, clipped to the crease points of each kind (2 % trimmed).
    const Eigen::Vector3d d = cross.normalized();
    Eigen::Matrix3d N;
    N.row(0) = A.normal_C;
    N.row(1) = B.normal_C;
    N.row(2) = d;
    const Eigen::Vector3d origin =
        N.partialPivLu().solve(Eigen::Vector3d(-A.offset_m, -B.offset_m, d.dot(A.centroid_C)));
    for (const EdgeKind kind : {EdgeKind::kConvex, EdgeKind::kConcave}) {
      if (convex_only && kind == EdgeKind::kConcave) continue;
      const std::vector<Eigen::Vector3d>& points = v.crease_points[static_cast<int>(kind)];
      if (static_cast<int>(points.size()) < min_crease_votes) continue;
      for (const Run& run :
           RunsAlongLine(points, origin, d, params.max_edge_gap_px_vga, k, min_crease_votes / 2)) {
        Eigen::Vector3d p0 = origin + run.first * d;
        Eigen::Vector3d p1 = origin + run.last * d;
        // Two faces standing apart by a gap the pixels barely resolve (a box 2.5–4 cm off a
        // wall at QVGA, its side seen at a grazing angle): many pairs across it pass the test,
        // as at a concave crease, but some fail on a pixel at the planes' line that is on
        // neither plane on its side of the crossing (the wall, seen through the gap on the
        // box's side of the line). At a crease such pixels are noise beyond the tolerance,
        // rarer. A concave run is dropped when more of them lie within kJumpNearCreasePxVga of
        // its image segment than crease_max_jumps_per_vote per vote. (A run whose ends do not
        // project, never seen, is kept.)
        if (kind == EdgeKind::kConcave) {
          const auto q0 = k.Project(p0);
          const auto q1 = k.Project(p1);
          if (q0 && q1 &&
              PointsNearSegment(v.jump_points, *q0, *q1, kJumpNearCreasePxVga * width / 640.0) >
                  params.crease_max_jumps_per_vote * run.votes) {
            continue;
          }
        }
        TrimOccludedEnds(features, 3.0, &p0, &p1);  // a crease passing behind an occluder
        if ((p1 - p0).norm() < params.min_edge_length_m) continue;
        SceneEdge edge;
        edge.segment_a = key.first;
        edge.segment_b = key.second;
        edge.kind = kind;
        edge.dihedral_rad = M_PI - std::acos(std::clamp(A.normal_C.dot(B.normal_C), -1.0, 1.0));
        edge.p0_C = p0;
        edge.p1_C = p1;
        edge.support_pixels = run.votes;
        features.edges.push_back(edge);
      }
    }
  }
}

}  // namespace ecgrasp::perception::internal
