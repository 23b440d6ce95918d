#pragma once

// The one entry point of the libecgrasp_pcd module (src/pcd/read_pcd.cc), looked up by name
// when the module is loaded (pipeline/pcd_plugin.cc).

#include <cstddef>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

/// Reads the organized PCD at `path` (ascii, binary or binary_compressed; x, y, z 32-bit floats)
/// into *cloud, with its sensor origin and orientation (the VIEWPOINT line). Returns 0, or
/// non-zero with one line (no file name) in error[0, error_size).
extern "C" int ecgrasp_pcd_read_xyz(const char* path, long long max_points,
                                    pcl::PointCloud<pcl::PointXYZ>* cloud, char* error,
                                    std::size_t error_size);

/// The type of ecgrasp_pcd_read_xyz, for dlsym.
using EcgraspPcdReadXyz = int (*)(const char*, long long, pcl::PointCloud<pcl::PointXYZ>*, char*,
                                  std::size_t);
