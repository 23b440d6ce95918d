#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

/// @file
/// Argument checks that throw instead of aborting (Drake's DRAKE_THROW_UNLESS habit). The
/// library never catches these; apps and tests do. The message is what users read: it says
/// what is wrong in their terms (the condition's source text is not appended to it).

namespace ecgrasp::core::internal {

[[noreturn]] inline void ThrowInvalidArgument(const std::string& message) {
  throw std::invalid_argument(message);
}

}  // namespace ecgrasp::core::internal

/// Throws std::invalid_argument with `message` (any streamable expression) unless `condition`.
#define ECGRASP_THROW_UNLESS(condition, message)                                     \
  do {                                                                               \
    if (!(condition)) {                                                              \
      std::ostringstream ecgrasp_check_message_;                                     \
      ecgrasp_check_message_ << message;                                             \
      ::ecgrasp::core::internal::ThrowInvalidArgument(ecgrasp_check_message_.str()); \
    }                                                                                \
  } while (false)
