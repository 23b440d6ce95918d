#include "ecgrasp/scene/renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace ecgrasp::scene {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct Shape {
  PrimitiveType type = PrimitiveType::kBox;
  Eigen::Matrix3d R_WS;
  Eigen::Vector3d p_WS;
  Eigen::Vector3d half;  // box half sizes; plane half sizes (0 = unbounded); cylinder (r, r, L/2)
  int face_offset = 0;
};

struct Hit {
  double t = kInfinity;
  int local_face = -1;
  Eigen::Vector3d normal_S = Eigen::Vector3d::Zero();  // facing the ray origin, shape frame
};

std::vector<Shape> MakeShapes(const Scene& scene) {
  std::vector<Shape> shapes;
  int faces = 0;
  auto add = [&](PrimitiveType type, const Eigen::Isometry3d& X, const Eigen::Vector3d& half) {
    Shape s;
    s.type = type;
    s.R_WS = X.linear();
    s.p_WS = X.translation();
    s.half = half;
    s.face_offset = faces;
    faces += type == PrimitiveType::kBox ? 6 : type == PrimitiveType::kCylinder ? 3 : 1;
    shapes.push_back(s);
  };
  for (const Primitive& p : scene.primitives) {
    if (p.type == PrimitiveType::kCylinder) {
      add(p.type, p.X_WP, Eigen::Vector3d(p.radius_m, p.radius_m, 0.5 * p.length_m));
    } else {
      add(p.type, p.X_WP, 0.5 * p.extents_m);
    }
  }
  add(PrimitiveType::kBox, scene.object.X_WO, 0.5 * scene.object.extents_m);
  return shapes;
}

// The intersections below are inlined into the per-pixel loops: the calls dominated the frame
// time otherwise.
#if defined(__GNUC__)
#define ECGRASP_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define ECGRASP_ALWAYS_INLINE inline
#endif

// First entry of the ray o + t d (t in (t_min, t_max)) into the box S of half sizes s.half
// (slab method): the face it enters through is the one of the last slab entered.
ECGRASP_ALWAYS_INLINE bool IntersectBox(const Shape& s, const Eigen::Vector3d& o,
                                        const Eigen::Vector3d& d, double t_min, double t_max,
                                        Hit* hit) {
  double t_enter = -kInfinity;
  double t_exit = kInfinity;
  int enter_face = -1;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (std::abs(o[k]) > s.half[k]) return false;
      continue;
    }
    const double inv = 1.0 / d[k];
    double t1 = (-s.half[k] - o[k]) * inv;
    double t2 = (s.half[k] - o[k]) * inv;
    int face = 2 * k + 1;  // entering through −k when moving towards +k
    if (t1 > t2) {
      std::swap(t1, t2);
      face = 2 * k;
    }
    if (t1 > t_enter) {
      t_enter = t1;
      enter_face = face;
    }
    t_exit = std::min(t_exit, t2);
    // t_enter only grows: stop as soon as the box is behind what was already hit.
    if (t_enter > t_exit || t_enter >= t_max) return false;
  }
  if (!(t_enter > t_min && t_enter < t_max) || enter_face < 0) return false;
  hit->t = t_enter;
  hit->local_face = enter_face;
  hit->normal_S = Eigen::Vector3d::Zero();
  hit->normal_S[enter_face / 2] = (enter_face % 2 == 0) ? 1.0 : -1.0;
  return true;
}

// Crossing of the ray o + t d (t in (t_min, t_max)) with the plane z = 0 of S, within its
// half sizes where they are not 0 (unbounded); the normal faces the ray's origin.
ECGRASP_ALWAYS_INLINE bool IntersectPlane(const Shape& s, const Eigen::Vector3d& o,
                                          const Eigen::Vector3d& d, double t_min, double t_max,
                                          Hit* hit) {
  if (std::abs(d.z()) < 1e-15) return false;
  const double t = -o.z() / d.z();
  if (!(t > t_min && t < t_max)) return false;
  const Eigen::Vector3d p = o + t * d;
  if (s.half.x() > 0.0 && std::abs(p.x()) > s.half.x()) return false;
  if (s.half.y() > 0.0 && std::abs(p.y()) > s.half.y()) return false;
  hit->t = t;
  hit->local_face = 0;
  hit->normal_S = Eigen::Vector3d(0, 0, o.z() >= 0.0 ? 1.0 : -1.0);
  return true;
}

