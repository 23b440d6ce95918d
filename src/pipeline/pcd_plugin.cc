#include "pipeline/pcd_plugin.h"

#include <stdexcept>

#include "core/module_loader.h"
#include "ecgrasp/core/camera.h"
#include "ecgrasp/io/text_file.h"
#include "pcd/read_pcd.h"

namespace ecgrasp::pipeline {

pcl::PointCloud<pcl::PointXYZ> ReadOrganizedPcd(const std::string& path) {
  io::CheckRegularFile(path, kMaxPcdFileBytes, "PCD cloud");
  static std::string load_error;
  static const auto read = reinterpret_cast<EcgraspPcdReadXyz>(core::internal::LoadModuleSymbol(
      "libecgrasp_pcd.so", "ecgrasp_pcd_read_xyz", "ECGRASP_PCD_MODULE", &load_error));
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
