#include "organized.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "edge_common.h"

namespace ecgrasp::perception::internal {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

bool Valid(const Eigen::Vector3f& p) { return std::isfinite(p.z()); }

}  // namespace

std::vector<std::int16_t> DistanceToDiscontinuity(const std::vector<Eigen::Vector3f>& points,
                                                  int width, int height, int cap,
                                                  double jump_factor) {
  const size_t n = points.size();
  // Chessboard distance, two passes, capped: callers need distances up to their window radius + 1.
  const auto capped = static_cast<std::int16_t>(std::clamp(cap, 1, 32766));
  std::vector<std::int16_t> distance(n, capped);
  const float factor = static_cast<float>(jump_factor);
  for (int v = 0; v < height; ++v) {
    const Eigen::Vector3f* row = &points[static_cast<size_t>(v) * width];
    const Eigen::Vector3f* up = v > 0 ? row - width : nullptr;
    const Eigen::Vector3f* down = v + 1 < height ? row + width : nullptr;
    std::int16_t* d = &distance[static_cast<size_t>(v) * width];
    for (int u = 0; u < width; ++u) {
      if (!Valid(row[u])) {
        d[u] = 0;
        continue;
      }
      const float z = row[u].z();
      const float limit = factor * z;
      // A missing neighbour (NaN) or a depth jump; neighbours outside the image do not count.
      auto jumps = [&](const Eigen::Vector3f& q) { return !(std::abs(q.z() - z) <= limit); };
      if ((u + 1 < width && jumps(row[u + 1])) || (u > 0 && jumps(row[u - 1])) ||
          (down != nullptr && jumps(down[u])) || (up != nullptr && jumps(up[u]))) {
        d[u] = 1;
      }
    }
  }
  auto relax = [](std::int16_t& d, std::int16_t neighbour) {
    if (neighbour + 1 < d) d = static_cast<std::int16_t>(neighbour + 1);
  };
  for (int v = 0; v < height; ++v) {
    std::int16_t* d = &distance[static_cast<size_t>(v) * width];
    const std::int16_t* above = v > 0 ? d - width : nullptr;
    for (int u = 0; u < width; ++u) {
      if (u > 0) relax(d[u], d[u - 1]);
      if (above != nullptr) {
        relax(d[u], above[u]);
        if (u > 0) relax(d[u], above[u - 1]);
        if (u + 1 < width) relax(d[u], above[u + 1]);
      }
    }
  }
  for (int v = height - 1; v >= 0; --v) {
    std::int16_t* d = &distance[static_cast<size_t>(v) * width];
    const std::int16_t* below = v + 1 < height ? d + width : nullptr;
    for (int u = width - 1; u >= 0; --u) {
      if (u + 1 < width) relax(d[u], d[u + 1]);
      if (below != nullptr) {
        relax(d[u], below[u]);
        if (u + 1 < width) relax(d[u], below[u + 1]);
        if (u > 0) relax(d[u], below[u - 1]);
      }
    }
  }
  return distance;
}

