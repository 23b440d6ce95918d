#pragma once

// Modules of ecgrasp's own (src/pcd, src/pcl_backend, src/fcl_backend): shared objects that link
// libraries only their feature needs (PCL's io, features and segmentation; FCL and OctoMap),
// loaded the first time the feature is used, so that the shared libraries behind them are not
// bound at every process start.

#include <stdexcept>
#include <string>

namespace ecgrasp::core::internal {

/// The folder libecgrasp was loaded from (dladdr; in a static build, the program's folder), or
/// "" if the loader does not say.
std::string LibraryDirectory();

/// The address of `symbol` in the module `file_name` ("libecgrasp_pcd.so"), loaded from the
/// path in the environment variable `env_var` if it is set, else from ecgrasp/ beside
/// libecgrasp (build tree and install), else from the install prefix's library directory;
/// nullptr with *error saying what was tried and why it failed. Thread-safe; a module is loaded
/// once.
void* LoadModuleSymbol(const char* file_name, const char* symbol, const char* env_var,
                       std::string* error);

/// The table of functions a backend module exports: its entry `symbol` (a function returning
/// const Backend*) found with LoadModuleSymbol and called once, on the first call; later calls
/// return the same table. One module per Backend type.
/// @throws std::runtime_error "<needs>: <what was tried>" if the module cannot be loaded.
template <typename Backend>
const Backend& LoadBackendModule(const char* file_name, const char* symbol, const char* env_var,
                                 const char* needs) {
  static std::string error;
  static const Backend* const backend = [&] {
    using Entry = const Backend* (*)();
    const auto entry =
        reinterpret_cast<Entry>(LoadModuleSymbol(file_name, symbol, env_var, &error));
    return entry != nullptr ? entry() : nullptr;
  }();
  if (backend == nullptr)
    throw std::runtime_error(std::string(needs) + ": " + error.substr(0, 300));
  return *backend;
}

}  // namespace ecgrasp::core::internal
