#include "ecgrasp/io/png_image.h"

#include <filesystem>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "ecgrasp/core/check.h"

namespace ecgrasp::io {
namespace {

template <typename T>
void Write(const std::string& path, const Image<T>& image, int cv_type) {
  ECGRASP_THROW_UNLESS(
      image.width > 0 && image.height > 0 &&
          image.data.size() == static_cast<size_t>(image.width) * image.height,
      path << ": image data does not match its size " << image.width << "x" << image.height);
  const cv::Mat mat(image.height, image.width, cv_type, const_cast<T*>(image.data.data()));
  bool ok = false;
  try {
    ok = cv::imwrite(path, mat);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot write PNG: " + e.what());
  }
  if (!ok) throw std::runtime_error(path + ": cannot write PNG");
}

template <typename T>
Image<T> Read(const std::string& path, int cv_depth, const char* what) {
  // Checked here: OpenCV would also print a warning of its own.
  if (!std::filesystem::is_regular_file(path)) {
    throw std::runtime_error(path + ": missing file or not an image");
  }
  cv::Mat mat;
  try {
    mat = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot read image: " + e.what());
  }
  if (mat.empty()) throw std::runtime_error(path + ": missing file or not an image");
  if (mat.channels() != 1) {
    throw std::runtime_error(path + ": expected a single-channel " + what + " image, got " +
                             std::to_string(mat.channels()) + " channels");
  }
  if (mat.depth() != cv_depth) {
    throw std::runtime_error(path + ": expected a " + what + " image, got another bit depth");
  }
  Image<T> image;
  image.width = mat.cols;
  image.height = mat.rows;
  image.data.resize(static_cast<size_t>(mat.cols) * mat.rows);
  for (int v = 0; v < mat.rows; ++v) {
    const T* row = mat.ptr<T>(v);
    std::copy(row, row + mat.cols, image.data.begin() + static_cast<std::ptrdiff_t>(v) * mat.cols);
  }
  return image;
}

}  // namespace

void WritePng16(const std::string& path, const Image<std::uint16_t>& image) {
  Write(path, image, CV_16UC1);
}

void WritePng8(const std::string& path, const Image<std::uint8_t>& image) {
  Write(path, image, CV_8UC1);
}

Image<std::uint16_t> ReadPng16(const std::string& path) {
  return Read<std::uint16_t>(path, CV_16U, "16-bit");
}

Image<std::uint8_t> ReadPng8(const std::string& path) {
  return Read<std::uint8_t>(path, CV_8U, "8-bit");
}

}  // namespace ecgrasp::io
