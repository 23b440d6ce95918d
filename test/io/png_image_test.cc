#include "ecgrasp/io/png_image.h"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <png.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace ecgrasp::io {
namespace {

const std::string kDir = (std::filesystem::temp_directory_path() / "ecgrasp_png_test").string();

std::string Path(const std::string& name) {
  std::filesystem::create_directories(kDir);
  return kDir + "/" + name;
}

std::string Bytes(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(file), {});
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// The message of the runtime_error that reading path throws, and what libpng printed meanwhile.
std::pair<std::string, std::string> ReadError(const std::string& path) {
  testing::internal::CaptureStderr();
  std::string message;
  try {
    ReadPng16(path);
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  return {message, testing::internal::GetCapturedStderr()};
}

// Written by OpenCV (libpng through cv::imwrite), read by ReadPng's own libpng calls: every
// 16-bit value, high byte and low byte, comes back, in an odd-sized image.
TEST(PngImageTest, SixteenAndEightBitImagesRoundTrip) {
  Image<std::uint16_t> depth{37, 11, {}};
  for (int i = 0; i < depth.width * depth.height; ++i) {
    depth.data.push_back(static_cast<std::uint16_t>((i * 2654435761u) >> 16));
  }
  depth.data[0] = 0;
  depth.data[1] = 65535;
  depth.data[2] = 256;
  WritePng16(Path("depth.png"), depth);
  const Image<std::uint16_t> back = ReadPng16(Path("depth.png"));
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 11);
  EXPECT_EQ(back.data, depth.data);

  Image<std::uint8_t> labels{5, 3, {0, 1, 2, 3, 4, 250, 251, 252, 253, 254, 255, 9, 8, 7, 6}};
  WritePng8(Path("labels.png"), labels);
  EXPECT_EQ(ReadPng8(Path("labels.png")).data, labels.data);
  // The same value as OpenCV reads it.
  const cv::Mat mat = cv::imread(Path("depth.png"), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(mat.at<std::uint16_t>(0, 5), depth.data[5]);
}

// An interlaced (Adam7) 16-bit PNG written with libpng from big-endian bytes set by hand.
TEST(PngImageTest, AnInterlacedPngIsReadInPixelOrder) {
  const int w = 37, h = 23;
  std::vector<png_byte> bytes(static_cast<size_t>(w) * h * 2);
  std::vector<std::uint16_t> expected;
  for (size_t i = 0; i < bytes.size() / 2; ++i) {
    const auto value = static_cast<std::uint16_t>((i * 40503u) & 0xffffu);
    expected.push_back(value);
    bytes[2 * i] = static_cast<png_byte>(value >> 8);
    bytes[2 * i + 1] = static_cast<png_byte>(value & 0xffu);
  }
  std::FILE* file = std::fopen(Path("interlaced.png").c_str(), "wb");
  ASSERT_NE(file, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, file);
  png_set_IHDR(png, info, w, h, 16, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_ADAM7,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  std::vector<png_bytep> rows;
  for (int v = 0; v < h; ++v) rows.push_back(bytes.data() + static_cast<size_t>(v) * w * 2);
  png_write_image(png, rows.data());
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  std::fclose(file);
  const Image<std::uint16_t> image = ReadPng16(Path("interlaced.png"));
  EXPECT_EQ(image.width, w);
  EXPECT_EQ(image.height, h);
  EXPECT_EQ(image.data, expected);
}

TEST(PngImageTest, ColourAndWrongBitDepthAreNamed) {
  cv::Mat colour(4, 6, CV_8UC3, cv::Scalar(10, 20, 30));
  ASSERT_TRUE(cv::imwrite(Path("colour.png"), colour));
  const PngSamples samples = ReadPng(Path("colour.png"));
  EXPECT_EQ(samples.channels, 3);
  EXPECT_EQ(samples.bit_depth, 8);
  ASSERT_EQ(samples.samples.size(), 4u * 6u * 3u);
  EXPECT_EQ(samples.samples[0], 30);  // OpenCV stores BGR, the PNG holds RGB
  EXPECT_EQ(ReadError(Path("colour.png")).first,
            Path("colour.png") + ": expected a single-channel 16-bit image, got 3 channels");
  WritePng8(Path("eight.png"), {2, 2, {1, 2, 3, 4}});
  EXPECT_EQ(ReadError(Path("eight.png")).first,
            Path("eight.png") + ": expected a 16-bit image, got another bit depth");
}

// A PNG cut short or with bytes overwritten, a file that is no PNG, and none: one message each
// naming the file, and libpng prints nothing of its own (OpenCV lets it print "libpng error").
TEST(PngImageTest, CorruptTruncatedOrMissingFilesGiveOneMessageAndPrintNothing) {
  Image<std::uint16_t> depth{64, 48, std::vector<std::uint16_t>(64 * 48)};
  // Hashed values: they do not compress away (a ramp did, below the 200 bytes needed here).
  for (size_t i = 0; i < depth.data.size(); ++i) {
    depth.data[i] = static_cast<std::uint16_t>((i * 2654435761u) >> 13);
  }
  WritePng16(Path("good.png"), depth);
  const std::string good = Bytes(Path("good.png"));
  ASSERT_GT(good.size(), 200u);
  WriteBytes(Path("truncated.png"), good.substr(0, good.size() / 2));
  std::string overwritten = good;
  for (size_t i = 100; i < 140; ++i) overwritten[i] = '\x5a';
  WriteBytes(Path("overwritten.png"), overwritten);
  for (const char* name : {"truncated.png", "overwritten.png"}) {
    const auto [message, printed] = ReadError(Path(name));
    EXPECT_EQ(message.rfind(Path(name) + ": corrupt or truncated PNG: ", 0), 0u) << message;
    EXPECT_EQ(printed, "") << name;
  }
  WriteBytes(Path("text.png"), "not a png at all");
  EXPECT_EQ(ReadError(Path("text.png")).first, Path("text.png") + ": not a PNG file");
  EXPECT_FALSE(IsPngFile(Path("text.png")));
  EXPECT_TRUE(IsPngFile(Path("good.png")));
  EXPECT_FALSE(IsPngFile(Path("absent.png")));
  EXPECT_EQ(ReadError(Path("absent.png")).first,
            Path("absent.png") + ": missing file or not an image");
}

}  // namespace
}  // namespace ecgrasp::io
