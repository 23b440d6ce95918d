#include "organized.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ecgrasp::perception::internal {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

bool Valid(const Eigen::Vector3f& p) { return std::isfinite(p.z()); }

}  // namespace

OrganizedNormals ComputeOrganizedNormals(const std::vector<Eigen::Vector3f>& points, int width,
                                         int height, int radius_px, double jump_factor) {
  const size_t n = points.size();
  OrganizedNormals out;
  out.normal.assign(n, Eigen::Vector3f::Constant(kNaN));
  out.curvature.assign(n, kNaN);

  // Chessboard distance (px) to the nearest discontinuity or invalid pixel, two passes.
  const int big = std::numeric_limits<int>::max() / 4;
  std::vector<int> distance(n, big);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const size_t i = static_cast<size_t>(v) * width + u;
      if (!Valid(points[i])) {
        distance[i] = 0;
        continue;
      }
      const float z = points[i].z();
      const float limit = static_cast<float>(jump_factor) * z;
      auto jumps = [&](int du, int dv) {
        const int uu = u + du;
        const int vv = v + dv;
        if (uu < 0 || vv < 0 || uu >= width || vv >= height) return false;
        const Eigen::Vector3f& q = points[static_cast<size_t>(vv) * width + uu];
        return !Valid(q) || std::abs(q.z() - z) > limit;
      };
      if (jumps(1, 0) || jumps(-1, 0) || jumps(0, 1) || jumps(0, -1)) distance[i] = 1;
    }
  }
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const size_t i = static_cast<size_t>(v) * width + u;
      if (u > 0) distance[i] = std::min(distance[i], distance[i - 1] + 1);
      if (v > 0) distance[i] = std::min(distance[i], distance[i - width] + 1);
      if (u > 0 && v > 0) distance[i] = std::min(distance[i], distance[i - width - 1] + 1);
      if (u + 1 < width && v > 0) distance[i] = std::min(distance[i], distance[i - width + 1] + 1);
    }
  }
  for (int v = height - 1; v >= 0; --v) {
    for (int u = width - 1; u >= 0; --u) {
      const size_t i = static_cast<size_t>(v) * width + u;
      if (u + 1 < width) distance[i] = std::min(distance[i], distance[i + 1] + 1);
      if (v + 1 < height) distance[i] = std::min(distance[i], distance[i + width] + 1);
      if (u + 1 < width && v + 1 < height) {
        distance[i] = std::min(distance[i], distance[i + width + 1] + 1);
      }
      if (u > 0 && v + 1 < height) distance[i] = std::min(distance[i], distance[i + width - 1] + 1);
    }
  }

  // Integral images of 1, x, y, z, xx, xy, xz, yy, yz, zz over valid pixels, one row of
  // (width+1) cells per image row plus a zero row on top. Row v of the output reads integral rows
  // v−r … v+r+1 (r <= radius_px) only, so a ring of 2·radius_px+2 rows suffices: it stays in
  // cache, where a full VGA integral image (25 MB) does not. Same sums as the full image.
  constexpr int kChannels = 10;
  const size_t iw = static_cast<size_t>(width) + 1;
  const int ring_rows = std::min(height + 1, 2 * radius_px + 2);
  std::vector<double> ring(static_cast<size_t>(ring_rows) * iw * kChannels, 0.0);
  auto cell = [&](int row, size_t col) {
    return &ring[(static_cast<size_t>(row % ring_rows) * iw + col) * kChannels];
  };
  int rows_done = 0;  // integral rows 0 … rows_done are in the ring (row 0 is the zero row)
  auto integrate_row = [&](int row) {  // integral row `row` from image row row − 1
    const int v = row - 1;
    double row_sum[kChannels] = {0};
    double* here = cell(row, 0);
    for (int c = 0; c < kChannels; ++c) here[c] = 0.0;
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector3f& p = points[static_cast<size_t>(v) * width + u];
      if (Valid(p)) {
        const double x = p.x(), y = p.y(), z = p.z();
        const double values[kChannels] = {1, x, y, z, x * x, x * y, x * z, y * y, y * z, z * z};
        for (int c = 0; c < kChannels; ++c) row_sum[c] += values[c];
      }
      const double* above = cell(row - 1, static_cast<size_t>(u) + 1);
      here = cell(row, static_cast<size_t>(u) + 1);
      for (int c = 0; c < kChannels; ++c) here[c] = above[c] + row_sum[c];
    }
  };

  for (int v = 0; v < height; ++v) {
    const int needed = std::min(height, v + radius_px + 1);
    while (rows_done < needed) integrate_row(++rows_done);
    for (int u = 0; u < width; ++u) {
      const size_t i = static_cast<size_t>(v) * width + u;
      const int r = std::min(radius_px, distance[i] - 1);
      if (r < 1) continue;
      const size_t u0 = static_cast<size_t>(std::max(0, u - r));
      const int v0 = std::max(0, v - r);
      const size_t u1 = static_cast<size_t>(std::min(width - 1, u + r)) + 1;
      const int v1 = std::min(height - 1, v + r) + 1;
      const double* a = cell(v0, u0);
      const double* b = cell(v0, u1);
      const double* c = cell(v1, u0);
      const double* d = cell(v1, u1);
      double s[kChannels];
      for (int k = 0; k < kChannels; ++k) s[k] = d[k] - b[k] - c[k] + a[k];
      const double count = s[0];
      if (count < 5) continue;
      const Eigen::Vector3d mean(s[1] / count, s[2] / count, s[3] / count);
      Eigen::Matrix3d C;
      C(0, 0) = s[4] / count - mean.x() * mean.x();
      C(0, 1) = C(1, 0) = s[5] / count - mean.x() * mean.y();
      C(0, 2) = C(2, 0) = s[6] / count - mean.x() * mean.z();
      C(1, 1) = s[7] / count - mean.y() * mean.y();
      C(1, 2) = C(2, 1) = s[8] / count - mean.y() * mean.z();
      C(2, 2) = s[9] / count - mean.z() * mean.z();
      const Eigen::Vector3d c01 = C.row(0).cross(C.row(1));
      const Eigen::Vector3d c02 = C.row(0).cross(C.row(2));
      const Eigen::Vector3d c12 = C.row(1).cross(C.row(2));
      const double n01 = c01.squaredNorm(), n02 = c02.squaredNorm(), n12 = c12.squaredNorm();
      Eigen::Vector3d normal = n01 >= n02 && n01 >= n12 ? c01 : (n02 >= n12 ? c02 : c12);
      const double length = normal.norm();
      const double trace = C.trace();
      if (!(length > 0.0) || !(trace > 0.0)) continue;
      normal /= length;
      if (normal.dot(points[i].cast<double>()) > 0.0) normal = -normal;  // toward the camera
      out.normal[i] = normal.cast<float>();
      out.curvature[i] = static_cast<float>(std::max(0.0, normal.dot(C * normal)) / trace);
    }
  }
  return out;
}

