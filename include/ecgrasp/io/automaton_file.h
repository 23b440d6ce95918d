#pragma once

#include <string>

#include "ecgrasp/control/hybrid_automaton.h"

namespace ecgrasp::io {

/// An automaton as JSON ("format": "ecgrasp.automaton", "version": 1; README.md, "File
/// formats"): its plan, start pose, hand frame, modes (hand command, trajectory, task frame and
/// force-controlled directions) and switches (source, target mode name or "success" /
/// "failure", conditions by type). SI units, quaternions w, x, y, z; numbers round-trip exactly,
/// rotations (matrices written as quaternions) to 1e-15.
/// @throws std::invalid_argument if the automaton is not valid (HybridAutomaton::IsValid).
std::string FormatAutomaton(const control::HybridAutomaton& automaton);

/// Parses FormatAutomaton's output; `source_name` prefixes every error.
/// @throws std::runtime_error naming the source and the field (a missing or mistyped field, an
///   unknown mode kind, condition type or switch target), or the automaton's IsValid problem.
control::HybridAutomaton ParseAutomaton(const std::string& json_text,
                                        const std::string& source_name);

/// Reads and parses a file. @throws std::runtime_error on an unreadable file or bad contents.
control::HybridAutomaton ReadAutomatonFile(const std::string& path);

/// Writes FormatAutomaton(automaton). @throws std::runtime_error if it cannot be written.
void WriteAutomatonFile(const control::HybridAutomaton& automaton, const std::string& path);

}  // namespace ecgrasp::io
