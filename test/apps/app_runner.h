#pragma once

#include <array>
#include <cstdio>
#include <memory>
#include <string>

#include <sys/wait.h>

namespace ecgrasp::test {

struct AppRun {
  int exit_code;
  std::string output;  // stdout and stderr
};

/// Runs one of the built apps with a shell argument string.
inline AppRun RunApp(const std::string& app, const std::string& arguments) {
  const std::string command = std::string(ECGRASP_APPS_DIR) + "/" + app + " " + arguments + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  std::string output;
  std::array<char, 4096> buffer;
  size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe.get())) > 0) {
    output.append(buffer.data(), n);
  }
  const int status = pclose(pipe.release());
  return {WEXITSTATUS(status), output};
}

}  // namespace ecgrasp::test
