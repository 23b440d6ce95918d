// The Python module `ecgrasp`: plan from a numpy depth array (issue 19, its planning part).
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

namespace py = pybind11;

namespace {

using ecgrasp::pipeline::PlanResult;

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

PlanResult Plan(const py::array& depth, const py::object& camera, const py::object& object,
                const py::object& depth_scale, const py::object& hand_pose,
                const py::object& params) {
  ecgrasp::io::CameraFile cam = ecgrasp::io::ParseCameraFile(AsJson(camera, "camera"), "camera");
  if (!depth_scale.is_none()) {
    const double scale = depth_scale.cast<double>();
    if (!(std::isfinite(scale) && scale > 0.0 && scale <= 10.0)) {
      throw py::value_error("depth_scale: must be in (0, 10] metres per unit");
    }
    cam.intrinsics.depth_scale = scale;
  }
  const ecgrasp::io::ObjectFile box =
      ecgrasp::io::ParseObjectFile(AsJson(object, "object"), "object");
  ecgrasp::pipeline::PipelineParams p;
  if (!params.is_none())
    p = ecgrasp::pipeline::ParsePipelineParams(AsJson(params, "params"), "params");
  std::optional<Eigen::Isometry3d> X_WH;
  if (!hand_pose.is_none())
    X_WH = ecgrasp::io::ParsePose(AsJson(hand_pose, "hand_pose"), "hand_pose");
  ecgrasp::perception::DepthImage image = DepthOf(depth, cam.intrinsics);
  py::gil_scoped_release release;
  ecgrasp::pipeline::PlanInputs inputs =
      ecgrasp::pipeline::MakePlanInputs(std::move(image), cam, box, "camera", "object");
  inputs.X_WH = X_WH;
  return ecgrasp::pipeline::PlanFromDepth(inputs, p);
}

py::list Plans(const PlanResult& r) {
  py::list plans;
  for (const auto& plan : r.planner.search.plans) {
    py::dict d;
    d["ece_ids"] = plan.ece_ids;
    d["grasp_kind"] = std::string(ecgrasp::ece::ToString(plan.grasp_kind));
    d["score"] = plan.score;
    plans.append(d);
  }
  return plans;
}

py::list Eces(const PlanResult& r) {
  py::list eces;
  for (const auto& e : r.eces) {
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

PYBIND11_MODULE(ecgrasp, m) {
  m.doc() =
      "ecgrasp: grasp planning that exploits environmental constraints (Eppner & Brock 2015). "
      "plan() takes a depth image as a numpy array; read_depth_png() reads one.";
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
          "timings", [](const PlanResult& r) { return r.timings_s; },
          "wall-clock seconds per stage")
      .def(
          "to_json",
          [](const PlanResult& r) {
            return ecgrasp::io::FormatPlanFile(
                ecgrasp::pipeline::ToPlanFile(r, ecgrasp::ece::EceParams().so3_level));
          },
          "plans.json, as ecgrasp-plan --out writes it");
  m.def("plan", &Plan, py::arg("depth"), py::arg("camera"), py::arg("object"), py::kw_only(),
        py::arg("depth_scale") = py::none(), py::arg("hand_pose") = py::none(),
        py::arg("params") = py::none(),
        "Plans grasps on a depth image: depth a 2-D numpy array (uint16 in units of depth_scale, "
        "or float32 in metres), camera a dict like camera.json, object a dict like object.json, "
        "hand_pose a dict like ecgrasp-plan --hand-pose (world frame; default: as ecgrasp-plan), "
        "params a dict like ecgrasp-plan --params. Raises ValueError on bad input.");
  m.def(
      "read_depth_png",
      [](const std::string& path) {
        const ecgrasp::io::Image<std::uint16_t> png = ecgrasp::io::ReadPng16(path);
        py::array_t<std::uint16_t> out({png.height, png.width});
        std::copy(png.data.begin(), png.data.end(), out.mutable_data());
        return out;
      },
      py::arg("path"), "A 16-bit depth PNG as a (height, width) uint16 array.");
}
