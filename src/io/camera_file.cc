#include "ecgrasp/io/camera_file.h"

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

}  // namespace ecgrasp::io
