#include "ecgrasp/perception/depth_image.h"

#include <limits>
#include <string>

#include "ecgrasp/core/check.h"

namespace ecgrasp::perception {

DepthImage DepthImage::FromUnits(const core::CameraIntrinsics& intrinsics,
                                 const std::vector<std::uint16_t>& units) {
  std::string error;
  ECGRASP_THROW_UNLESS(intrinsics.IsValid(&error), "DepthImage: " << error);
  ECGRASP_THROW_UNLESS(units.size() == static_cast<size_t>(intrinsics.width) * intrinsics.height,
                       "DepthImage: " << units.size() << " pixels for a " << intrinsics.width << "x"
                                      << intrinsics.height << " camera");
  DepthImage image;
  image.intrinsics = intrinsics;
  image.depth_m.resize(units.size());
  const float scale = static_cast<float>(intrinsics.depth_scale);
  for (size_t i = 0; i < units.size(); ++i) {
    image.depth_m[i] = units[i] == 0 ? std::numeric_limits<float>::quiet_NaN()
                                     : static_cast<float>(units[i]) * scale;
  }
  return image;
}

}  // namespace ecgrasp::perception
