// Visually-constrained positioning (Eppner & Brock 2015, Sec. IV): "we expand a box in visible
// free space starting from the current hand pose until collision with a depth measurement".
#include <algorithm>
#include <cmath>
#include <limits>

#include "ecgrasp/ece/extractors.h"
#include "extract_common.h"

namespace ecgrasp::ece {
namespace {

// The depth measured at p_C's pixel (NaN outside the image or with no measurement near).
// Where the depth is missing (projector shadows next to every occluder), the nearest surface
// measured within a few pixels stands in for it: conservative for free space, since it is the
// closest one.
float DepthAt(const perception::SceneFeatures& f, const Eigen::Vector3d& p_C) {
  const std::optional<Eigen::Vector2i> pixel = f.intrinsics.PixelOf(p_C);
  if (!pixel) return std::numeric_limits<float>::quiet_NaN();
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
  return z;
}

// A point is in visible free space when the camera sees it in front of the measured depth.
bool VisiblyFree(const Environment& env, const Eigen::Isometry3d& X_CW, const Eigen::Vector3d& p_W,
                 double margin_m) {
  const Eigen::Vector3d p_C = X_CW * p_W;
  const float z = DepthAt(*env.features, p_C);
  return std::isfinite(z) && p_C.z() < z - margin_m;
}

// Every grid point origin + step·(i, j, k), first <= (i, j, k) <= last, is visibly free. Points
// from integer indices: the box grows by whole steps, and a grid rebuilt from accumulated
// coordinates would round to extra intervals and test points between the slices.
bool GridFree(const Environment& env, const Eigen::Isometry3d& X_CW, const Eigen::Vector3d& origin,
              double step, const Eigen::Vector3i& first, const Eigen::Vector3i& last,
              double margin) {
  for (int i = first.x(); i <= last.x(); ++i) {
    for (int j = first.y(); j <= last.y(); ++j) {
      for (int k = first.z(); k <= last.z(); ++k) {
        const Eigen::Vector3d p(origin.x() + step * i, origin.y() + step * j,
                                origin.z() + step * k);
        if (!VisiblyFree(env, X_CW, p, margin)) return false;
      }
    }
  }
  return true;
}

}  // namespace

bool MeasuredInFront(const Environment& env, const Eigen::Vector3d& p_W, const EceParams& params) {
  if (env.features == nullptr) return false;
  const perception::SceneFeatures& f = *env.features;
  const Eigen::Vector3d p_C = env.X_WC.inverse() * p_W;
  // The pixel's own depth only: VisiblyFree's nearest neighbour stands in for a missing one
  // conservatively for free space, which here would read the object beside a shadow as a
  // board above it.
  const std::optional<Eigen::Vector2i> pixel = f.intrinsics.PixelOf(p_C);
  if (!pixel) return false;
  const float z = f.points_C[f.intrinsics.IndexOf(*pixel)].z();
  return std::isfinite(z) && p_C.z() >= z - params.free_space_margin_m;
}

bool PositioningStartsAt(const Environment& env, const Eigen::Vector3d& p_WH,
                         const EceParams& params) {
  return GridFree(env, env.X_WC.inverse(), p_WH, params.free_space_step_m, -Eigen::Vector3i::Ones(),
                  Eigen::Vector3i::Ones(), params.free_space_margin_m);
}

std::vector<Ece> ExtractPositioning(const Environment& env, const Eigen::Vector3d& p_WH,
                                    const EceParams& params) {
  if (!PositioningStartsAt(env, p_WH, params)) return {};
  const Eigen::Isometry3d X_CW = env.X_WC.inverse();
  const double step = params.free_space_step_m;
  const double margin = params.free_space_margin_m;
  // The box in grid steps from the hand: [first, last].
  Eigen::Vector3i first = -Eigen::Vector3i::Ones();
  Eigen::Vector3i last = Eigen::Vector3i::Ones();
  // Grow the bottom face (−z: toward the support the hand must reach first) alone while it
  // stays free, then each face in turn by one step while the new slice beyond it stays free
  // (every grid point of the box itself was checked when the box grew to it).
  for (bool down_only : {true, false}) {
    bool grew = true;
    while (grew) {
      grew = false;
      for (int face = down_only ? 5 : 0; face < 6; ++face) {
        const int k = face / 2;
        const bool up = face % 2 == 0;
        const int at = up ? last[k] : first[k];
        if (std::abs(at) * step >= params.free_space_max_half_extent_m) continue;
        Eigen::Vector3i slice_first = first;
        Eigen::Vector3i slice_last = last;
        slice_first[k] = slice_last[k] = up ? at + 1 : at - 1;
        if (!GridFree(env, X_CW, p_WH, step, slice_first, slice_last, margin)) continue;
        (up ? last : first)[k] = slice_first[k];
        grew = true;
      }
    }
  }
  const Eigen::Vector3d lo = p_WH + step * first.cast<double>();
  const Eigen::Vector3d hi = p_WH + step * last.cast<double>();
  return {internal::MakeEce(EceKind::kPositioning,
                            core::Obb::AxisAligned(0.5 * (lo + hi), 0.5 * (hi - lo)),
                            core::OrientationSet::All(params.so3_level), core::Wrench::Zero(),
                            {core::ContactMode::kAway})};
}

}  // namespace ecgrasp::ece
