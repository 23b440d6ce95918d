#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ecgrasp::io {

/// A single-channel image, row-major.
template <typename T>
struct Image {
  int width = 0;
  int height = 0;
  std::vector<T> data;
};

/// Writes a 16-bit (depth, labels) or 8-bit single-channel PNG.
/// @throws std::invalid_argument if data.size() != width·height, std::runtime_error naming
/// the path if it cannot be written.
void WritePng16(const std::string& path, const Image<std::uint16_t>& image);
void WritePng8(const std::string& path, const Image<std::uint8_t>& image);

/// Reads a 16-bit single-channel PNG. @throws std::runtime_error naming the path when the file
/// is missing, not an image, has colour channels or is not 16-bit.
Image<std::uint16_t> ReadPng16(const std::string& path);
/// Reads an 8-bit single-channel PNG (same errors).
Image<std::uint8_t> ReadPng8(const std::string& path);

}  // namespace ecgrasp::io
