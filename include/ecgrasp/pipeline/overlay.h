#pragma once

#include <string>

#include "ecgrasp/pipeline/plan_from_depth.h"

namespace ecgrasp::pipeline {

/// Draws the paper's Figs. 4–7 in one image and writes it as PNG: depth colourized, planar
/// segments tinted, concave edges blue and convex edges red, rejected shadow edges dimmed grey,
/// every ECE's obb projected as a wireframe in its kind's colour, plans as lines joining
/// consecutive ECE centres, and each plan's final grasp box drawn thick (surface orange, edge
/// cyan, wall purple). @throws std::runtime_error naming the path if it cannot be written.
void WriteOverlay(const PlanInputs& inputs, const PlanResult& result, const std::string& path);

}  // namespace ecgrasp::pipeline