// First entry of the ray o + t d (t in (t_min, t_max)) into the cylinder about S.z of radius
// s.half.x() and half length s.half.z(): the side (entering root) and the two caps (entered
// from outside), whichever comes first.
ECGRASP_ALWAYS_INLINE bool IntersectCylinder(const Shape& s, const Eigen::Vector3d& o,
                                             const Eigen::Vector3d& d, double t_min, double t_max,
                                             Hit* hit) {
  const double r = s.half.x();
  const double hl = s.half.z();
  bool found = false;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-18) {
    const double b = o.x() * d.x() + o.y() * d.y();
    const double c = o.x() * o.x() + o.y() * o.y() - r * r;
    const double disc = b * b - a * c;
    if (disc >= 0.0) {
      const double t = (-b - std::sqrt(disc)) / a;
      if (t > t_min && t < t_max && std::abs(o.z() + t * d.z()) <= hl) {
        hit->t = t;
        hit->local_face = 0;
        hit->normal_S = Eigen::Vector3d(o.x() + t * d.x(), o.y() + t * d.y(), 0.0) / r;
        found = true;
      }
    }
  }
  if (std::abs(d.z()) > 1e-15) {
    for (int cap = 1; cap <= 2; ++cap) {
      const double z = cap == 1 ? hl : -hl;
      if ((cap == 1 && d.z() >= 0.0) || (cap == 2 && d.z() <= 0.0)) continue;  // from inside
      const double t = (z - o.z()) / d.z();
      if (!(t > t_min && t < t_max) || (found && t >= hit->t)) continue;
      const double x = o.x() + t * d.x();
      const double y = o.y() + t * d.y();
      if (x * x + y * y > r * r) continue;
      hit->t = t;
      hit->local_face = cap;
      hit->normal_S = Eigen::Vector3d(0, 0, cap == 1 ? 1.0 : -1.0);
      found = true;
    }
  }
  return found;
}

// First entry of the ray o + t d (t in (t_min, t_max)) into the shape; o and d in the shape
// frame S.
ECGRASP_ALWAYS_INLINE bool IntersectLocal(const Shape& s, const Eigen::Vector3d& o,
                                          const Eigen::Vector3d& d, double t_min, double t_max,
                                          Hit* hit) {
  if (s.type == PrimitiveType::kBox) return IntersectBox(s, o, d, t_min, t_max, hit);
  if (s.type == PrimitiveType::kPlane) return IntersectPlane(s, o, d, t_min, t_max, hit);
  return IntersectCylinder(s, o, d, t_min, t_max, hit);
}

#undef ECGRASP_ALWAYS_INLINE

struct PixelRect {
  int u0 = 0, v0 = 0, u1 = -1, v1 = -1;  // inclusive
};

// Image rectangle that holds the projection of a shape, seen from a camera at p_WC with
// orientation R_WC: empty when its bounding box lies wholly outside one plane of the view
// frustum (behind the camera, or beside the image by more than a pixel: such shapes cost
// nothing however many there are), the whole image when the box straddles the camera's plane
// or the shape is unbounded.
PixelRect ScreenRect(const Shape& s, const core::CameraIntrinsics& k, const Eigen::Matrix3d& R_WC,
                     const Eigen::Vector3d& p_WC) {
  const PixelRect full{0, 0, k.width - 1, k.height - 1};
  const PixelRect none{0, 0, -1, -1};
  if (s.type == PrimitiveType::kPlane && (s.half.x() == 0.0 || s.half.y() == 0.0)) return full;
  std::array<Eigen::Vector3d, 8> corners_C;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d sign((c & 1) ? -1.0 : 1.0, (c & 2) ? -1.0 : 1.0, (c & 4) ? -1.0 : 1.0);
    corners_C[static_cast<size_t>(c)] =
        R_WC.transpose() * (s.p_WS + s.R_WS * sign.cwiseProduct(s.half) - p_WC);
  }
  // The frustum's planes through the camera centre, normals inward (u >= -1, u <= width,
  // v >= -1, v <= height), and the near plane z >= 1e-3.
  const std::array<Eigen::Vector4d, 5> planes = {
      Eigen::Vector4d(k.fx, 0.0, k.cx + 1.0, 0.0), Eigen::Vector4d(-k.fx, 0.0, k.width - k.cx, 0.0),
      Eigen::Vector4d(0.0, k.fy, k.cy + 1.0, 0.0),
      Eigen::Vector4d(0.0, -k.fy, k.height - k.cy, 0.0), Eigen::Vector4d(0.0, 0.0, 1.0, -1e-3)};
  for (const Eigen::Vector4d& plane : planes) {
    bool all_outside = true;
    for (const Eigen::Vector3d& p : corners_C) {
      all_outside = all_outside && plane.head<3>().dot(p) + plane[3] < 0.0;
    }
    if (all_outside) return none;
  }
  double u_lo = kInfinity, u_hi = -kInfinity, v_lo = kInfinity, v_hi = -kInfinity;
  for (const Eigen::Vector3d& p_C : corners_C) {
    if (p_C.z() < 1e-3) return full;
    const double u = k.fx * p_C.x() / p_C.z() + k.cx;
    const double v = k.fy * p_C.y() / p_C.z() + k.cy;
    u_lo = std::min(u_lo, u);
    u_hi = std::max(u_hi, u);
    v_lo = std::min(v_lo, v);
    v_hi = std::max(v_hi, v);
  }
  PixelRect r;
  r.u0 = static_cast<int>(std::max(0.0, std::floor(u_lo) - 1.0));
  r.v0 = static_cast<int>(std::max(0.0, std::floor(v_lo) - 1.0));
  r.u1 = static_cast<int>(std::min(k.width - 1.0, std::ceil(u_hi) + 1.0));
  r.v1 = static_cast<int>(std::min(k.height - 1.0, std::ceil(v_hi) + 1.0));
  return r;
}

