#include "ecgrasp/pipeline/overlay.h"

#include "ecgrasp/io/png_image.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace ecgrasp::pipeline {
namespace {

cv::Scalar KindColor(ece::EceKind kind) {  // BGR
  switch (kind) {
    case ece::EceKind::kPositioning:
      return {200, 200, 200};
    case ece::EceKind::kCaging:
      return {120, 230, 120};
    case ece::EceKind::kSliding:
      return {120, 230, 240};
    case ece::EceKind::kSurfaceGrasp:
      return {0, 140, 255};
    case ece::EceKind::kWallGrasp:
      return {230, 80, 170};
    case ece::EceKind::kEdgeGrasp:
      return {255, 255, 0};
  }
  return {255, 255, 255};
}

}  // namespace

void WriteOverlay(const PlanInputs& inputs, const PlanResult& result, const std::string& path) {
  const perception::SceneFeatures& f = *result.features;
  const core::CameraIntrinsics& k = f.intrinsics;
  const int scale = k.width < 480 ? 2 : 1;  // draw QVGA at twice the size: lines stay legible

  // Depth, colourized between its 2nd and 98th percentile; invalid black.
  std::vector<float> valid;
  for (float z : inputs.depth.depth_m) {
    if (std::isfinite(z)) valid.push_back(z);
  }
  float lo = 0.0f, hi = 1.0f;
  if (!valid.empty()) {
    std::sort(valid.begin(), valid.end());
    lo = valid[valid.size() / 50];
    hi = std::max(lo + 1e-3f, valid[valid.size() - 1 - valid.size() / 50]);
  }
  cv::Mat gray(k.height, k.width, CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const float z = inputs.depth.depth_m[static_cast<size_t>(v) * k.width + u];
      if (std::isfinite(z)) {
        gray.at<std::uint8_t>(v, u) =
            static_cast<std::uint8_t>(255 - std::clamp((z - lo) / (hi - lo), 0.0f, 1.0f) * 200.0f);
      }
    }
  }
  cv::Mat image;
  cv::applyColorMap(gray, image, cv::COLORMAP_BONE);
  // Segments tinted with a fixed palette.
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const int s = f.segment_of_pixel[static_cast<size_t>(v) * k.width + u];
      if (s < 0) continue;
      const cv::Vec3b tint(static_cast<std::uint8_t>((s * 67) % 200 + 55),
                           static_cast<std::uint8_t>((s * 131) % 200 + 55),
                           static_cast<std::uint8_t>((s * 29) % 200 + 55));
      cv::Vec3b& px = image.at<cv::Vec3b>(v, u);
      for (int c = 0; c < 3; ++c) px[c] = static_cast<std::uint8_t>((px[c] + tint[c]) / 2);
    }
  }
  cv::resize(image, image, cv::Size(), scale, scale, cv::INTER_NEAREST);

  const Eigen::Isometry3d X_CW = result.environment.X_WC.inverse();
  auto pixel = [&](const Eigen::Vector3d& p_W, cv::Point* out) {
    const auto uv = k.Project(X_CW * p_W);
    if (!uv) return false;
    *out = cv::Point(static_cast<int>(std::lround((*uv)[0] * scale)),
                     static_cast<int>(std::lround((*uv)[1] * scale)));
    return true;
  };
  auto line = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const cv::Scalar& color,
                  int thickness) {
    cv::Point pa, pb;
    if (pixel(a, &pa) && pixel(b, &pb)) cv::line(image, pa, pb, color, thickness, cv::LINE_AA);
  };
  auto box = [&](const core::Obb& obb, const cv::Scalar& color, int thickness) {
    const auto c = obb.Corners();
    for (int i = 0; i < 8; ++i) {
      for (int bit = 0; bit < 3; ++bit) {
        const int j = i ^ (1 << bit);
        if (j > i) line(c[static_cast<size_t>(i)], c[static_cast<size_t>(j)], color, thickness);
      }
    }
  };

  for (const perception::RejectedEdge& r : f.rejected_edges) {
    if (r.p0_C != r.p1_C) {
      line(result.environment.X_WC * r.p0_C, result.environment.X_WC * r.p1_C, {110, 110, 110}, 1);
    }
  }
  for (const perception::SceneEdge& e : f.edges) {
    const cv::Scalar color =
        e.kind == perception::EdgeKind::kConcave ? cv::Scalar(255, 60, 0) : cv::Scalar(0, 0, 255);
    line(result.environment.X_WC * e.p0_C, result.environment.X_WC * e.p1_C, color, 2);
  }
  for (const ece::Ece& e : result.eces) box(e.obb, KindColor(e.kind), 1);
  const auto& graph = result.planner.graph;
  for (const planning::Plan& plan : result.planner.search.plans) {
    for (size_t i = 0; i + 1 < plan.ece_ids.size(); ++i) {
      const auto& a = graph.ece(*graph.VertexOfId(plan.ece_ids[i]));
      const auto& b = graph.ece(*graph.VertexOfId(plan.ece_ids[i + 1]));
      line(a.obb.center(), b.obb.center(), {255, 255, 255}, 2);
    }
    const auto& goal = graph.ece(*graph.VertexOfId(plan.ece_ids.back()));
    box(goal.obb, KindColor(goal.kind), 3);
  }
  cv::Point hand;
  if (pixel(result.X_WH.translation(), &hand)) cv::circle(image, hand, 5, {255, 255, 255}, 2);

  io::RgbImage rgb;
  rgb.width = image.cols;
  rgb.height = image.rows;
  rgb.rgb.resize(3 * static_cast<size_t>(image.cols) * image.rows);
  cv::Mat rgb_view(image.rows, image.cols, CV_8UC3, rgb.rgb.data());
  // Same size and type: cvtColor writes into rgb.rgb through the view, no reallocation.
  cv::cvtColor(image, rgb_view, cv::COLOR_BGR2RGB);
  io::WritePngRgb(path, rgb);
}

}  // namespace ecgrasp::pipeline
