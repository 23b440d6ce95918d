// Pictures of a simulated execution: the scene camera's view with the robot added.
// The execution frames' drawing (sim::DrawExecutionFrame), in ecgrasp's OpenCV module.
#include "draw/draw_backend.h"
#include "ecgrasp/sim/execution_frames.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "ecgrasp/scene/renderer.h"

namespace ecgrasp::sim {
namespace {

using Rgb = std::array<double, 3>;

constexpr Rgb kBackground = {38, 42, 50};
constexpr Rgb kTable = {172, 146, 116};
constexpr Rgb kPedestal = {95, 95, 100};
constexpr Rgb kEnvironment = {190, 190, 185};
constexpr Rgb kArm = {70, 110, 175};
constexpr Rgb kHand = {125, 175, 235};
constexpr Rgb kObject = {245, 140, 30};

Rgb PrimitiveColour(const scene::Primitive& p) {
  if (p.label == "table") return kTable;
  if (p.label == "robot_base") return kPedestal;
  return kEnvironment;
}

cv::Scalar ContactColour(ContactPoint::Pair pair) {  // BGR
  switch (pair) {
    case ContactPoint::Pair::kHandObject:
      return cv::Scalar(40, 40, 235);
    case ContactPoint::Pair::kHandEnvironment:
      return cv::Scalar(220, 60, 220);
    case ContactPoint::Pair::kArmEnvironment:
      return cv::Scalar(40, 230, 240);
    case ContactPoint::Pair::kObjectEnvironment:
      return cv::Scalar(60, 200, 60);
  }
  return cv::Scalar(255, 255, 255);
}

// The robot's shapes as scene primitives (a sphere drawn as its bounding cylinder: the
// renderer has none, and the URDFs use none).
scene::Primitive AsPrimitive(const RobotShape& shape) {
  scene::Primitive p;
  p.name = shape.link;
  p.label = shape.hand ? "hand" : "arm";
  p.X_WP = shape.X_WS;
  switch (shape.type) {
    case RobotShape::Type::kBox:
      p.type = scene::PrimitiveType::kBox;
      p.extents_m = 2.0 * shape.half_extents_m;
      break;
    case RobotShape::Type::kCylinder:
      p.type = scene::PrimitiveType::kCylinder;
      p.radius_m = shape.radius_m;
      p.length_m = shape.length_m;
      break;
    case RobotShape::Type::kSphere:
      p.type = scene::PrimitiveType::kCylinder;
      p.radius_m = shape.radius_m;
      p.length_m = 2.0 * shape.radius_m;
      break;
  }
  return p;
}

}  // namespace

io::RgbImage DrawExecutionFrameDrawn(const scene::Scene& scene, const World& world,
                                     const std::string& caption) {
  scene::Scene view = scene;
  view.object.X_WO = world.ObjectPose();
  view.sensor.ideal = true;
  const std::size_t num_scene = scene.primitives.size();
  for (const RobotShape& shape : world.RobotShapes()) view.primitives.push_back(AsPrimitive(shape));
  const scene::SurfaceImage surfaces = scene::RenderSurfaces(view);
  const core::CameraIntrinsics& k = surfaces.intrinsics;
  const Eigen::Matrix3d R_WC = surfaces.X_WC.linear();

  cv::Mat bgr(k.height, k.width, CV_8UC3);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * k.width + u;
      const int label = surfaces.labels[i];
      Rgb colour = kBackground;
      double shade = 1.0;
      if (label > 0) {
        const std::size_t s = static_cast<std::size_t>(label - 1);
        colour = s < num_scene                ? PrimitiveColour(scene.primitives[s])
                 : s < view.primitives.size() ? (view.primitives[s].label == "hand" ? kHand : kArm)
                                              : kObject;
        const Eigen::Vector3d ray_W = (R_WC * k.Ray(u, v)).normalized();
        shade = 0.35 + 0.65 * std::abs(surfaces.normal_W[i].cast<double>().dot(ray_W));
      }
      cv::Vec3b& px = bgr.at<cv::Vec3b>(v, u);
      for (int c = 0; c < 3; ++c) {
        px[2 - c] = static_cast<unsigned char>(std::clamp(colour[c] * shade, 0.0, 255.0));
      }
    }
  }
  const Eigen::Isometry3d X_CW = surfaces.X_WC.inverse();
  const int radius = std::max(2, k.width / 160);
  for (const ContactPoint& contact : world.ContactPoints()) {
    const Eigen::Vector3d p_C = X_CW * contact.p_W;
    if (p_C.z() <= 1e-3) continue;
    const double u = k.fx * p_C.x() / p_C.z() + k.cx;
    const double v = k.fy * p_C.y() / p_C.z() + k.cy;
    if (!(u >= 0 && v >= 0 && u < k.width && v < k.height)) continue;
    cv::circle(bgr, cv::Point(static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v))),
               radius, ContactColour(contact.pair), cv::FILLED, cv::LINE_AA);
  }
  if (!caption.empty()) {
    const double scale = std::max(0.3, k.width / 900.0);
    const cv::Point origin(4, static_cast<int>(4 + 22 * scale));
    cv::putText(bgr, caption, origin, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3,
                cv::LINE_AA);
    cv::putText(bgr, caption, origin, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 1,
                cv::LINE_AA);
  }
  io::RgbImage image;
  image.width = k.width;
  image.height = k.height;
  image.rgb.resize(3 * static_cast<std::size_t>(k.width) * k.height);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const cv::Vec3b& px = bgr.at<cv::Vec3b>(v, u);
      const std::size_t i = 3 * (static_cast<std::size_t>(v) * k.width + u);
      image.rgb[i] = px[2];
      image.rgb[i + 1] = px[1];
      image.rgb[i + 2] = px[0];
    }
  }
  return image;
}

}  // namespace ecgrasp::sim
