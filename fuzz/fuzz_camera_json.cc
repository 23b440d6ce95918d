// camera.json (io::ParseCameraFile).
#include "ecgrasp/io/camera_file.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ecgrasp::fuzz::ExpectOnlyDocumentedErrors(
      [&] { ecgrasp::io::ParseCameraFile(ecgrasp::fuzz::Text(data, size), "camera.json"); });
  return 0;
}
