// Organized PCD files (pipeline::LoadPlanInputsFromCloud, through PCL's PCDReader in the
// libecgrasp_pcd module), with a fixed object box one metre in front of the camera.
#include "ecgrasp/pipeline/plan_from_depth.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string object = [] {
    const std::string path = "/tmp/ecgrasp_fuzz_" + std::to_string(::getpid()) + "_object.json";
    std::ofstream(path) << R"({"frame": "camera", "center": [0, 0, 1], )"
                        << R"("rotation_quat_wxyz": [1, 0, 0, 0], "extents_m": [0.1, 0.1, 0.1]})";
    return path;
  }();
  const std::string path = ecgrasp::fuzz::WriteInput(data, size, ".pcd");
  ecgrasp::fuzz::ExpectOnlyDocumentedErrors([&] {
    ecgrasp::pipeline::LoadPlanInputsFromCloud(path, std::nullopt, object, std::nullopt);
  });
  return 0;
}
