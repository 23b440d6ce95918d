#include "core/module_loader.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

namespace ecgrasp::core::internal {

std::string LibraryDirectory() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&LibraryDirectory), &info) == 0 ||
      info.dli_fname == nullptr) {
    return "";
  }
  std::filesystem::path path(info.dli_fname);
  if (path.is_relative()) {
    // A static build names the program as it was run ("ecgrasp-plan" from the PATH): the
    // kernel knows where it is.
    std::error_code error;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
    if (error) return "";
    path = exe;
  }
  return path.parent_path().string();
}

void* LoadModuleSymbol(const char* file_name, const char* symbol, const char* env_var,
                       std::string* error) {
  std::vector<std::string> candidates;
  if (const char* path = std::getenv(env_var); path != nullptr && *path != '\0') {
    candidates.emplace_back(path);
  } else {
    if (const std::string dir = LibraryDirectory(); !dir.empty()) {
      candidates.push_back((std::filesystem::path(dir) / "ecgrasp" / file_name).string());
    }
    if (const std::string libdir = ECGRASP_INSTALL_LIBDIR; !libdir.empty()) {
      candidates.push_back(libdir + "/ecgrasp/" + file_name);
    }
  }
  std::string tried;
  for (const std::string& candidate : candidates) {
    // dlopen is thread-safe and returns the loaded module again on later calls.
    void* module = ::dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (module == nullptr) {
      const char* why = ::dlerror();
      tried += (tried.empty() ? "" : "; ") + std::string(why != nullptr ? why : candidate);
      continue;
    }
    if (void* address = ::dlsym(module, symbol)) return address;
    tried += (tried.empty() ? "" : "; ") + candidate + ": no " + symbol;
  }
  *error = tried;
  return nullptr;
}

}  // namespace ecgrasp::core::internal
