// URDF loading (robot::RobotModel::FromUrdfString, through urdfdom), the WAM's chain names.
#include "ecgrasp/robot/robot_model.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ecgrasp::fuzz::ExpectOnlyDocumentedErrors([&] {
    ecgrasp::robot::RobotModel::FromUrdfString(ecgrasp::fuzz::Text(data, size), "wam_base",
                                               "bh_palm", "robot.urdf");
  });
  return 0;
}
