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
  // In double, then rounded once: the metres a depth PNG read from a file gives, to the bit
  // (the pipeline's results, and a simulation's contacts, depend on the last bits).
  const double scale = intrinsics.depth_scale;
  for (size_t i = 0; i < units.size(); ++i) {
    image.depth_m[i] = units[i] == 0 ? std::numeric_limits<float>::quiet_NaN()
                                     : static_cast<float>(units[i] * scale);
  }
  return image;
}

}  // namespace ecgrasp::perception
