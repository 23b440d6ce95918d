#include "ecgrasp/scene/renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>

namespace ecgrasp::scene {
namespace {

// A camera at the origin of W looking along +z (X_WC = identity), QVGA Xtion intrinsics.
Scene EmptyScene() {
  Scene scene;
  scene.name = "test";
  scene.seed = 42;
  scene.camera.intrinsics = {320, 240, 285.0, 285.0, 159.5, 119.5, 0.001};
  // The object out of view, behind the camera.
  scene.object.X_WO.translation() = Eigen::Vector3d(0, 0, -5);
  scene.object.extents_m = Eigen::Vector3d(0.1, 0.1, 0.1);
  return scene;
}

SensorModel AllOff() {
  SensorModel s;
  s.projector_shadows = s.axial_noise = s.disparity_quantization = s.range_limits =
      s.grazing_invalid = false;
  return s;
}

Primitive Plane(const Eigen::Vector3d& normal, double distance, const char* name = "plane") {
  Primitive p;
  p.name = name;
  p.type = PrimitiveType::kPlane;
  p.X_WP.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), normal).toRotationMatrix();
  p.X_WP.translation() = distance * normal.normalized();
  return p;
}

Primitive Box(const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& extents, const char* name) {
  Primitive p;
  p.name = name;
  p.type = PrimitiveType::kBox;
  p.X_WP = X_WB;
  p.extents_m = extents;
  return p;
}

size_t Index(const RenderedFrame& f, int u, int v) {
  return static_cast<size_t>(v) * f.width() + u;
}

// Ideal mode: a tilted plane n·p = d renders to the analytic depth z = d / (n·(x, y, 1)).
TEST(RendererTest, PlaneMatchesAnalyticDepthInIdealMode) {
  Scene scene = EmptyScene();
  scene.sensor.ideal = true;
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, -0.3, -1.0).normalized();  // faces the camera
  const double d = -1.3;  // n·p = d  <=>  plane at distance 1.3 m along −n
  scene.primitives.push_back(Plane(n, d));
  const RenderedFrame frame = Render(scene);
  const core::CameraIntrinsics& k = scene.camera.intrinsics;
  double worst = 0.0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const double z = d / n.dot(k.Ray(u, v));
      const size_t i = Index(frame, u, v);
      ASSERT_GT(frame.depth[i], 0) << u << "," << v;
      worst = std::max(worst, std::abs(frame.depth[i] * k.depth_scale - z));
      EXPECT_NEAR(frame.true_depth_m[i], z, 1e-6);
      EXPECT_EQ(frame.labels[i], 1);
    }
  }
  EXPECT_LT(worst, 0.0005 + 1e-9);
}

// A rotated box's silhouette is the convex hull of its projected corners.
TEST(RendererTest, BoxSilhouetteMatchesItsProjection) {
  Scene scene = EmptyScene();
  scene.sensor.ideal = true;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.linear() =
      Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 2, 0.5).normalized()).toRotationMatrix();
  X_WB.translation() = Eigen::Vector3d(0.05, -0.03, 1.2);
  const Eigen::Vector3d extents(0.3, 0.2, 0.15);
  scene.primitives.push_back(Box(X_WB, extents, "box"));
  const RenderedFrame frame = Render(scene);
  const core::CameraIntrinsics& k = scene.camera.intrinsics;

  std::vector<Eigen::Vector2d> corners;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d s((c & 1) ? -0.5 : 0.5, (c & 2) ? -0.5 : 0.5, (c & 4) ? -0.5 : 0.5);
    corners.push_back(*k.Project(X_WB * s.cwiseProduct(extents)));
  }
  // Convex hull (monotone chain), counter-clockwise.
  std::sort(corners.begin(), corners.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> hull;
  for (int pass = 0; pass < 2; ++pass) {
    const size_t start = hull.size();
    for (const Eigen::Vector2d& p : corners) {
      while (hull.size() >= start + 2 && cross(hull[hull.size() - 2], hull.back(), p) <= 0) {
        hull.pop_back();
      }
      hull.push_back(p);
    }
    hull.pop_back();
    std::reverse(corners.begin(), corners.end());
  }
  // Signed distance (px) of a pixel centre to the hull: > 0 inside.
  auto inside_by = [&](const Eigen::Vector2d& p) {
    double margin = 1e9;
    for (size_t e = 0; e < hull.size(); ++e) {
      const Eigen::Vector2d& a = hull[e];
      const Eigen::Vector2d& b = hull[(e + 1) % hull.size()];
      margin = std::min(margin, cross(a, b, p) / (b - a).norm());
    }
    return margin;
  };
  int inside = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const double m = inside_by(Eigen::Vector2d(u, v));
      if (std::abs(m) < 1e-6) continue;  // on the outline
      const bool hit = frame.labels[Index(frame, u, v)] == 1;
      EXPECT_EQ(hit, m > 0) << u << "," << v;
      inside += m > 0;
    }
  }
  EXPECT_GT(inside, 1000);
}