// Counter-based generator: the noise of a pixel depends only on (seed, pixel, stream), never
// on the order in which pixels are visited.
// Z-buffer by ray casting each shape over the pixels of its screen rectangle: per pixel the
// depth of the first hit (inf for none), the shape (label s + 1), the global face and the
// outward normal in W. With the ray direction (x, y, 1) in C, the ray parameter is the depth z.
void CastPrimaryRays(const Scene& scene, const std::vector<Shape>& shapes,
                     std::vector<double>* t_best_out, std::vector<std::uint16_t>* labels,
                     std::vector<std::int32_t>* faces, std::vector<Eigen::Vector3f>* normals) {
  const core::CameraIntrinsics& k = scene.camera.intrinsics;
  const Eigen::Matrix3d R_WC = scene.camera.X_WC.linear();
  const Eigen::Vector3d p_WC = scene.camera.X_WC.translation();
  const size_t n = static_cast<size_t>(k.width) * static_cast<size_t>(k.height);
  std::vector<double>& t_best = *t_best_out;
  t_best.assign(n, kInfinity);
  labels->assign(n, 0);
  faces->assign(n, -1);
  normals->assign(n, Eigen::Vector3f::Zero());
  for (int s = 0; s < static_cast<int>(shapes.size()); ++s) {
    const PixelRect r = ScreenRect(shapes[s], k, R_WC, p_WC);
    // In the shape frame the ray of pixel (u, v) is o_S + t (c + x a + y b), (x, y) = K⁻¹(u, v).
    const Eigen::Vector3d o_S = shapes[s].R_WS.transpose() * (p_WC - shapes[s].p_WS);
    const Eigen::Matrix3d R_SC = shapes[s].R_WS.transpose() * R_WC;
    for (int v = r.v0; v <= r.v1; ++v) {
      const Eigen::Vector3d row = R_SC.col(2) + ((v - k.cy) / k.fy) * R_SC.col(1);
      for (int u = r.u0; u <= r.u1; ++u) {
        const size_t i = static_cast<size_t>(v) * k.width + u;
        Hit hit;
        const Eigen::Vector3d d_S = row + ((u - k.cx) / k.fx) * R_SC.col(0);
        if (!IntersectLocal(shapes[s], o_S, d_S, 1e-6, t_best[i], &hit)) continue;
        t_best[i] = hit.t;
        (*labels)[i] = static_cast<std::uint16_t>(s + 1);
        (*faces)[i] = shapes[s].face_offset + hit.local_face;
        (*normals)[i] = (shapes[s].R_WS * hit.normal_S).cast<float>();
      }
    }
  }
}

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

double Uniform01(std::uint64_t seed, std::uint64_t pixel, std::uint64_t stream) {
  const std::uint64_t bits = SplitMix64(seed ^ SplitMix64(pixel * 4 + stream));
  return (static_cast<double>(bits >> 11) + 0.5) * (1.0 / 9007199254740992.0);  // (0, 1)
}

