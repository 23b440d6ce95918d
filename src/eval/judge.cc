// Judging plans' final grasps against the renderer's ground truth (issue 16's rule, used by
// ecgrasp-eval): a grasp is real when it uses a true feature the object can be pushed to.
#include "ecgrasp/eval/judge.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

#include "ecgrasp/core/obb.h"
#include "ecgrasp/scene/renderer.h"

namespace ecgrasp::eval {
namespace {

using Eigen::Vector3d;

core::Obb ObjectBox(const scene::Scene& scene) {
  return core::Obb(scene.object.X_WO.translation(), scene.object.X_WO.linear(),
                   0.5 * scene.object.extents_m);
}

bool IsObjectFace(const scene::Scene& scene, const scene::GroundTruthFace& f) {
  return f.shape == static_cast<int>(scene.primitives.size());
}

// Height along z, relative to the object's centre, where the vertical through the centre meets
// the face's plane (n·p + offset = 0; n not horizontal).
double PlaneHeightAt(const scene::GroundTruthFace& f, const Vector3d& c) {
  return -(f.normal_W.dot(c) + f.offset_m) / f.normal_W.z();
}

// q (on the face's plane) inside the face's convex outline; an unbounded face has none.
bool InsideOutline(const scene::GroundTruthFace& f, const Vector3d& q) {
  const std::vector<Vector3d>& poly = f.polygon_W;
  if (poly.size() < 3) return true;
  bool positive = false, negative = false;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Vector3d& a = poly[k];
    const Vector3d& b = poly[(k + 1) % poly.size()];
    const double side = f.normal_W.dot((b - a).cross(q - a));
    positive |= side > 1e-9;
    negative |= side < -1e-9;
  }
  return !(positive && negative);
}

// Index into truth.faces of the face with global index `face`, or -1.
int FaceIndex(const scene::GroundTruth& truth, int face) {
  for (std::size_t i = 0; i < truth.faces.size(); ++i) {
    if (truth.faces[i].face == face) return static_cast<int>(i);
  }
  return -1;
}

// The grasp's line [a, b] lies on the true edge e (see JudgeOptions): the overlap, as distances
// from e.p0_W along the edge, or nullopt.
std::optional<std::pair<double, double>> LiesOn(const Vector3d& a, const Vector3d& b,
                                                const scene::GroundTruthEdge& e,
                                                const JudgeOptions& o) {
  const Vector3d d = e.p1_W - e.p0_W;
  const double length = d.norm();
  if (length < 1e-9 || (b - a).norm() < 1e-9) return std::nullopt;
  const Vector3d u = d / length;
  if (std::abs(u.dot((b - a).normalized())) < std::cos(o.line_angle_rad)) return std::nullopt;
  for (const Vector3d& p : {a, b}) {
    const Vector3d off = p - e.p0_W;
    if ((off - off.dot(u) * u).norm() > o.line_distance_m) return std::nullopt;
  }
  const double sa = (a - e.p0_W).dot(u);
  const double sb = (b - e.p0_W).dot(u);
  const double lo = std::max(std::min(sa, sb), 0.0);
  const double hi = std::min(std::max(sa, sb), length);
  if (hi - lo < o.min_overlap * (b - a).norm()) return std::nullopt;
  return std::make_pair(lo, hi);
}

// At least half the samples of free_along within [lo, hi] of an edge of the given length.
bool FreeOver(const std::vector<char>& samples, double length, double lo, double hi) {
  const int n = static_cast<int>(samples.size());
  int inside = 0, free = 0;
  for (int k = 0; k < n; ++k) {
    const double s = (k + 0.5) * length / n;
    if (s < lo || s > hi) continue;
    ++inside;
    free += samples[static_cast<size_t>(k)];
  }
  if (inside == 0) {  // a short overlap between two samples: the nearest one
    const int k = std::clamp(static_cast<int>(0.5 * (lo + hi) / length * n), 0, n - 1);
    return samples[static_cast<size_t>(k)] != 0;
  }
  return 2 * free >= inside;
}

std::string EdgeName(const JudgeContext& context, const scene::GroundTruthEdge& e) {
  auto name = [&](int f) {
    return f >= 0 && f < static_cast<int>(context.face_names.size())
               ? context.face_names[static_cast<std::size_t>(f)]
               : std::string("?");
  };
  return name(e.face_a) + " / " + name(e.face_b);
}

// The line a–b runs along the far side of a depth jump (JudgeContext::boundaries).
bool OnShadow(const JudgeContext& c, const Vector3d& a, const Vector3d& b) {
  if (c.boundaries.empty()) return false;
  const int steps = std::clamp(static_cast<int>((b - a).norm() / 0.005), 1, 2000);
  const int w = c.intrinsics.width, h = c.intrinsics.height;
  int near = 0;
  for (int i = 0; i <= steps; ++i) {
    const std::optional<Eigen::Vector2d> uv =
        c.intrinsics.Project(c.X_CW * (a + (b - a) * (static_cast<double>(i) / steps)));
    if (!uv) continue;
    const int u = static_cast<int>(std::lround((*uv)[0]));
    const int v = static_cast<int>(std::lround((*uv)[1]));
    bool found = false;
    for (int dv = -2; dv <= 2 && !found; ++dv) {
      for (int du = -2; du <= 2 && !found; ++du) {
        const int uu = u + du, vv = v + dv;
        if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
        const auto b_px = static_cast<scene::PixelBoundary>(
            c.boundaries[static_cast<std::size_t>(vv) * static_cast<std::size_t>(w) + uu]);
        found = b_px == scene::PixelBoundary::kOccluded ||
                b_px == scene::PixelBoundary::kProjectorShadow;
      }
    }
    near += found ? 1 : 0;
  }
  return 2 * near >= steps + 1;
}

constexpr double kDegreesPerRadian = 180.0 / M_PI;

// Judges the grasp's candidate lines against every true edge of its type: real when one lies
// on an edge meeting every condition, else the reason of the first edge it lies on.
GraspJudgement JudgeLines(const scene::GroundTruth& truth, const JudgeContext& place,
                          const std::vector<std::pair<Vector3d, Vector3d>>& lines, bool wall,
                          const JudgeOptions& o) {
  const scene::EdgeType type = wall ? scene::EdgeType::kConcave : scene::EdgeType::kConvex;
  const char* kind = wall ? "concave" : "convex";
  const double lo = wall ? o.wall_min_dihedral_rad : o.edge_min_dihedral_rad;
  const double hi = wall ? o.wall_max_dihedral_rad : o.edge_max_dihedral_rad;
  GraspJudgement first;
  first.reason = std::string("on no true ") + kind + " edge";
  bool found = false;
  for (std::size_t i = 0; i < truth.edges.size(); ++i) {
    const scene::GroundTruthEdge& e = truth.edges[i];
    if (e.type != type) continue;
    std::optional<std::pair<double, double>> on;
    for (const auto& [a, b] : lines) {
      if (!on) on = LiesOn(a, b, e, o);
    }
    if (!on) continue;
    GraspJudgement j;
    j.edge = static_cast<int>(i);
    const std::string name = std::string("the ") + kind + " edge of " + EdgeName(place, e);
    const int fa = FaceIndex(truth, e.face_a);
    const int fb = FaceIndex(truth, e.face_b);
    auto reachable = [&](int f) {
      return f >= 0 && place.reachable[static_cast<std::size_t>(f)] != 0;
    };
    if (e.involves_object) {
      j.reason = "on " + name + ", the object's own";
    } else if (!FreeOver(place.free_along[i], (e.p1_W - e.p0_W).norm(), on->first, on->second)) {
      j.reason = "on " + name + ", whose face lies inside another solid";
    } else if (!reachable(fa) && !reachable(fb)) {
      j.reason = "on " + name + ", whose faces the object cannot be pushed onto";
    } else if (e.dihedral_rad < lo || e.dihedral_rad > hi) {
      j.reason = "on " + name + ", bent " +
                 std::to_string(static_cast<int>(std::lround(e.dihedral_rad * kDegreesPerRadian))) +
                 " degrees";
    } else {
      j.real = true;
      j.reason = "on " + name;
      return j;
    }
    if (!found) first = j;
    found = true;
  }
  return first;
}

// The face extends (within its outline; unbounded directions have zero axes) to q.
bool OnFace(const scene::SceneFace& f, const Vector3d& q) {
  const Vector3d r = q - f.center_W;
  if (f.disc) return (r - r.dot(f.normal_W) * f.normal_W).norm() <= f.axis_u_W.norm() + 1e-6;
  for (const Vector3d& axis : {f.axis_u_W, f.axis_v_W}) {
    const double half = axis.norm();
    if (half > 0.0 && std::abs(r.dot(axis / half)) > half + 1e-6) return false;
  }
  return true;
}

// JudgeContext::free_along of every true edge.
std::vector<std::vector<char>> FreeAlongEdges(const scene::Scene& scene,
                                              const std::vector<scene::SceneFace>& faces,
                                              const scene::GroundTruth& truth) {
  std::vector<std::vector<char>> free_along(truth.edges.size());
  for (std::size_t i = 0; i < truth.edges.size(); ++i) {
    const scene::GroundTruthEdge& e = truth.edges[i];
    const double length = (e.p1_W - e.p0_W).norm();
    const Vector3d d = (e.p1_W - e.p0_W) / std::max(length, 1e-12);
    const int n = std::clamp(static_cast<int>(std::lround(length / 0.01)), 1, 10000);
    std::vector<char>& samples = free_along[i];
    samples.assign(static_cast<size_t>(n), 0);
    for (int k = 0; k < n; ++k) {
      const Vector3d q = e.p0_W + ((k + 0.5) * length / n) * d;
      bool both = true;
      for (const int f : {e.face_a, e.face_b}) {
        const scene::SceneFace& face = faces[static_cast<std::size_t>(f)];
        const Vector3d w = face.normal_W.cross(d).normalized();
        bool there = false;
        for (const double side : {-1.0, 1.0}) {
          const Vector3d into = q + 0.01 * side * w;
          there |= OnFace(face, into) && !InsideSolid(scene, into + 0.002 * face.normal_W);
        }
        both &= there;
      }
      samples[static_cast<size_t>(k)] = both ? 1 : 0;
    }
  }
  return free_along;
}

}  // namespace