// A thin occluder at z ∈ [0.95, 1.05], x ∈ [0, 0.1] in front of a wall at z = 2, the projector
// 7.5 cm to the right of the camera. By hand: a wall point (x, y, 2) is in the projector's
// shadow iff the segment from (0.075, 0, 0) to it crosses the occluder, i.e. iff
// 0.075 + (x − 0.075)·z/2 ∈ [0, 0.1] for some z ∈ [0.95, 1.05] and the camera sees the point.
TEST(RendererTest, ProjectorShadowIsExactlyWhereTheProjectorRayIsBlocked) {
  Scene scene = EmptyScene();
  scene.sensor = AllOff();
  scene.sensor.projector_shadows = true;
  scene.sensor.baseline_m = 0.075;
  scene.primitives.push_back(Plane({0, 0, -1}, -2.0, "wall"));
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0.05, 0, 1.0);
  scene.primitives.push_back(Box(X_WB, {0.1, 4.0, 0.1}, "occluder"));
  const RenderedFrame frame = Render(scene);
  const core::CameraIntrinsics& k = scene.camera.intrinsics;

  auto blocked = [](double x) {  // x of the wall point; the ray's x is linear in z
    const double at_front = 0.075 + (x - 0.075) * 0.95 / 2.0;
    const double at_back = 0.075 + (x - 0.075) * 1.05 / 2.0;
    return std::max(at_front, at_back) >= 0.0 && std::min(at_front, at_back) <= 0.1;
  };
  int shadowed = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const size_t i = Index(frame, u, v);
      if (frame.labels[i] != 1) {
        EXPECT_GT(frame.depth[i], 0) << "the occluder itself is lit";
        continue;
      }
      // The wall point seen at this pixel, and half a pixel either side.
      const double x = 2.0 * (u - k.cx) / k.fx;
      const double half_px = 1.0 / k.fx;
      if (blocked(x - half_px) != blocked(x + half_px)) continue;  // shadow border
      const bool expect_shadow = blocked(x);
      EXPECT_EQ(frame.depth[i] == 0, expect_shadow) << u << "," << v;
      EXPECT_EQ(frame.boundaries[i] == static_cast<std::uint8_t>(PixelBoundary::kProjectorShadow),
                expect_shadow)
          << u << "," << v;
      shadowed += expect_shadow;
    }
  }
  EXPECT_GT(shadowed, 240 * 3) << "a visible band of shadow";
  // Projector on the other side: the shadow moves to the other side of the occluder.
  scene.sensor.baseline_m = -0.075;
  const RenderedFrame mirrored = Render(scene);
  int mirrored_shadow_right_of_occluder = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const size_t i = Index(mirrored, u, v);
      if (mirrored.labels[i] == 1 && mirrored.depth[i] == 0 && 2.0 * (u - k.cx) / k.fx > 0.1) {
        ++mirrored_shadow_right_of_occluder;
      }
    }
  }
  EXPECT_GT(mirrored_shadow_right_of_occluder, 240 * 3);
}

// Axial noise alone: mean and standard deviation over a frontal plane match the model
// σ(z, θ) = a + b (z − c)² + d/√z · θ²/(π/2 − θ)², plus the 1 mm rounding of the PNG.
TEST(RendererTest, NoiseStatisticsMatchTheModelAtOneAndTwoMetres) {
  for (double distance : {1.0, 2.0}) {
    Scene scene = EmptyScene();
    scene.sensor = AllOff();
    scene.sensor.axial_noise = true;
    scene.primitives.push_back(Plane({0, 0, -1}, -distance));
    const RenderedFrame frame = Render(scene);
    const core::CameraIntrinsics& k = scene.camera.intrinsics;
    const SensorModel& s = scene.sensor;
    double sum = 0.0, sum_sq = 0.0, model_var = 0.0;
    int n = 0;
    for (int v = 0; v < k.height; ++v) {
      for (int u = 0; u < k.width; ++u) {
        const size_t i = Index(frame, u, v);
        const double error = frame.depth[i] * k.depth_scale - distance;
        const double theta = std::acos(1.0 / k.Ray(u, v).norm());
        const double sigma =
            s.noise_a_m + s.noise_b_per_m * std::pow(distance - s.noise_c_m, 2) +
            s.noise_d_m / std::sqrt(distance) * theta * theta / std::pow(M_PI / 2 - theta, 2);
        sum += error;
        sum_sq += error * error;
        model_var += sigma * sigma + 1e-6 / 12.0;
        ++n;
      }
    }
    const double mean = sum / n;
    const double std_dev = std::sqrt(sum_sq / n - mean * mean);
    const double model_std = std::sqrt(model_var / n);
    EXPECT_LT(std::abs(mean), 4.0 * model_std / std::sqrt(n) + 1e-5) << distance << " m";
    EXPECT_NEAR(std_dev, model_std, 0.03 * model_std) << distance << " m";
  }
}