double StandardNormal(std::uint64_t seed, std::uint64_t pixel) {
  const double u1 = Uniform01(seed, pixel, 0);
  const double u2 = Uniform01(seed, pixel, 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

// Tiles of the projector image listing the shapes whose projection may cover them.
class ProjectorTiles {
 public:
  static constexpr int kTile = 16;
  ProjectorTiles(const std::vector<Shape>& shapes, const core::CameraIntrinsics& k,
                 const Eigen::Matrix3d& R_WC, const Eigen::Vector3d& p_WP)
      : width_(k.width), height_(k.height) {
    tiles_u_ = (k.width + kTile - 1) / kTile;
    tiles_v_ = (k.height + kTile - 1) / kTile;
    tiles_.resize(static_cast<size_t>(tiles_u_ * tiles_v_));
    for (int s = 0; s < static_cast<int>(shapes.size()); ++s) {
      const PixelRect r = ScreenRect(shapes[s], k, R_WC, p_WP);
      for (int tv = r.v0 / kTile; tv <= r.v1 / kTile && r.v1 >= 0; ++tv) {
        for (int tu = r.u0 / kTile; tu <= r.u1 / kTile && r.u1 >= 0; ++tu) {
          tiles_[static_cast<size_t>(tv * tiles_u_ + tu)].push_back(s);
        }
      }
    }
    all_.resize(shapes.size());
    for (size_t s = 0; s < shapes.size(); ++s) all_[s] = static_cast<int>(s);
  }
  // Shapes that may block the projector ray through projector pixel (u, v).
  const std::vector<int>& At(double u, double v) const {
    if (!(u >= 0.0 && v >= 0.0 && u < width_ && v < height_)) return all_;
    return tiles_[static_cast<size_t>(static_cast<int>(v) / kTile * tiles_u_ +
                                      static_cast<int>(u) / kTile)];
  }

 private:
  int width_, height_, tiles_u_ = 0, tiles_v_ = 0;
  std::vector<std::vector<int>> tiles_;
  std::vector<int> all_;
};

// Per pixel, whether the surface point it sees is in the projector's shadow (1) or not (0):
// facing away from the projector, or with a shape between it and the projector. Pure geometry,
// whatever the sensor settings: the boundary image marks these pixels either way.
std::vector<char> ProjectorShadows(const Scene& scene, const std::vector<Shape>& shapes,
                                   const std::vector<double>& t_best,
                                   const std::vector<Eigen::Vector3f>& normal_W) {
  const core::CameraIntrinsics& k = scene.camera.intrinsics;
  const Eigen::Matrix3d R_WC = scene.camera.X_WC.linear();
  const Eigen::Vector3d p_WC = scene.camera.X_WC.translation();
  const size_t n = t_best.size();
  const Eigen::Vector3d p_WProjector = p_WC + scene.sensor.baseline_m * R_WC.col(0);
  const ProjectorTiles tiles(shapes, k, R_WC, p_WProjector);
  std::vector<Eigen::Vector3d> projector_S(shapes.size());
  for (size_t s = 0; s < shapes.size(); ++s) {
    projector_S[s] = shapes[s].R_WS.transpose() * (p_WProjector - shapes[s].p_WS);
  }
  std::vector<char> shadow(n, 0);
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(t_best[i])) continue;
    const int u = static_cast<int>(i % k.width);
    const int v = static_cast<int>(i / k.width);
    const Eigen::Vector3d p_W = p_WC + t_best[i] * (R_WC * k.Ray(u, v));
    const Eigen::Vector3d to_projector = p_WProjector - p_W;
    if (normal_W[i].cast<double>().dot(to_projector) <= 0.0) {  // faces away from it
      shadow[i] = 1;
      continue;
    }
    const Eigen::Vector3d p_P = R_WC.transpose() * (p_W - p_WProjector);
    const std::vector<int>& candidates =
        tiles.At(k.fx * p_P.x() / p_P.z() + k.cx, k.fy * p_P.y() / p_P.z() + k.cy);
    const double length = to_projector.norm();
    const double t_max = 1.0 - 1e-4 / std::max(length, 1e-6);  // stop 0.1 mm short of p
    for (int s : candidates) {
      Hit hit;
      if (IntersectLocal(shapes[s], projector_S[s], shapes[s].R_WS.transpose() * -to_projector,
                         1e-9, t_max, &hit)) {
        shadow[i] = 1;
        break;
      }
    }
  }
  return shadow;
}

