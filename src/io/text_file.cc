#include "ecgrasp/io/text_file.h"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace ecgrasp::io {

void CheckRegularFile(const std::string& path, std::size_t max_bytes, const char* what) {
  if (path.empty()) throw std::runtime_error(std::string("empty path for a ") + what);
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    const std::string reason = std::strerror(errno);
    throw std::runtime_error(Printable(path, 200) + ": cannot open " + what + " (" + reason + ")");
  }
  if (S_ISDIR(info.st_mode)) {
    throw std::runtime_error(Printable(path, 200) + ": is a directory, expected a " + what);
  }
  if (!S_ISREG(info.st_mode)) {
    throw std::runtime_error(Printable(path, 200) +
                             ": is not a regular file (a device, FIFO or socket), expected a " +
                             what);
  }
  if (static_cast<unsigned long long>(info.st_size) > max_bytes) {
    throw std::runtime_error(Printable(path, 200) + ": " + std::to_string(info.st_size) +
                             " bytes, more than the " + std::to_string(max_bytes >> 20) +
                             " MiB a " + what + " may have");
  }
}

std::string ReadTextFile(const std::string& path) {
  CheckRegularFile(path, kMaxTextFileBytes, "text file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(Printable(path, 200) + ": cannot open file for reading");
  std::string text;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxTextFileBytes) {  // grown since the check
      throw std::runtime_error(Printable(path, 200) + ": more than the " +
                               std::to_string(kMaxTextFileBytes >> 20) +
                               " MiB a text file may have");
    }
  }
  if (in.bad()) throw std::runtime_error(Printable(path, 200) + ": read error");
  return text;
}

void WriteTextFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(Printable(path, 200) + ": cannot open file for writing");
  out << text;
  out.close();
  if (!out) throw std::runtime_error(Printable(path, 200) + ": write error");
}

namespace {

// Length of the valid UTF-8 sequence starting at s[i] (1–4), or 0 if it is not one.
std::size_t Utf8Length(std::string_view s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = byte(i);
  std::size_t n = 0;
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
  }
  // Overlong three- and four-byte forms, surrogates and code points above U+10FFFF.
  if (c == 0xE0 && byte(i + 1) < 0xA0) return 0;
  if (c == 0xED && byte(i + 1) > 0x9F) return 0;
  if (c == 0xF0 && byte(i + 1) < 0x90) return 0;
  if (c == 0xF4 && byte(i + 1) > 0x8F) return 0;
  return n;
}

}  // namespace

std::optional<double> ParseNumber(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return std::nullopt;
  const size_t last = text.find_last_not_of(" \t\r\n");
  const std::string trimmed = text.substr(first, last - first + 1);
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(trimmed.c_str(), &end);
  if (*end != '\0' || errno != 0 || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::string Printable(std::string_view text, std::size_t max_chars) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    if (out.size() >= max_chars) {
      out += "...";
      break;
    }
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7F) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", c);
      out += hex;
    } else if (c < 0x80) {
      out += static_cast<char>(c);
    } else if (const std::size_t n = Utf8Length(text, i)) {
      out.append(text.substr(i, n));
      i += n;
      continue;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", c);
      out += hex;
    }
    ++i;
  }
  return out;
}

}  // namespace ecgrasp::io
