#include "ecgrasp/io/camera_file.h"

#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "json_reader.h"

namespace ecgrasp::io {

using internal::json;
using internal::ordered_json;
using internal::Reader;

std::string FormatCameraFile(const CameraFile& camera) {
  ordered_json j = internal::IntrinsicsJson(camera.intrinsics);
  if (camera.X_WC) j["pose_world_camera"] = internal::PoseJson(*camera.X_WC);
  return j.dump(2) + "\n";
}

CameraFile ParseCameraFile(const std::string& json_text, const std::string& source) {
  const Reader r(source);
  const json root = internal::ParseObject(r, json_text, source);
  CameraFile camera;
  camera.intrinsics = internal::IntrinsicsFromJson(r, root, "");
  if (const json* pose = r.Find(root, "", "pose_world_camera")) {
    camera.X_WC = internal::PoseFromJson(r, *pose, "pose_world_camera");
  }
  return camera;
}

CameraFile ReadBack(const CameraFile& camera) {
  return ParseCameraFile(FormatCameraFile(camera), "camera.json (read back)");
}

ObjectFile ReadBack(const ObjectFile& object) {
  return ParseObjectFile(FormatObjectFile(object), "object.json (read back)");
}

std::string FormatObjectFile(const ObjectFile& object) {
  ordered_json j;
  j["frame"] = object.frame;
  j["center"] = internal::Vector3Json(object.X_FO.translation());
  j["rotation_quat_wxyz"] = internal::QuaternionJson(object.X_FO.linear());
  j["extents_m"] = internal::Vector3Json(object.extents_m);
  return j.dump(2) + "\n";
}

ObjectFile ParseObjectFile(const std::string& json_text, const std::string& source) {
  const Reader r(source);
  const json root = internal::ParseObject(r, json_text, source);
  ObjectFile object;
  object.frame = r.String(r.Get(root, "", "frame"), "frame");
  if (object.frame != "world" && object.frame != "camera") {
    r.Fail("frame", "expected \"world\" or \"camera\", got \"" + object.frame + "\"");
  }
  object.X_FO.translation() = r.Vector<3>(r.Get(root, "", "center"), "center");
  object.X_FO.linear() =
      r.Quaternion(r.Get(root, "", "rotation_quat_wxyz"), "rotation_quat_wxyz").toRotationMatrix();
  object.extents_m = r.NonNegativeVector3(r.Get(root, "", "extents_m"), "extents_m");
  if (!(object.extents_m.minCoeff() > 0.0)) r.Fail("extents_m", "every extent must be > 0");
  return object;
}

namespace {

// The text after the first line "key:" or "image_key:" (leading spaces allowed), trimmed.
std::optional<std::string> YamlValue(const std::string& text, const std::string& key) {
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const size_t start = line.find_first_not_of(" \t");
    if (start == std::string::npos) continue;
    for (const std::string& k : {key, "image_" + key}) {
      if (line.compare(start, k.size() + 1, k + ":") == 0) {
        std::string value = line.substr(start + k.size() + 1);
        const size_t first = value.find_first_not_of(" \t\r");
        const size_t last = value.find_last_not_of(" \t\r");
        return first == std::string::npos ? "" : value.substr(first, last - first + 1);
      }
    }
  }
  return std::nullopt;
}

// The numbers of the first "[...]" list after `marker` in the text.
std::optional<std::vector<double>> YamlList(const std::string& text, const std::string& marker) {
  const size_t at = text.find(marker);
  if (at == std::string::npos) return std::nullopt;
  const size_t open = text.find('[', at);
  const size_t close = text.find(']', open);
  if (open == std::string::npos || close == std::string::npos) return std::nullopt;
  std::vector<double> values;
  std::stringstream in(text.substr(open + 1, close - open - 1));
  std::string item;
  while (std::getline(in, item, ',')) {
    const std::optional<double> value = ParseNumber(item);
    if (!value) return std::nullopt;
    values.push_back(*value);
  }
  return values;
}

}  // namespace

CameraFile ParseCameraInfoYaml(const std::string& text, const std::string& source) {
  auto fail = [&](const std::string& what) { throw std::runtime_error(source + ": " + what); };
  CameraFile camera;
  auto size = [&](const char* key) {
    const std::optional<std::string> value = YamlValue(text, key);
    if (!value) fail(std::string(key) + ": missing");
    const std::optional<double> n = ParseNumber(*value);
    if (!n || *n != std::floor(*n) || *n < 1 || *n > core::CameraIntrinsics::kMaxSide_px) {
      fail(std::string(key) + ": expected an integer in [1, " +
           std::to_string(core::CameraIntrinsics::kMaxSide_px) + "], got \"" +
           Printable(*value, 40) + "\"");
    }
    return static_cast<int>(*n);
  };
  camera.intrinsics.width = size("width");
  camera.intrinsics.height = size("height");
  std::optional<std::vector<double>> k;
  for (const char* marker : {"\nK:", "\nk:", "camera_matrix:"}) {
    k = YamlList("\n" + text, marker);
    if (k) break;
  }
  if (!k) fail("K (or camera_matrix.data): missing or not a list of numbers");
  if (k->size() != 9) fail("K: expected 9 numbers, got " + std::to_string(k->size()));
  camera.intrinsics.fx = (*k)[0];
  camera.intrinsics.cx = (*k)[2];
  camera.intrinsics.fy = (*k)[4];
  camera.intrinsics.cy = (*k)[5];
  std::string error;
  if (!camera.intrinsics.IsValid(&error)) fail(error);
  return camera;
}

}  // namespace ecgrasp::io
