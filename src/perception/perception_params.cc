#include "ecgrasp/perception/perception_params.h"

#include <cmath>
#include <string>
#include <utility>

#include "../core/validity.h"

namespace ecgrasp::perception {

bool PerceptionParams::IsValid(std::string* error) const {
  using core::internal::InRange;
  using core::internal::Invalid;
  using core::internal::Positive;
  // Every field has an upper bound too: sizes and counts become loops and buffers.
  if (!InRange(hole_fill_max_px_vga, 0, 64)) {
    return Invalid(error, "hole_fill_max_px_vga must be in [0, 64]");
  }
  if (!(Positive(normal_smoothing_px_vga) && normal_smoothing_px_vga <= 200.0)) {
    return Invalid(error, "normal_smoothing_px_vga must be in (0, 200]");
  }
  if (!(fine_normal_smoothing_px_vga >= 0.0 &&
        fine_normal_smoothing_px_vga < normal_smoothing_px_vga)) {
    return Invalid(error,
                   "fine_normal_smoothing_px_vga must be >= 0 and < normal_smoothing_px_vga");
  }
  if (!InRange(fine_crease_min_bend_deg, 0.0, 180.0)) {
    return Invalid(error, "fine_crease_min_bend_deg must be in [0, 180]");
  }
  if (!(Positive(depth_discontinuity_factor) && depth_discontinuity_factor <= 1.0)) {
    return Invalid(error, "depth_discontinuity_factor must be in (0, 1]");
  }
  if (!(smoothness_deg > 0.0 && smoothness_deg <= 90.0)) {
    return Invalid(error, "smoothness_deg must be in (0, 90]");
  }
  if (!(curvature_threshold > 0.0 && curvature_threshold <= 1.0)) {
    return Invalid(error, "curvature_threshold must be in (0, 1]");
  }
  constexpr int kVgaPixels = 640 * 480;
  const std::pair<const char*, int> counts[] = {
      {"min_segment_px_vga", min_segment_px_vga},
      {"crease_band_px_vga", crease_band_px_vga},
      {"min_crease_px_vga", min_crease_px_vga},
      {"min_boundary_px_vga", min_boundary_px_vga},
      {"min_small_segment_px_vga", min_small_segment_px_vga}};
  for (const auto& [name, v] : counts) {
    if (!InRange(v, 1, kVgaPixels)) {
      return Invalid(error, std::string(name) + " must be in [1, 307200] (a VGA image)");
    }
  }
  if (!InRange(crease_max_jumps_per_vote, 0.0, 1000.0)) {
    return Invalid(error, "crease_max_jumps_per_vote must be in [0, 1000]");
  }
  if (!InRange(min_segment_width_px_vga, 0.0, 640.0) || !InRange(max_edge_gap_px_vga, 0.0, 640.0)) {
    return Invalid(error, "min_segment_width_px_vga and max_edge_gap_px_vga must be in [0, 640]");
  }
  const std::pair<const char*, double> lengths_m[] = {
      {"max_seed_plane_distance_at_1m_m", max_seed_plane_distance_at_1m_m},
      {"max_plane_rms_at_1m_m", max_plane_rms_at_1m_m},
      {"crease_depth_tolerance_at_1m_m", crease_depth_tolerance_at_1m_m},
      {"min_edge_length_m", min_edge_length_m},
      {"boundary_behind_plane_at_1m_m", boundary_behind_plane_at_1m_m},
      {"boundary_line_tolerance_at_1m_m", boundary_line_tolerance_at_1m_m}};
  for (const auto& [name, v] : lengths_m) {
    if (!(Positive(v) && v <= 1.0))
      return Invalid(error, std::string(name) + " must be in (0, 1] m");
  }
  return true;
}

}  // namespace ecgrasp::perception
