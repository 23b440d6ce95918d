#include "ecgrasp/scene/render_outputs.h"

#include <chrono>
#include <filesystem>

#include "ecgrasp/io/camera_file.h"
#include "ecgrasp/io/plan_file.h"
#include "ecgrasp/io/png_image.h"

namespace ecgrasp::scene {

io::CameraFile CameraFileOf(const Scene& scene) {
  return {scene.camera.intrinsics, scene.camera.X_WC};
}

io::ObjectFile ObjectFileOf(const Scene& scene) {
  return {"world", scene.object.X_WO, scene.object.extents_m};
}

RenderSummary RenderToDirectory(const Scene& scene, const std::string& out_dir) {
  std::error_code error;
  std::filesystem::create_directories(out_dir, error);
  if (error) throw std::runtime_error(out_dir + ": cannot create directory: " + error.message());

  RenderSummary summary;
  auto t0 = std::chrono::steady_clock::now();
  const RenderedFrame frame = Render(scene);
  auto t1 = std::chrono::steady_clock::now();
  const GroundTruth truth = ComputeGroundTruth(scene, frame);
  auto t2 = std::chrono::steady_clock::now();
  summary.render_time_s = std::chrono::duration<double>(t1 - t0).count();
  summary.ground_truth_time_s = std::chrono::duration<double>(t2 - t1).count();

  const std::string dir = out_dir + "/";
  io::WritePng16(dir + "depth.png", {frame.width(), frame.height(), frame.depth});
  io::WritePng16(dir + "labels.png", {frame.width(), frame.height(), frame.labels});
  io::WritePng8(dir + "boundaries.png", {frame.width(), frame.height(), frame.boundaries});
  io::WriteTextFile(dir + "camera.json", io::FormatCameraFile(CameraFileOf(scene)));
  io::WriteTextFile(dir + "object.json", io::FormatObjectFile(ObjectFileOf(scene)));
  io::WriteTextFile(dir + "ground_truth.json", FormatGroundTruth(scene, truth));
  io::WriteTextFile(dir + "robot_base.json", io::FormatPoseFile(scene.X_WRobotBase));

  const auto object_label = static_cast<std::uint16_t>(scene.primitives.size() + 1);
  for (size_t i = 0; i < frame.depth.size(); ++i) {
    summary.valid_pixels += frame.depth[i] != 0;
    summary.object_pixels += frame.labels[i] == object_label;
  }
  summary.faces = static_cast<int>(truth.faces.size());
  for (const GroundTruthEdge& e : truth.edges) {
    (e.type == EdgeType::kConcave ? summary.concave_edges : summary.convex_edges)++;
  }
  return summary;
}

}  // namespace ecgrasp::scene
