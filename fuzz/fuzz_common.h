#pragma once

// What every fuzz target checks besides the sanitizers: a reader either returns or throws one
// of its documented exceptions (std::runtime_error for bad input, std::invalid_argument for bad
// values) with a message of one non-empty line; anything else (another exception type, a
// message over two lines) aborts, and libFuzzer reports the input.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

namespace ecgrasp::fuzz {

inline void CheckMessage(const char* what) {
  const std::string message = what;
  if (message.empty() || message.find('\n') != std::string::npos || message.size() > 2000) {
    std::fprintf(stderr, "fuzz: a message that is not one line: \"%s\"\n", what);
    std::abort();
  }
}

/// Runs `read`, accepting a return or a documented exception with a one-line message.
template <typename Read>
void ExpectOnlyDocumentedErrors(Read read) {
  try {
    read();
  } catch (const std::runtime_error& e) {
    CheckMessage(e.what());
  } catch (const std::invalid_argument& e) {
    CheckMessage(e.what());
  }
}

inline std::string Text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// A file of this process holding the input (for readers that take a path), with `suffix`.
inline std::string WriteInput(const std::uint8_t* data, std::size_t size, const char* suffix) {
  const std::string path = "/tmp/ecgrasp_fuzz_" + std::to_string(::getpid()) + std::string(suffix);
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

}  // namespace ecgrasp::fuzz
