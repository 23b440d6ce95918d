// What every reader of text input shares: regular files only and a size cap (ReadTextFile), a
// nesting limit on JSON, and messages that stay one line (Printable).
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "ecgrasp/io/camera_file.h"
#include "ecgrasp/io/png_image.h"
#include "ecgrasp/io/text_file.h"

namespace ecgrasp::io {
namespace {

std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(ParseNumberTest, NumbersAndNothingElse) {
  EXPECT_EQ(ParseNumber("2.5"), 2.5);
  EXPECT_EQ(ParseNumber(" -3e-2\r\n"), -0.03);
  EXPECT_EQ(ParseNumber("0x10"), 16.0);  // strtod's syntax
  for (const char* bad : {"", "  ", "0.001abc", "1 2", "1e400", "nan", "inf", "-", "e5"}) {
    EXPECT_FALSE(ParseNumber(bad).has_value()) << bad;
  }
}

TEST(PrintableTest, EscapesControlsAndInvalidUtf8AndKeepsValidUtf8) {
  EXPECT_EQ(Printable("plain text"), "plain text");
  EXPECT_EQ(Printable("wor\nld\t\r"), "wor\\nld\\t\\r");
  EXPECT_EQ(Printable(std::string("a\0b", 3)), "a\\x00b");
  EXPECT_EQ(Printable("\x7F"), "\\x7F");
  EXPECT_EQ(Printable("caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80"),
            "caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80");
  EXPECT_EQ(Printable("\xFF"), "\\xFF");
  EXPECT_EQ(Printable("\xC3"), "\\xC3");                             // truncated sequence
  EXPECT_EQ(Printable("\xC0\xAF"), "\\xC0\\xAF");                    // overlong '/'
  EXPECT_EQ(Printable("\xED\xA0\x80"), "\\xED\\xA0\\x80");           // a surrogate
  EXPECT_EQ(Printable("\xF4\x90\x80\x80"), "\\xF4\\x90\\x80\\x80");  // above U+10FFFF
  EXPECT_EQ(Printable(std::string(1000, 'x'), 10), std::string(10, 'x') + "...");
}

class TextFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/text_input_" + std::to_string(getpid());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string dir_;
};

TEST_F(TextFileTest, OnlyRegularFilesUpToTheCapAreRead) {
  std::ofstream(dir_ + "/a.json") << "{}";
  EXPECT_EQ(ReadTextFile(dir_ + "/a.json"), "{}");
  EXPECT_NE(MessageOf([&] { ReadTextFile(dir_); }).find(": is a directory"), std::string::npos);
  EXPECT_NE(MessageOf([] { ReadTextFile("/dev/zero"); }).find("/dev/zero: is not a regular file"),
            std::string::npos);
  const std::string fifo = dir_ + "/fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(MessageOf([&] { ReadTextFile(fifo); }).find(": is not a regular file"),
            std::string::npos);  // refused without opening it: no hang
  EXPECT_NE(MessageOf([&] { ReadTextFile(dir_ + "/missing.json"); }).find(": cannot open"),
            std::string::npos);
  std::ofstream(dir_ + "/big.json") << "{";
  std::filesystem::resize_file(dir_ + "/big.json", kMaxTextFileBytes + 1);  // sparse
  EXPECT_NE(MessageOf([&] { ReadTextFile(dir_ + "/big.json"); }).find("more than the 64 MiB"),
            std::string::npos);
  std::filesystem::resize_file(dir_ + "/big.json", kMaxTextFileBytes);
  EXPECT_EQ(ReadTextFile(dir_ + "/big.json").size(), kMaxTextFileBytes);
}

// 63 arrays inside the top-level object (the deepest starts with 63 containers around it) are
// parsed; 64 are refused while parsing, naming the file.
TEST(JsonDepthTest, SixtyFourLevelsAreTheLimit) {
  auto nested = [](int arrays) {
    return "{\"deep\": " + std::string(static_cast<std::size_t>(arrays), '[') +
           std::string(static_cast<std::size_t>(arrays), ']') + "}";
  };
  const std::string ok = MessageOf([&] { ParseObjectFile(nested(63), "o.json"); });
  EXPECT_EQ(ok.find("nested deeper"), std::string::npos) << ok;
  EXPECT_NE(ok.find("o.json: frame: missing"), std::string::npos) << ok;
  const std::string deep = MessageOf([&] { ParseObjectFile(nested(64), "o.json"); });
  EXPECT_EQ(deep, "o.json: not accepted: arrays and objects nested deeper than 64 levels");
  // Messages stay short however long the offending text: here the parser's own message, which
  // quotes the 100 000-digit number, is cut.
  const std::string big = MessageOf(
      [&] { ParseObjectFile("{\"frame\": [" + std::string(100000, '1') + "]}", "o.json"); });
  EXPECT_LT(big.size(), 300u) << big;
}

TEST_F(TextFileTest, PngSizeComesFromTheHeaderAlone) {
  WritePng16(dir_ + "/d.png", {7, 5, std::vector<std::uint16_t>(35, 1)});
  EXPECT_EQ(ReadPngSize(dir_ + "/d.png"), std::make_pair(7, 5));
  std::ofstream(dir_ + "/t.png") << "not a png at all, longer than 24 bytes";
  EXPECT_NE(MessageOf([&] { ReadPngSize(dir_ + "/t.png"); }).find(": not a PNG file"),
            std::string::npos);
  EXPECT_NE(MessageOf([] { ReadPngSize("/dev/zero"); }).find("is not a regular file"),
            std::string::npos);
}

}  // namespace
}  // namespace ecgrasp::io
