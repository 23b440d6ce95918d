#include "core/module_loader.h"
#include "pcl_backend.h"

namespace ecgrasp::perception::internal {

const PclBackend& LoadPclBackend() {
  return core::internal::LoadBackendModule<PclBackend>(
      "libecgrasp_pcl.so", "ecgrasp_pcl_backend", "ECGRASP_PCL_MODULE",
      "perception backend \"pcl\" needs ecgrasp's PCL module (libecgrasp_pcl.so, built with "
      "PCL's features and segmentation libraries)");
}

}  // namespace ecgrasp::perception::internal
