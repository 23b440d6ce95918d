// libecgrasp_pcd: organized PCD files read with PCL's PCDReader. A module that libecgrasp loads
// the first time a PCD is read (pipeline/pcd_plugin.cc): PCL's io library pulls in VTK, OpenNI
// and ~60 other shared libraries that no other path needs, and binding them would cost every
// process at start.

#include <sys/stat.h>

#include <cstdint>
#include <cstdio>
#include <exception>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pcd/read_pcd.h"

namespace {

// The PCD's x, y and z fields as 32-bit floats, one value each; false (and why) otherwise.
bool HasXyzFloats(const pcl::PCLPointCloud2& header, std::string* why) {
  for (const char* name : {"x", "y", "z"}) {
    bool found = false;
    for (const auto& field : header.fields) {
      if (field.name != name) continue;
      found = true;
      if (field.datatype != pcl::PCLPointField::FLOAT32 || field.count != 1) {
        *why = std::string("field ") + name + " must be one 32-bit float (TYPE F, SIZE 4, COUNT 1)";
        return false;
      }
    }
    if (!found) {
      *why = std::string("no field ") + name + " (an organized x y z cloud is needed)";
      return false;
    }
  }
  return true;
}

int Fail(const std::string& message, char* error, std::size_t error_size) {
  std::snprintf(error, error_size, "%s", message.c_str());
  return 1;
}

// What the header promises, scanned before PCL's readHeader, which allocates the whole body
// (WIDTH x HEIGHT points) before anything is read: the sizes are checked against the file's
// first.
struct Layout {
  long long width = -1, height = 1, point_bytes = 0, values = 0;
  std::string data;           // ascii, binary, binary_compressed
  long long data_offset = 0;  // of the body
};

bool ScanHeader(std::FILE* file, Layout* layout) {
  std::vector<long long> sizes, counts;
  char line[4096];
  for (int lines = 0; lines < 1000 && std::fgets(line, sizeof line, file) != nullptr; ++lines) {
    std::istringstream in(line);
    std::string key;
    if (!(in >> key) || key[0] == '#') continue;
    if (key == "SIZE" || key == "COUNT") {
      std::vector<long long>& list = key == "SIZE" ? sizes : counts;
      for (long long n = 0; in >> n;) list.push_back(n);
    } else if (key == "WIDTH") {
      in >> layout->width;
    } else if (key == "HEIGHT") {
      in >> layout->height;
    } else if (key == "DATA") {
      in >> layout->data;
      layout->data_offset = std::ftell(file);
      if (counts.empty()) counts.assign(sizes.size(), 1);
      if (sizes.empty() || sizes.size() != counts.size()) return false;
      for (std::size_t i = 0; i < sizes.size(); ++i) {
        if (sizes[i] <= 0 || sizes[i] > 8 || counts[i] <= 0 || counts[i] > 1024) return false;
        layout->point_bytes += sizes[i] * counts[i];
        layout->values += counts[i];
      }
      return true;
    }
  }
  return false;
}

// Whether the file holds the body the layout promises of `points` points ("" if so).
std::string CheckBodySize(std::FILE* file, const Layout& layout, long long points,
                          long long file_bytes) {
  const long long body = file_bytes - layout.data_offset;
  const long long uncompressed = points * layout.point_bytes;
  const auto truncated = [&] {
    return "truncated: the header promises " + std::to_string(points) + " points, the file holds " +
           std::to_string(file_bytes) + " bytes";
  };
  if (layout.data == "binary") return body < uncompressed ? truncated() : "";
  // ascii: at least one character and a separator per value.
  if (layout.data == "ascii") return body < points * 2 * layout.values ? truncated() : "";
  if (layout.data != "binary_compressed") return "DATA " + layout.data + ": not a PCD encoding";
  // binary_compressed: the compressed and uncompressed sizes come first (PCL would allocate
  // whatever the second says); LZF expands at most 88-fold (264 bytes from a 3-byte reference).
  std::uint32_t sizes[2] = {0, 0};
  if (body < 8 || std::fread(sizes, sizeof sizes, 1, file) != 1) return truncated();
  if (sizes[1] != uncompressed || static_cast<long long>(sizes[0]) > body - 8 ||
      static_cast<long long>(sizes[1]) > 100LL * sizes[0] + 1024) {
    return "the compressed body's sizes (" + std::to_string(sizes[0]) + " compressed, " +
           std::to_string(sizes[1]) + " uncompressed bytes) do not fit the header's " +
           std::to_string(uncompressed) + " bytes and the file's " + std::to_string(file_bytes);
  }
  return "";
}

}  // namespace

