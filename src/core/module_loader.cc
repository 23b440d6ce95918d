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
  return std::filesystem::path(info.dli_fname).parent_path().string();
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
    candidates.push_back(std::string(ECGRASP_INSTALL_LIBDIR "/ecgrasp/") + file_name);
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
