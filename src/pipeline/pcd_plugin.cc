#include "pipeline/pcd_plugin.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "ecgrasp/core/camera.h"
#include "ecgrasp/io/text_file.h"
#include "pcd/read_pcd.h"

namespace ecgrasp::pipeline {
namespace {

// Where to look for the module, in order.
std::vector<std::string> ModuleCandidates() {
  std::vector<std::string> candidates;
  if (const char* path = std::getenv("ECGRASP_PCD_MODULE"); path != nullptr && *path != '\0') {
    candidates.emplace_back(path);
    return candidates;
  }
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&ReadOrganizedPcd), &info) != 0 &&
      info.dli_fname != nullptr) {
    candidates.push_back(
        (std::filesystem::path(info.dli_fname).parent_path() / "ecgrasp" / "libecgrasp_pcd.so")
            .string());
  }
  candidates.emplace_back(ECGRASP_INSTALL_LIBDIR "/ecgrasp/libecgrasp_pcd.so");
  return candidates;
}

EcgraspPcdReadXyz LoadModule(std::string* error) {
  std::string tried;
  for (const std::string& candidate : ModuleCandidates()) {
    void* module = ::dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (module == nullptr) {
      const char* why = ::dlerror();
      tried += (tried.empty() ? "" : "; ") + std::string(why != nullptr ? why : candidate);
      continue;
    }
    if (void* symbol = ::dlsym(module, "ecgrasp_pcd_read_xyz")) {
      return reinterpret_cast<EcgraspPcdReadXyz>(symbol);
    }
    tried += (tried.empty() ? "" : "; ") + candidate + ": no ecgrasp_pcd_read_xyz";
  }
  *error = tried;
  return nullptr;
}

}  // namespace

pcl::PointCloud<pcl::PointXYZ> ReadOrganizedPcd(const std::string& path) {
  io::CheckRegularFile(path, kMaxPcdFileBytes, "PCD cloud");
  static std::string load_error;
  static const EcgraspPcdReadXyz read = LoadModule(&load_error);
  if (read == nullptr) {
    throw std::runtime_error(io::Printable(path, 200) +
                             ": reading PCD needs ecgrasp's PCD module (libecgrasp_pcd.so, "
                             "built with PCL's io library): " +
                             io::Printable(load_error, 300));
  }
  pcl::PointCloud<pcl::PointXYZ> cloud;
  char error[512] = {};
  if (read(path.c_str(), core::CameraIntrinsics::kMaxPixels, &cloud, error, sizeof error) != 0) {
    throw std::runtime_error(io::Printable(path, 200) + ": " + io::Printable(error, 300));
  }
  return cloud;
}

}  // namespace ecgrasp::pipeline
