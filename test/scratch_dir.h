#pragma once

// A folder of this test process for the files a test writes, removed when the process exits
// (ctest runs every test in a process of its own; thousands of runs left thousands of folders).

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

#include <gtest/gtest.h>

namespace ecgrasp::test {

inline const std::string& ScratchDir() {
  // Never destroyed: the exit handler runs after function-local statics are gone.
  static const std::string* const dir = [] {
    auto* d = new std::string(::testing::TempDir() + "/ecgrasp_test_" + std::to_string(::getpid()));
    std::filesystem::remove_all(*d);
    std::filesystem::create_directories(*d);
    return d;
  }();
  static const bool removed_at_exit = [] {
    return std::atexit([] {
             std::error_code ignored;
             std::filesystem::remove_all(*dir, ignored);
           }) == 0;
  }();
  (void)removed_at_exit;
  return *dir;
}

}  // namespace ecgrasp::test