// Standard deviation of the axial depth noise [m] at depth z [m] on a surface seen at
// incidence angle acos(cos_incidence) (Nguyen et al. 2012): quadratic in the distance from
// noise_c_m, growing without bound towards grazing incidence.
double AxialNoiseSigma(const SensorModel& sensor, double z, double cos_incidence) {
  const double theta = std::acos(cos_incidence);
  const double angular = theta < 1.5 ? theta * theta / ((M_PI_2 - theta) * (M_PI_2 - theta)) : 1e3;
  return sensor.noise_a_m + sensor.noise_b_per_m * (z - sensor.noise_c_m) * (z - sensor.noise_c_m) +
         sensor.noise_d_m / std::sqrt(z) * angular;
}

// The sensor model, pixel by pixel (Nguyen et al. 2012 noise, Kinect disparity steps): fills
// frame->true_depth_m from the exact depth t_best, and frame->depth with what the sensor
// measures (0 where it measures nothing: in a projector shadow, out of range, at grazing
// incidence, dropped out, or beyond depth.png's range).
void ApplySensor(const Scene& scene, const std::vector<double>& t_best,
                 const std::vector<Eigen::Vector3f>& normal_W, const std::vector<char>& shadow,
                 RenderedFrame* frame) {
  const core::CameraIntrinsics& k = scene.camera.intrinsics;
  const SensorModel& sensor = scene.sensor;
  const Eigen::Matrix3d R_WC = scene.camera.X_WC.linear();
  const size_t n = t_best.size();
  const bool ideal = sensor.ideal;
  const double cos_max_incidence = std::cos(sensor.max_incidence_deg * M_PI / 180.0);
  const double disparity_scale = sensor.native_focal_px * std::abs(sensor.baseline_m);
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(t_best[i])) continue;
    const double z_true = t_best[i];
    frame->true_depth_m[i] = static_cast<float>(z_true);
    double z = z_true;
    if (!ideal) {
      const int u = static_cast<int>(i % k.width);
      const int v = static_cast<int>(i / k.width);
      const Eigen::Vector3d ray_C = k.Ray(u, v);
      const Eigen::Vector3d normal_C = R_WC.transpose() * normal_W[i].cast<double>();
      const double cos_incidence = std::min(1.0, std::abs(normal_C.dot(ray_C)) / ray_C.norm());
      if (sensor.projector_shadows && shadow[i]) continue;
      if (sensor.range_limits && (z < sensor.min_range_m || z > sensor.max_range_m)) continue;
      if (sensor.grazing_invalid && cos_incidence < cos_max_incidence) continue;
      if (sensor.dropout_probability > 0.0 &&
          Uniform01(scene.seed, i, 2) < sensor.dropout_probability) {
        continue;
      }
      if (sensor.axial_noise) {
        const double sigma = AxialNoiseSigma(sensor, z, cos_incidence);
        z += sigma * StandardNormal(scene.seed, i);
      }
      if (sensor.disparity_quantization && disparity_scale > 0.0 && z > 0.0) {
        const double steps = sensor.subpixel_steps;
        const double disparity = std::round(disparity_scale / z * steps) / steps;
        if (disparity <= 0.0) continue;
        z = disparity_scale / disparity;
      }
    }
    const double units = std::round(z / k.depth_scale);
    if (units >= 1.0 && units <= 65535.0) frame->depth[i] = static_cast<std::uint16_t>(units);
  }
}

// Occlusion boundaries from the exact depth t_best: |Δz| > 2 % of z between 4-neighbours
// (PCL's OrganizedEdgeBase default), or a neighbour that sees nothing; and the projector
// shadows. A projector shadow wins over an occlusion class; otherwise a pixel keeps the first
// class it is given.
void MarkBoundaries(const core::CameraIntrinsics& k, const std::vector<double>& t_best,
                    const std::vector<char>& shadow, std::vector<std::uint8_t>* boundaries) {
  auto mark = [&](size_t i, PixelBoundary b) {
    if ((*boundaries)[i] == static_cast<std::uint8_t>(PixelBoundary::kNone)) {
      (*boundaries)[i] = static_cast<std::uint8_t>(b);
    }
  };
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const size_t i = static_cast<size_t>(v) * k.width + u;
      if (!std::isfinite(t_best[i])) continue;
      if (shadow[i]) {
        (*boundaries)[i] = static_cast<std::uint8_t>(PixelBoundary::kProjectorShadow);
      }
      const int du[4] = {1, -1, 0, 0};
      const int dv[4] = {0, 0, 1, -1};
      for (int q = 0; q < 4; ++q) {
        const int un = u + du[q];
        const int vn = v + dv[q];
        if (un < 0 || vn < 0 || un >= k.width || vn >= k.height) continue;
        const size_t j = static_cast<size_t>(vn) * k.width + un;
        if (!std::isfinite(t_best[j])) {
          mark(i, PixelBoundary::kOccluding);
        } else if (t_best[j] - t_best[i] > 0.02 * t_best[i]) {
          mark(i, PixelBoundary::kOccluding);
          mark(j, PixelBoundary::kOccluded);
        }
      }
    }
  }
}

}  // namespace

