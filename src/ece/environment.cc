#include "ecgrasp/ece/environment.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace ecgrasp::ece {
namespace {

// The object's lowest point along "up" and its distance from a plane n·p + d = 0.
double BottomDistance(const core::Obb& box, const Eigen::Vector3d& n, double offset) {
  const double half_along_n = box.HalfExtentAlong(n);
  return n.dot(box.center()) + offset - half_along_n;
}

// Largest axis-aligned rectangle of true cells (histogram + stack, O(cells)).
struct Rect {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // inclusive cells
  int area() const { return (x1 - x0 + 1) * (y1 - y0 + 1); }
};

Rect MaximalRectangle(const std::vector<char>& grid, int nx, int ny) {
  Rect best;
  int best_area = 0;
  std::vector<int> height(static_cast<size_t>(nx), 0);
  std::vector<int> stack;
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      height[static_cast<size_t>(x)] =
          grid[static_cast<size_t>(y) * nx + x] ? height[static_cast<size_t>(x)] + 1 : 0;
    }
    stack.clear();
    for (int x = 0; x <= nx; ++x) {
      const int h = x < nx ? height[static_cast<size_t>(x)] : 0;
      while (!stack.empty() && height[static_cast<size_t>(stack.back())] >= h) {
        const int top = stack.back();
        stack.pop_back();
        const int left = stack.empty() ? 0 : stack.back() + 1;
        const int hh = height[static_cast<size_t>(top)];
        const int area = hh * (x - left);
        if (area > best_area) {
          best_area = area;
          best = {left, y - hh + 1, x - 1, y};
        }
      }
      stack.push_back(x);
    }
  }
  return best;
}

// Does the segment a → b pass through the box inflated by `margin` (slab test)?
bool SegmentHitsBox(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, const core::Obb& box,
                    double margin) {
  const Eigen::Vector3d a = box.rotation().transpose() * (a_W - box.center());
  const Eigen::Vector3d d = box.rotation().transpose() * (b_W - a_W);
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double h = box.half_extents()[k] + margin;
    if (std::abs(d[k]) < 1e-12) {
      if (std::abs(a[k]) > h) return false;
      continue;
    }
    double u0 = (-h - a[k]) / d[k];
    double u1 = (h - a[k]) / d[k];
    if (u0 > u1) std::swap(u0, u1);
    t0 = std::max(t0, u0);
    t1 = std::min(t1, u1);
    if (t0 > t1) return false;
  }
  return true;
}

// Largest axis-aligned rectangle of true cells that contains cell (cx, cy). For rows y0 <= cy <=
// y1, the columns that stay true over all of them form one run around cx, bounded by the
// shortest of the rows' own runs from cx to the left and to the right. O(rows · (rows + columns)).
Rect MaximalRectangleContaining(const std::vector<char>& grid, int nx, int ny, int cx, int cy) {
  Rect best;
  if (cx < 0 || cy < 0 || cx >= nx || cy >= ny || !grid[static_cast<size_t>(cy) * nx + cx]) {
    return best;
  }
  // Per row: how far its true cells reach from cx to the left and to the right (−1: cx false).
  std::vector<int> left(static_cast<size_t>(ny), -1);
  std::vector<int> right(static_cast<size_t>(ny), -1);
  for (int y = 0; y < ny; ++y) {
    const char* row = &grid[static_cast<size_t>(y) * nx];
    if (!row[cx]) continue;
    int x0 = cx, x1 = cx;
    while (x0 > 0 && row[x0 - 1]) --x0;
    while (x1 + 1 < nx && row[x1 + 1]) ++x1;
    left[static_cast<size_t>(y)] = x0;
    right[static_cast<size_t>(y)] = x1;
  }
  int best_area = 0;
  int top_x0 = 0, top_x1 = nx - 1;
  for (int y0 = cy; y0 >= 0; --y0) {
    if (left[static_cast<size_t>(y0)] < 0) break;
    top_x0 = std::max(top_x0, left[static_cast<size_t>(y0)]);
    top_x1 = std::min(top_x1, right[static_cast<size_t>(y0)]);
    int x0 = top_x0, x1 = top_x1;
    for (int y1 = cy; y1 < ny; ++y1) {
      if (left[static_cast<size_t>(y1)] < 0) break;
      x0 = std::max(x0, left[static_cast<size_t>(y1)]);
      x1 = std::min(x1, right[static_cast<size_t>(y1)]);
      const int area = (x1 - x0 + 1) * (y1 - y0 + 1);
      if (area > best_area) {
        best_area = area;
        best = {x0, y0, x1, y1};
      }
    }
  }
  return best;
}

