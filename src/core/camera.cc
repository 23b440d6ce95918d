#include "ecgrasp/core/camera.h"

#include <cmath>

namespace ecgrasp::core {

bool CameraIntrinsics::IsValid(std::string* error) const {
  auto fail = [error](const char* what) {
    if (error != nullptr) *error = what;
    return false;
  };
  if (width <= 0 || height <= 0) return fail("width and height must be positive");
  if (width > 16384 || height > 16384) return fail("width and height must be at most 16384");
  if (!(std::isfinite(fx) && fx > 0.0)) return fail("fx must be finite and positive");
  if (!(std::isfinite(fy) && fy > 0.0)) return fail("fy must be finite and positive");
  if (!std::isfinite(cx)) return fail("cx must be finite");
  if (!std::isfinite(cy)) return fail("cy must be finite");
  if (!(std::isfinite(depth_scale) && depth_scale > 0.0)) {
    return fail("depth_scale must be finite and positive");
  }
  return true;
}

}  // namespace ecgrasp::core
