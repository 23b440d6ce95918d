#pragma once

#include <string>

#include "ecgrasp/pipeline/plan_from_depth.h"

namespace ecgrasp::pipeline {

struct OverlayOptions {
  /// Every ECE drawn in its kind's colour; by default those on no plan are faint (30 %).
  bool all_eces = false;
};

/// Draws the paper's Figs. 4–7 in one image and writes it as PNG: depth colourized, planar
/// segments tinted, concave edges blue and convex edges red, rejected shadow edges dimmed grey,
/// the ECEs of the plans projected as wireframes in their kind's colour (the others faint, or
/// as bright with options.all_eces), plans as white lines joining consecutive ECE centres, each
/// plan's final grasp box drawn thick (surface orange, edge cyan, wall purple) with the numbers
/// of the plans ending there (from 1, as ecgrasp-plan lists them), the hand pose as a circle and
/// a legend in the top left corner. QVGA and smaller images are drawn at twice their size.
/// @throws std::runtime_error naming the path if it cannot be written.
void WriteOverlay(const PlanInputs& inputs, const PlanResult& result, const std::string& path,
                  const OverlayOptions& options = {});

}  // namespace ecgrasp::pipeline