OrganizedNormals ComputeOrganizedNormals(const std::vector<Eigen::Vector3f>& points, int width,
                                         int height, int radius_px,
                                         const std::vector<std::int16_t>& distance,
                                         const std::vector<std::int32_t>* taken) {
  const size_t n = points.size();
  OrganizedNormals out;
  out.normal.assign(n, Eigen::Vector3f::Constant(kNaN));
  out.curvature.assign(n, kNaN);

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
    // Running row sums in named registers: an array written by scalars and read as pairs
    // stalls on store forwarding.
    double s1 = 0, sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
    double* const row_here = cell(row, 0);
    const double* const row_above = cell(row - 1, 0);
    for (int c = 0; c < kChannels; ++c) row_here[c] = 0.0;
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector3f& p = points[static_cast<size_t>(v) * width + u];
      if (Valid(p)) {
        const double x = p.x(), y = p.y(), z = p.z();
        s1 += 1;
        sx += x;
        sy += y;
        sz += z;
        sxx += x * x;
        sxy += x * y;
        sxz += x * z;
        syy += y * y;
        syz += y * z;
        szz += z * z;
      }
      const double* above = row_above + (static_cast<size_t>(u) + 1) * kChannels;
      double* here = row_here + (static_cast<size_t>(u) + 1) * kChannels;
      here[0] = above[0] + s1;
      here[1] = above[1] + sx;
      here[2] = above[2] + sy;
      here[3] = above[3] + sz;
      here[4] = above[4] + sxx;
      here[5] = above[5] + sxy;
      here[6] = above[6] + sxz;
      here[7] = above[7] + syy;
      here[8] = above[8] + syz;
      here[9] = above[9] + szz;
    }
  };

  // Per output row, the ring rows a window of each radius 1 … radius_px reads (top and bottom).
  std::vector<const double*> top(static_cast<size_t>(radius_px) + 1);
  std::vector<const double*> bottom(static_cast<size_t>(radius_px) + 1);
  for (int v = 0; v < height; ++v) {
    const int needed = std::min(height, v + radius_px + 1);
    while (rows_done < needed) integrate_row(++rows_done);
    for (int r = 1; r <= radius_px; ++r) {
      top[static_cast<size_t>(r)] = cell(std::max(0, v - r), 0);
      bottom[static_cast<size_t>(r)] = cell(std::min(height - 1, v + r) + 1, 0);
    }
    for (int u = 0; u < width; ++u) {
      const size_t i = static_cast<size_t>(v) * width + u;
      const int r = std::min(radius_px, distance[i] - 1);
      if (r < 1 || (taken != nullptr && (*taken)[i] >= 0)) continue;
      const size_t u0 = static_cast<size_t>(std::max(0, u - r)) * kChannels;
      const size_t u1 = (static_cast<size_t>(std::min(width - 1, u + r)) + 1) * kChannels;
      const double* a = top[static_cast<size_t>(r)] + u0;
      const double* b = top[static_cast<size_t>(r)] + u1;
      const double* c = bottom[static_cast<size_t>(r)] + u0;
      const double* d = bottom[static_cast<size_t>(r)] + u1;
      double s[kChannels];
      for (int k = 0; k < kChannels; ++k) s[k] = d[k] - b[k] - c[k] + a[k];
      const double count = s[0];
      if (count < 5) continue;
      // The scatter matrix M = count·C: the normal and the curvature do not depend on its scale,
      // and it takes one division instead of nine.
      const double inv_count = 1.0 / count;
      const double mx = s[1] * inv_count, my = s[2] * inv_count, mz = s[3] * inv_count;
      const double mxx = s[4] - s[1] * mx, mxy = s[5] - s[1] * my, mxz = s[6] - s[1] * mz;
      const double myy = s[7] - s[2] * my, myz = s[8] - s[2] * mz, mzz = s[9] - s[3] * mz;
      // Cross products of rows 0×1, 0×2 and 1×2 of M (its adjugate's columns), in scalars:
      // Eigen temporaries chosen by a ternary cost a third more here.
      const double a0 = mxy * myz - mxz * myy, a1 = mxz * mxy - mxx * myz,
                   a2 = mxx * myy - mxy * mxy;
      const double b0 = mxy * mzz - mxz * myz, b1 = mxz * mxz - mxx * mzz,
                   b2 = mxx * myz - mxy * mxz;
      const double c0 = myy * mzz - myz * myz, c1 = myz * mxz - mxy * mzz,
                   c2 = mxy * myz - myy * mxz;
      const double n01 = a0 * a0 + a1 * a1 + a2 * a2;
      const double n02 = b0 * b0 + b1 * b1 + b2 * b2;
      const double n12 = c0 * c0 + c1 * c1 + c2 * c2;
      // The longest one (ties go to 0×1, then 0×2).
      double nx = c0, ny = c1, nz = c2, length2 = n12;
      if (n02 >= n12) {
        nx = b0;
        ny = b1;
        nz = b2;
        length2 = n02;
      }
      if (n01 >= n02 && n01 >= n12) {
        nx = a0;
        ny = a1;
        nz = a2;
        length2 = n01;
      }
      const double trace = mxx + myy + mzz;
      if (!(length2 > 0.0) || !(trace > 0.0)) continue;
      // Unit length, toward the camera.
      const Eigen::Vector3f& p = points[i];
      const double scale =
          (nx * p.x() + ny * p.y() + nz * p.z() > 0.0 ? -1.0 : 1.0) / std::sqrt(length2);
      nx *= scale;
      ny *= scale;
      nz *= scale;
      const double rayleigh = nx * (mxx * nx + mxy * ny + mxz * nz) +
                              ny * (mxy * nx + myy * ny + myz * nz) +
                              nz * (mxz * nx + myz * ny + mzz * nz);
      out.normal[i] =
          Eigen::Vector3f(static_cast<float>(nx), static_cast<float>(ny), static_cast<float>(nz));
      out.curvature[i] = static_cast<float>(std::max(0.0, rayleigh) / trace);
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
  int offset[8];
  for (int k = 0; k < 8; ++k) offset[k] = dv[k] * width + du[k];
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
      const double jump_limit = jump_factor * p.z();
      const int u = i % width;
      const int v = i / width;
      const bool interior = u > 0 && v > 0 && u + 1 < width && v + 1 < height;
      for (int k = 0; k < 8; ++k) {
        const int j = i + offset[k];
        if (!interior) {
          const int uu = u + du[k];
          const int vv = v + dv[k];
          if (uu < 0 || vv < 0 || uu >= width || vv >= height) continue;
        }
        if (label[static_cast<size_t>(j)] != -1) continue;
        const Eigen::Vector3f& nj = normals.normal[static_cast<size_t>(j)];
        const Eigen::Vector3f& q = points[static_cast<size_t>(j)];
        if (!std::isfinite(nj.x()) || std::abs(q.z() - p.z()) > jump_limit) continue;
        if (nj.dot(seed_normal) < cos_max) continue;
        if (std::abs(seed_normal.dot(q - seed_point)) >
            ToleranceAtDepth(max_plane_distance_at_1m_m, q.z()))
          continue;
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
