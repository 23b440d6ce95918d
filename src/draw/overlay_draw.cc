// The overlay's drawing (pipeline::WriteOverlay), in ecgrasp's OpenCV module.
#include "draw/draw_backend.h"
#include "ecgrasp/io/png_image.h"
#include "ecgrasp/pipeline/overlay.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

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

// The colours' meanings, top left on a darkened panel.
void DrawLegend(cv::Mat* image) {
  struct Entry {
    const char* text;
    cv::Scalar color;
    bool box;  // a box swatch, else a line
  };
  const Entry entries[] = {
      {"positioning", KindColor(ece::EceKind::kPositioning), true},
      {"caging", KindColor(ece::EceKind::kCaging), true},
      {"sliding", KindColor(ece::EceKind::kSliding), true},
      {"surface grasp", KindColor(ece::EceKind::kSurfaceGrasp), true},
      {"wall grasp", KindColor(ece::EceKind::kWallGrasp), true},
      {"edge grasp", KindColor(ece::EceKind::kEdgeGrasp), true},
      {"concave edge", {255, 60, 0}, false},
      {"convex edge", {0, 0, 255}, false},
      {"rejected (shadow)", {110, 110, 110}, false},
      {"plan (number)", {255, 255, 255}, false},
  };
  const int row = 14, pad = 4, swatch = 16;
  const int n = static_cast<int>(sizeof entries / sizeof entries[0]);
  const cv::Rect panel(pad, pad, 150, n * row + 2 * pad);
  if (panel.br().x > image->cols || panel.br().y > image->rows) return;
  cv::Mat region = (*image)(panel);
  region *= 0.35;
  for (int i = 0; i < n; ++i) {
    const int y = pad + pad + i * row + row / 2;
    const cv::Point a(2 * pad, y), b(2 * pad + swatch, y);
    if (entries[i].box) {
      cv::rectangle(*image, a - cv::Point(0, 4), b + cv::Point(0, 4), entries[i].color, 1);
    } else {
      cv::line(*image, a, b, entries[i].color, 2);
    }
    cv::putText(*image, entries[i].text, b + cv::Point(pad, 4), cv::FONT_HERSHEY_SIMPLEX, 0.38,
                {235, 235, 235}, 1, cv::LINE_AA);
  }
}

}  // namespace

void WriteOverlayDrawn(const PlanInputs& inputs, const PlanResult& result, const std::string& path,
                       const OverlayOptions& options) {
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
  cv::Mat* canvas = &image;  // where line and box draw
  auto line = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const cv::Scalar& color,
                  int thickness) {
    cv::Point pa, pb;
    if (pixel(a, &pa) && pixel(b, &pb)) cv::line(*canvas, pa, pb, color, thickness, cv::LINE_AA);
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
  // ECEs: those on a plan in their kind's colour; the others faint (30 %) unless all_eces.
  const auto& graph = result.planner.graph;
  std::set<int> on_plan;
  for (const planning::Plan& plan : result.planner.search.plans) {
    on_plan.insert(plan.ece_ids.begin(), plan.ece_ids.end());
  }
  {
    cv::Mat faint = image.clone();
    bool any_faint = false;
    canvas = &faint;
    for (const ece::Ece& e : result.eces) {
      if (options.all_eces || on_plan.count(e.id) != 0) continue;
      box(e.obb, KindColor(e.kind), 1);
      any_faint = true;
    }
    canvas = &image;
    if (any_faint) cv::addWeighted(faint, 0.3, image, 0.7, 0.0, image);
  }
  for (const ece::Ece& e : result.eces) {
    if (options.all_eces || on_plan.count(e.id) != 0) box(e.obb, KindColor(e.kind), 1);
  }
  // Plans: white lines joining their ECEs' centres, the final grasp thick, and the numbers of
  // the plans ending there (as ecgrasp-plan lists them, from 1).
  std::map<int, std::string> numbers_at_goal;
  const auto& plans = result.planner.search.plans;
  for (size_t p = 0; p < plans.size(); ++p) {
    const planning::Plan& plan = plans[p];
    for (size_t i = 0; i + 1 < plan.ece_ids.size(); ++i) {
      const auto& a = graph.ece(*graph.VertexOfId(plan.ece_ids[i]));
      const auto& b = graph.ece(*graph.VertexOfId(plan.ece_ids[i + 1]));
      line(a.obb.center(), b.obb.center(), {255, 255, 255}, 2);
    }
    const auto& goal = graph.ece(*graph.VertexOfId(plan.ece_ids.back()));
    box(goal.obb, KindColor(goal.kind), 3);
    std::string& label = numbers_at_goal[goal.id];
    label += (label.empty() ? "" : ",") + std::to_string(p + 1);
  }
  const double font_scale = 0.4 * scale;
  for (const auto& [id, label] : numbers_at_goal) {
    cv::Point at;
    if (!pixel(graph.ece(*graph.VertexOfId(id)).obb.center(), &at)) continue;
    at += cv::Point(6 * scale, -4 * scale);
    int baseline = 0;
    const cv::Size size =
        cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, font_scale, 3 * scale, &baseline);
    at.x = std::clamp(at.x, 2, std::max(2, image.cols - size.width - 2));  // inside the image
    at.y = std::clamp(at.y, size.height + 2, std::max(size.height + 2, image.rows - baseline - 2));
    cv::putText(image, label, at, cv::FONT_HERSHEY_SIMPLEX, font_scale, {0, 0, 0}, 3 * scale,
                cv::LINE_AA);
    cv::putText(image, label, at, cv::FONT_HERSHEY_SIMPLEX, font_scale, {255, 255, 255}, scale,
                cv::LINE_AA);
  }
  cv::Point hand;
  if (pixel(result.X_WH.translation(), &hand)) cv::circle(image, hand, 5, {255, 255, 255}, 2);
  DrawLegend(&image);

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