std::vector<SceneFace> SceneFaces(const Scene& scene) {
  std::vector<SceneFace> faces;
  const std::vector<Shape> shapes = MakeShapes(scene);
  for (int i = 0; i < static_cast<int>(shapes.size()); ++i) {
    const Shape& s = shapes[i];
    if (s.type == PrimitiveType::kBox) {
      for (int f = 0; f < 6; ++f) {
        const int k = f / 2;
        const double sign = f % 2 == 0 ? 1.0 : -1.0;
        SceneFace face;
        face.shape = i;
        face.local_face = f;
        face.normal_W = sign * s.R_WS.col(k);
        face.center_W = s.p_WS + s.half[k] * face.normal_W;
        face.axis_u_W = s.half[(k + 1) % 3] * s.R_WS.col((k + 1) % 3);
        face.axis_v_W = s.half[(k + 2) % 3] * s.R_WS.col((k + 2) % 3);
        faces.push_back(face);
      }
    } else if (s.type == PrimitiveType::kPlane) {
      SceneFace face;
      face.shape = i;
      face.normal_W = s.R_WS.col(2);
      face.center_W = s.p_WS;
      face.axis_u_W = s.half.x() * s.R_WS.col(0);
      face.axis_v_W = s.half.y() * s.R_WS.col(1);
      face.unbounded = s.half.x() == 0.0 || s.half.y() == 0.0;
      faces.push_back(face);
    } else {
      SceneFace side;
      side.shape = i;
      side.planar = false;
      side.center_W = s.p_WS;
      faces.push_back(side);
      for (int cap = 1; cap <= 2; ++cap) {
        SceneFace face;
        face.shape = i;
        face.local_face = cap;
        face.disc = true;
        face.normal_W = (cap == 1 ? 1.0 : -1.0) * s.R_WS.col(2);
        face.center_W = s.p_WS + s.half.z() * face.normal_W;
        face.axis_u_W = s.half.x() * s.R_WS.col(0);
        face.axis_v_W = s.half.x() * s.R_WS.col(1);
        faces.push_back(face);
      }
    }
  }
  return faces;
}

RenderedFrame Render(const Scene& scene) {
  const core::CameraIntrinsics& k = scene.camera.intrinsics;
  const std::vector<Shape> shapes = MakeShapes(scene);
  const size_t n = static_cast<size_t>(k.width) * static_cast<size_t>(k.height);

  RenderedFrame frame;
  frame.intrinsics = k;
  frame.X_WC = scene.camera.X_WC;
  frame.depth.assign(n, 0);
  frame.true_depth_m.assign(n, std::numeric_limits<float>::quiet_NaN());
  frame.labels.assign(n, 0);
  frame.faces.assign(n, -1);
  frame.boundaries.assign(n, static_cast<std::uint8_t>(PixelBoundary::kNone));

  std::vector<double> t_best;
  std::vector<Eigen::Vector3f> normal_W;
  CastPrimaryRays(scene, shapes, &t_best, &frame.labels, &frame.faces, &normal_W);
  const std::vector<char> shadow = ProjectorShadows(scene, shapes, t_best, normal_W);
  ApplySensor(scene, t_best, normal_W, shadow, &frame);
  MarkBoundaries(k, t_best, shadow, &frame.boundaries);
  return frame;
}

SurfaceImage RenderSurfaces(const Scene& scene) {
  const std::vector<Shape> shapes = MakeShapes(scene);
  SurfaceImage image;
  image.intrinsics = scene.camera.intrinsics;
  image.X_WC = scene.camera.X_WC;
  std::vector<double> t_best;
  std::vector<std::int32_t> faces;
  CastPrimaryRays(scene, shapes, &t_best, &image.labels, &faces, &image.normal_W);
  image.true_depth_m.resize(t_best.size());
  for (size_t i = 0; i < t_best.size(); ++i) {
    image.true_depth_m[i] = std::isfinite(t_best[i]) ? static_cast<float>(t_best[i])
                                                     : std::numeric_limits<float>::quiet_NaN();
  }
  return image;
}

}  // namespace ecgrasp::scene
