#include "core/module_loader.h"
#include "draw/draw_backend.h"

namespace ecgrasp::draw::internal {

const DrawBackend& LoadDrawBackend() {
  return core::internal::LoadBackendModule<DrawBackend>(
      "libecgrasp_draw.so", "ecgrasp_draw_backend", "ECGRASP_DRAW_MODULE",
      "drawing overlays and execution frames and reading TIFF or EXR depth images need "
      "ecgrasp's OpenCV module (libecgrasp_draw.so, built with OpenCV's core and imgproc)");
}

}  // namespace ecgrasp::draw::internal
