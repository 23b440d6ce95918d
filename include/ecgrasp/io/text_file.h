#pragma once

#include <string>

namespace ecgrasp::io {

/// Reads a whole text file. @throws std::runtime_error naming the path if it cannot be read.
std::string ReadTextFile(const std::string& path);

/// Writes text to a file. @throws std::runtime_error naming the path.
void WriteTextFile(const std::string& path, const std::string& text);

}  // namespace ecgrasp::io
