#include "ecgrasp/io/png_image.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include <png.h>

#include "ecgrasp/core/camera.h"
#include "ecgrasp/core/check.h"
#include "ecgrasp/io/text_file.h"

namespace ecgrasp::io {
namespace {

// libpng's error handler (below) and the writing calls, between a setjmp and its longjmp: no
// object with a destructor lives in WriteRows' frame.
[[noreturn]] void OnPngError(png_structp png, png_const_charp message);
void OnPngWarning(png_structp /*png*/, png_const_charp /*message*/) {}

bool WriteRows(png_structp png, png_infop info, std::FILE* file, int width, int height,
               int color_type, int bit_depth, png_bytep* rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height),
               bit_depth, color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 1);  // fast, as OpenCV writes them
  png_write_info(png, info);
  const std::uint16_t one = 1;
  if (bit_depth == 16 && *reinterpret_cast<const unsigned char*>(&one) == 1) {
    png_set_swap(png);  // PNG is big-endian
  }
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  return true;
}

// Writes interleaved 8- or 16-bit samples with libpng (channels 1: grey, 3: RGB).
void WritePngSamples(const std::string& path, int width, int height, int channels, int bit_depth,
                     const void* samples) {
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "wb"),
                                                             &std::fclose);
  if (!file) throw std::runtime_error(Printable(path, 200) + ": cannot write PNG");
  std::string error;
  struct Writer {
    png_structp png = nullptr;
    png_infop info = nullptr;
    ~Writer() { png_destroy_write_struct(&png, info != nullptr ? &info : nullptr); }
  } writer;
  writer.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, &OnPngError, &OnPngWarning);
  if (writer.png != nullptr) writer.info = png_create_info_struct(writer.png);
  if (writer.info == nullptr) throw std::runtime_error(path + ": cannot write PNG: out of memory");
  const size_t row_bytes = static_cast<size_t>(width) * channels * (bit_depth / 8);
  std::vector<png_bytep> rows(static_cast<size_t>(height));
  auto* base = static_cast<png_bytep>(const_cast<void*>(samples));
  for (size_t v = 0; v < rows.size(); ++v) rows[v] = base + v * row_bytes;
  const int color_type = channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY;
  if (!WriteRows(writer.png, writer.info, file.get(), width, height, color_type, bit_depth,
                 rows.data())) {
    throw std::runtime_error(Printable(path, 200) + ": cannot write PNG: " + error);
  }
  if (std::fflush(file.get()) != 0)
    throw std::runtime_error(Printable(path, 200) + ": write error");
}

template <typename T>
void Write(const std::string& path, const Image<T>& image) {
  ECGRASP_THROW_UNLESS(
      image.width > 0 && image.height > 0 &&
          image.data.size() == static_cast<size_t>(image.width) * image.height,
      path << ": image data does not match its size " << image.width << "x" << image.height);
  WritePngSamples(path, image.width, image.height, 1, 8 * static_cast<int>(sizeof(T)),
                  image.data.data());
}

// libpng's error handler: keeps the reason and jumps back to ReadRows' setjmp.
[[noreturn]] void OnPngError(png_structp png, png_const_charp message) {
  *static_cast<std::string*>(png_get_error_ptr(png)) = message;
  png_longjmp(png, 1);
}

// The libpng calls, between a setjmp and the error handler's longjmp: no object with a
// destructor lives in this frame (a longjmp past one is undefined), so the buffers are the
// caller's. Fills *out but its samples, and *raw with the rows as stored; false on an error.
bool ReadRows(png_structp png, png_infop info, std::FILE* file, PngSamples* out,
              std::vector<png_byte>* raw, std::vector<png_bytep>* rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, file);
  png_set_sig_bytes(png, 8);  // ReadPng has read and checked them
  png_set_user_limits(png, core::CameraIntrinsics::kMaxSide_px,
                      core::CameraIntrinsics::kMaxSide_px);
  png_read_info(png, info);
  // The header's size is checked before anything is allocated for the pixels.
  if (static_cast<long long>(png_get_image_width(png, info)) * png_get_image_height(png, info) >
      core::CameraIntrinsics::kMaxPixels) {
    png_error(png, "image larger than 4096 x 4096 pixels");
  }
  if (png_get_color_type(png, info) == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (png_get_bit_depth(png, info) < 8) png_set_packing(png);
  const std::uint16_t one = 1;
  const bool little_endian = *reinterpret_cast<const unsigned char*>(&one) == 1;
  if (png_get_bit_depth(png, info) == 16 && little_endian) png_set_swap(png);  // PNG is big-endian
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  out->width = static_cast<int>(png_get_image_width(png, info));
  out->height = static_cast<int>(png_get_image_height(png, info));
  out->channels = png_get_channels(png, info);
  out->bit_depth = png_get_bit_depth(png, info);
  const size_t row_bytes = png_get_rowbytes(png, info);
  // 16-bit samples are decoded straight into out->samples (no second copy of the image).
  png_bytep base = nullptr;
  if (out->bit_depth == 16) {
    out->samples.resize(row_bytes * static_cast<size_t>(out->height) / 2);
    base = reinterpret_cast<png_bytep>(out->samples.data());
  } else {
    raw->resize(row_bytes * static_cast<size_t>(out->height));
    base = raw->data();
  }
  rows->resize(static_cast<size_t>(out->height));
  for (size_t v = 0; v < rows->size(); ++v) (*rows)[v] = base + v * row_bytes;
  png_read_image(png, rows->data());
  png_read_end(png, nullptr);
  return true;
}

