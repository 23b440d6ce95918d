// libecgrasp_pcd: organized PCD files read with PCL's PCDReader. A module that libecgrasp loads
// the first time a PCD is read (pipeline/pcd_plugin.cc): PCL's io library pulls in VTK, OpenNI
// and ~60 other shared libraries that no other path needs, and binding them would cost every
// process at start.

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <istream>
#include <set>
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

// What the header promises, scanned before PCL's readHeader. PCL allocates POINTS x the point
// size the moment it meets a POINTS line, so every number it reads is checked here first. The
// scan reads lines as PCL does: a line is trimmed, its type is its first word matched by prefix
// ("WIDTHS" is WIDTH), its values are split at tabs, CRs and spaces, and the loop runs on past
// DATA until a line of no known type (one of blanks, or the body's first). A header line PCL
// would read twice, or a value that is not a plain decimal number, is refused.
struct Layout {
  long long width = -1, height = 1, points = -1, point_bytes = 0, values = 0;
  std::string data;           // ascii, binary, binary_compressed
  long long data_offset = 0;  // of the body
};

bool IsSpace(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

// A count PCL reads with >> from `in`: decimal digits only, in [min, max].
bool ReadCount(std::istream& in, long long min, long long max, long long* value) {
  std::string token;
  if (!(in >> token) || token.size() > 18 ||
      token.find_first_not_of("0123456789") != std::string::npos) {
    return false;
  }
  *value = std::stoll(token);
  return *value >= min && *value <= max;
}

// The line's words as PCL splits them (at tabs, CRs and spaces; none empty after the trim).
std::vector<std::string> Words(const std::string& line) {
  std::vector<std::string> words;
  std::size_t i = 0;
  while (i < line.size()) {
    const std::size_t end = line.find_first_of("\t\r ", i);
    words.push_back(line.substr(i, end == std::string::npos ? std::string::npos : end - i));
    if (end == std::string::npos) break;
    i = line.find_first_not_of("\t\r ", end);
  }
  return words;
}

// The header's line types in the order PCL tests them ("" for a line that ends its header).
std::string LineType(const std::string& first_word) {
  for (const char* type : {"#", "VERSION", "FIELDS", "COLUMNS", "SIZE", "TYPE", "COUNT", "WIDTH",
                           "HEIGHT", "VIEWPOINT", "POINTS", "DATA"}) {
    if (first_word.compare(0, std::strlen(type), type) == 0) {
      return std::string(type) == "COLUMNS" ? "FIELDS" : type;
    }
  }
  return "";
}

// "" if the header is one PCL reads as *layout says; what is wrong otherwise.
std::string ScanHeader(std::istream& file, long long max_points, long long file_bytes,
                       Layout* layout) {
  std::vector<long long> sizes, counts;
  std::set<std::string> seen;
  long long fields = -1, point_step = 0;  // PCL's, as it goes
  std::string line;
  while (std::getline(file, line)) {
    if (line.empty()) continue;
    const auto first = std::find_if_not(line.begin(), line.end(), IsSpace);
    const auto last = std::find_if_not(line.rbegin(), line.rend(), IsSpace).base();
    line = first < last ? std::string(first, last) : std::string();
    std::istringstream in(line);
    std::string word;
    in >> word;
    const std::string type = LineType(word);
    if (type.empty()) break;
    if (type == "#" || type == "VERSION" || type == "VIEWPOINT") continue;
    if (!seen.insert(type).second) return type + " is given twice";
    const std::vector<std::string> words = Words(line);
    const long long n = static_cast<long long>(words.size()) - 1;
    if (type == "FIELDS") {
      fields = n;
      point_step = 4 * n;
    } else if (type == "SIZE" || type == "COUNT") {
      if (n != fields)
        return type + " has " + std::to_string(n) + " values for FIELDS' " +
               std::to_string(std::max(fields, 0LL));
      if (type == "COUNT" && sizes.empty()) return "COUNT comes before SIZE";
      std::vector<long long>& list = type == "SIZE" ? sizes : counts;
      point_step = 0;
      for (long long i = 0, value = 0; i < n; ++i) {
        if (!ReadCount(in, 1, type == "SIZE" ? 8 : 1024, &value)) {
          return type + ": each value must be a whole number from 1 to " +
                 (type == "SIZE" ? "8" : "1024");
        }
        list.push_back(value);
        point_step += type == "SIZE" ? value : value * sizes[static_cast<std::size_t>(i)];
      }
    }
    // PCL sums the point's bytes in an int.
    if (point_step > (1 << 20)) return "a point of more than 1 MiB (FIELDS, SIZE, COUNT)";
    if (type == "WIDTH" || type == "HEIGHT") {
      if (!ReadCount(in, 1, max_points, type == "WIDTH" ? &layout->width : &layout->height)) {
        return type + " must be a whole number from 1 to " + std::to_string(max_points);
      }
    } else if (type == "POINTS") {
      long long& points = layout->points;
      if (!ReadCount(in, 1, 999999999999999999LL, &points)) {
        return "POINTS must be a whole number of at least 1";
      }
      if (points > max_points) {
        return "POINTS " + std::to_string(points) + " is more than " + std::to_string(max_points) +
               " points";
      }
      // No encoding holds a point in less than 1/100 of its bytes (LZF: at most 88-fold).
      if (points * point_step > 100 * file_bytes + 1024) {
        return "truncated: the header promises " + std::to_string(points) + " points of " +
               std::to_string(point_step) + " bytes, the file holds " + std::to_string(file_bytes) +
               " bytes";
      }
    } else if (type == "DATA") {
      layout->data_offset = static_cast<long long>(file.tellg());
      layout->data = n >= 1 ? words[1] : "";
    }
  }
  if (fields < 1 || sizes.empty() || layout->width < 1 || layout->data.empty() ||
      layout->points < 1) {
    return "not a PCD file, or its header is malformed (no DATA, FIELDS, SIZE, WIDTH or POINTS)";
  }
  if (counts.empty()) counts.assign(sizes.size(), 1);
  layout->point_bytes = point_step;
  for (const long long count : counts) layout->values += count;
  if (layout->points != layout->width * layout->height) {
    return "POINTS " + std::to_string(layout->points) + " is not WIDTH x HEIGHT " +
           std::to_string(layout->width) + "x" + std::to_string(layout->height);
  }
  return "";
}

// Whether the file holds the body the layout promises ("" if so).
std::string CheckBodySize(std::istream& file, const Layout& layout, long long file_bytes) {
  const long long points = layout.points;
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
  file.clear();
  file.seekg(layout.data_offset);
  if (body < 8 || !file.read(reinterpret_cast<char*>(sizes), sizeof sizes)) return truncated();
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
      std::ifstream file(path, std::ios::binary);
      if (!file) return Fail("cannot open for reading", error, error_size);
      problem = ScanHeader(file, max_points, status.st_size, &layout);
      if (problem.empty() && (layout.height < 2 || layout.width < 2)) {
        problem = "the cloud is not organized (WIDTH " + std::to_string(layout.width) +
                  ", HEIGHT " + std::to_string(layout.height) + "): it needs its image grid";
      }
      if (problem.empty() && layout.width * layout.height > max_points) {
        problem = "WIDTH x HEIGHT " + std::to_string(layout.width) + "x" +
                  std::to_string(layout.height) + " is more than " + std::to_string(max_points) +
                  " points";
      }
      if (problem.empty()) problem = CheckBodySize(file, layout, status.st_size);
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
