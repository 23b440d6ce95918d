#include "ecgrasp/core/camera.h"

#include <cmath>

namespace ecgrasp::core {

bool CameraIntrinsics::IsValid(std::string* error) const {
  auto fail = [error](const char* what) {
    if (error != nullptr) *error = what;
    return false;
  };
  if (width <= 0 || height <= 0) return fail("width and height must be positive");
  if (width > kMaxSide_px || height > kMaxSide_px) {
    return fail("width and height must be at most 8192");
  }
  if (static_cast<long long>(width) * height > kMaxPixels) {
    return fail("width x height must be at most 4096 x 4096 pixels");
  }
  if (!(std::isfinite(fx) && fx > 0.0 && fx <= 1e6)) return fail("fx must be in (0, 1e6] px");
  if (!(std::isfinite(fy) && fy > 0.0 && fy <= 1e6)) return fail("fy must be in (0, 1e6] px");
  if (!(std::isfinite(cx) && std::abs(cx - 0.5 * width) <= 1.5 * width)) {
    return fail("cx must be within one image width of the image");
  }
  if (!(std::isfinite(cy) && std::abs(cy - 0.5 * height) <= 1.5 * height)) {
    return fail("cy must be within one image height of the image");
  }
  if (!(std::isfinite(depth_scale) && depth_scale > 0.0 && depth_scale <= 10.0)) {
    return fail("depth_scale must be in (0, 10] m per unit");
  }
  return true;
}

}  // namespace ecgrasp::core