template <typename T>
Image<T> ReadSingleChannel(const std::string& path, int bit_depth, const char* what) {
  PngSamples png = ReadPng(path);
  if (png.channels != 1) {
    throw std::runtime_error(path + ": expected a single-channel " + what + " image, got " +
                             std::to_string(png.channels) + " channels");
  }
  if (png.bit_depth != bit_depth) {
    throw std::runtime_error(path + ": expected a " + what + " image, got another bit depth");
  }
  Image<T> image;
  image.width = png.width;
  image.height = png.height;
  if constexpr (std::is_same_v<T, std::uint16_t>) {
    image.data = std::move(png.samples);
  } else {
    image.data.assign(png.samples.begin(), png.samples.end());
  }
  return image;
}

}  // namespace

bool IsPngFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  png_byte signature[8] = {};
  file.read(reinterpret_cast<char*>(signature), sizeof signature);
  return file.gcount() == sizeof signature && png_sig_cmp(signature, 0, sizeof signature) == 0;
}

std::pair<int, int> ReadPngSize(const std::string& path) {
  CheckRegularFile(path, kMaxPngFileBytes, "PNG file");
  std::ifstream file(path, std::ios::binary);
  // The signature, then the IHDR chunk: length, "IHDR", width and height (big-endian).
  unsigned char head[24] = {};
  file.read(reinterpret_cast<char*>(head), sizeof head);
  if (file.gcount() != sizeof head || png_sig_cmp(head, 0, 8) != 0 ||
      std::memcmp(head + 12, "IHDR", 4) != 0) {
    throw std::runtime_error(Printable(path, 200) + ": not a PNG file");
  }
  auto be32 = [&](int at) {
    return (static_cast<unsigned long>(head[at]) << 24) |
           (static_cast<unsigned long>(head[at + 1]) << 16) |
           (static_cast<unsigned long>(head[at + 2]) << 8) |
           static_cast<unsigned long>(head[at + 3]);
  };
  const unsigned long width = be32(16), height = be32(20);
  if (width == 0 || height == 0 || width > (1UL << 30) || height > (1UL << 30)) {
    throw std::runtime_error(Printable(path, 200) + ": corrupt PNG header (size " +
                             std::to_string(width) + "x" + std::to_string(height) + ")");
  }
  return {static_cast<int>(width), static_cast<int>(height)};
}

PngSamples ReadPng(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw std::runtime_error(path + ": missing file or not an image");
  }
  CheckRegularFile(path, kMaxPngFileBytes, "PNG file");
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                             &std::fclose);
  if (!file) throw std::runtime_error(path + ": cannot open for reading");
  // The signature from the open file, which libpng is then told it has read.
  png_byte signature[8] = {};
  if (std::fread(signature, 1, sizeof signature, file.get()) != sizeof signature ||
      png_sig_cmp(signature, 0, sizeof signature) != 0) {
    throw std::runtime_error(path + ": not a PNG file");
  }
  std::string error;
  struct Reader {  // libpng's structs, freed however ReadPng leaves
    png_structp png = nullptr;
    png_infop info = nullptr;
    ~Reader() { png_destroy_read_struct(&png, info != nullptr ? &info : nullptr, nullptr); }
  } reader;
  reader.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, &OnPngError, &OnPngWarning);
  if (reader.png != nullptr) reader.info = png_create_info_struct(reader.png);
  if (reader.info == nullptr) throw std::runtime_error(path + ": cannot read PNG: out of memory");
  PngSamples out;
  std::vector<png_byte> raw;
  std::vector<png_bytep> rows;
  if (!ReadRows(reader.png, reader.info, file.get(), &out, &raw, &rows)) {
    throw std::runtime_error(path + ": corrupt or truncated PNG: " + error);
  }
  if (out.bit_depth != 16) out.samples.assign(raw.begin(), raw.end());
  return out;
}

void WritePng16(const std::string& path, const Image<std::uint16_t>& image) { Write(path, image); }

void WritePng8(const std::string& path, const Image<std::uint8_t>& image) { Write(path, image); }

void WritePngRgb(const std::string& path, const RgbImage& image) {
  ECGRASP_THROW_UNLESS(
      image.width > 0 && image.height > 0 &&
          image.rgb.size() == 3 * static_cast<size_t>(image.width) * image.height,
      path << ": RGB data does not match its size " << image.width << "x" << image.height);
  WritePngSamples(path, image.width, image.height, 3, 8, image.rgb.data());
}

Image<std::uint16_t> ReadPng16(const std::string& path) {
  return ReadSingleChannel<std::uint16_t>(path, 16, "16-bit");
}

Image<std::uint8_t> ReadPng8(const std::string& path) {
  return ReadSingleChannel<std::uint8_t>(path, 8, "8-bit");
}

}  // namespace ecgrasp::io
