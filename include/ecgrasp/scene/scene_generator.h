#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ecgrasp/core/camera.h"
#include "ecgrasp/scene/scene.h"

namespace ecgrasp::scene {

/// The indoor scene families of the paper's clutter evaluation (Eppner & Brock 2015, Sec. V-A:
/// "office desks, book shelves, and kitchen environments").
enum class ClutterSceneKind { kOfficeDesk, kBookshelf, kKitchenCounter };

/// The scene-name prefix: "desk", "shelf", "kitchen".
/// @throws std::invalid_argument for a value outside the enum.
std::string ToString(ClutterSceneKind kind);

/// Parameters of GenerateClutterScene. Lengths in metres, angles in radians, masses in kg.
struct SceneGeneratorOptions {
  /// Clutter items tried on every support surface (desk top, shelf board, counter top, side
  /// table); an item that finds no free spot is left out. Shelf boards also get rows of books.
  int min_items_per_support = 2;
  int max_items_per_support = 6;

  /// The target box. Its x extent (length) is drawn in [min_object_extent_m,
  /// max_object_length_m], its y extent (width) in [min_object_extent_m,
  /// min(length, max_object_width_m)], its z extent in [min_object_extent_m,
  /// max_object_height_m].
  double min_object_extent_m = 0.04;
  double max_object_length_m = 0.25;
  double max_object_width_m = 0.12;
  double max_object_height_m = 0.12;
  /// Mass = density × volume, clamped to [min_object_mass_kg, max_object_mass_kg].
  double object_density_kg_per_m3 = 300.0;
  double min_object_mass_kg = 0.02;
  double max_object_mass_kg = 1.0;
  double object_friction = 0.5;
  /// The target goes only on supports whose top face is at most this high [m] (within the
  /// reach of a WAM on its base); the floor is never a support.
  double max_support_height_m = 1.5;
  /// Horizontal free space kept between the target box and every other primitive's bounding
  /// box [m].
  double object_clearance_m = 0.01;
  /// Chance that the target is placed parallel to, and close to, the convex front edge of its
  /// support (its side face 0.5–4 cm from the edge), or to a wall standing on the support's
  /// border (a gap of clearance + 1–4 cm); otherwise it goes anywhere free on the support.
  double near_edge_probability = 0.25;
  double near_wall_probability = 0.25;

  /// The camera looks at (a point within a few cm of) the object center from this distance
  /// [m], with the line of sight this far below horizontal [rad] (30°–70°), from an azimuth
  /// within ±max_camera_azimuth_rad of the supports' front normal (the robot side).
  double min_camera_distance_m = 0.8;
  double max_camera_distance_m = 1.8;
  double min_camera_depression_rad = 0.5235987755982988;  // 30°
  double max_camera_depression_rad = 1.2217304763960306;  // 70°
  double max_camera_azimuth_rad = 1.0471975511965976;     // 60°
  /// The camera keeps this distance from every primitive's bounding box [m].
  double camera_clearance_m = 0.25;
  /// Every corner of the object projects at least this far inside the image [px].
  double image_margin_px = 5.0;
  /// Asus Xtion Live at QVGA (the paper's sensor, Sec. V-B).
  core::CameraIntrinsics intrinsics{320, 240, 285.2, 285.2, 159.5, 119.5, 0.001};
  SensorModel sensor;

  /// Object placements tried per furniture layout, and camera poses tried per placement (a
  /// camera pose is kept only if the object's top face is in plain view and in the image).
  int max_object_attempts = 300;
  int max_camera_attempts = 100;

  /// Every field in range (counts positive and ordered, sizes positive and ordered,
  /// probabilities in [0, 1] with a sum <= 1, angles in (0, π/2), valid intrinsics and
  /// sensor); otherwise *error (if given) names the field.
  bool IsValid(std::string* error = nullptr) const;
};

/// A random, cluttered indoor scene of primitives (boxes, cylinders, the floor plane):
/// - kOfficeDesk: a desk (legs or side panels, maybe a drawer pedestal) before a wall (touching
///   it or not), maybe a side table and a wall shelf; monitors, keyboards, mugs, book stacks,
///   boxes, lamps, papers on top;
/// - kBookshelf: one or two bookshelf units (side panels, back panel, boards), maybe before a
///   wall; rows of standing books, book stacks, boxes, vases on the boards;
/// - kKitchenCounter: a counter top overhanging its base cabinets, a backsplash wall, maybe
///   upper cabinets, a fridge and a side wall; cans, bottles, cereal boxes, jars, a kettle, a
///   microwave, a cutting board on top.
/// Clutter is placed anywhere, against walls and along front edges. Then a target box is put
/// on a free part of a support top face (bottom face on the face, footprint inside it,
/// clearance to every other primitive), so CheckStaticStability(scene) is "". The robot base
/// (a box labelled robot_base, 0.30 × 0.40 m, X_WRobotBase at the center of its top face, its
/// x axis toward the object) stands on the floor at the origin of W where a WAM on it reaches
/// the object: 0.45–0.70 m from it horizontally, on the supports' front side, its top 0–20 cm
/// below the object's support (at least 0.3 m high), nothing above its footprint up to 2.5 m;
/// the whole layout has a random yaw about W.z. The camera (options.intrinsics, options.sensor)
/// sees the object's top face from above. scene.name is "<ToString(kind)>_<seed>", scene.seed =
/// seed.
///
/// Deterministic: every random choice comes from one std::mt19937_64 seeded with `seed`,
/// through arithmetic fixed by the standard, so a seed gives the same scene on every platform.
/// @throws std::invalid_argument on invalid options or an unknown kind.
/// @throws std::runtime_error when no placement with a clear camera view was found within the
/// attempt limits (not seen with the default options).
Scene GenerateClutterScene(ClutterSceneKind kind, std::uint64_t seed,
                           const SceneGeneratorOptions& options = {});

/// `count` scenes cycling desk, shelf, kitchen; scene i has the seed SplitMix64(seed + i) and
/// the name "<kind>_<iii>" (desk_000, shelf_001, kitchen_002, ...).
/// @throws std::invalid_argument if count < 0 or count > 100000, or on invalid options.
std::vector<Scene> GenerateClutterScenes(int count, std::uint64_t seed,
                                         const SceneGeneratorOptions& options = {});

/// Scene `index` of GenerateClutterScenes(count, seed, options) for any count > index, alone
/// (so that a caller can write each scene as it is made). @throws as GenerateClutterScenes
/// when index < 0 or index >= 100000.
Scene GenerateClutterSceneAt(int index, std::uint64_t seed,
                             const SceneGeneratorOptions& options = {});

}  // namespace ecgrasp::scene
