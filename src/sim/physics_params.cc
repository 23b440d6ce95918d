#include "ecgrasp/sim/physics_params.h"

#include <cmath>
#include <stdexcept>

#include "ecgrasp/io/text_file.h"
#include "io/json_reader.h"

namespace ecgrasp::sim {

using io::internal::json;
using io::internal::ordered_json;
using io::internal::Reader;

bool PhysicsParams::IsValid(std::string* error) const {
  std::string message;
  auto positive = [&message](double value, const char* name) {
    if (message.empty() && !(std::isfinite(value) && value > 0.0)) {
      message = std::string(name) + " must be a finite number > 0";
    }
  };
  auto non_negative = [&message](double value, const char* name) {
    if (message.empty() && !(std::isfinite(value) && value >= 0.0)) {
      message = std::string(name) + " must be a finite number >= 0";
    }
  };
  // Bounded below too: 1e-7 s would take hours per simulated second, 1e-10 s overflowed the
  // step count.
  if (!(time_step_s >= 1e-4 && time_step_s <= 0.05)) {
    message = "time_step_s must be in [0.0001, 0.05] s";
  }
  non_negative(solver_residual_threshold, "solver_residual_threshold");
  if (message.empty() && (solver_iterations < 1 || solver_iterations > 10000)) {
    message = "solver_iterations must be in [1, 10000]";
  }
  if (message.empty() && !(contact_erp > 0.0 && contact_erp <= 1.0)) {
    message = "contact_erp must be in (0, 1]";
  }
  non_negative(hand_friction, "hand_friction");
  non_negative(arm_friction, "arm_friction");
  non_negative(object_rolling_friction_m, "object_rolling_friction_m");
  non_negative(object_spinning_friction_m, "object_spinning_friction_m");
  non_negative(contact_processing_threshold_m, "contact_processing_threshold_m");
  positive(collision_margin_m, "collision_margin_m");
  if (message.empty() && collision_margin_m > 0.01) message = "collision_margin_m must be <= 0.01";
  if (message.empty() && !(gravity_W.allFinite() && gravity_W.norm() <= 100.0)) {
    message = "gravity_W must be finite and at most 100 m/s^2";
  }
  if (message.empty() && !(hand_friction <= 10.0 && arm_friction <= 10.0)) {
    message = "hand_friction and arm_friction must be at most 10";
  }
  if (message.empty() && !(object_rolling_friction_m <= 0.1 && object_spinning_friction_m <= 0.1 &&
                           contact_processing_threshold_m <= 0.1)) {
    message =
        "object_rolling_friction_m, object_spinning_friction_m and "
        "contact_processing_threshold_m must be at most 0.1 m";
  }
  if (error != nullptr) *error = message;
  return message.empty();
}

std::string FormatPhysicsParams(const PhysicsParams& p) {
  ordered_json j;
  j["time_step_s"] = p.time_step_s;
  j["solver_iterations"] = p.solver_iterations;
  j["articulated_warm_starting"] = p.articulated_warm_starting;
  j["solver_residual_threshold"] = p.solver_residual_threshold;
  j["split_impulse"] = p.split_impulse;
  j["contact_erp"] = p.contact_erp;
  j["hand_friction"] = p.hand_friction;
  j["arm_friction"] = p.arm_friction;
  j["object_rolling_friction_m"] = p.object_rolling_friction_m;
  j["object_spinning_friction_m"] = p.object_spinning_friction_m;
  j["two_friction_directions"] = p.two_friction_directions;
  j["contact_processing_threshold_m"] = p.contact_processing_threshold_m;
  j["collision_margin_m"] = p.collision_margin_m;
  j["gravity_W"] = io::internal::Vector3Json(p.gravity_W);
  return j.dump(2) + "\n";
}

PhysicsParams ParsePhysicsParams(const std::string& json_text, const std::string& source) {
  const Reader r(source);
  const json root = io::internal::ParseObject(r, json_text, source);
  PhysicsParams p;
  const std::map<std::string, double*> doubles = {
      {"time_step_s", &p.time_step_s},
      {"solver_residual_threshold", &p.solver_residual_threshold},
      {"contact_erp", &p.contact_erp},
      {"hand_friction", &p.hand_friction},
      {"arm_friction", &p.arm_friction},
      {"object_rolling_friction_m", &p.object_rolling_friction_m},
      {"object_spinning_friction_m", &p.object_spinning_friction_m},
      {"contact_processing_threshold_m", &p.contact_processing_threshold_m},
      {"collision_margin_m", &p.collision_margin_m}};
  const std::map<std::string, bool*> booleans = {
      {"split_impulse", &p.split_impulse},
      {"two_friction_directions", &p.two_friction_directions},
      {"articulated_warm_starting", &p.articulated_warm_starting}};
  for (const auto& [key, value] : root.items()) {
    if (const auto it = doubles.find(key); it != doubles.end()) {
      *it->second = r.Number(value, key);
    } else if (const auto b = booleans.find(key); b != booleans.end()) {
      *b->second = r.Boolean(value, key);
    } else if (key == "solver_iterations") {
      p.solver_iterations = r.Integer(value, key);
    } else if (key == "gravity_W") {
      const json& a = r.Array(value, key);
      if (a.size() != 3) r.Fail(key, "expected 3 numbers");
      for (int i = 0; i < 3; ++i) p.gravity_W[i] = r.Number(a[i], Reader::Index(key, i));
    } else {
      r.Fail(key, "unknown parameter");
    }
  }
  std::string error;
  if (!p.IsValid(&error)) {
    const std::string field = error.substr(0, error.find(' '));
    r.Fail(field, error.substr(error.find(' ') + 1));
  }
  return p;
}

PhysicsParams ReadPhysicsParamsFile(const std::string& path) {
  return ParsePhysicsParams(io::ReadTextFile(path), path);
}

}  // namespace ecgrasp::sim