TEST(RendererTest, SameSeedIsByteIdenticalAndAnotherSeedIsNot) {
  Scene scene = EmptyScene();
  scene.primitives.push_back(Plane(Eigen::Vector3d(0.1, 0.2, -1), -1.5));
  scene.sensor.dropout_probability = 0.01;
  const RenderedFrame a = Render(scene);
  const RenderedFrame b = Render(scene);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.boundaries, b.boundaries);
  scene.seed = 43;
  EXPECT_NE(Render(scene).depth, a.depth);
}

// Shapes out of view (behind the camera, beside or above the image) cost nothing and change
// nothing: with 3000 of them the frame is byte-identical to the frame without them (projector
// shadows and noise on); a box half in view at the image's edge and one straddling the camera's
// plane are still drawn. (10 000 boxes out of view once took 20 s: every one behind the camera
// was cast over the whole image.)
TEST(RendererTest, ShapesOutOfViewAreCulledAndShapesPartlyInViewAreNot) {
  Scene scene = EmptyScene();
  scene.primitives.push_back(Plane(Eigen::Vector3d(0, 0, -1), -2.0, "back"));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.0, 0.0, 1.2);
  scene.primitives.push_back(Box(X, Eigen::Vector3d(0.2, 0.2, 0.2), "middle"));
  // Half in view at the left edge: u = 0 at x = -cx / fx z.
  X.translation() = Eigen::Vector3d(-159.5 / 285.0 * 1.5, 0.0, 1.5);
  scene.primitives.push_back(Box(X, Eigen::Vector3d(0.2, 0.2, 0.2), "edge"));
  // From 0.5 m behind the camera to 1 m in front of it, below the optical axis.
  X.translation() = Eigen::Vector3d(0.0, 0.4, 0.25);
  scene.primitives.push_back(Box(X, Eigen::Vector3d(0.1, 0.1, 1.5), "straddling"));
  const RenderedFrame in_view = Render(scene);
  const size_t edge_label = 3, straddling_label = 4;
  EXPECT_EQ(in_view.labels[Index(in_view, 0, 120)], edge_label);
  EXPECT_NE(std::count(in_view.labels.begin(), in_view.labels.end(), straddling_label), 0);

  for (int i = 0; i < 3000; ++i) {
    const double a = 0.01 * i;
    const std::array<Eigen::Vector3d, 3> places = {
        Eigen::Vector3d(std::cos(a), std::sin(a), -1.0 - 0.001 * i),  // behind
        Eigen::Vector3d(3.0 + 0.001 * i, std::sin(a), 1.0),           // right of the image
        Eigen::Vector3d(std::cos(a), -3.0 - 0.001 * i, 1.0)};         // above it
    X.translation() = places[static_cast<size_t>(i % 3)];
    scene.primitives.push_back(Box(X, Eigen::Vector3d(0.1, 0.1, 0.1), "out"));
    scene.primitives.back().name = "out_" + std::to_string(i);
  }
  const RenderedFrame culled = Render(scene);
  EXPECT_EQ(culled.depth, in_view.depth);
  EXPECT_EQ(culled.labels, in_view.labels);
  EXPECT_EQ(culled.boundaries, in_view.boundaries);
}

