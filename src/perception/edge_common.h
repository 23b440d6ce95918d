#pragma once

// Internal: what the crease and boundary-edge steps of ExtractFeatures share.

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace ecgrasp::perception::internal {

/// A length in pixels given at VGA, scaled to an image `width` pixels wide (at least 1).
inline int Scaled(int vga_px, int width) {
  return std::max(1, static_cast<int>(std::lround(vga_px * width / 640.0)));
}

/// A vote count given at VGA, scaled to the image width (at least 4).
inline int ScaledVotes(int vga_votes, int width) {
  return std::max(4, static_cast<int>(vga_votes * static_cast<double>(width) / 640.0));
}

// Splits sorted positions along a line into runs without gaps longer than max_gap, each
// trimmed by 2 % of its votes at both ends: an edge seen on both sides of an occluder is two
// edges, not one drawn behind it. Returns (first, last) position pairs.
inline std::vector<std::pair<double, double>> Runs(const std::vector<double>& sorted,
                                                   double max_gap, int min_votes) {
  std::vector<std::pair<double, double>> runs;
  size_t start = 0;
  for (size_t k = 1; k <= sorted.size(); ++k) {
    if (k < sorted.size() && sorted[k] - sorted[k - 1] <= max_gap) continue;
    const size_t count = k - start;
    if (static_cast<int>(count) >= min_votes) {
      const size_t trim = count / 50;
      runs.emplace_back(sorted[start + trim], sorted[k - 1 - trim]);
    }
    start = k;
  }
  return runs;
}

}  // namespace ecgrasp::perception::internal
