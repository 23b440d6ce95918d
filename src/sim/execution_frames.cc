// Pictures of a simulated execution: the scene camera's view with the robot added.
#include "ecgrasp/sim/execution_frames.h"

#include "draw/draw_backend.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include "ecgrasp/scene/renderer.h"

namespace ecgrasp::sim {

io::RgbImage DrawExecutionFrame(const scene::Scene& scene, const World& world,
                                const std::string& caption) {
  return draw::internal::LoadDrawBackend().draw_execution_frame(scene, world, caption);
}

FrameRecorder::FrameRecorder(scene::Scene scene, std::string dir, std::string prefix)
    : scene_(std::move(scene)), dir_(std::move(dir)), prefix_(std::move(prefix)) {
  std::error_code error;
  std::filesystem::create_directories(dir_, error);
  if (!std::filesystem::is_directory(dir_)) {
    throw std::runtime_error(dir_ + ": cannot create the frames directory" +
                             (error ? ": " + error.message() : std::string()));
  }
}

void FrameRecorder::Record(const World& world, double time_s, const std::string& mode) {
  char number[16];
  std::snprintf(number, sizeof(number), "%04d", static_cast<int>(paths_.size()));
  const std::string path = (std::filesystem::path(dir_) / (prefix_ + number + ".png")).string();
  char time[32];
  std::snprintf(time, sizeof(time), "t = %.1f s  ", time_s);
  io::WritePngRgb(path, DrawExecutionFrame(scene_, world, time + mode));
  paths_.push_back(path);
}

std::function<void(const World&, double, const std::string&)> FrameRecorder::AsCallback() {
  return [this](const World& world, double time_s, const std::string& mode) {
    Record(world, time_s, mode);
  };
}

}  // namespace ecgrasp::sim
