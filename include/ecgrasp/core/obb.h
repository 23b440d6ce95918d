#pragma once

#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ecgrasp::core {

/// Distance below which two closed boxes count as touching, and a point counts as on a box's
/// surface [m]. Boxes are closed sets: touching boxes overlap.
inline constexpr double kObbTolerance_m = 1e-9;

/// An oriented bounding box B in the world frame W: the set
/// { p_W : |R_WB^T (p_W - p_WBo)|_k <= half_extents_k, k = 0..2 }.
class Obb {
 public:
  /// A degenerate box (a point) at the origin.
  Obb();

  /// @param p_WBo  center of the box in W [m].
  /// @param R_WB   orientation of the box in W; must be a rotation (orthonormal, det +1, to 1e-6).
  /// @param half_extents_m  half sizes along the box axes [m], each finite and >= 0.
  /// @throws std::invalid_argument on a non-rotation, a negative or non-finite value.
  Obb(const Eigen::Vector3d& p_WBo, const Eigen::Matrix3d& R_WB,
      const Eigen::Vector3d& half_extents_m);

  /// An axis-aligned box (R_WB = identity).
  static Obb AxisAligned(const Eigen::Vector3d& p_WBo, const Eigen::Vector3d& half_extents_m);

  const Eigen::Vector3d& center() const { return p_WBo_; }
  const Eigen::Matrix3d& rotation() const { return R_WB_; }
  const Eigen::Vector3d& half_extents() const { return half_extents_m_; }

  /// Radius of the sphere about center() that encloses the box [m].
  double bounding_radius() const { return half_extents_m_.norm(); }

  /// How far the box reaches from its centre along the unit direction n_W [m]: max over the
  /// box of n_W·(p − center()) (half its height above a support whose normal is n_W).
  double HalfExtentAlong(const Eigen::Vector3d& n_W) const {
    return (R_WB_.transpose() * n_W).cwiseAbs().dot(half_extents_m_);
  }

  /// The eight corners in W, corner k has sign (-1)^bit for bits 0, 1, 2 of k.
  std::array<Eigen::Vector3d, 8> Corners() const;

  /// True iff p_W is inside or on the box (within `tolerance_m`).
  bool Contains(const Eigen::Vector3d& p_W, double tolerance_m = kObbTolerance_m) const;

  /// True iff the two closed boxes share a point. Separating axis theorem over all 15 axes (3 +
  /// 3 face normals, 9 edge-edge cross products). Cross products of (nearly) parallel edges are
  /// (nearly) zero; an epsilon added to |R| keeps those axes from reporting a false separation
  /// (Ericsson, Real-Time Collision Detection, 4.4.1). Boxes closer than kObbTolerance_m count
  /// as overlapping.
  bool Overlaps(const Obb& other) const;

  /// True iff the closed segment from a_W to b_W meets the box grown by `margin_m` (>= 0) along
  /// each axis (slab test in the box frame). A point segment (a = b) meets it iff Contains.
  bool IntersectsSegment(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W,
                         double margin_m = 0.0) const;

 private:
  Eigen::Vector3d p_WBo_;
  Eigen::Matrix3d R_WB_;
  Eigen::Vector3d half_extents_m_;
};

/// The axes (column indices of R_WB) of a box B standing on a support whose normal is `up`
/// (any sign and length): `vertical` is the axis most nearly parallel to up; `longer` and
/// `shorter` are the other two ordered by `sizes` (ties: axis (vertical + 1) % 3 is longer).
struct UprightAxes {
  int vertical = 2;
  int longer = 0;
  int shorter = 1;
};
UprightAxes UprightAxesOf(const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& sizes,
                          const Eigen::Vector3d& up);

/// The intersection of two boxes, a convex polytope, summarized for the controllers that need a
/// target inside it.
struct ObbIntersection {
  /// The exact vertices of the polytope a ∩ b in W (duplicates within 1e-9 m merged).
  std::vector<Eigen::Vector3d> vertices_W;
  /// The tightest box with the orientation of `a` that contains a ∩ b.
  Obb bounds;
  /// Mean of the vertices: a point inside a ∩ b (a convex combination of its vertices), used
  /// as a controller set-point.
  Eigen::Vector3d center_estimate_W;
};

/// Computes a ∩ b exactly by enumerating the vertices of the 12 half-spaces that bound both
/// boxes. Returns nullopt when the boxes do not share a point (within kObbTolerance_m). This is
/// an independent computation from Obb::Overlaps (no separating axes), ~20x slower: use it
/// where a target point is needed, not for the overlap test.
std::optional<ObbIntersection> Intersect(const Obb& a, const Obb& b);

}  // namespace ecgrasp::core
