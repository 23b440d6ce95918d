#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace ecgrasp::io {

/// A single-channel image, row-major.
template <typename T>
struct Image {
  int width = 0;
  int height = 0;
  std::vector<T> data;
};

/// An 8-bit RGB image, row-major, 3 samples (r, g, b) per pixel.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
};

/// Writes an 8-bit RGB PNG. @throws std::invalid_argument if rgb.size() != 3·width·height,
/// std::runtime_error naming the path if it cannot be written.
void WritePngRgb(const std::string& path, const RgbImage& image);

/// Writes a 16-bit (depth, labels) or 8-bit single-channel PNG.
/// @throws std::invalid_argument if data.size() != width·height, std::runtime_error naming
/// the path if it cannot be written.
void WritePng16(const std::string& path, const Image<std::uint16_t>& image);
void WritePng8(const std::string& path, const Image<std::uint8_t>& image);

/// A PNG's samples as stored: 1–4 interleaved channels (a palette image as RGB) of 8 or 16
/// bits (fewer bits widened to 8), row-major, each sample in a uint16_t.
struct PngSamples {
  int width = 0;
  int height = 0;
  int channels = 0;
  int bit_depth = 0;
  std::vector<std::uint16_t> samples;
};

/// The largest PNG file the readers open [bytes] (a 4096 x 4096 16-bit image is 32 MiB raw).
inline constexpr std::size_t kMaxPngFileBytes = std::size_t{256} << 20;

/// A PNG's width and height from its header, without decoding it (to compare with the
/// camera's before anything is allocated). @throws std::runtime_error naming the path when it
/// is not a regular file of at most kMaxPngFileBytes or not a PNG.
std::pair<int, int> ReadPngSize(const std::string& path);

/// True when the file starts with the PNG signature (false when it cannot be read).
bool IsPngFile(const std::string& path);

/// Reads any PNG of at most core::CameraIntrinsics::kMaxPixels (checked from the header
/// before the pixels are allocated; 16-bit samples are decoded in place) with libpng, which
/// prints nothing: its warnings are dropped and its errors become the exception's message. @throws
/// std::runtime_error naming the path when the file is missing, not a PNG, or corrupt or truncated
/// ("<path>: corrupt or truncated PNG: <libpng's reason>").
PngSamples ReadPng(const std::string& path);

/// Reads a 16-bit single-channel PNG. @throws std::runtime_error naming the path as ReadPng
/// does, and when it has colour channels or is not 16-bit.
Image<std::uint16_t> ReadPng16(const std::string& path);
/// Reads an 8-bit single-channel PNG (same errors).
Image<std::uint8_t> ReadPng8(const std::string& path);

}  // namespace ecgrasp::io
