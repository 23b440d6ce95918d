// The extension module `ecgrasp._ecgrasp` (the package `ecgrasp` re-exports it): plan from a
// numpy depth array, render a scene, simulate a plan.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "ecgrasp/io/camera_file.h"
#include "ecgrasp/io/plan_file.h"
#include "ecgrasp/io/png_image.h"
#include "ecgrasp/pipeline/plan_from_depth.h"
#include "ecgrasp/robot/robot_model.h"
#include "ecgrasp/scene/ground_truth.h"
#include "ecgrasp/scene/render_outputs.h"
#include "ecgrasp/scene/renderer.h"
#include "ecgrasp/scene/scene.h"
#include "ecgrasp/sim/run_plans.h"

namespace py = pybind11;

namespace {

// A plan result with the SO(3) level it was planned at (plans.json records it).
struct PlanResult {
  ecgrasp::pipeline::PlanResult result;
  int so3_level = 0;
  ecgrasp::io::PlanFile File() const { return ecgrasp::pipeline::ToPlanFile(result, so3_level); }
};

py::object FromJson(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

// A dict as the JSON text a file would hold (Python's json module: its numbers and strings).
std::string AsJson(const py::handle& value, const char* what) {
  if (!py::isinstance<py::dict>(value)) {
    throw py::value_error(std::string(what) + ": expected a dict like " + what + ".json");
  }
  return py::module_::import("json").attr("dumps")(value).cast<std::string>();
}

// The depth array as the pipeline's image: uint16 in units of depth_scale, or float32 metres;
// any strides (a slice is copied row by row).
ecgrasp::perception::DepthImage DepthOf(const py::array& depth,
                                        const ecgrasp::core::CameraIntrinsics& k) {
  if (depth.ndim() != 2) {
    throw py::value_error("depth: expected a 2-D array (height, width), got " +
                          std::to_string(depth.ndim()) + " dimensions");
  }
  const auto rows = static_cast<int>(depth.shape(0));
  const auto cols = static_cast<int>(depth.shape(1));
  if (rows != k.height || cols != k.width) {
    throw py::value_error("depth: " + std::to_string(cols) + "x" + std::to_string(rows) +
                          " (width x height), but the camera says " + std::to_string(k.width) +
                          "x" + std::to_string(k.height));
  }
  ecgrasp::perception::DepthImage image;
  image.intrinsics = k;
  image.depth_m.resize(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  if (py::isinstance<py::array_t<std::uint16_t>>(depth) &&
      depth.dtype().is(py::dtype::of<std::uint16_t>())) {
    const auto a = depth.unchecked<std::uint16_t, 2>();
    for (int v = 0; v < rows; ++v) {
      for (int u = 0; u < cols; ++u) {
        const std::uint16_t d = a(v, u);
        image.depth_m[static_cast<std::size_t>(v) * cols + u] =
            d == 0 ? nan : static_cast<float>(d * k.depth_scale);
      }
    }
  } else if (depth.dtype().is(py::dtype::of<float>())) {
    const auto a = depth.unchecked<float, 2>();
    for (int v = 0; v < rows; ++v) {
      for (int u = 0; u < cols; ++u) {
        const float z = a(v, u);
        image.depth_m[static_cast<std::size_t>(v) * cols + u] =
            std::isfinite(z) && z > 0.0f ? z : nan;
      }
    }
  } else {
    throw py::value_error(
        "depth: expected uint16 (units of depth_scale) or float32 (metres), got " +
        py::str(depth.dtype()).cast<std::string>());
  }
  return image;
}

// (fx, fy, cx, cy) as camera.json, its size that of the depth array.
py::dict CameraDict(const py::handle& camera, const py::array& depth) {
  if (py::isinstance<py::dict>(camera)) return py::reinterpret_borrow<py::dict>(camera);
  if (!py::isinstance<py::sequence>(camera) || py::isinstance<py::str>(camera) ||
      py::len(camera) != 4) {
    throw py::value_error("camera: expected a dict like camera.json or (fx, fy, cx, cy)");
  }
  const auto k = py::reinterpret_borrow<py::sequence>(camera);
  py::dict d;
  d["fx"] = k[0];
  d["fy"] = k[1];
  d["cx"] = k[2];
  d["cy"] = k[3];
  d["width"] = depth.ndim() == 2 ? depth.shape(1) : 0;
  d["height"] = depth.ndim() == 2 ? depth.shape(0) : 0;
  d["depth_scale"] = 0.001;
  return d;
}

// (center, quaternion wxyz, extents) as object.json: in the world frame when the camera has a
// pose, else in the camera's.
py::dict ObjectDict(const py::handle& object, bool camera_has_pose) {
  if (py::isinstance<py::dict>(object)) return py::reinterpret_borrow<py::dict>(object);
  if (!py::isinstance<py::sequence>(object) || py::isinstance<py::str>(object) ||
      py::len(object) != 3) {
    throw py::value_error(
        "object: expected a dict like object.json or (center, quaternion_wxyz, extents_m)");
  }
  const auto o = py::reinterpret_borrow<py::sequence>(object);
  const auto as_list = [](const py::handle& v) {
    return py::module_::import("builtins")
        .attr("list")(py::module_::import("numpy").attr("asarray")(v, "float64").attr("tolist")());
  };
  py::dict d;
  d["frame"] = camera_has_pose ? "world" : "camera";
  d["center"] = as_list(o[0]);
  d["rotation_quat_wxyz"] = as_list(o[1]);
  d["extents_m"] = as_list(o[2]);
  return d;
}

// A str or os.PathLike as a path.
std::string PathOf(const py::handle& path) {
  return py::module_::import("os").attr("fspath")(path).cast<std::string>();
}

PlanResult Plan(const py::array& depth, const py::object& camera, const py::object& object,
                const py::object& depth_scale, const py::object& camera_pose,
                const py::object& hand_pose, const py::object& params, const py::object& robot_base,
                const py::object& urdf) {
  ecgrasp::io::CameraFile cam =
      ecgrasp::io::ParseCameraFile(AsJson(CameraDict(camera, depth), "camera"), "camera");
  if (!depth_scale.is_none()) {
    const double scale = depth_scale.cast<double>();
    if (!(std::isfinite(scale) && scale > 0.0 && scale <= 10.0)) {
      throw py::value_error("depth_scale: must be in (0, 10] metres per unit");
    }
    cam.intrinsics.depth_scale = scale;
  }
  if (!camera_pose.is_none())
    cam.X_WC = ecgrasp::io::ParsePose(AsJson(camera_pose, "camera_pose"), "camera_pose");
  const ecgrasp::io::ObjectFile box = ecgrasp::io::ParseObjectFile(
      AsJson(ObjectDict(object, cam.X_WC.has_value()), "object"), "object");
  ecgrasp::pipeline::PipelineParams p;
  if (!params.is_none())
    p = ecgrasp::pipeline::ParsePipelineParams(AsJson(params, "params"), "params");
  std::optional<Eigen::Isometry3d> X_WH;
  if (!hand_pose.is_none())
    X_WH = ecgrasp::io::ParsePose(AsJson(hand_pose, "hand_pose"), "hand_pose");
  std::optional<ecgrasp::pipeline::RobotPlacement> robot;
  if (!robot_base.is_none()) {
    if (!cam.X_WC) {
      throw py::value_error(
          "robot_base: the robot's base is in the world frame, but the camera's pose in it is "
          "not known (give camera_pose, or pose_world_camera in camera)");
    }
    robot = ecgrasp::pipeline::RobotPlacement{
        urdf.is_none() ? ecgrasp::robot::DefaultUrdfPath() : PathOf(urdf),
        ecgrasp::io::ParsePose(AsJson(robot_base, "robot_base"), "robot_base")};
    ecgrasp::robot::RobotModel::FromUrdfFile(robot->urdf_path);  // a bad URDF: ValueError here
  } else if (!urdf.is_none()) {
    throw py::value_error("urdf: goes with robot_base");
  }
  ecgrasp::perception::DepthImage image = DepthOf(depth, cam.intrinsics);
  py::gil_scoped_release release;
  ecgrasp::pipeline::PlanInputs inputs =
      ecgrasp::pipeline::MakePlanInputs(std::move(image), cam, box, "camera", "object");
  inputs.X_WH = X_WH;
  inputs.robot = robot;
  return {ecgrasp::pipeline::PlanFromDepth(inputs, p), p.eces.so3_level};
}

// A scene: a dict like scene.json, or the path of one (str or os.PathLike).
ecgrasp::scene::Scene SceneOf(const py::handle& scene) {
  if (py::isinstance<py::dict>(scene)) {
    return ecgrasp::scene::ParseScene(AsJson(scene, "scene"), "scene");
  }
  if (py::isinstance<py::str>(scene) || py::hasattr(scene, "__fspath__")) {
    return ecgrasp::scene::ReadSceneFile(PathOf(scene));
  }
  throw py::value_error("scene: expected a dict like scene.json or the path of one");
}

template <typename T>
py::array_t<T> ImageArray(const std::vector<T>& pixels, int rows, int cols) {
  py::array_t<T> out({rows, cols});
  std::copy(pixels.begin(), pixels.end(), out.mutable_data());
  return out;
}

py::tuple Render(const py::object& scene_arg) {
  const ecgrasp::scene::Scene scene = SceneOf(scene_arg);
  ecgrasp::scene::RenderedFrame frame;
  std::string truth;
  {
    py::gil_scoped_release release;
    frame = ecgrasp::scene::Render(scene);
    truth =
        ecgrasp::scene::FormatGroundTruth(scene, ecgrasp::scene::ComputeGroundTruth(scene, frame));
  }
  return py::make_tuple(ImageArray(frame.depth, frame.height(), frame.width()),
                        ImageArray(frame.labels, frame.height(), frame.width()), FromJson(truth));
}

py::dict SimulateOne(const py::object& scene_arg, const PlanResult& planned, int plan,
                     bool collision_check, const py::object& urdf_arg,
                     const py::object& physics_arg) {
  const ecgrasp::scene::Scene scene = SceneOf(scene_arg);
  // The plans.json to_json() gives, read back: the run is ecgrasp-sim's on that file, to the
  // bit.
  const ecgrasp::io::PlanFile file = ecgrasp::io::ReadBack(planned.File());
  const int count = static_cast<int>(file.plans.size());
  if (plan < 0 || plan >= count) {
    throw py::value_error("plan: " + std::to_string(plan) +
                          " is not a plan index (the result has " + std::to_string(count) +
                          (count == 1 ? " plan)" : " plans)"));
  }
  const std::string urdf =
      urdf_arg.is_none() ? ecgrasp::robot::DefaultUrdfPath() : PathOf(urdf_arg);
  ecgrasp::sim::PhysicsParams physics;
  if (!physics_arg.is_none())
    physics = ecgrasp::sim::ParsePhysicsParams(AsJson(physics_arg, "physics"), "physics");
  std::string report;
  {
    py::gil_scoped_release release;
    const ecgrasp::robot::RobotModel model = ecgrasp::robot::RobotModel::FromUrdfFile(urdf);
    std::optional<ecgrasp::robot::MotionCollisionChecker> checker;
    if (collision_check) checker.emplace(ecgrasp::sim::SceneCollisionChecker(scene, model, urdf));
    const ecgrasp::sim::PlanExecution run = ecgrasp::sim::RunPlanOfFile(
        scene, urdf, physics, model, file, plan, {}, checker ? &*checker : nullptr);
    report = ecgrasp::sim::FormatExecutionReport(scene.name, {run});
  }
  const py::object runs = FromJson(report)["plans"];
  return runs[py::int_(0)];
}

py::list Plans(const PlanResult& planned) {
  py::list plans;
  for (const auto& plan : planned.result.planner.search.plans) {
    py::dict d;
    d["ece_ids"] = plan.ece_ids;
    d["grasp_kind"] = std::string(ecgrasp::ece::ToString(plan.grasp_kind));
    d["score"] = plan.score;
    plans.append(d);
  }
  return plans;
}

py::list Eces(const PlanResult& planned) {
  py::list eces;
  for (const auto& e : planned.result.eces) {
    py::dict d;
    d["id"] = e.id;
    d["kind"] = std::string(ecgrasp::ece::ToString(e.kind));
    const Eigen::Vector3d c = e.obb.center();
    const Eigen::Vector3d h = e.obb.half_extents();
    const Eigen::Quaterniond q(e.obb.rotation());
    d["center"] = py::array_t<double>(3, c.data());
    d["half_extents_m"] = py::array_t<double>(3, h.data());
    d["rotation_quat_wxyz"] = py::make_tuple(q.w(), q.x(), q.y(), q.z());
    py::list modes;
    for (const auto m : {ecgrasp::core::ContactMode::kAway, ecgrasp::core::ContactMode::kCaged,
                         ecgrasp::core::ContactMode::kGrasped}) {
      if (e.modes.Contains(m)) modes.append(std::string(ecgrasp::core::ToString(m)));
    }
    d["modes"] = modes;
    d["force_N"] = py::array_t<double>(3, e.wrench.force_N.data());
    d["torque_Nm"] = py::array_t<double>(3, e.wrench.torque_Nm.data());
    eces.append(d);
  }
  return eces;
}

}  // namespace

PYBIND11_MODULE(_ecgrasp, m) {
  m.doc() =
      "ecgrasp: grasp planning that exploits environmental constraints (Eppner & Brock 2015). "
      "plan() takes a depth image as a numpy array; render() makes one of a scene; simulate() "
      "executes a plan on the simulated WAM + BarrettHand.";
  // The library's errors are one line naming the input and the field: bad input, ValueError.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::runtime_error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  py::class_<PlanResult>(m, "PlanResult", "Plans, ECEs and timings of one depth image.")
      .def_property_readonly("plans", &Plans,
                             "list of dicts: ece_ids, grasp_kind, score, best first (ranked)")
      .def_property_readonly("eces", &Eces,
                             "list of dicts: id, kind, center, rotation_quat_wxyz, "
                             "half_extents_m, modes, force_N, torque_Nm (world frame)")
      .def_property_readonly(
          "timings", [](const PlanResult& r) { return r.result.timings_s; },
          "wall-clock seconds per stage")
      .def(
          "to_json", [](const PlanResult& r) { return ecgrasp::io::FormatPlanFile(r.File()); },
          "plans.json, as ecgrasp-plan --out writes it");
  m.def("plan", &Plan, py::arg("depth"), py::arg("camera"), py::arg("object"), py::kw_only(),
        py::arg("depth_scale") = py::none(), py::arg("camera_pose") = py::none(),
        py::arg("hand_pose") = py::none(), py::arg("params") = py::none(),
        py::arg("robot_base") = py::none(), py::arg("urdf") = py::none(),
        "Plans grasps on a depth image: depth a 2-D numpy array (uint16 in units of depth_scale, "
        "or float32 in metres), camera a dict like camera.json or (fx, fy, cx, cy), object a "
        "dict like object.json or (center, quaternion_wxyz, extents_m), camera_pose "
        "{translation, rotation_quat_wxyz} (X_WC), hand_pose likewise (world frame; default: as "
        "ecgrasp-plan), params a dict like ecgrasp-plan --params, robot_base the robot's base "
        "pose likewise (world frame; with it the default start pose is one the arm stands at, "
        "as ecgrasp-plan --robot-base) and urdf its URDF path (default: the bundled WAM + "
        "BH-262). Raises ValueError on bad input.");
  m.def("render", &Render, py::arg("scene"),
        "Renders a scene (a dict like scene.json, or its path) with its sensor model, as "
        "ecgrasp-render: (depth uint16 (h, w) in units of the camera's depth_scale, labels "
        "uint16 (h, w), ground_truth dict as ground_truth.json).");
  m.def(
      "scene_camera",
      [](const py::object& scene) {
        const ecgrasp::scene::Scene s = SceneOf(scene);
        return FromJson(ecgrasp::io::FormatCameraFile(ecgrasp::scene::CameraFileOf(s)));
      },
      py::arg("scene"), "The scene's camera as a camera.json dict (with pose_world_camera).");
  m.def(
      "scene_object",
      [](const py::object& scene) {
        const ecgrasp::scene::Scene s = SceneOf(scene);
        return FromJson(ecgrasp::io::FormatObjectFile(ecgrasp::scene::ObjectFileOf(s)));
      },
      py::arg("scene"), "The scene's target object box as an object.json dict (world frame).");
  m.def("simulate", &SimulateOne, py::arg("scene"), py::arg("plan_result"), py::arg("plan") = 0,
        py::kw_only(), py::arg("collision_check") = true, py::arg("urdf") = py::none(),
        py::arg("physics") = py::none(),
        "Executes plan `plan` (0-based) of plan_result, planned on a rendering of `scene` with "
        "its camera pose, on the simulated WAM + BH-262, as ecgrasp-sim --plans: a dict with "
        "outcome, reason, failed_mode, object_rise_m, modes, ... (one entry of "
        "execution.json's plans).");
  m.def(
      "default_urdf", [] { return ecgrasp::robot::DefaultUrdfPath(); },
      "The bundled WAM 7-DOF + BH-262 URDF that simulate() uses by default.");
  m.def(
      "read_depth_png",
      [](const std::string& path) {
        const ecgrasp::io::Image<std::uint16_t> png = ecgrasp::io::ReadPng16(path);
        return ImageArray(png.data, png.height, png.width);
      },
      py::arg("path"), "A 16-bit depth PNG as a (height, width) uint16 array.");
}
