#include "ecgrasp/core/camera.h"

#include <random>

#include <gtest/gtest.h>

namespace ecgrasp::core {
namespace {

CameraIntrinsics Qvga() {
  CameraIntrinsics k;
  k.width = 320;
  k.height = 240;
  k.fx = 285.2;
  k.fy = 286.0;
  k.cx = 159.5;
  k.cy = 119.5;
  return k;
}

// PixelOf against the pixel whose ray passes nearest: every point on the ray through a pixel
// centre (at any depth) maps back to that pixel, and points a little off the centre too.
TEST(CameraIntrinsicsTest, PixelOfInvertsRayAtEveryPixelCentre) {
  const CameraIntrinsics k = Qvga();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> depth(0.3, 5.0), jitter(-0.45, 0.45);
  for (int v = 0; v < k.height; v += 7) {
    for (int u = 0; u < k.width; u += 7) {
      const Eigen::Vector3d p_C = depth(rng) * k.Ray(u + jitter(rng), v + jitter(rng));
      const auto pixel = k.PixelOf(p_C);
      ASSERT_TRUE(pixel.has_value());
      EXPECT_EQ(pixel->x(), u);
      EXPECT_EQ(pixel->y(), v);
      EXPECT_EQ(k.IndexOf(*pixel), static_cast<std::size_t>(v * k.width + u));
    }
  }
}

TEST(CameraIntrinsicsTest, PixelOfRejectsPointsOutsideTheImageOrBehind) {
  const CameraIntrinsics k = Qvga();
  EXPECT_FALSE(k.PixelOf(Eigen::Vector3d(0.0, 0.0, -1.0)).has_value());
  EXPECT_FALSE(k.PixelOf(Eigen::Vector3d(0.0, 0.0, 0.0)).has_value());
  EXPECT_FALSE(k.PixelOf(k.Ray(-0.6, 10.0)).has_value());   // rounds to column -1
  EXPECT_TRUE(k.PixelOf(k.Ray(-0.4, 10.0)).has_value());    // rounds to column 0
  EXPECT_FALSE(k.PixelOf(k.Ray(319.6, 10.0)).has_value());  // rounds to column 320
  EXPECT_FALSE(k.PixelOf(k.Ray(10.0, 239.5)).has_value());  // rounds to row 240
  EXPECT_FALSE(k.PixelOf(Eigen::Vector3d(1e300, 0.0, 1e-300)).has_value());
}

}  // namespace
}  // namespace ecgrasp::core