bool InsideSolid(const scene::Scene& scene, const Vector3d& p_W) {
  for (const scene::Primitive& shape : scene.primitives) {
    const Vector3d p = shape.X_WP.inverse() * p_W;
    switch (shape.type) {
      case scene::PrimitiveType::kBox:
        if ((p.cwiseAbs() - 0.5 * shape.extents_m).maxCoeff() < 0.0) return true;
        break;
      case scene::PrimitiveType::kCylinder:
        if (p.head<2>().norm() < shape.radius_m && std::abs(p.z()) < 0.5 * shape.length_m) {
          return true;
        }
        break;
      case scene::PrimitiveType::kPlane: {
        const bool in_x = shape.extents_m.x() == 0.0 || std::abs(p.x()) < 0.5 * shape.extents_m.x();
        const bool in_y = shape.extents_m.y() == 0.0 || std::abs(p.y()) < 0.5 * shape.extents_m.y();
        if (p.z() < 0.0 && in_x && in_y) return true;
        break;
      }
    }
  }
  const Vector3d o = scene.object.X_WO.inverse() * p_W;
  return (o.cwiseAbs() - 0.5 * scene.object.extents_m).maxCoeff() < 0.0;
}

JudgeContext PrepareJudge(const scene::Scene& scene, const scene::GroundTruth& truth,
                          const scene::RenderedFrame* frame, const JudgeOptions& o) {
  JudgeContext place;
  place.reachable.assign(truth.faces.size(), 0);
  const core::Obb object = ObjectBox(scene);
  const double cos_tilt = std::cos(o.support_max_tilt_rad);
  double best_gap = o.support_gap_m;
  for (std::size_t i = 0; i < truth.faces.size(); ++i) {
    const scene::GroundTruthFace& f = truth.faces[i];
    if (IsObjectFace(scene, f) || f.normal_W.z() < cos_tilt) continue;
    // The object's lowest point along the face's normal, and its centre dropped on the plane.
    const double gap =
        f.normal_W.dot(object.center()) + f.offset_m - object.HalfExtentAlong(f.normal_W);
    const Vector3d foot = object.center() + PlaneHeightAt(f, object.center()) * Vector3d::UnitZ();
    if (std::abs(gap) <= best_gap && InsideOutline(f, foot)) {
      best_gap = std::abs(gap);
      place.support = static_cast<int>(i);
    }
  }
  const std::vector<scene::SceneFace> faces = scene::SceneFaces(scene);
  place.free_along = FreeAlongEdges(scene, faces, truth);
  if (frame != nullptr) {
    place.boundaries = frame->boundaries;
    place.intrinsics = frame->intrinsics;
    place.X_CW = frame->X_WC.inverse();
  }
  for (const scene::SceneFace& f : faces) {
    place.face_names.push_back(f.shape < static_cast<int>(scene.primitives.size())
                                   ? scene.primitives[static_cast<std::size_t>(f.shape)].name
                                   : std::string("object"));
  }
  if (!place.support) return place;
  const double support_height =
      PlaneHeightAt(truth.faces[static_cast<std::size_t>(*place.support)], object.center());
  for (std::size_t i = 0; i < truth.faces.size(); ++i) {
    const scene::GroundTruthFace& f = truth.faces[i];
    if (IsObjectFace(scene, f) || f.normal_W.z() < cos_tilt) continue;
    const double step = PlaneHeightAt(f, object.center()) - support_height;
    place.reachable[i] = std::abs(step) <= o.support_max_step_m ? 1 : 0;
  }
  return place;
}