// Disparity quantisation alone: every depth is f·b / (m / steps) for an integer m, to the
// 0.5 mm rounding of the PNG.
TEST(RendererTest, DisparityQuantisationPutsDepthsOnTheDisparityLattice) {
  Scene scene = EmptyScene();
  scene.sensor = AllOff();
  scene.sensor.disparity_quantization = true;
  scene.primitives.push_back(Plane(Eigen::Vector3d(0.3, 0.0, -1), -1.8));
  const RenderedFrame frame = Render(scene);
  const double fb = scene.sensor.native_focal_px * scene.sensor.baseline_m;
  const double steps = scene.sensor.subpixel_steps;
  std::set<std::uint16_t> values;
  for (std::uint16_t d : frame.depth) {
    ASSERT_GT(d, 0);
    const double z = d * 0.001;
    const double m = std::round(fb * steps / z);
    EXPECT_NEAR(fb * steps / m, z, 0.0005 + 1e-9);
    values.insert(d);
  }
  // A plane spanning ~1.5–2.3 m has only a few hundred disparity levels, not one per mm.
  EXPECT_LT(values.size(), 400u);
  EXPECT_GT(values.size(), 20u);
}

TEST(RendererTest, RangeAndGrazingLimitsInvalidatePixels) {
  Scene scene = EmptyScene();
  scene.sensor = AllOff();
  scene.sensor.range_limits = true;
  scene.primitives.push_back(Plane({0, 0, -1}, -6.0));  // beyond 4.5 m
  RenderedFrame frame = Render(scene);
  EXPECT_TRUE(std::all_of(frame.depth.begin(), frame.depth.end(), [](auto d) { return d == 0; }));
  EXPECT_TRUE(std::all_of(frame.labels.begin(), frame.labels.end(), [](auto l) { return l == 1; }));

  scene.sensor = AllOff();
  scene.sensor.grazing_invalid = true;
  scene.primitives = {Plane(Eigen::Vector3d(0, -1, -0.1), -0.5)};  // seen at ~84° at the centre
  frame = Render(scene);
  const core::CameraIntrinsics& k = scene.camera.intrinsics;
  const Eigen::Vector3d n = Eigen::Vector3d(0, -1, -0.1).normalized();
  for (int v = 0; v < k.height; v += 7) {
    for (int u = 0; u < k.width; u += 7) {
      const size_t i = Index(frame, u, v);
      if (frame.labels[i] != 1) continue;
      const double incidence = std::acos(std::abs(n.dot(k.Ray(u, v).normalized()))) * 180.0 / M_PI;
      if (std::abs(incidence - scene.sensor.max_incidence_deg) < 0.5) continue;
      EXPECT_EQ(frame.depth[i] == 0, incidence > scene.sensor.max_incidence_deg) << u << "," << v;
    }
  }
}

// Labels agree with depth: in ideal mode a pixel has depth iff it sees a shape; a depth jump
// marks the near side occluding and the far side occluded.
TEST(RendererTest, LabelsDepthAndBoundariesAgree) {
  Scene scene = EmptyScene();
  scene.sensor.ideal = true;
  scene.primitives.push_back(Plane({0, 0, -1}, -2.0, "wall"));
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0, 0, 1.0);
  scene.primitives.push_back(Box(X_WB, {0.2, 0.2, 0.2}, "box"));
  const RenderedFrame frame = Render(scene);
  int occluding = 0, occluded = 0;
  for (int v = 0; v < frame.height(); ++v) {
    for (int u = 0; u < frame.width(); ++u) {
      const size_t i = Index(frame, u, v);
      EXPECT_EQ(frame.depth[i] > 0, frame.labels[i] > 0);
      EXPECT_EQ(std::isfinite(frame.true_depth_m[i]), frame.labels[i] > 0);
      if (frame.boundaries[i] == static_cast<std::uint8_t>(PixelBoundary::kOccluding)) {
        EXPECT_EQ(frame.labels[i], 2) << "near side is the box";
        ++occluding;
      }
      if (frame.boundaries[i] == static_cast<std::uint8_t>(PixelBoundary::kOccluded)) {
        EXPECT_EQ(frame.labels[i], 1) << "far side is the wall";
        ++occluded;
      }
    }
  }
  EXPECT_GT(occluding, 100);
  EXPECT_GT(occluded, 100);
  // The projector's shadow of the box is geometry: marked even in ideal mode, on the wall,
  // whose depth ideal mode keeps.
  int shadow = 0;
  for (size_t i = 0; i < frame.boundaries.size(); ++i) {
    if (frame.boundaries[i] != static_cast<std::uint8_t>(PixelBoundary::kProjectorShadow)) continue;
    EXPECT_EQ(frame.labels[i], 1);
    EXPECT_GT(frame.depth[i], 0);
    ++shadow;
  }
  EXPECT_GT(shadow, 100);
}

}  // namespace
}  // namespace ecgrasp::scene