// Binary 3×3 dilation then erosion (cells outside the grid count as false), each as a row pass
// and a column pass: the same result as the 3×3 windows, a third of the work.
void Close3x3(std::vector<char>* grid, int nx, int ny) {
  std::vector<char>& g = *grid;
  std::vector<char> a(g.size()), b(g.size());
  auto at = [nx](int x, int y) { return static_cast<size_t>(y) * nx + x; };
  for (int y = 0; y < ny; ++y) {  // dilate along rows: g → a
    for (int x = 0; x < nx; ++x) {
      a[at(x, y)] = g[at(x, y)] || (x > 0 && g[at(x - 1, y)]) || (x + 1 < nx && g[at(x + 1, y)]);
    }
  }
  for (int y = 0; y < ny; ++y) {  // dilate along columns: a → b
    for (int x = 0; x < nx; ++x) {
      b[at(x, y)] = a[at(x, y)] || (y > 0 && a[at(x, y - 1)]) || (y + 1 < ny && a[at(x, y + 1)]);
    }
  }
  for (int y = 0; y < ny; ++y) {  // erode along rows: b → a
    for (int x = 0; x < nx; ++x) {
      a[at(x, y)] = b[at(x, y)] && x > 0 && b[at(x - 1, y)] && x + 1 < nx && b[at(x + 1, y)];
    }
  }
  for (int y = 0; y < ny; ++y) {  // erode along columns, kept where g was already true
    for (int x = 0; x < nx; ++x) {
      const bool closed = a[at(x, y)] && y > 0 && a[at(x, y - 1)] && y + 1 < ny && a[at(x, y + 1)];
      g[at(x, y)] = closed || g[at(x, y)];
    }
  }
}

