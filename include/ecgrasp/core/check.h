#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

/// @file
/// Argument checks that throw instead of aborting (Drake's DRAKE_THROW_UNLESS habit). The
/// library never catches these; apps and tests do.

namespace ecgrasp::core::internal {

[[noreturn]] inline void ThrowInvalidArgument(const char* condition, const std::string& message) {
  std::ostringstream out;
  out << message << " (failed check: " << condition << ")";
  throw std::invalid_argument(out.str());
}

}  // namespace ecgrasp::core::internal

/// Throws std::invalid_argument with `message` (any streamable expression) unless `condition`.
#define ECGRASP_THROW_UNLESS(condition, message)                                                 \
  do {                                                                                           \
    if (!(condition)) {                                                                          \
      std::ostringstream ecgrasp_check_message_;                                                 \
      ecgrasp_check_message_ << message;                                                         \
      ::ecgrasp::core::internal::ThrowInvalidArgument(#condition, ecgrasp_check_message_.str()); \
    }                                                                                            \
  } while (false)
