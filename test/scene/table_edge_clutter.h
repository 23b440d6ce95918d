#pragma once

// The clutter of issue 16's tests: table_edge with a 12 cm box beside the object on the table,
// and optionally a 3 cm "keyboard", neither of which the object can be pushed up onto.

#include <string>

#include <Eigen/Geometry>

#include "ecgrasp/scene/scene.h"

namespace ecgrasp::test {

inline constexpr double kTableEdgeTop = 0.72;  // table_edge's table top [m]
inline constexpr double kClutterBoxTop = kTableEdgeTop + 0.12;
inline constexpr double kKeyboardTop = kTableEdgeTop + 0.03;

/// A box (label "clutter") of full sizes `extents` centred at `center`, added to *s.
inline void AddClutterBox(scene::Scene* s, const std::string& name, const Eigen::Vector3d& center,
                          const Eigen::Vector3d& extents) {
  scene::Primitive box;
  box.name = name;
  box.label = "clutter";
  box.X_WP.translation() = center;
  box.extents_m = extents;
  s->primitives.push_back(box);
}

/// table_edge with a 12 cm box at (0.62, 0) on the table (its top at kClutterBoxTop) and, with
/// `keyboard`, a 16 × 42 × 3 cm keyboard at (0.62, 0.3) (its top at kKeyboardTop).
inline scene::Scene TableEdgeWithClutter(bool keyboard) {
  scene::Scene s =
      scene::ReadSceneFile(std::string(ECGRASP_DATA_DIR) + "/scenes/table_edge/scene.json");
  AddClutterBox(&s, "box", {0.62, 0.0, kTableEdgeTop + 0.06}, Eigen::Vector3d(0.12, 0.12, 0.12));
  if (keyboard) {
    AddClutterBox(&s, "keyboard", {0.62, 0.3, kTableEdgeTop + 0.015},
                  Eigen::Vector3d(0.16, 0.42, 0.03));
  }
  return s;
}

}  // namespace ecgrasp::test
