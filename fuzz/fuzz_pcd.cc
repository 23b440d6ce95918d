// Organized PCD files (pipeline::LoadPlanInputsFromCloud, through PCL's PCDReader in the
// libecgrasp_pcd module), with a fixed object box one metre in front of the camera.
#include "ecgrasp/pipeline/plan_from_depth.h"
#include "fuzz_common.h"

namespace {

const std::string& ObjectFile() {
  static const std::string path = [] {
    const std::string p = "/tmp/ecgrasp_fuzz_" + std::to_string(::getpid()) + "_object.json";
    std::ofstream(p) << R"({"frame": "camera", "center": [0, 0, 1], )"
                     << R"("rotation_quat_wxyz": [1, 0, 0, 0], "extents_m": [0.1, 0.1, 0.1]})";
    return p;
  }();
  return path;
}

}  // namespace

// The PCD module (PCL's io and its ~60 libraries, under ASan) is loaded here, not in the first
// input's one-second budget.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const std::string path = "/tmp/ecgrasp_fuzz_" + std::to_string(::getpid()) + "_init.pcd";
  std::ofstream(path) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                         "WIDTH 2\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\nDATA ascii\n"
                         "0 0 1\n0 0 1\n0 0 1\n0 0 1\n";
  ecgrasp::fuzz::ExpectOnlyDocumentedErrors([&] {
    ecgrasp::pipeline::LoadPlanInputsFromCloud(path, std::nullopt, ObjectFile(), std::nullopt);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& object = ObjectFile();
  const std::string path = ecgrasp::fuzz::WriteInput(data, size, ".pcd");
  ecgrasp::fuzz::ExpectOnlyDocumentedErrors([&] {
    ecgrasp::pipeline::LoadPlanInputsFromCloud(path, std::nullopt, object, std::nullopt);
  });
  return 0;
}
