#include "ecgrasp/scene/scene.h"

#include <array>
#include <cmath>
#include <set>

#include "../core/validity.h"
#include "../io/json_reader.h"
#include "ecgrasp/core/obb.h"
#include "ecgrasp/io/text_file.h"

namespace ecgrasp::scene {
namespace {

using io::internal::json;
using io::internal::ordered_json;
using io::internal::PoseFromJson;
using io::internal::PoseJson;
using io::internal::Reader;
using io::internal::Vector3Json;

constexpr const char* kFormat = "ecgrasp.scene";
constexpr int kVersion = 1;

double PositiveNumber(const Reader& r, const json& j, const std::string& path) {
  const double v = r.Number(j, path);
  if (!(v > 0.0)) r.Fail(path, "expected a number > 0, got " + io::internal::Describe(j));
  return v;
}

double NonNegativeNumber(const Reader& r, const json& j, const std::string& path) {
  const double v = r.Number(j, path);
  if (v < 0.0) r.Fail(path, "expected a number >= 0, got " + io::internal::Describe(j));
  return v;
}

Eigen::Vector3d PositiveVector3(const Reader& r, const json& j, const std::string& path) {
  const Eigen::Vector3d v = r.Vector<3>(j, path);
  for (int i = 0; i < 3; ++i) {
    if (!(v[i] > 0.0)) {
      r.Fail(Reader::Index(path, static_cast<size_t>(i)),
             "expected a number > 0, got " + std::to_string(v[i]));
    }
  }
  return v;
}

Primitive PrimitiveFromJson(const Reader& r, const json& j, const std::string& path) {
  Primitive p;
  p.name = r.String(r.Get(j, path, "name"), Reader::Join(path, "name"));
  if (p.name.empty()) r.Fail(Reader::Join(path, "name"), "must not be empty");
  if (const json* label = r.Find(j, path, "label")) {
    p.label = r.String(*label, Reader::Join(path, "label"));
  }
  const std::string type_path = Reader::Join(path, "type");
  const std::string type = r.String(r.Get(j, path, "type"), type_path);
  p.X_WP = PoseFromJson(r, r.Get(j, path, "pose"), Reader::Join(path, "pose"));
  if (type == "box") {
    p.type = PrimitiveType::kBox;
    p.extents_m = PositiveVector3(r, r.Get(j, path, "extents_m"), Reader::Join(path, "extents_m"));
  } else if (type == "cylinder") {
    p.type = PrimitiveType::kCylinder;
    p.radius_m = PositiveNumber(r, r.Get(j, path, "radius_m"), Reader::Join(path, "radius_m"));
    p.length_m = PositiveNumber(r, r.Get(j, path, "length_m"), Reader::Join(path, "length_m"));
  } else if (type == "plane") {
    p.type = PrimitiveType::kPlane;
    if (const json* e = r.Find(j, path, "extents_m")) {
      p.extents_m = r.NonNegativeVector3(*e, Reader::Join(path, "extents_m"));
    }
  } else {
    r.Fail(type_path, "expected \"box\", \"cylinder\" or \"plane\", got \"" + type + "\"");
  }
  if (const json* f = r.Find(j, path, "friction")) {
    p.friction = NonNegativeNumber(r, *f, Reader::Join(path, "friction"));
  }
  return p;
}

ordered_json PrimitiveJson(const Primitive& p) {
  ordered_json j;
  j["name"] = p.name;
  j["label"] = p.label;
  j["type"] = ToString(p.type);
  j["pose"] = PoseJson(p.X_WP);
  if (p.type == PrimitiveType::kCylinder) {
    j["radius_m"] = p.radius_m;
    j["length_m"] = p.length_m;
  } else {
    j["extents_m"] = Vector3Json(p.extents_m);
  }
  j["friction"] = p.friction;
  return j;
}

void ReadBool(const Reader& r, const json& j, const std::string& path, const char* key, bool* v) {
  if (const json* f = r.Find(j, path, key)) *v = r.Boolean(*f, Reader::Join(path, key));
}

void ReadNumber(const Reader& r, const json& j, const std::string& path, const char* key,
                double* v) {
  if (const json* f = r.Find(j, path, key)) *v = r.Number(*f, Reader::Join(path, key));
}

SensorModel SensorFromJson(const Reader& r, const json& j, const std::string& path) {
  r.ExpectObject(j, path);
  SensorModel s;
  ReadBool(r, j, path, "ideal", &s.ideal);
  ReadBool(r, j, path, "projector_shadows", &s.projector_shadows);
  ReadNumber(r, j, path, "baseline_m", &s.baseline_m);
  ReadBool(r, j, path, "axial_noise", &s.axial_noise);
  ReadNumber(r, j, path, "noise_a_m", &s.noise_a_m);
  ReadNumber(r, j, path, "noise_b_per_m", &s.noise_b_per_m);
  ReadNumber(r, j, path, "noise_c_m", &s.noise_c_m);
  ReadNumber(r, j, path, "noise_d_m", &s.noise_d_m);
  ReadBool(r, j, path, "disparity_quantization", &s.disparity_quantization);
  ReadNumber(r, j, path, "native_focal_px", &s.native_focal_px);
  if (const json* f = r.Find(j, path, "subpixel_steps")) {
    s.subpixel_steps = r.Integer(*f, Reader::Join(path, "subpixel_steps"));
  }
  ReadBool(r, j, path, "range_limits", &s.range_limits);
  ReadNumber(r, j, path, "min_range_m", &s.min_range_m);
  ReadNumber(r, j, path, "max_range_m", &s.max_range_m);
  ReadBool(r, j, path, "grazing_invalid", &s.grazing_invalid);
  ReadNumber(r, j, path, "max_incidence_deg", &s.max_incidence_deg);
  ReadNumber(r, j, path, "dropout_probability", &s.dropout_probability);
  std::string error;
  if (!s.IsValid(&error)) r.Fail(path, error);
  return s;
}

ordered_json SensorJson(const SensorModel& s) {
  ordered_json j;
  j["ideal"] = s.ideal;
  j["projector_shadows"] = s.projector_shadows;
  j["baseline_m"] = s.baseline_m;
  j["axial_noise"] = s.axial_noise;
  j["noise_a_m"] = s.noise_a_m;
  j["noise_b_per_m"] = s.noise_b_per_m;
  j["noise_c_m"] = s.noise_c_m;
  j["noise_d_m"] = s.noise_d_m;
  j["disparity_quantization"] = s.disparity_quantization;
  j["native_focal_px"] = s.native_focal_px;
  j["subpixel_steps"] = s.subpixel_steps;
  j["range_limits"] = s.range_limits;
  j["min_range_m"] = s.min_range_m;
  j["max_range_m"] = s.max_range_m;
  j["grazing_invalid"] = s.grazing_invalid;
  j["max_incidence_deg"] = s.max_incidence_deg;
  j["dropout_probability"] = s.dropout_probability;
  return j;
}

// One face of a box: outward unit normal, center and the two in-plane half axes.
struct BoxFace {
  Eigen::Vector3d normal;
  Eigen::Vector3d center;
  Eigen::Vector3d axis_u;  // half-extent vectors spanning the face
  Eigen::Vector3d axis_v;
};

std::array<BoxFace, 6> BoxFaces(const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& extents) {
  std::array<BoxFace, 6> faces;
  const Eigen::Vector3d half = 0.5 * extents;
  for (int k = 0; k < 3; ++k) {
    const int u = (k + 1) % 3;
    const int v = (k + 2) % 3;
    for (int s = 0; s < 2; ++s) {
      const double sign = s == 0 ? 1.0 : -1.0;
      BoxFace& f = faces[static_cast<size_t>(2 * k + s)];
      f.normal = sign * X_WB.linear().col(k);
      f.center = X_WB.translation() + half[k] * f.normal;
      f.axis_u = half[u] * X_WB.linear().col(u);
      f.axis_v = half[v] * X_WB.linear().col(v);
    }
  }
  return faces;
}

// Is p (on the face's plane) inside the face rectangle?
bool InsideFace(const BoxFace& f, const Eigen::Vector3d& p, double tolerance) {
  const Eigen::Vector3d d = p - f.center;
  return std::abs(d.dot(f.axis_u)) <= f.axis_u.squaredNorm() + tolerance * f.axis_u.norm() &&
         std::abs(d.dot(f.axis_v)) <= f.axis_v.squaredNorm() + tolerance * f.axis_v.norm();
}

// How far a support face's plane may be from the object's bottom face, and how deep the
// object may sink into a primitive, before the scene is not statically stable.
constexpr double kPlaneTolerance_m = 0.002;
constexpr double kPenetration_m = 0.001;

// The bottom face of the object's box: its outward normal within the tilt of −z (cos_tilt is
// the cosine of that angle; at most one face of a box is when it is small), or nullptr.
const BoxFace* HorizontalBottomFace(const std::array<BoxFace, 6>& object_faces, double cos_tilt) {
  const BoxFace* bottom = nullptr;
  for (const BoxFace& f : object_faces) {
    if (-f.normal.z() >= cos_tilt) bottom = &f;
  }
  return bottom;
}

// Does an upward face of box p hold the bottom face in its plane and p_support (the COM's
// vertical projection onto the bottom face) inside it?
bool BoxTopSupports(const Primitive& p, const BoxFace& bottom, const Eigen::Vector3d& p_support,
                    double cos_tilt) {
  bool supported = false;
  for (const BoxFace& f : BoxFaces(p.X_WP, p.extents_m)) {
    if (f.normal.z() < cos_tilt) continue;
    const double gap = f.normal.dot(bottom.center - f.center);
    if (std::abs(gap) > kPlaneTolerance_m) continue;
    const Eigen::Vector3d on_plane = p_support - f.normal.dot(p_support - f.center) * f.normal;
    if (InsideFace(f, on_plane, 0.0)) supported = true;
  }
  return supported;
}

// Does the upward plane p hold p_support within its extents (0: unbounded)?
bool PlaneSupports(const Primitive& p, const Eigen::Vector3d& p_support, double cos_tilt) {
  const Eigen::Vector3d n = p.X_WP.linear().col(2);
  if (n.z() < cos_tilt) return false;
  const Eigen::Vector3d p_P = p.X_WP.inverse() * p_support;
  if (std::abs(p_P.z()) > kPlaneTolerance_m) return false;
  const bool in_x = p.extents_m.x() == 0.0 || std::abs(p_P.x()) <= 0.5 * p.extents_m.x();
  const bool in_y = p.extents_m.y() == 0.0 || std::abs(p_P.y()) <= 0.5 * p.extents_m.y();
  return in_x && in_y;
}

// Does an upward cap of cylinder p hold the bottom face in its plane and p_support inside it?
bool CylinderCapSupports(const Primitive& p, const BoxFace& bottom,
                         const Eigen::Vector3d& p_support, double cos_tilt) {
  bool supported = false;
  const Eigen::Vector3d axis = p.X_WP.linear().col(2);
  for (double sign : {1.0, -1.0}) {
    if (sign * axis.z() < cos_tilt) continue;
    const Eigen::Vector3d cap = p.X_WP.translation() + sign * 0.5 * p.length_m * axis;
    if (std::abs((bottom.center - cap).dot(sign * axis)) > kPlaneTolerance_m) continue;
    const Eigen::Vector3d d = p_support - cap;
    if ((d - d.dot(axis) * axis).norm() <= p.radius_m) supported = true;
  }
  return supported;
}

// Does primitive p (a box, plane or cylinder) hold the bottom face in an upward support plane,
// and p_support inside that support?
bool Supports(const Primitive& p, const BoxFace& bottom, const Eigen::Vector3d& p_support,
              double cos_tilt) {
  if (p.type == PrimitiveType::kBox) return BoxTopSupports(p, bottom, p_support, cos_tilt);
  if (p.type == PrimitiveType::kPlane) return PlaneSupports(p, p_support, cos_tilt);
  return CylinderCapSupports(p, bottom, p_support, cos_tilt);
}

// Does the object reach more than kPenetration_m below plane p while over it? A plane has no
// bounding box to test: the object must lie on its positive side.
bool PenetratesPlane(const TargetObject& object, const Primitive& p) {
  const Eigen::Vector3d p_WOcm = object.X_WO.translation();
  const Eigen::Vector3d n = p.X_WP.linear().col(2);
  const double lowest =
      n.dot(p_WOcm - p.X_WP.translation()) -
      (object.X_WO.linear().transpose() * n).cwiseAbs().dot(0.5 * object.extents_m);
  const Eigen::Vector3d p_P = p.X_WP.inverse() * p_WOcm;
  const bool over = (p.extents_m.x() == 0.0 || std::abs(p_P.x()) <= 0.5 * p.extents_m.x()) &&
                    (p.extents_m.y() == 0.0 || std::abs(p_P.y()) <= 0.5 * p.extents_m.y());
  return over && lowest < -kPenetration_m;
}

// The bounding box of a box or cylinder primitive.
core::Obb BoundingObb(const Primitive& p) {
  if (p.type == PrimitiveType::kBox) {
    return core::Obb(p.X_WP.translation(), p.X_WP.linear(), 0.5 * p.extents_m);
  }
  return core::Obb(p.X_WP.translation(), p.X_WP.linear(),
                   Eigen::Vector3d(p.radius_m, p.radius_m, 0.5 * p.length_m));
}

// Why the object penetrates a primitive by more than kPenetration_m, or "" when it does not:
// the box shrunk by that much overlaps no box's or cylinder's bounding box, and lies over no
// plane's negative side.
std::string DescribePenetration(const Scene& scene) {
  const TargetObject& object = scene.object;
  const Eigen::Vector3d shrunk = 0.5 * object.extents_m - Eigen::Vector3d::Constant(kPenetration_m);
  if (!(shrunk.minCoeff() > 0.0)) return "";
  const core::Obb inner(object.X_WO.translation(), object.X_WO.linear(), shrunk);
  for (const Primitive& p : scene.primitives) {
    if (p.type == PrimitiveType::kBox || p.type == PrimitiveType::kCylinder) {
      if (inner.Overlaps(BoundingObb(p))) {
        return "not statically stable: the box penetrates primitive \"" + p.name +
               "\" by more than 1 mm";
      }
    } else if (PenetratesPlane(object, p)) {
      return "not statically stable: the box penetrates plane \"" + p.name + "\"";
    }
  }
  return "";
}

}  // namespace

std::string ToString(PrimitiveType type) {
  switch (type) {
    case PrimitiveType::kBox:
      return "box";
    case PrimitiveType::kCylinder:
      return "cylinder";
    case PrimitiveType::kPlane:
      return "plane";
  }
  return "box";
}

bool SensorModel::IsValid(std::string* error) const {
  using core::internal::Invalid;
  if (!(std::isfinite(baseline_m) && std::abs(baseline_m) <= 1.0)) {
    return Invalid(error, "baseline_m must be finite with |baseline_m| <= 1 m");
  }
  for (double v : {noise_a_m, noise_b_per_m, noise_c_m, noise_d_m}) {
    if (!(std::isfinite(v) && v >= 0.0))
      return Invalid(error, "noise_* coefficients must be finite, >= 0");
  }
  if (!(std::isfinite(native_focal_px) && native_focal_px > 0.0)) {
    return Invalid(error, "native_focal_px must be positive");
  }
  if (subpixel_steps < 1 || subpixel_steps > 1024)
    return Invalid(error, "subpixel_steps must be in [1, 1024]");
  if (!(std::isfinite(min_range_m) && std::isfinite(max_range_m) && min_range_m >= 0.0 &&
        max_range_m > min_range_m)) {
    return Invalid(error, "need 0 <= min_range_m < max_range_m");
  }
  if (!(max_incidence_deg > 0.0 && max_incidence_deg <= 90.0)) {
    return Invalid(error, "max_incidence_deg must be in (0, 90]");
  }
  if (!(dropout_probability >= 0.0 && dropout_probability < 1.0)) {
    return Invalid(error, "dropout_probability must be in [0, 1)");
  }
  return true;
}

Scene ParseScene(const std::string& json_text, const std::string& source) {
  const Reader r(source);
  const json root = io::internal::ParseObject(r, json_text, source);
  if (const json* format = r.Find(root, "", "format")) {
    if (r.String(*format, "format") != kFormat) {
      r.Fail("format", std::string("expected \"") + kFormat + "\"");
    }
  }
  if (const json* version = r.Find(root, "", "version")) {
    if (r.Integer(*version, "version") != kVersion) {
      r.Fail("version", "this ecgrasp reads version " + std::to_string(kVersion));
    }
  }
  Scene scene;
  if (const json* name = r.Find(root, "", "name")) scene.name = r.String(*name, "name");
  if (const json* seed = r.Find(root, "", "seed")) {
    if (!seed->is_number_unsigned()) r.Fail("seed", "expected an integer >= 0");
    scene.seed = seed->get<std::uint64_t>();
  }
  const json& primitives = r.Array(r.Get(root, "", "primitives"), "primitives");
  std::set<std::string> names;
  for (size_t i = 0; i < primitives.size(); ++i) {
    const std::string path = Reader::Index("primitives", i);
    scene.primitives.push_back(PrimitiveFromJson(r, primitives[i], path));
    if (!names.insert(scene.primitives.back().name).second) {
      r.Fail(path + ".name", "duplicate primitive name \"" + scene.primitives.back().name + "\"");
    }
  }
  if (scene.primitives.size() > 60000) r.Fail("primitives", "at most 60000 primitives");

  const json& object = r.Get(root, "", "object");
  scene.object.X_WO = PoseFromJson(r, r.Get(object, "object", "pose"), "object.pose");
  scene.object.extents_m =
      PositiveVector3(r, r.Get(object, "object", "extents_m"), "object.extents_m");
  if (const json* m = r.Find(object, "object", "mass_kg")) {
    scene.object.mass_kg = PositiveNumber(r, *m, "object.mass_kg");
  }
  if (const json* f = r.Find(object, "object", "friction")) {
    scene.object.friction = NonNegativeNumber(r, *f, "object.friction");
  }

  const json& camera = r.Get(root, "", "camera");
  scene.camera.intrinsics = io::internal::IntrinsicsFromJson(r, camera, "camera");
  scene.camera.X_WC =
      PoseFromJson(r, r.Get(camera, "camera", "pose_world_camera"), "camera.pose_world_camera");
  if (const json* sensor = r.Find(root, "", "sensor")) {
    scene.sensor = SensorFromJson(r, *sensor, "sensor");
  }
  if (const json* base = r.Find(root, "", "robot_base")) {
    scene.X_WRobotBase = PoseFromJson(r, r.Get(*base, "robot_base", "pose"), "robot_base.pose");
  }
  const std::string unstable = CheckStaticStability(scene);
  if (!unstable.empty()) r.Fail("object", unstable);
  return scene;
}

Scene ReadSceneFile(const std::string& path) { return ParseScene(io::ReadTextFile(path), path); }

std::string FormatScene(const Scene& scene) {
  ordered_json root;
  root["format"] = kFormat;
  root["version"] = kVersion;
  root["name"] = scene.name;
  root["seed"] = scene.seed;
  root["primitives"] = ordered_json::array();
  for (const Primitive& p : scene.primitives) root["primitives"].push_back(PrimitiveJson(p));
  ordered_json object;
  object["pose"] = PoseJson(scene.object.X_WO);
  object["extents_m"] = Vector3Json(scene.object.extents_m);
  object["mass_kg"] = scene.object.mass_kg;
  object["friction"] = scene.object.friction;
  root["object"] = std::move(object);
  ordered_json camera = io::internal::IntrinsicsJson(scene.camera.intrinsics);
  camera["pose_world_camera"] = PoseJson(scene.camera.X_WC);
  root["camera"] = std::move(camera);
  root["sensor"] = SensorJson(scene.sensor);
  root["robot_base"] = {{"pose", PoseJson(scene.X_WRobotBase)}};
  return root.dump(2) + "\n";
}

void WriteSceneFile(const Scene& scene, const std::string& path) {
  io::WriteTextFile(path, FormatScene(scene));
}

std::string CheckStaticStability(const Scene& scene) {
  const double cos_tilt = std::cos(2.0 * M_PI / 180.0);
  const TargetObject& object = scene.object;
  const Eigen::Vector3d p_WOcm = object.X_WO.translation();

  const std::array<BoxFace, 6> object_faces = BoxFaces(object.X_WO, object.extents_m);
  const BoxFace* bottom = HorizontalBottomFace(object_faces, cos_tilt);
  if (bottom == nullptr)
    return "not statically stable: no face of the box is horizontal (within 2°)";

  // A supporting upward face whose plane holds the bottom face and contains the COM's
  // vertical projection.
  const Eigen::Vector3d p_support(p_WOcm.x(), p_WOcm.y(), bottom->center.z());
  bool supported = false;
  for (const Primitive& p : scene.primitives) {
    if (Supports(p, *bottom, p_support, cos_tilt)) supported = true;
  }
  if (!supported) {
    return "not statically stable: its bottom face rests on no upward support face that holds "
           "its centre of mass (within 2 mm)";
  }
  return DescribePenetration(scene);
}

}  // namespace ecgrasp::scene
