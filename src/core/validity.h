#pragma once

#include <cmath>
#include <string>

// Helpers of the parameter structs' IsValid checks (internal to the library).
namespace ecgrasp::core::internal {

/// The end of a failed check: *error, when asked for, says what is wrong; returns false.
inline bool Invalid(std::string* error, const std::string& what) {
  if (error != nullptr) *error = what;
  return false;
}

/// A finite number greater than zero.
inline bool Positive(double v) { return std::isfinite(v) && v > 0.0; }

/// A number in [lo, hi] (NaN is not).
inline bool InRange(double v, double lo, double hi) { return v >= lo && v <= hi; }

}  // namespace ecgrasp::core::internal
