#pragma once

#include <functional>
#include <string>
#include <vector>

#include "ecgrasp/io/png_image.h"
#include "ecgrasp/scene/scene.h"
#include "ecgrasp/sim/world.h"

namespace ecgrasp::sim {

/// The world now, as the scene's camera sees it (scene::RenderSurfaces, no sensor model): the
/// scene's primitives in grey tones (tables brown), the robot's collision shapes blue (the hand
/// lighter), the object orange at its simulated pose, each surface shaded by how squarely it
/// faces the camera; the last step's contact points on top as dots (red hand–object, magenta
/// hand–environment, yellow arm–environment, green object–environment), and `caption` in the
/// top left corner.
io::RgbImage DrawExecutionFrame(const scene::Scene& scene, const World& world,
                                const std::string& caption);

/// Writes the frames of an execution (ExecutionOptions::on_frame) as
/// <dir>/<prefix>0000.png, 0001, ..., captioned with the time and the mode.
class FrameRecorder {
 public:
  /// Creates `dir` if needed. @throws std::runtime_error naming it if it cannot be created or
  /// is not a directory.
  FrameRecorder(scene::Scene scene, std::string dir, std::string prefix);

  /// Draws and writes one frame. @throws std::runtime_error naming the file it cannot write.
  void Record(const World& world, double time_s, const std::string& mode);
  /// Record as an ExecutionOptions::on_frame; the recorder must outlive the run.
  std::function<void(const World&, double, const std::string&)> AsCallback();

  const std::vector<std::string>& paths() const { return paths_; }

 private:
  scene::Scene scene_;
  std::string dir_;
  std::string prefix_;
  std::vector<std::string> paths_;
};

}  // namespace ecgrasp::sim