extern "C" int ecgrasp_pcd_read_xyz(const char* path, long long max_points,
                                    pcl::PointCloud<pcl::PointXYZ>* cloud, char* error,
                                    std::size_t error_size) {
  try {
    struct stat status {};
    if (::stat(path, &status) != 0) return Fail("cannot stat the file", error, error_size);
    Layout layout;
    std::string problem;
    {
      std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path, "rb"), &std::fclose);
      if (!file) return Fail("cannot open for reading", error, error_size);
      if (!ScanHeader(file.get(), &layout) || layout.width <= 0) {
        return Fail("not a PCD file, or its header is malformed (no DATA, FIELDS, SIZE or WIDTH)",
                    error, error_size);
      }
      if (layout.height < 2 || layout.width < 2) {
        return Fail("the cloud is not organized (WIDTH " + std::to_string(layout.width) +
                        ", HEIGHT " + std::to_string(layout.height) + "): it needs its image grid",
                    error, error_size);
      }
      if (layout.width > max_points || layout.height > max_points ||
          layout.width * layout.height > max_points) {
        return Fail("WIDTH x HEIGHT " + std::to_string(layout.width) + "x" +
                        std::to_string(layout.height) + " is more than " +
                        std::to_string(max_points) + " points",
                    error, error_size);
      }
      problem = CheckBodySize(file.get(), layout, layout.width * layout.height, status.st_size);
    }
    if (!problem.empty()) return Fail(problem, error, error_size);

    // PCL reports its failures on stderr itself; the caller gets ours, one line.
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    pcl::PCDReader reader;
    pcl::PCLPointCloud2 header;
    Eigen::Vector4f origin;
    Eigen::Quaternionf orientation;
    int version = 0;
    int data_type = 0;
    unsigned int data_index = 0;
    if (reader.readHeader(path, header, origin, orientation, version, data_type, data_index) < 0) {
      return Fail("not a PCD file, or its header is malformed (PCL's PCDReader)", error,
                  error_size);
    }
    const long long width = header.width, height = header.height;
    if (width != layout.width || height != layout.height ||
        static_cast<long long>(header.point_step) != layout.point_bytes) {
      return Fail("the header is ambiguous (PCL reads " + std::to_string(width) + "x" +
                      std::to_string(height) + " points of " + std::to_string(header.point_step) +
                      " bytes)",
                  error, error_size);
    }
    std::string why;
    if (!HasXyzFloats(header, &why)) return Fail(why, error, error_size);
    if (reader.read(path, *cloud) < 0) {
      return Fail("PCL's PCDReader could not read the data (malformed or truncated body)", error,
                  error_size);
    }
    if (static_cast<long long>(cloud->width) != width ||
        static_cast<long long>(cloud->height) != height ||
        static_cast<long long>(cloud->size()) != width * height) {
      return Fail("PCL's PCDReader returned " + std::to_string(cloud->size()) + " points for a " +
                      std::to_string(width) + "x" + std::to_string(height) + " header",
                  error, error_size);
    }
    return 0;
  } catch (const std::exception& e) {
    return Fail(std::string("PCL's PCDReader failed: ") + e.what(), error, error_size);
  } catch (...) {
    return Fail("PCL's PCDReader failed", error, error_size);
  }
}
