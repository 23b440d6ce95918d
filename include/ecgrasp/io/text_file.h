#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace ecgrasp::io {

/// The largest text input the readers accept [bytes]: 64 MiB (a plans.json of 100 000 ECEs is
/// about 40 MB; a camera.json or params file is a few KB).
inline constexpr std::size_t kMaxTextFileBytes = std::size_t{64} << 20;

/// Reads a whole text file of at most kMaxTextFileBytes. Refuses, naming the path, what is not
/// a regular file (a directory, a device such as /dev/zero, a FIFO, a socket) before opening it,
/// so that nothing hangs or reads without end. @throws std::runtime_error naming the path.
std::string ReadTextFile(const std::string& path);

/// Writes text to a file. @throws std::runtime_error naming the path.
void WriteTextFile(const std::string& path, const std::string& text);

/// Checks that `path` names a regular file of at most max_bytes before it is opened (the
/// checks of ReadTextFile, for binary readers); `what` names the kind of file in messages
/// ("PNG file"). @throws std::runtime_error naming the path.
void CheckRegularFile(const std::string& path, std::size_t max_bytes, const char* what);

/// A decimal number and nothing else, surrounding white space allowed: strtod's syntax without
/// trailing text, finite, not out of range ("1e400" and "0.001abc" are not numbers).
std::optional<double> ParseNumber(const std::string& text);

/// `text` made safe to print on one line in a message: control characters and bytes that are
/// not valid UTF-8 become \n, \t, \xNN escapes; the result is cut to about max_chars with
/// "..." appended.
std::string Printable(std::string_view text, std::size_t max_chars = 80);

}  // namespace ecgrasp::io
