#pragma once

// Modules of ecgrasp's own (src/pcd, src/pcl_backend): shared objects that link libraries only
// their feature needs (PCL's io, features and segmentation), loaded the first time the feature
// is used, so that the ~100 shared libraries behind them are not bound at every process start.

#include <string>

namespace ecgrasp::core::internal {

/// The address of `symbol` in the module `file_name` ("libecgrasp_pcd.so"), loaded from the
/// path in the environment variable `env_var` if it is set, else from ecgrasp/ beside
/// libecgrasp (build tree and install), else from the install prefix's library directory;
/// nullptr with *error saying what was tried and why it failed. Thread-safe; a module is loaded
/// once.
void* LoadModuleSymbol(const char* file_name, const char* symbol, const char* env_var,
                       std::string* error);

}  // namespace ecgrasp::core::internal
