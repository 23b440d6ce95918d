#pragma once

// ecgrasp's OpenCV module, libecgrasp_draw.so: the overlay (pipeline::WriteOverlay), the
// execution frames (sim::DrawExecutionFrame) and TIFF/EXR depth images, loaded the first time
// one of them is used. OpenCV's core pulls in X11, GLX, LAPACK, gfortran and TBB, whose binding
// cost every process about 6 ms at start; planning from a PNG needs none of it.

#include <cstdint>
#include <string>
#include <vector>

#include "ecgrasp/io/png_image.h"
#include "ecgrasp/pipeline/overlay.h"
#include "ecgrasp/pipeline/plan_from_depth.h"
#include "ecgrasp/scene/scene.h"
#include "ecgrasp/sim/world.h"

namespace ecgrasp::draw::internal {

/// A depth image read by OpenCV (TIFF, EXR): one of u16 / f32 filled, row-major; `error` set
/// instead when OpenCV cannot read it ("" when read, even if not a depth image).
struct CvImage {
  int width = 0;
  int height = 0;
  int channels = 0;
  bool sixteen_bit = false;
  bool float_metres = false;
  bool empty = true;
  std::vector<std::uint16_t> u16;
  std::vector<float> f32;
  std::string error;
};

/// The module's functions (entry: ecgrasp_draw_backend).
struct DrawBackend {
  void (*write_overlay)(const pipeline::PlanInputs& inputs, const pipeline::PlanResult& result,
                        const std::string& path, const pipeline::OverlayOptions& options);
  io::RgbImage (*draw_execution_frame)(const scene::Scene& scene, const sim::World& world,
                                       const std::string& caption);
  /// cv::imread (imgcodecs loaded by the module on first use) of a depth image. @throws
  /// std::runtime_error naming the path when imgcodecs cannot be loaded.
  CvImage (*read_image)(const std::string& path);
};

/// The module, loaded once. @throws std::runtime_error saying what it needs when it cannot be
/// loaded (ECGRASP_DRAW_MODULE overrides its path).
const DrawBackend& LoadDrawBackend();

}  // namespace ecgrasp::draw::internal

namespace ecgrasp::pipeline {
/// In the module: the overlay drawn and written.
void WriteOverlayDrawn(const PlanInputs& inputs, const PlanResult& result, const std::string& path,
                       const OverlayOptions& options);
}  // namespace ecgrasp::pipeline

namespace ecgrasp::sim {
/// In the module: the frame drawn.
io::RgbImage DrawExecutionFrameDrawn(const scene::Scene& scene, const World& world,
                                     const std::string& caption);
}  // namespace ecgrasp::sim
