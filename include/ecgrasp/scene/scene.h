#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ecgrasp/core/camera.h"

namespace ecgrasp::scene {

enum class PrimitiveType { kBox, kCylinder, kPlane };

/// JSON name: "box", "cylinder", "plane".
std::string ToString(PrimitiveType type);

/// A static piece of the world. Its frame P has the pose X_WP; the shape is centred on P:
/// - box: full sizes `extents_m` along P's axes;
/// - cylinder: axis P.z, `radius_m`, full `length_m`;
/// - plane: the plane z = 0 of P with normal +P.z, a rectangle of full sizes
///   `extents_m.x() × extents_m.y()`, or unbounded where a size is 0.
struct Primitive {
  std::string name;   ///< unique in the scene
  std::string label;  ///< semantic class: table, wall, shelf, floor, curtain, clutter, robot_base…
  PrimitiveType type = PrimitiveType::kBox;
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  Eigen::Vector3d extents_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
  double length_m = 0.0;
  double friction = 0.5;  ///< Coulomb coefficient (Bullet multiplies the two bodies')
};

/// The box to grasp. Frame O at its center, full sizes along O's axes.
struct TargetObject {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  Eigen::Vector3d extents_m = Eigen::Vector3d::Zero();
  double mass_kg = 0.1;
  double friction = 0.5;
};

/// Structured-light depth sensor model of a Kinect / Xtion class camera. Each term can be
/// switched off; `ideal` switches all of them off (pure ray-cast geometry).
struct SensorModel {
  bool ideal = false;
  /// Projector offset from the IR camera along camera +x [m]; surface points the projector
  /// cannot see come back invalid (Kinect v1 / Xtion: 7.5 cm, Khoshelham & Elberink 2012).
  bool projector_shadows = true;
  double baseline_m = 0.075;
  /// Axial noise σ_z(z, θ) = a + b (z − c)² + d / √z · θ² / (π/2 − θ)² [m] (Nguyen, Izadi,
  /// Lovell 2012, eq. 1 and Fig. 6: a = 0.0012, b = 0.0019, c = 0.4 m, d = 0.0001).
  bool axial_noise = true;
  double noise_a_m = 0.0012;
  double noise_b_per_m = 0.0019;
  double noise_c_m = 0.4;
  double noise_d_m = 0.0001;
  /// Disparity quantisation: disparity f·b/z rounded to 1/subpixel_steps px at the native
  /// focal length (Kinect v1: 1/8 px at ~580 px; Khoshelham & Elberink 2012).
  bool disparity_quantization = true;
  double native_focal_px = 580.0;
  int subpixel_steps = 8;
  /// Valid range [m] (Xtion: 0.8–3.5 m specified, ~0.5–4.5 m returned in practice).
  bool range_limits = true;
  double min_range_m = 0.5;
  double max_range_m = 4.5;
  /// Pixels whose surface is seen at more than this incidence angle are invalid.
  bool grazing_invalid = true;
  double max_incidence_deg = 78.0;
  /// Random invalid pixels, independent per pixel.
  double dropout_probability = 0.0;

  /// Every field in range; otherwise *error names the field.
  bool IsValid(std::string* error = nullptr) const;
};

/// The camera that observes the scene: intrinsics and the pose X_WC of its optical frame
/// (x right, y down, z forward).
struct SceneCamera {
  core::CameraIntrinsics intrinsics;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
};

/// One world W (z up, gravity −z) as scene.json describes it: the input of the renderer, and
/// later of the simulator.
struct Scene {
  std::string name;
  std::uint64_t seed = 0;  ///< every random choice (sensor noise) derives from it
  std::vector<Primitive> primitives;
  TargetObject object;
  SceneCamera camera;
  SensorModel sensor;
  Eigen::Isometry3d X_WRobotBase = Eigen::Isometry3d::Identity();
};

/// Parses scene.json text; `source` prefixes every error.
/// @throws std::runtime_error naming the source and field ("scene.json: primitives[2].extents_m[0]:
/// expected a number > 0, got -1") on bad syntax, values out of range, duplicate names, or an
/// object that is not statically stable (CheckStaticStability).
Scene ParseScene(const std::string& json_text, const std::string& source);
Scene ReadSceneFile(const std::string& path);
std::string FormatScene(const Scene& scene);
void WriteSceneFile(const Scene& scene, const std::string& path);

/// Why the object is not statically stable, or "" when it is: one face of the box rests on
/// the upward top face of a primitive (its normal within 2° of −z, its plane within 2 mm of
/// the support's), the object's centre of mass projects inside that support face, and the box
/// penetrates no primitive by more than 1 mm.
std::string CheckStaticStability(const Scene& scene);

}  // namespace ecgrasp::scene
