#pragma once

// Internal JSON helpers shared by the io readers and writers (not installed).

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "ecgrasp/core/camera.h"
#include "ecgrasp/core/wrench.h"
#include "ecgrasp/io/text_file.h"

namespace ecgrasp::io::internal {

using nlohmann::json;
using nlohmann::ordered_json;

/// The deepest nesting of arrays and objects the readers accept (the formats need 6).
inline constexpr int kMaxJsonDepth = 64;

/// A value as messages show it: its type and, for scalars, the value cut to about 40
/// characters and escaped (io::Printable); arrays and objects by their size only (never
/// dumped: a dump of an unbounded value is unbounded).
inline std::string Describe(const json& j) {
  if (j.is_null()) return "null";
  if (j.is_array()) return "an array of " + std::to_string(j.size()) + " elements";
  if (j.is_object()) return "an object of " + std::to_string(j.size()) + " members";
  if (j.is_string()) return "string \"" + Printable(j.get_ref<const std::string&>(), 40) + "\"";
  if (j.is_binary()) return "binary";
  return std::string(j.type_name()) + " " + j.dump();
}

/// Reads JSON values and reports every problem as "<source>: <path>: <problem>".
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  // Path and problem may echo the input (a key, a string value): escaped and cut (Printable).
  [[noreturn]] void Fail(const std::string& path, const std::string& problem) const {
    throw std::runtime_error(source_ + ": " + (path.empty() ? "top level" : Printable(path, 120)) +
                             ": " + Printable(problem, 300));
  }

  void ExpectObject(const json& j, const std::string& path) const {
    if (!j.is_object()) Fail(path, "expected an object, got " + Describe(j));
  }

  const json* Find(const json& object, const std::string& path, const char* key) const {
    ExpectObject(object, path);
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }

  const json& Get(const json& object, const std::string& path, const char* key) const {
    const json* value = Find(object, path, key);
    if (value == nullptr) Fail(Join(path, key), "missing");
    return *value;
  }

  static std::string Join(const std::string& path, const char* key) {
    return path.empty() ? std::string(key) : path + "." + key;
  }
  static std::string Index(const std::string& path, size_t i) {
    return path + "[" + std::to_string(i) + "]";
  }

  const json& Array(const json& j, const std::string& path) const {
    if (!j.is_array()) Fail(path, "expected an array, got " + Describe(j));
    return j;
  }

  double Number(const json& j, const std::string& path) const {
    if (!j.is_number()) Fail(path, "expected a number, got " + Describe(j));
    const double value = j.get<double>();
    if (!std::isfinite(value)) Fail(path, "expected a finite number");
    return value;
  }

  int Integer(const json& j, const std::string& path) const {
    if (!j.is_number_integer()) Fail(path, "expected an integer, got " + Describe(j));
    const auto value = j.get<long long>();
    if (value < -(1LL << 31) || value >= (1LL << 31)) Fail(path, "integer out of range");
    return static_cast<int>(value);
  }

  bool Boolean(const json& j, const std::string& path) const {
    if (!j.is_boolean()) Fail(path, "expected true or false, got " + Describe(j));
    return j.get<bool>();
  }

  std::string String(const json& j, const std::string& path) const {
    if (!j.is_string()) Fail(path, "expected a string, got " + Describe(j));
    return j.get<std::string>();
  }

  template <int N>
  Eigen::Matrix<double, N, 1> Vector(const json& j, const std::string& path) const {
    if (!j.is_array() || j.size() != N) {
      Fail(path, "expected an array of " + std::to_string(N) + " numbers, got " + Describe(j));
    }
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = Number(j[static_cast<size_t>(i)], Index(path, i));
    return v;
  }

  Eigen::Vector3d NonNegativeVector3(const json& j, const std::string& path) const {
    const Eigen::Vector3d v = Vector<3>(j, path);
    for (int i = 0; i < 3; ++i) {
      if (v[i] < 0.0) {
        Fail(Index(path, static_cast<size_t>(i)),
             "expected a number >= 0, got " + std::to_string(v[i]));
      }
    }
    return v;
  }

  Eigen::Vector3d Direction(const json& j, const std::string& path) const {
    const Eigen::Vector3d v = Vector<3>(j, path);
    if (v.norm() < 1e-9) Fail(path, "expected a non-zero direction");
    return v.normalized();
  }

  // Unit quaternion w, x, y, z; |q| must be within 1e-3 of 1 (it is then normalized).
  Eigen::Quaterniond Quaternion(const json& j, const std::string& path) const {
    const Eigen::Vector4d v = Vector<4>(j, path);
    if (std::abs(v.norm() - 1.0) > 1e-3) {
      std::ostringstream problem;
      problem << "expected a unit quaternion [w, x, y, z], got norm " << v.norm();
      Fail(path, problem.str());
    }
    return Eigen::Quaterniond(v[0], v[1], v[2], v[3]).normalized();
  }

  double Tolerance(const json& object, const std::string& path) const {
    const std::string field = Join(path, "tolerance_rad");
    const double t = Number(Get(object, path, "tolerance_rad"), field);
    if (t < 0.0 || t > M_PI) Fail(field, "expected an angle in [0, pi] rad");
    return t;
  }

