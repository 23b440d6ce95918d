// object.json (io::ParseObjectFile) and a hand pose file (io::ParsePose).
#include "ecgrasp/io/camera_file.h"
#include "ecgrasp/io/plan_file.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = ecgrasp::fuzz::Text(data, size);
  ecgrasp::fuzz::ExpectOnlyDocumentedErrors(
      [&] { ecgrasp::io::ParseObjectFile(text, "object.json"); });
  ecgrasp::fuzz::ExpectOnlyDocumentedErrors([&] { ecgrasp::io::ParsePose(text, "pose.json"); });
  return 0;
}
