#include "ecgrasp/io/text_file.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ecgrasp::io {

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::runtime_error(path + ": read error");
  return text.str();
}

void WriteTextFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open file for writing");
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path + ": write error");
}

}  // namespace ecgrasp::io