 private:
  std::string source_;
};

/// The farthest a pose's translation may be from its frame's origin [m] (a robot's workspace is
/// metres; 1e308 m made every later check fail somewhere else).
inline constexpr double kMaxTranslation_m = 1e4;

inline Eigen::Isometry3d PoseFromJson(const Reader& r, const json& j, const std::string& path) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = r.Vector<3>(r.Get(j, path, "translation"), Reader::Join(path, "translation"));
  if (!(X.translation().cwiseAbs().maxCoeff() <= kMaxTranslation_m)) {
    r.Fail(Reader::Join(path, "translation"), "expected coordinates within 1e4 m of the origin");
  }
  X.linear() =
      r.Quaternion(r.Get(j, path, "rotation_quat_wxyz"), Reader::Join(path, "rotation_quat_wxyz"))
          .toRotationMatrix();
  return X;
}

/// Parses `text` as a JSON object. @throws std::runtime_error "<source>: not valid JSON: …" or
/// "<source>: top level: expected an object …".
inline json ParseObject(const Reader& r, const std::string& text, const std::string& source) {
  json root;
  // Refuse deep nesting while parsing (the parser itself copes; what walks the value
  // afterwards may recurse).
  // At an array's or object's start, `depth` counts the containers around it.
  const json::parser_callback_t depth_limit = [&](int depth, json::parse_event_t event, json&) {
    const bool opens =
        event == json::parse_event_t::array_start || event == json::parse_event_t::object_start;
    if (opens && depth >= kMaxJsonDepth) {
      throw std::runtime_error(source + ": not accepted: arrays and objects nested deeper than " +
                               std::to_string(kMaxJsonDepth) + " levels");
    }
    return true;
  };
  try {
    root = json::parse(text, depth_limit);
  } catch (const json::parse_error& e) {  // its message quotes the input: cut and escaped
    throw std::runtime_error(source + ": not valid JSON: " + Printable(e.what(), 200));
  } catch (const json::exception& e) {  // a number out of range (1e400), ...
    throw std::runtime_error(source + ": not valid JSON: " + Printable(e.what(), 200));
  }
  r.ExpectObject(root, "");
  return root;
}

inline ordered_json Vector3Json(const Eigen::Vector3d& v) {
  return ordered_json::array({v[0], v[1], v[2]});
}

inline ordered_json QuaternionJson(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // One sign for the same rotation.
  return ordered_json::array({q.w(), q.x(), q.y(), q.z()});
}

inline ordered_json WrenchJson(const core::Wrench& w) {
  ordered_json j;
  j["force_N"] = Vector3Json(w.force_N);
  j["torque_Nm"] = Vector3Json(w.torque_Nm);
  return j;
}

inline core::Wrench WrenchFromJson(const Reader& r, const json& j, const std::string& path) {
  core::Wrench w;
  w.force_N = r.Vector<3>(r.Get(j, path, "force_N"), Reader::Join(path, "force_N"));
  w.torque_Nm = r.Vector<3>(r.Get(j, path, "torque_Nm"), Reader::Join(path, "torque_Nm"));
  return w;
}

inline ordered_json PoseJson(const Eigen::Isometry3d& X) {
  ordered_json j;
  j["translation"] = Vector3Json(X.translation());
  j["rotation_quat_wxyz"] = QuaternionJson(X.linear());
  return j;
}

/// Camera intrinsics at `path` (width, height, fx, fy, cx, cy, optional depth_scale), checked
/// with CameraIntrinsics::IsValid; camera.json and scene.json's "camera" share it.
inline core::CameraIntrinsics IntrinsicsFromJson(const Reader& r, const json& j,
                                                 const std::string& path) {
  core::CameraIntrinsics k;
  k.width = r.Integer(r.Get(j, path, "width"), Reader::Join(path, "width"));
  k.height = r.Integer(r.Get(j, path, "height"), Reader::Join(path, "height"));
  k.fx = r.Number(r.Get(j, path, "fx"), Reader::Join(path, "fx"));
  k.fy = r.Number(r.Get(j, path, "fy"), Reader::Join(path, "fy"));
  k.cx = r.Number(r.Get(j, path, "cx"), Reader::Join(path, "cx"));
  k.cy = r.Number(r.Get(j, path, "cy"), Reader::Join(path, "cy"));
  if (const json* s = r.Find(j, path, "depth_scale")) {
    k.depth_scale = r.Number(*s, Reader::Join(path, "depth_scale"));
  }
  std::string error;
  if (!k.IsValid(&error)) r.Fail(path, error);
  return k;
}

inline ordered_json IntrinsicsJson(const core::CameraIntrinsics& k) {
  ordered_json j;
  j["width"] = k.width;
  j["height"] = k.height;
  j["fx"] = k.fx;
  j["fy"] = k.fy;
  j["cx"] = k.cx;
  j["cy"] = k.cy;
  j["depth_scale"] = k.depth_scale;
  return j;
}

}  // namespace ecgrasp::io::internal