std::vector<std::int32_t> GrowOrganizedRegions(const std::vector<Eigen::Vector3f>& points,
                                               const OrganizedNormals& normals, int width,
                                               int height, double jump_factor, double max_angle_rad,
                                               double max_curvature,
                                               double max_plane_distance_at_1m_m, int min_size,
                                               int* segment_count) {
  const size_t n = points.size();
  std::vector<std::int32_t> label(n, -1);
  // Seeds in increasing curvature, by a counting sort on quantised curvature.
  constexpr int kBins = 1024;
  std::vector<int> bin_start(kBins + 1, 0);
  auto bin_of = [&](float curvature) {
    return std::min(kBins - 1, static_cast<int>(curvature / max_curvature * (kBins - 1)));
  };
  for (size_t i = 0; i < n; ++i) {
    if (std::isfinite(normals.curvature[i]) && normals.curvature[i] <= max_curvature) {
      ++bin_start[static_cast<size_t>(bin_of(normals.curvature[i])) + 1];
    }
  }
  for (int b = 0; b < kBins; ++b) bin_start[b + 1] += bin_start[b];
  std::vector<int> seeds(static_cast<size_t>(bin_start[kBins]));
  std::vector<int> fill(bin_start.begin(), bin_start.end() - 1);
  for (size_t i = 0; i < n; ++i) {
    if (std::isfinite(normals.curvature[i]) && normals.curvature[i] <= max_curvature) {
      seeds[static_cast<size_t>(fill[static_cast<size_t>(bin_of(normals.curvature[i]))]++)] =
          static_cast<int>(i);
    }
  }

  const float cos_max = static_cast<float>(std::cos(max_angle_rad));
  std::vector<int> queue;
  std::vector<int> members;
  int next_id = 0;
  const int du[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  const int dv[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  for (int seed : seeds) {
    if (label[static_cast<size_t>(seed)] != -1) continue;
    const Eigen::Vector3f seed_normal = normals.normal[static_cast<size_t>(seed)];
    const Eigen::Vector3f seed_point = points[static_cast<size_t>(seed)];
    const int id = next_id++;
    members.clear();
    queue.clear();
    queue.push_back(seed);
    label[static_cast<size_t>(seed)] = id;
    for (size_t head = 0; head < queue.size(); ++head) {
      const int i = queue[head];
      members.push_back(i);
      const Eigen::Vector3f& p = points[static_cast<size_t>(i)];
      const int u = i % width;
      const int v = i / width;
      for (int k = 0; k < 8; ++k) {
        const int uu = u + du[k];
        const int vv = v + dv[k];
        if (uu < 0 || vv < 0 || uu >= width || vv >= height) continue;
        const int j = vv * width + uu;
        if (label[static_cast<size_t>(j)] != -1) continue;
        const Eigen::Vector3f& nj = normals.normal[static_cast<size_t>(j)];
        const Eigen::Vector3f& q = points[static_cast<size_t>(j)];
        if (!std::isfinite(nj.x()) || std::abs(q.z() - p.z()) > jump_factor * p.z()) continue;
        if (nj.dot(seed_normal) < cos_max) continue;
        const double allowed = max_plane_distance_at_1m_m * std::max(1.0f, q.z() * q.z());
        if (std::abs(seed_normal.dot(q - seed_point)) > allowed) continue;
        label[static_cast<size_t>(j)] = id;
        if (normals.curvature[static_cast<size_t>(j)] <= max_curvature) {
          queue.push_back(j);
        } else {
          members.push_back(j);  // joins, but does not grow the region
        }
      }
    }
    if (static_cast<int>(members.size()) < min_size) {
      for (int i : members) label[static_cast<size_t>(i)] = -2;  // too small: never again
    }
  }
  // Compact ids of the kept segments.
  std::vector<std::int32_t> remap(static_cast<size_t>(next_id), -1);
  int kept = 0;
  for (size_t i = 0; i < n; ++i) {
    if (label[i] < 0) {
      label[i] = -1;
      continue;
    }
    std::int32_t& id = remap[static_cast<size_t>(label[i])];
    if (id == -1) id = kept++;
    label[i] = id;
  }
  *segment_count = kept;
  return label;
}

std::vector<std::uint8_t> ClassifyDepthEdges(const std::vector<Eigen::Vector3f>& points, int width,
                                             int height, float jump_factor,
                                             int max_search_neighbors) {
  std::vector<std::uint8_t> label(points.size(), static_cast<std::uint8_t>(PixelEdge::kNone));
  // PCL's neighbour order (it decides the search direction across missing data).
  const int du[8] = {-1, -1, 0, 1, 1, 1, 0, -1};
  const int dv[8] = {0, -1, -1, -1, 0, 1, 1, 1};
  int offset[8];
  for (int k = 0; k < 8; ++k) offset[k] = dv[k] * width + du[k];
  for (int v = 1; v < height - 1; ++v) {
    for (int u = 1; u < width - 1; ++u) {
      const int i = v * width + u;
      const float z = points[static_cast<size_t>(i)].z();
      if (!std::isfinite(z)) continue;
      const float depth = std::abs(z);
      float dist_min = std::numeric_limits<float>::infinity();
      float dist_max = -std::numeric_limits<float>::infinity();
      int dx = 0, dy = 0, invalid = 0;
      for (int k = 0; k < 8; ++k) {
        const float q = points[static_cast<size_t>(i + offset[k])].z();
        if (!std::isfinite(q)) {
          dx += du[k];
          dy += dv[k];
          ++invalid;
          continue;
        }
        const float dist = depth - std::abs(q);
        dist_min = std::min(dist_min, dist);
        dist_max = std::max(dist_max, dist);
      }
      float dist = 0.0f;
      if (invalid == 0) {
        dist = std::abs(dist_min) > std::abs(dist_max) ? dist_min : dist_max;
      } else {
        // Across the missing data, in the mean direction of the invalid neighbours.
        const float fx = static_cast<float>(dx) / static_cast<float>(invalid);
        const float fy = static_cast<float>(dy) / static_cast<float>(invalid);
        float across = std::numeric_limits<float>::quiet_NaN();
        for (int s = 1; s < max_search_neighbors; ++s) {
          const int vv = v + static_cast<int>(std::floor(fy * static_cast<float>(s)));
          const int uu = u + static_cast<int>(std::floor(fx * static_cast<float>(s)));
          if (vv < 0 || vv >= height || uu < 0 || uu >= width) break;
          const float q = points[static_cast<size_t>(vv) * width + uu].z();
          if (std::isfinite(q)) {
            across = std::abs(q);
            break;
          }
        }
        if (std::isnan(across)) {
          label[static_cast<size_t>(i)] = static_cast<std::uint8_t>(PixelEdge::kNanBoundary);
          continue;
        }
        dist = depth - across;
      }
      if (std::abs(dist) > jump_factor * depth) {
        label[static_cast<size_t>(i)] =
            static_cast<std::uint8_t>(dist > 0.0f ? PixelEdge::kOccluded : PixelEdge::kOccluding);
      }
    }
  }
  return label;
}

}  // namespace ecgrasp::perception::internal