GraspJudgement JudgeGrasp(const scene::GroundTruth& truth, const JudgeContext& place,
                          const ece::Ece& grasp, const JudgeOptions& o) {
  if (place.reachable.size() != truth.faces.size() ||
      place.free_along.size() != truth.edges.size()) {
    throw std::invalid_argument("JudgeGrasp: the JudgeContext is not of this ground truth");
  }
  const core::Obb& box = grasp.obb;
  const Vector3d x = box.rotation().col(0);
  const Vector3d y = box.rotation().col(1);
  const Vector3d z = box.rotation().col(2);
  const Vector3d& h = box.half_extents();
  switch (grasp.kind) {
    case ece::EceKind::kSurfaceGrasp: {
      GraspJudgement j;
      j.real = place.support.has_value();
      j.reason = j.real ? "the object stands on " +
                              truth.faces[static_cast<std::size_t>(*place.support)].name
                        : "the object stands on no true face";
      return j;
    }
    case ece::EceKind::kEdgeGrasp: {
      // The box straddles its edge: the edge runs along x at the bottom of the box.
      const Vector3d mid = box.center() - h.z() * z;
      GraspJudgement j = JudgeLines(truth, place, {{mid - h.x() * x, mid + h.x() * x}}, false, o);
      if (j.edge < 0 && OnShadow(place, mid - h.x() * x, mid + h.x() * x)) {
        j.shadow_edge = true;
        j.reason = "on a shadow edge (the far side of a depth jump), no true convex edge";
      }
      return j;
    }
    case ece::EceKind::kWallGrasp: {
      // The box lies on the support beside its edge, which runs along x at one of its two
      // bottom long sides (the one toward the wall).
      std::vector<std::pair<Vector3d, Vector3d>> lines;
      for (const double side : {-1.0, 1.0}) {
        const Vector3d mid = box.center() - h.z() * z + side * h.y() * y;
        lines.emplace_back(mid - h.x() * x, mid + h.x() * x);
      }
      return JudgeLines(truth, place, lines, true, o);
    }
    default:
      throw std::invalid_argument(std::string("JudgeGrasp: ECE ") + std::to_string(grasp.id) +
                                  " is a " + std::string(ece::ToString(grasp.kind)) +
                                  ", not a grasp");
  }
}

}  // namespace ecgrasp::eval
