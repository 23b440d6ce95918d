#include "ecgrasp/pipeline/overlay.h"

#include "draw/draw_backend.h"

namespace ecgrasp::pipeline {

void WriteOverlay(const PlanInputs& inputs, const PlanResult& result, const std::string& path,
                  const OverlayOptions& options) {
  draw::internal::LoadDrawBackend().write_overlay(inputs, result, path, options);
}

}  // namespace ecgrasp::pipeline
