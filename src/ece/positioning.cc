// Visually-constrained positioning (Eppner & Brock 2015, Sec. IV): "we expand a box in visible
// free space starting from the current hand pose until collision with a depth measurement".
#include <algorithm>
#include <cmath>

#include "ecgrasp/ece/extractors.h"
#include "extract_common.h"

namespace ecgrasp::ece {
namespace {

// A point is in visible free space when the camera sees it in front of the measured depth.
// Where the depth is missing (projector shadows next to every occluder), the nearest surface
// measured within a few pixels stands in for it: conservative, since it is the closest one.
bool VisiblyFree(const Environment& env, const Eigen::Isometry3d& X_CW, const Eigen::Vector3d& p_W,
                 double margin_m) {
  const perception::SceneFeatures& f = *env.features;
  const Eigen::Vector3d p_C = X_CW * p_W;
  const std::optional<Eigen::Vector2i> pixel = f.intrinsics.PixelOf(p_C);
  if (!pixel) return false;
  const int u = pixel->x();
  const int v = pixel->y();
  const int width = f.intrinsics.width;
  const int height = f.intrinsics.height;
  float z = f.points_C[f.intrinsics.IndexOf(*pixel)].z();
  if (!std::isfinite(z)) {
    const int r = std::max(2, width / 40);
    for (int dv = -r; dv <= r; ++dv) {
      for (int du = -r; du <= r; ++du) {
        const int uu = u + du, vv = v + dv;
        if (uu < 0 || vv < 0 || uu >= width || vv >= height) continue;
        const float zz = f.points_C[static_cast<size_t>(vv) * width + uu].z();
        if (std::isfinite(zz) && !(zz >= z)) z = zz;  // NaN compares false: takes the first
      }
    }
  }
  return std::isfinite(z) && p_C.z() < z - margin_m;
}

// All of the axis-aligned box [lo, hi] is visibly free, checked on a grid of at most `step`.
bool BoxFree(const Environment& env, const Eigen::Isometry3d& X_CW, const Eigen::Vector3d& lo,
             const Eigen::Vector3d& hi, double step, double margin) {
  // Grid intervals per axis; none along an axis where the box is flat (one slice).
  int n[3];
  for (int k = 0; k < 3; ++k) {
    n[k] = hi[k] > lo[k] ? std::max(1, static_cast<int>(std::ceil((hi[k] - lo[k]) / step))) : 0;
  }
  auto at = [&](int axis, int i) {
    return n[axis] == 0 ? lo[axis] : lo[axis] + (hi[axis] - lo[axis]) * i / n[axis];
  };
  for (int i = 0; i <= n[0]; ++i) {
    for (int j = 0; j <= n[1]; ++j) {
      for (int k = 0; k <= n[2]; ++k) {
        const Eigen::Vector3d p(at(0, i), at(1, j), at(2, k));
        if (!VisiblyFree(env, X_CW, p, margin)) return false;
      }
    }
  }
  return true;
}

}  // namespace

bool PositioningStartsAt(const Environment& env, const Eigen::Vector3d& p_WH,
                         const EceParams& params) {
  const double step = params.free_space_step_m;
  return BoxFree(env, env.X_WC.inverse(), p_WH - Eigen::Vector3d::Constant(step),
                 p_WH + Eigen::Vector3d::Constant(step), step, params.free_space_margin_m);
}

std::vector<Ece> ExtractPositioning(const Environment& env, const Eigen::Vector3d& p_WH,
                                    const EceParams& params) {
  if (!PositioningStartsAt(env, p_WH, params)) return {};
  const Eigen::Isometry3d X_CW = env.X_WC.inverse();
  const double step = params.free_space_step_m;
  const double margin = params.free_space_margin_m;
  Eigen::Vector3d lo = p_WH - Eigen::Vector3d::Constant(step);
  Eigen::Vector3d hi = p_WH + Eigen::Vector3d::Constant(step);
  // Grow the bottom face (−z: toward the support the hand must reach first) alone while it
  // stays free, then each face in turn by one step while the new layer stays free.
  bool grew = true;
  for (bool down_only : {true, false}) {
    grew = true;
    while (grew) {
      grew = false;
      for (int face = down_only ? 5 : 0; face < 6; ++face) {
        const int k = face / 2;
        const double sign = face % 2 == 0 ? 1.0 : -1.0;
        // The new slice one step beyond the face: the grid points of the box itself, its face
        // included, were all checked when the box grew to them.
        Eigen::Vector3d slice_lo = lo;
        Eigen::Vector3d slice_hi = hi;
        if (sign > 0) {
          if (hi[k] - p_WH[k] >= params.free_space_max_half_extent_m) continue;
          slice_lo[k] = slice_hi[k] = hi[k] + step;
        } else {
          if (p_WH[k] - lo[k] >= params.free_space_max_half_extent_m) continue;
          slice_lo[k] = slice_hi[k] = lo[k] - step;
        }
        if (!BoxFree(env, X_CW, slice_lo, slice_hi, step, margin)) continue;
        (sign > 0 ? hi : lo)[k] = slice_lo[k];
        grew = true;
      }
    }
  }
  return {internal::MakeEce(EceKind::kPositioning,
                            core::Obb::AxisAligned(0.5 * (lo + hi), 0.5 * (hi - lo)),
                            core::OrientationSet::All(params.so3_level), core::Wrench::Zero(),
                            {core::ContactMode::kAway})};
}

}  // namespace ecgrasp::ece
