#include "ecgrasp/scene/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "../io/json_reader.h"

namespace ecgrasp::scene {
namespace {

using io::internal::ordered_json;
using io::internal::Vector3Json;

constexpr double kOnFaceTolerance_m = 0.002;
constexpr double kMinEdgeLength_m = 0.005;
constexpr double kSampleStep_m = 0.002;
// How far from an edge each face must be seen for the edge to count as seen from both sides.
constexpr double kBesideEdge_m = 0.01;

bool IsRectangle(const SceneFace& f) { return f.planar && !f.disc; }

// Interval [lo, hi] of s for which p + s d lies on face f (within tolerance).
std::optional<std::pair<double, double>> LineOnFace(const SceneFace& f, const Eigen::Vector3d& p,
                                                    const Eigen::Vector3d& d) {
  double lo = -10.0;
  double hi = 10.0;
  for (const Eigen::Vector3d& axis : {f.axis_u_W, f.axis_v_W}) {
    const double h = axis.norm();
    if (h == 0.0) continue;  // unbounded along this axis
    const Eigen::Vector3d a = axis / h;
    const double offset = (p - f.center_W).dot(a);
    const double rate = d.dot(a);
    const double limit = h + kOnFaceTolerance_m;
    if (std::abs(rate) < 1e-12) {
      if (std::abs(offset) > limit) return std::nullopt;
      continue;
    }
    double s0 = (-limit - offset) / rate;
    double s1 = (limit - offset) / rate;
    if (s0 > s1) std::swap(s0, s1);
    lo = std::max(lo, s0);
    hi = std::min(hi, s1);
  }
  if (hi - lo < kMinEdgeLength_m) return std::nullopt;
  return std::make_pair(lo, hi);
}

// Which sides of the line (p, d) the face extends to along w (in its plane, ⟂ d).
void Sides(const SceneFace& f, const Eigen::Vector3d& p, const Eigen::Vector3d& w, bool* plus,
           bool* minus) {
  if (f.axis_u_W.norm() == 0.0 || f.axis_v_W.norm() == 0.0) {
    *plus = *minus = true;  // an unbounded plane extends everywhere
    return;
  }
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (double su : {-1.0, 1.0}) {
    for (double sv : {-1.0, 1.0}) {
      const double x = (f.center_W + su * f.axis_u_W + sv * f.axis_v_W - p).dot(w);
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  *plus = hi > kOnFaceTolerance_m;
  *minus = lo < -kOnFaceTolerance_m;
}

std::vector<Eigen::Vector3d> Polygon(const SceneFace& f) {
  std::vector<Eigen::Vector3d> corners;
  if (f.disc) {
    for (int k = 0; k < 16; ++k) {
      const double a = 2.0 * M_PI * k / 16;
      corners.push_back(f.center_W + std::cos(a) * f.axis_u_W + std::sin(a) * f.axis_v_W);
    }
  } else if (f.axis_u_W.norm() > 0.0 && f.axis_v_W.norm() > 0.0) {
    for (const auto& [su, sv] : {std::pair{1.0, 1.0}, {-1.0, 1.0}, {-1.0, -1.0}, {1.0, -1.0}}) {
      corners.push_back(f.center_W + su * f.axis_u_W + sv * f.axis_v_W);
    }
  }
  return corners;
}

std::string ShapeName(const Scene& scene, int shape) {
  return shape < static_cast<int>(scene.primitives.size()) ? scene.primitives[shape].name
                                                           : std::string("object");
}

std::string ShapeLabel(const Scene& scene, int shape) {
  return shape < static_cast<int>(scene.primitives.size()) ? scene.primitives[shape].label
                                                           : std::string("object");
}

// How many pixels of the frame see each of face_count faces (global face indices).
std::vector<int> PixelsPerFace(const RenderedFrame& frame, size_t face_count) {
  std::vector<int> pixels(face_count, 0);
  for (std::int32_t f : frame.faces) {
    if (f >= 0) ++pixels[static_cast<size_t>(f)];
  }
  return pixels;
}

// The planar faces that at least one pixel sees (pixels from PixelsPerFace), in face order.
void AddSeenFaces(const Scene& scene, const std::vector<SceneFace>& faces,
                  const std::vector<int>& pixels, GroundTruth* truth) {
  for (size_t f = 0; f < faces.size(); ++f) {
    if (!faces[f].planar || pixels[f] == 0) continue;
    GroundTruthFace g;
    g.face = static_cast<int>(f);
    g.shape = faces[f].shape;
    g.name = ShapeName(scene, g.shape);
    g.label = ShapeLabel(scene, g.shape);
    g.normal_W = faces[f].normal_W;
    g.offset_m = -faces[f].normal_W.dot(faces[f].center_W);
    g.visible_pixels = pixels[f];
    g.polygon_W = Polygon(faces[f]);
    truth->faces.push_back(std::move(g));
  }
}

// Is the point p_W, on face a or b, what the camera sees at its pixel (or a neighbouring one,
// at about p_W's depth)? X_CW is the inverse of frame.X_WC.
bool Seen(const RenderedFrame& frame, const Eigen::Isometry3d& X_CW, const Eigen::Vector3d& p_W,
          int a, int b) {
  const core::CameraIntrinsics& k = frame.intrinsics;
  const Eigen::Vector3d p_C = X_CW * p_W;
  const std::optional<Eigen::Vector2d> uv = k.Project(p_C);
  if (!uv) return false;
  const int u = static_cast<int>(std::lround((*uv)[0]));
  const int v = static_cast<int>(std::lround((*uv)[1]));
  const double tolerance = std::max(0.004, 0.01 * p_C.z());
  for (int dv = -1; dv <= 1; ++dv) {
    for (int du = -1; du <= 1; ++du) {
      const int uu = u + du;
      const int vv = v + dv;
      if (uu < 0 || vv < 0 || uu >= k.width || vv >= k.height) continue;
      const size_t i = static_cast<size_t>(vv) * k.width + uu;
      if ((frame.faces[i] == a || frame.faces[i] == b) &&
          std::abs(frame.true_depth_m[i] - p_C.z()) <= tolerance) {
        return true;
      }
    }
  }
  return false;
}

// Per face, the radius [m] of a sphere about its centre that holds it (with the on-face
// tolerance), infinite for an unbounded one: faces whose spheres are apart cannot meet.
std::vector<double> BoundingRadii(const std::vector<SceneFace>& faces) {
  std::vector<double> radius(faces.size());
  for (size_t f = 0; f < faces.size(); ++f) {
    const bool bounded =
        !faces[f].unbounded && faces[f].axis_u_W.norm() > 0.0 && faces[f].axis_v_W.norm() > 0.0;
    radius[f] = bounded ? std::hypot(faces[f].axis_u_W.norm(), faces[f].axis_v_W.norm()) +
                              kOnFaceTolerance_m
                        : std::numeric_limits<double>::infinity();
  }
  return radius;
}

// The stretch p + s d, s in [lo, hi], of the line where two faces' planes meet that lies on
// both faces; d is a unit vector.
struct SharedLine {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d d = Eigen::Vector3d::UnitX();
  double lo = 0.0;
  double hi = 0.0;
};

// Where the planes of faces A and B meet on both faces for at least kMinEdgeLength_m; none for
// (nearly) parallel planes.
std::optional<SharedLine> SharedLineOf(const SceneFace& A, const SceneFace& B) {
  const Eigen::Vector3d cross = A.normal_W.cross(B.normal_W);
  if (cross.norm() < std::sin(M_PI / 180.0)) return std::nullopt;  // parallel planes
  const Eigen::Vector3d d = cross.normalized();
  Eigen::Matrix3d N;
  N.row(0) = A.normal_W;
  N.row(1) = B.normal_W;
  N.row(2) = d;
  const Eigen::Vector3d p = N.partialPivLu().solve(
      Eigen::Vector3d(A.normal_W.dot(A.center_W), B.normal_W.dot(B.center_W), d.dot(A.center_W)));
  const auto on_a = LineOnFace(A, p, d);
  const auto on_b = LineOnFace(B, p, d);
  if (!on_a || !on_b) return std::nullopt;
  const double lo = std::max(on_a->first, on_b->first);
  const double hi = std::min(on_a->second, on_b->second);
  if (hi - lo < kMinEdgeLength_m) return std::nullopt;
  return SharedLine{p, d, lo, hi};
}

// The in-face direction of face F away from its edge with face `other` along the line (p, d):
// where F crosses the line, its half on the outer side of `other`. None when F does not
// extend to either side of the line.
std::optional<Eigen::Vector3d> AwayFromEdge(const SceneFace& F, const SceneFace& other,
                                            const Eigen::Vector3d& p, const Eigen::Vector3d& d) {
  const Eigen::Vector3d w = F.normal_W.cross(d);
  bool plus, minus;
  Sides(F, p, w, &plus, &minus);
  if (!plus && !minus) return std::nullopt;
  return (plus && minus) ? (other.normal_W.dot(w) >= 0.0 ? w : -w) : (plus ? w : -w);
}

// The runs of the edge's line that the camera sees on face a or b, sampled every
// kSampleStep_m: appended to e->visible_segments_W, their lengths added to e->visible_length_m.
void AddVisibleSegments(const RenderedFrame& frame, const Eigen::Isometry3d& X_CW,
                        const SharedLine& line, int a, int b, GroundTruthEdge* e) {
  const Eigen::Vector3d& p = line.p;
  const Eigen::Vector3d& d = line.d;
  const double lo = line.lo;
  const double hi = line.hi;
  const int samples = std::clamp(static_cast<int>((hi - lo) / kSampleStep_m) + 1, 2, 5000);
  int run_start = -1;
  auto close_run = [&](int end) {
    if (run_start >= 0 && end > run_start) {
      const double s0 = lo + (hi - lo) * run_start / (samples - 1);
      const double s1 = lo + (hi - lo) * end / (samples - 1);
      e->visible_segments_W.emplace_back(p + s0 * d, p + s1 * d);
      e->visible_length_m += s1 - s0;
    }
    run_start = -1;
  };
  for (int s = 0; s < samples; ++s) {
    const Eigen::Vector3d q = p + (lo + (hi - lo) * s / (samples - 1)) * d;
    if (Seen(frame, X_CW, q, a, b)) {
      if (run_start < 0) run_start = s;
    } else {
      close_run(s - 1);
    }
  }
  close_run(samples - 1);
}

// Seen from both sides: adds to e->both_sides_visible_length_m the part of each visible
// segment where face a is seen kBesideEdge_m from the edge along u_a, and face b along u_b.
void AddBothSidesVisibleLength(const RenderedFrame& frame, const Eigen::Isometry3d& X_CW,
                               const Eigen::Vector3d& u_a, const Eigen::Vector3d& u_b, int a, int b,
                               GroundTruthEdge* e) {
  for (const auto& [s0, s1] : e->visible_segments_W) {
    const double step = kSampleStep_m;
    const double length = (s1 - s0).norm();
    const int n = std::max(1, static_cast<int>(length / step));
    for (int s = 0; s < n; ++s) {
      const Eigen::Vector3d q = s0 + (s1 - s0) * ((s + 0.5) / n);
      if (Seen(frame, X_CW, q + kBesideEdge_m * u_a, a, a) &&
          Seen(frame, X_CW, q + kBesideEdge_m * u_b, b, b)) {
        e->both_sides_visible_length_m += length / n;
      }
    }
  }
}

// The edge between faces a and b (a < b) if their planes meet on both faces and the camera
// sees part of it; object_shape is the target object's shape index.
std::optional<GroundTruthEdge> EdgeBetween(const std::vector<SceneFace>& faces, size_t a, size_t b,
                                           int object_shape, const RenderedFrame& frame,
                                           const Eigen::Isometry3d& X_CW) {
  const SceneFace& A = faces[a];
  const SceneFace& B = faces[b];
  const std::optional<SharedLine> line = SharedLineOf(A, B);
  if (!line) return std::nullopt;
  const Eigen::Vector3d& p = line->p;
  const Eigen::Vector3d& d = line->d;
  const std::optional<Eigen::Vector3d> u_a = AwayFromEdge(A, B, p, d);
  const std::optional<Eigen::Vector3d> u_b = AwayFromEdge(B, A, p, d);
  if (!u_a || !u_b) return std::nullopt;

  const Eigen::Vector3d p_WC = frame.X_WC.translation();
  GroundTruthEdge e;
  e.face_a = static_cast<int>(a);
  e.face_b = static_cast<int>(b);
  e.type = B.normal_W.dot(*u_a) > 0.0 ? EdgeType::kConcave : EdgeType::kConvex;
  e.dihedral_rad = std::acos(std::clamp(u_a->dot(*u_b), -1.0, 1.0));
  e.p0_W = p + line->lo * d;
  e.p1_W = p + line->hi * d;
  e.involves_object = A.shape == object_shape || B.shape == object_shape;
  const Eigen::Vector3d mid = 0.5 * (e.p0_W + e.p1_W);
  e.both_faces_front_facing = A.normal_W.dot(p_WC - mid) > 0.0 && B.normal_W.dot(p_WC - mid) > 0.0;
  AddVisibleSegments(frame, X_CW, *line, static_cast<int>(a), static_cast<int>(b), &e);
  AddBothSidesVisibleLength(frame, X_CW, *u_a, *u_b, static_cast<int>(a), static_cast<int>(b), &e);
  if (e.visible_length_m > 0.0) return e;
  return std::nullopt;
}

// Every seen edge between two rectangles (pixels from PixelsPerFace), in the order of the
// all-pairs loop over a < b.
void AddEdges(const std::vector<SceneFace>& faces, const std::vector<int>& pixels,
              const RenderedFrame& frame, int object_shape, GroundTruth* truth) {
  const Eigen::Isometry3d X_CW = frame.X_WC.inverse();
  // Two faces share an edge only where they meet: faces whose bounding spheres are apart are
  // skipped at once (60 000 primitives' faces against every seen face took minutes).
  const std::vector<double> radius = BoundingRadii(faces);
  // The pairs (a, b), a < b, of rectangles of which at least one is seen, in the order of the
  // all-pairs loop: a seen face with every later rectangle, an unseen one with the later seen
  // rectangles only (O(seen × faces), not O(faces²)).
  std::vector<size_t> rectangles, seen_rectangles;
  for (size_t f = 0; f < faces.size(); ++f) {
    if (!IsRectangle(faces[f])) continue;
    rectangles.push_back(f);
    if (pixels[f] != 0) seen_rectangles.push_back(f);
  }
  for (const size_t a : rectangles) {
    const std::vector<size_t>& partners = pixels[a] != 0 ? rectangles : seen_rectangles;
    for (auto it = std::upper_bound(partners.begin(), partners.end(), a); it != partners.end();
         ++it) {
      const size_t b = *it;
      const double reach = radius[a] + radius[b];
      if (std::isfinite(reach) &&
          (faces[a].center_W - faces[b].center_W).squaredNorm() > reach * reach) {
        continue;
      }
      std::optional<GroundTruthEdge> e = EdgeBetween(faces, a, b, object_shape, frame, X_CW);
      if (e) truth->edges.push_back(std::move(*e));
    }
  }
}

// The pixel counts of the boundary image's classes.
void CountBoundaryPixels(const RenderedFrame& frame, GroundTruth* truth) {
  for (std::uint8_t b : frame.boundaries) {
    truth->occluding_pixels += b == static_cast<std::uint8_t>(PixelBoundary::kOccluding);
    truth->occluded_pixels += b == static_cast<std::uint8_t>(PixelBoundary::kOccluded);
    truth->projector_shadow_pixels +=
        b == static_cast<std::uint8_t>(PixelBoundary::kProjectorShadow);
  }
}

}  // namespace

GroundTruth ComputeGroundTruth(const Scene& scene, const RenderedFrame& frame) {
  GroundTruth truth;
  const std::vector<SceneFace> faces = SceneFaces(scene);
  const int object_shape = static_cast<int>(scene.primitives.size());
  const std::vector<int> pixels = PixelsPerFace(frame, faces.size());
  AddSeenFaces(scene, faces, pixels, &truth);
  AddEdges(faces, pixels, frame, object_shape, &truth);
  CountBoundaryPixels(frame, &truth);
  return truth;
}

std::string FormatGroundTruth(const Scene& scene, const GroundTruth& truth) {
  const std::vector<SceneFace> faces = SceneFaces(scene);
  ordered_json root;
  root["format"] = "ecgrasp.ground_truth";
  root["version"] = 1;
  root["frame"] = "world";
  ordered_json labels = ordered_json::array();
  for (size_t i = 0; i <= scene.primitives.size(); ++i) {
    const int shape = static_cast<int>(i);
    labels.push_back({{"id", shape + 1},
                      {"name", ShapeName(scene, shape)},
                      {"label", ShapeLabel(scene, shape)}});
  }
  root["labels"] = std::move(labels);
  ordered_json face_list = ordered_json::array();
  for (const GroundTruthFace& f : truth.faces) {
    ordered_json j;
    j["face"] = f.face;
    j["primitive"] = f.name;
    j["label"] = f.label;
    j["local_face"] = faces[static_cast<size_t>(f.face)].local_face;
    j["normal"] = Vector3Json(f.normal_W);
    j["offset_m"] = f.offset_m;
    j["visible_pixels"] = f.visible_pixels;
    ordered_json polygon = ordered_json::array();
    for (const Eigen::Vector3d& c : f.polygon_W) polygon.push_back(Vector3Json(c));
    j["polygon"] = std::move(polygon);
    face_list.push_back(std::move(j));
  }
  root["faces"] = std::move(face_list);
  ordered_json edge_list = ordered_json::array();
  for (const GroundTruthEdge& e : truth.edges) {
    ordered_json j;
    j["type"] = e.type == EdgeType::kConcave ? "concave" : "convex";
    j["dihedral_deg"] = e.dihedral_rad * 180.0 / M_PI;
    j["faces"] = {e.face_a, e.face_b};
    j["primitives"] = {ShapeName(scene, faces[static_cast<size_t>(e.face_a)].shape),
                       ShapeName(scene, faces[static_cast<size_t>(e.face_b)].shape)};
    j["segment"] = {Vector3Json(e.p0_W), Vector3Json(e.p1_W)};
    ordered_json visible = ordered_json::array();
    for (const auto& [s0, s1] : e.visible_segments_W) {
      visible.push_back({Vector3Json(s0), Vector3Json(s1)});
    }
    j["visible_segments"] = std::move(visible);
    j["visible_length_m"] = e.visible_length_m;
    j["both_sides_visible_length_m"] = e.both_sides_visible_length_m;
    j["both_faces_front_facing"] = e.both_faces_front_facing;
    j["involves_object"] = e.involves_object;
    edge_list.push_back(std::move(j));
  }
  root["edges"] = std::move(edge_list);
  root["boundaries"] = {{"image", "boundaries.png"},
                        {"values",
                         {{"0", "none"},
                          {"1", "occluding (near side of a depth jump)"},
                          {"2", "occluded (far side: shadow edges appear here)"},
                          {"3", "projector shadow (invalid depth)"}}},
                        {"occluding_pixels", truth.occluding_pixels},
                        {"occluded_pixels", truth.occluded_pixels},
                        {"projector_shadow_pixels", truth.projector_shadow_pixels}};
  return root.dump(2) + "\n";
}

}  // namespace ecgrasp::scene
