// The entry of ecgrasp's OpenCV module and its TIFF/EXR reader.
#include <dlfcn.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>  // the flags only: the library is loaded lazily

#include "draw/draw_backend.h"
#include "ecgrasp/core/camera.h"
#include "ecgrasp/io/text_file.h"

namespace ecgrasp::draw::internal {
namespace {

// cv::imread from OpenCV's imgcodecs, loaded the first time a TIFF or EXR is read: linked, it
// pulls in about 140 shared libraries (GDAL and its tree) whose binding cost ~0.15 s.
cv::Mat ImreadLazily(const std::string& path, int flags) {
  using Imread = cv::Mat (*)(const std::string&, int);
  static std::string load_error;
  static const Imread imread = []() -> Imread {
    // OpenCV's own limit on decoded pixels, read when its codecs first run: ours (a TIFF or
    // EXR header may claim any size).
    ::setenv("OPENCV_IO_MAX_IMAGE_PIXELS",
             std::to_string(core::CameraIntrinsics::kMaxPixels).c_str(), 0);
    void* library = ::dlopen(ECGRASP_IMGCODECS_SONAME, RTLD_NOW | RTLD_LOCAL);
    if (library == nullptr) {
      load_error = ::dlerror();
      return nullptr;
    }
    // cv::imread(const std::string&, int), mangled (the C++ ABI of this build's compiler).
    void* symbol =
        ::dlsym(library, "_ZN2cv6imreadERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEEi");
    if (symbol == nullptr) load_error = ::dlerror();
    return reinterpret_cast<Imread>(symbol);
  }();
  if (imread == nullptr) {
    throw std::runtime_error(io::Printable(path, 200) + ": reading TIFF or EXR needs OpenCV's " +
                             ECGRASP_IMGCODECS_SONAME + ": " + load_error);
  }
  return imread(path, flags);
}

CvImage ReadImage(const std::string& path) {
  CvImage out;
  cv::Mat image;
  try {
    image = ImreadLazily(path, cv::IMREAD_UNCHANGED | cv::IMREAD_ANYDEPTH);
  } catch (const cv::Exception& e) {
    out.error = e.what();
    return out;
  }
  out.empty = image.empty();
  if (out.empty) return out;
  out.width = image.cols;
  out.height = image.rows;
  out.channels = image.channels();
  out.sixteen_bit = image.depth() == CV_16U;
  out.float_metres = image.depth() == CV_32F;
  if (out.channels != 1 || !(out.sixteen_bit || out.float_metres)) return out;
  const std::size_t n = static_cast<std::size_t>(image.cols) * static_cast<std::size_t>(image.rows);
  if (out.sixteen_bit) out.u16.resize(n);
  if (out.float_metres) out.f32.resize(n);
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * image.cols + u;
      if (out.sixteen_bit) out.u16[i] = image.at<std::uint16_t>(v, u);
      if (out.float_metres) out.f32[i] = image.at<float>(v, u);
    }
  }
  return out;
}

const DrawBackend kBackend = {&pipeline::WriteOverlayDrawn, &sim::DrawExecutionFrameDrawn,
                              &ReadImage};

}  // namespace
}  // namespace ecgrasp::draw::internal

extern "C" const ecgrasp::draw::internal::DrawBackend* ecgrasp_draw_backend() {
  return &ecgrasp::draw::internal::kBackend;
}