// Where gravity comes from: the camera pose when given; otherwise (a camera frame) the plane
// the object stands on: the largest segment whose normal is within 30° of the box's z axis
// (object.json's convention: box z = support normal) and whose plane passes within 3 cm of the
// box's lowest point. The largest, not the nearest: a small face under the box (a strip of table
// between two items) is as near, and its normal is fitted from far fewer points. When none is
// seen (the support hidden by the object or clutter), the box's z axis itself.
void SetGravityFrame(const perception::SceneFeatures& features,
                     const std::optional<Eigen::Isometry3d>& X_WC, const core::Obb& box_C,
                     Environment* env) {
  if (X_WC) {
    env->X_WC = *X_WC;
    env->gravity_source = "camera pose";
    return;
  }
  int largest = 0;
  std::optional<Eigen::Vector3d> up_C;
  const Eigen::Vector3d box_z = box_C.rotation().col(2);
  for (const perception::PlanarSegment& s : features.segments) {
    if (std::abs(s.normal_C.dot(box_z)) < std::cos(M_PI / 6)) continue;
    if (s.normal_C.dot(box_C.center()) + s.offset_m <= 0.0) continue;  // object behind it
    if (std::abs(BottomDistance(box_C, s.normal_C, s.offset_m)) >= 0.03) continue;
    if (s.pixel_count > largest) {
      largest = s.pixel_count;
      up_C = s.normal_C;
    }
  }
  env->gravity_source = "support plane under the object";
  if (!up_C) {
    // Up is the box axis pointing toward the camera's side (the box is seen from above).
    up_C = box_z.dot(-box_C.center()) >= 0.0 ? box_z : Eigen::Vector3d(-box_z);
    env->gravity_source = "object box z axis (no support plane seen under the object)";
  }
  env->X_WC = Eigen::Isometry3d::Identity();
  env->X_WC.linear() =
      Eigen::Quaterniond::FromTwoVectors(*up_C, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// The points of every segment, in W.
std::vector<std::vector<Eigen::Vector3d>> SegmentPoints(const perception::SceneFeatures& features,
                                                        const Eigen::Isometry3d& X_WC) {
  std::vector<std::vector<Eigen::Vector3d>> points(features.segments.size());
  for (size_t s = 0; s < points.size(); ++s) {
    points[s].reserve(static_cast<size_t>(features.segments[s].pixel_count));
  }
  for (size_t i = 0; i < features.segment_of_pixel.size(); ++i) {
    const int s = features.segment_of_pixel[i];
    if (s >= 0)
      points[static_cast<size_t>(s)].push_back(X_WC * features.points_C[i].cast<double>());
  }
  return points;
}

// The support under the object: the nearest upward plane to the box's lowest point (within
// 3 cm). The nearest, unlike for gravity: an object on a book on a table stands on the book,
// while the table's normal, fitted from more points, is as good an "up" or better.
std::optional<int> ObjectSupport(const perception::SceneFeatures& features, const Environment& env,
                                 double cos_tilt) {
  std::optional<int> support;
  double best_gap = 0.03;
  const Eigen::Matrix3d& R_WC = env.X_WC.linear();
  for (size_t s = 0; s < features.segments.size(); ++s) {
    const Eigen::Vector3d n = R_WC * features.segments[s].normal_C;
    if (n.dot(Eigen::Vector3d::UnitZ()) < cos_tilt) continue;
    const Eigen::Vector3d c = env.X_WC * features.segments[s].centroid_C;
    const double gap = std::abs(BottomDistance(env.object_W, n, -n.dot(c)));
    if (gap < best_gap) {
      best_gap = gap;
      support = static_cast<int>(s);
    }
  }
  return support;
}

// The occupancy grid of a surface's points in its principal axes (a1, a2), cells of c metres
// from (lo1, lo2).
struct SurfaceGrid {
  Eigen::Vector3d a1, a2;
  double lo1 = 1e9, hi1 = -1e9, lo2 = 1e9, hi2 = -1e9;
  int nx = 1, ny = 1;
  std::vector<char> cells;

  Eigen::Vector3d Center(const Eigen::Vector3d& origin, int x, int y, double c) const {
    return origin + (lo1 + (x + 0.5) * c) * a1 + (lo2 + (y + 0.5) * c) * a2;
  }
};

SurfaceGrid GridOf(const Surface& surface, const std::vector<Eigen::Vector3d>& points, double c) {
  const Eigen::Vector3d& n = surface.normal_W;
  // In-plane axes: principal directions of the segment's points.
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  const Eigen::Vector3d e1 = n.unitOrthogonal();
  const Eigen::Vector3d e2 = n.cross(e1);
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector2d q((p - surface.centroid_W).dot(e1), (p - surface.centroid_W).dot(e2));
    cov += q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(cov);
  const Eigen::Vector2d major = solver.eigenvectors().col(1);
  SurfaceGrid g;
  g.a1 = (major.x() * e1 + major.y() * e2).normalized();
  g.a2 = n.cross(g.a1);
  for (const Eigen::Vector3d& p : points) {
    const double x = (p - surface.centroid_W).dot(g.a1);
    const double y = (p - surface.centroid_W).dot(g.a2);
    g.lo1 = std::min(g.lo1, x);
    g.hi1 = std::max(g.hi1, x);
    g.lo2 = std::min(g.lo2, y);
    g.hi2 = std::max(g.hi2, y);
  }
  g.nx = std::clamp(static_cast<int>((g.hi1 - g.lo1) / c) + 1, 1, 2000);
  g.ny = std::clamp(static_cast<int>((g.hi2 - g.lo2) / c) + 1, 1, 2000);
  g.cells.assign(static_cast<size_t>(g.nx) * g.ny, 0);
  for (const Eigen::Vector3d& p : points) {
    const int x =
        std::clamp(static_cast<int>(((p - surface.centroid_W).dot(g.a1) - g.lo1) / c), 0, g.nx - 1);
    const int y =
        std::clamp(static_cast<int>(((p - surface.centroid_W).dot(g.a2) - g.lo2) / c), 0, g.ny - 1);
    g.cells[static_cast<size_t>(y) * g.nx + x] = 1;
  }
  return g;
}

// One segment as a surface with its inscribed rectangle; on the object's support the object's
// footprint and the part of the plane it hides from the camera count as surface, and the
// rectangle is the largest that holds the object (the one it can be slid on).
Surface MakeSurface(const perception::SceneFeatures& features, const Environment& env, size_t s,
                    const std::vector<Eigen::Vector3d>& points, double c) {
  const perception::PlanarSegment& seg = features.segments[s];
  Surface surface;
  surface.segment = static_cast<int>(s);
  surface.normal_W = env.X_WC.linear() * seg.normal_C;
  surface.centroid_W = env.X_WC * seg.centroid_C;
  SurfaceGrid g = GridOf(surface, points, c);
  const core::Obb object_inflated(env.object_W.center(), env.object_W.rotation(),
                                  env.object_W.half_extents() + Eigen::Vector3d::Constant(0.01));
  int inside_object = 0;
  for (const Eigen::Vector3d& p : points) inside_object += object_inflated.Contains(p, 0.0);
  surface.on_object = 2 * inside_object > static_cast<int>(points.size());
  const bool supports_object = env.object_support && static_cast<int>(s) == *env.object_support;
  if (supports_object) {
    const Eigen::Vector3d h = env.object_W.half_extents() + Eigen::Vector3d::Constant(0.02);
    const Eigen::Vector3d camera_W = env.X_WC.translation();
    for (int y = 0; y < g.ny; ++y) {
      for (int x = 0; x < g.nx; ++x) {
        const Eigen::Vector3d q = g.Center(surface.centroid_W, x, y, c);
        const Eigen::Vector3d local =
            env.object_W.rotation().transpose() * (q - env.object_W.center());
        if ((local.cwiseAbs() - h).maxCoeff() <= 0.0 ||
            SegmentHitsBox(camera_W, q, env.object_W, 0.02)) {
          g.cells[static_cast<size_t>(y) * g.nx + x] = 1;
        }
      }
    }
  }
  // Close one-cell gaps between the (perspective-sparse) samples: dilate, then erode.
  Close3x3(&g.cells, g.nx, g.ny);
  const auto occupied = std::count(g.cells.begin(), g.cells.end(), 1);
  surface.area_m2 = static_cast<double>(occupied) * c * c;
  Rect r;
  if (supports_object) {
    const Eigen::Vector3d d = env.object_W.center() - surface.centroid_W;
    r = MaximalRectangleContaining(g.cells, g.nx, g.ny, static_cast<int>((d.dot(g.a1) - g.lo1) / c),
                                   static_cast<int>((d.dot(g.a2) - g.lo2) / c));
  } else {
    r = MaximalRectangle(g.cells, g.nx, g.ny);
  }
  if (r.area() > 0) {
    const double cx = g.lo1 + 0.5 * (r.x0 + r.x1 + 1) * c;
    const double cy = g.lo2 + 0.5 * (r.y0 + r.y1 + 1) * c;
    Eigen::Matrix3d R;
    R << g.a1, g.a2, surface.normal_W;
    surface.inscribed_rectangle_W =
        core::Obb(surface.centroid_W + cx * g.a1 + cy * g.a2, R,
                  Eigen::Vector3d(0.5 * (r.x1 - r.x0 + 1) * c, 0.5 * (r.y1 - r.y0 + 1) * c, 0.0));
  }
  return surface;
}

// The perceived edges with a support face (one face within the tilt of up), not the object's.
std::vector<EnvironmentEdge> EdgesWithSupport(const perception::SceneFeatures& features,
                                              const Environment& env, double cos_tilt) {
  std::vector<EnvironmentEdge> edges;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  for (const perception::SceneEdge& e : features.edges) {
    EnvironmentEdge edge;
    edge.kind = e.kind;
    edge.dihedral_rad = e.dihedral_rad;
    edge.p0_W = env.X_WC * e.p0_C;
    edge.p1_W = env.X_WC * e.p1_C;
    const double up_a = env.surfaces[static_cast<size_t>(e.segment_a)].normal_W.dot(up);
    const double up_b =
        e.segment_b >= 0 ? env.surfaces[static_cast<size_t>(e.segment_b)].normal_W.dot(up) : -2.0;
    if (std::max(up_a, up_b) < cos_tilt) continue;
    if (env.surfaces[static_cast<size_t>(e.segment_a)].on_object ||
        (e.segment_b >= 0 && env.surfaces[static_cast<size_t>(e.segment_b)].on_object)) {
      continue;  // the object's own edges are not environment
    }
    edge.support = up_a >= up_b ? e.segment_a : e.segment_b;
    edge.wall = up_a >= up_b ? e.segment_b : e.segment_a;
    edges.push_back(edge);
  }
  return edges;
}

// Perception ends an edge's run where its votes stop, and the object itself hides the part of
// an edge behind or under it from the camera: an object standing in front of a wall splits the
// table-wall edge into runs on either side of it. Two edges of one kind between the same faces,
// on one line (within 5 mm and 2 degrees), are joined when every point of the gap between them
// (every 5 mm) is hidden from the camera by the object's box grown by kHiddenMargin_m.
constexpr double kHiddenMargin_m = 0.02;

bool GapHiddenByObject(const Eigen::Vector3d& g0, const Eigen::Vector3d& g1,
                       const Eigen::Vector3d& camera_W, const core::Obb& object) {
  const int steps = std::max(1, static_cast<int>(std::ceil((g1 - g0).norm() / 0.005)));
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector3d q = g0 + (g1 - g0) * (static_cast<double>(i) / steps);
    if (!object.IntersectsSegment(camera_W, q, kHiddenMargin_m)) return false;
  }
  return true;
}

// Joins b into a when they are one edge split by the object (above); returns whether it did.
bool JoinIfSplitByObject(const EnvironmentEdge& b, const Eigen::Vector3d& camera_W,
                         const core::Obb& object, EnvironmentEdge* a) {
  if (a->kind != b.kind || a->support != b.support || a->wall != b.wall) return false;
  const Eigen::Vector3d along = a->p1_W - a->p0_W;
  const double length = along.norm();
  const Eigen::Vector3d u_b = b.p1_W - b.p0_W;
  if (length < 1e-9 || u_b.norm() < 1e-9) return false;
  const Eigen::Vector3d u = along / length;
  if (std::abs(u.dot(u_b.normalized())) < std::cos(2.0 * M_PI / 180.0)) return false;
  for (const Eigen::Vector3d& p : {b.p0_W, b.p1_W}) {
    const Eigen::Vector3d off = p - a->p0_W;
    if ((off - off.dot(u) * u).norm() > 0.005) return false;
  }
  const double s0 = (b.p0_W - a->p0_W).dot(u), s1 = (b.p1_W - a->p0_W).dot(u);
  const double b_lo = std::min(s0, s1), b_hi = std::max(s0, s1);
  // The gap between the two intervals [0, length] and [b_lo, b_hi] (none when they overlap).
  const double g_lo = b_lo > length ? length : b_hi;
  const double g_hi = b_lo > length ? b_lo : 0.0;
  if (g_hi > g_lo && !GapHiddenByObject(a->p0_W + g_lo * u, a->p0_W + g_hi * u, camera_W, object)) {
    return false;
  }
  const double lo = std::min(0.0, b_lo), hi = std::max(length, b_hi);
  const Eigen::Vector3d origin = a->p0_W;
  a->p0_W = origin + lo * u;
  a->p1_W = origin + hi * u;
  return true;
}

void JoinEdgesSplitByObject(const Eigen::Vector3d& camera_W, const core::Obb& object,
                            std::vector<EnvironmentEdge>* edges) {
  for (size_t i = 0; i < edges->size(); ++i) {
    for (size_t j = i + 1; j < edges->size();) {
      if (JoinIfSplitByObject((*edges)[j], camera_W, object, &(*edges)[i])) {
        edges->erase(edges->begin() + static_cast<std::ptrdiff_t>(j));
        j = i + 1;  // a's new extent may now reach an edge passed over before
      } else {
        ++j;
      }
    }
  }
}

}  // namespace

Environment MakeEnvironment(const perception::SceneFeatures& features,
                            const std::optional<Eigen::Isometry3d>& X_WC, const core::Obb& object,
                            bool object_in_camera_frame, double support_max_tilt_rad,
                            double rectangle_cell_m) {
  Environment env;
  env.features = &features;
  const double cos_tilt = std::cos(support_max_tilt_rad);
  // Without a camera pose the object is in the camera frame.
  SetGravityFrame(features, X_WC, object, &env);
  env.object_W = object_in_camera_frame
                     ? core::Obb(env.X_WC * object.center(), env.X_WC.linear() * object.rotation(),
                                 object.half_extents())
                     : object;
  const std::vector<std::vector<Eigen::Vector3d>> points = SegmentPoints(features, env.X_WC);
  env.object_support = ObjectSupport(features, env, cos_tilt);
  for (size_t s = 0; s < features.segments.size(); ++s) {
    env.surfaces.push_back(MakeSurface(features, env, s, points[s], rectangle_cell_m));
  }
  env.edges = EdgesWithSupport(features, env, cos_tilt);
  JoinEdgesSplitByObject(env.X_WC.translation(), env.object_W, &env.edges);
  return env;
}

}  // namespace ecgrasp::ece
