// The whole pipeline (pipeline::PlanFromDepth: perception, ECEs, graph, plans) on a small
// fuzzed depth image: 48 x 36 pixels of 16-bit depth in millimetres after an 8-byte head that
// places the object box (pixel, depth, size) and tilts the camera. A 48 x 36 frame keeps every
// input well under libFuzzer's one-second timeout.
#include <cmath>
#include <vector>

#include "ecgrasp/pipeline/plan_from_depth.h"
#include "fuzz_common.h"

namespace {

constexpr int kWidth = 48, kHeight = 36;
constexpr std::size_t kHead = 8;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto byte = [&](std::size_t i) -> unsigned { return i < size ? data[i] : 0u; };
  ecgrasp::core::CameraIntrinsics k;
  k.width = kWidth;
  k.height = kHeight;
  k.fx = k.fy = 42.8;  // the QVGA Kinect's 58° horizontal field of view
  k.cx = 0.5 * (kWidth - 1);
  k.cy = 0.5 * (kHeight - 1);
  k.depth_scale = 0.001;
  std::vector<std::uint16_t> units(static_cast<std::size_t>(kWidth) * kHeight, 0);
  for (std::size_t i = 0; i < units.size(); ++i) {
    units[i] = static_cast<std::uint16_t>(byte(kHead + 2 * i) | (byte(kHead + 2 * i + 1) << 8));
  }
  ecgrasp::pipeline::PlanInputs inputs;
  inputs.depth = ecgrasp::perception::DepthImage::FromUnits(k, units);
  bool any_valid = false;
  for (float z : inputs.depth.depth_m) any_valid = any_valid || std::isfinite(z);
  if (!any_valid) return 0;  // LoadPlanInputs refuses such an image
  // The box: at pixel (u, v), 0.3–2.85 m deep, 2–27.5 cm a side, in the camera frame.
  const double u = byte(0) % kWidth, v = byte(1) % kHeight;
  const double z = 0.3 + 0.01 * byte(2);
  const double side = 0.02 + 0.001 * byte(3);
  inputs.object_in_camera_frame = true;
  inputs.object =
      ecgrasp::core::Obb(Eigen::Vector3d((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z),
                         Eigen::Matrix3d::Identity(), Eigen::Vector3d::Constant(0.5 * side));
  // Half of the inputs with a camera pose: looking down at the world's z = 0 from 1.2 m, tilted
  // by 0–90° about the camera's x axis.
  if (byte(4) % 2 == 1) {
    const double tilt = (byte(5) / 255.0) * 1.5707963;
    Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
    X_WC.linear() = (Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()) *
                     Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
    X_WC.translation() = Eigen::Vector3d(0, 0, 1.2);
    inputs.X_WC = X_WC;
  }
  ecgrasp::fuzz::ExpectOnlyDocumentedErrors([&] { ecgrasp::pipeline::PlanFromDepth(inputs); });
  return 0;
}
