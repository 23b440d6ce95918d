#include <stdexcept>
#include <string>

#include "core/module_loader.h"
#include "pcl_backend.h"

namespace ecgrasp::perception::internal {

const PclBackend& LoadPclBackend() {
  static std::string error;
  static const PclBackend* backend = [] {
    using Entry = const PclBackend* (*)();
    const auto entry = reinterpret_cast<Entry>(core::internal::LoadModuleSymbol(
        "libecgrasp_pcl.so", "ecgrasp_pcl_backend", "ECGRASP_PCL_MODULE", &error));
    return entry != nullptr ? entry() : nullptr;
  }();
  if (backend == nullptr) {
    throw std::runtime_error(
        "perception backend \"pcl\" needs ecgrasp's PCL module (libecgrasp_pcl.so, built with "
        "PCL's features and segmentation libraries): " +
        error.substr(0, 300));
  }
  return *backend;
}

}  // namespace ecgrasp::perception::internal
