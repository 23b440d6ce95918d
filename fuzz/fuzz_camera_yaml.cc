// A ROS camera_info YAML (io::ParseCameraInfoYaml).
#include "ecgrasp/io/camera_file.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ecgrasp::fuzz::ExpectOnlyDocumentedErrors(
      [&] { ecgrasp::io::ParseCameraInfoYaml(ecgrasp::fuzz::Text(data, size), "camera.yaml"); });
  return 0;
}
