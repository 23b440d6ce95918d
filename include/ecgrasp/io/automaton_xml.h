#pragma once

#include <string>

#include "ecgrasp/control/hybrid_automaton.h"

namespace ecgrasp::io {

/// The automaton as XML in the schema of the hybrid automaton library of TU Berlin's Robotics
/// and Biology Lab (tu-rbo/hybrid-automaton-library, the format of the paper's lab's
/// ec_grasp_planner): HybridAutomaton › ControlMode › ControlSet › Controller, and
/// ControlSwitch › JumpCondition › Sensor. Matrices are written "[rows,cols]a,b;c,d". The
/// mapping (README.md, "File formats"): each mode a ControlSet with an
/// InterpolatedHTransformController (position-controlled palm; goal [4, 4k], the k waypoints
/// side by side) or a ForceHTransformController (some directions force-controlled:
/// desired_force_dimension, desired_wrench, task_frame) and a BarrettHandController; every
/// condition a JumpCondition: pose → FramePoseSensor NORM_TRANSFORM, wrench change →
/// ForceTorqueSensor THRESH_UPPER_BOUND on the predicted direction, unexpected wrench →
/// ForceTorqueSensor NORM_L2 negated, stall → JointVelocitySensor, pre-shape reached →
/// JointConfigurationSensor, timeout → ClockSensor THRESH_UPPER_BOUND; the ends "success" and
/// "failure" are empty modes (rxControlSet). ecgrasp's exact semantics ride along as extra
/// attributes (ecgrasp_*) that the library ignores.
/// @throws std::invalid_argument if the automaton is not valid (HybridAutomaton::IsValid).
std::string FormatAutomatonXml(const control::HybridAutomaton& automaton);

/// Writes FormatAutomatonXml(automaton). @throws std::runtime_error if it cannot be written.
void WriteAutomatonXmlFile(const control::HybridAutomaton& automaton, const std::string& path);

}  // namespace ecgrasp::io
