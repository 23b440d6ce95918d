#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ecgrasp/core/so3_grid.h"

namespace ecgrasp::core {

/// A set of hand orientations R_WH: a bitset over the cells of one So3Grid level, so that
/// intersection is a bitwise AND (the paper's "discretizing all possible rotations").
///
/// Membership is decided on cell centers, exactly: a constructor that promises "rotations with
/// property P, within tolerance t" selects cell c iff the center of c is within t of a rotation
/// with P, by the closed-form distance stated at each constructor. A cell is never selected
/// for containing such rotations elsewhere inside it. Tolerances below the grid's covering
/// radius can therefore give empty sets; extractors use tolerances >= covering_radius_rad().
///
/// Sets of different levels never mix: binary operations on them throw.
class OrientationSet {
 public:
  /// The empty set at So3Grid::kDefaultLevel.
  OrientationSet();
  /// The empty set at `level`. @throws std::invalid_argument on a bad level.
  explicit OrientationSet(int level);

  static OrientationSet All(int level = So3Grid::kDefaultLevel);
  static OrientationSet None(int level = So3Grid::kDefaultLevel);

  /// Cells whose center's approach axis R·e_z makes an angle <= tolerance_rad with
  /// `direction_W` (normalized here), any roll: e.g. "palm normal to a surface" with
  /// direction = −n. @throws std::invalid_argument on a zero/non-finite direction or a
  /// negative tolerance.
  static OrientationSet ApproachWithin(const Eigen::Vector3d& direction_W, double tolerance_rad,
                                       int level = So3Grid::kDefaultLevel);

  /// Cells whose center lies within tolerance_rad of the one-parameter family
  /// { Rot(axis_W, α)·R_WH0 : α ∈ [0, 2π) }: every rotation of the hand pose R_WH0 about a
  /// world axis (e.g. a surface normal). The distance is exact: for a center q, with
  /// p = q ⊗ q0⁻¹ and unit axis a, min_α d = 2 acos √(p_w² + (p_v·a)²).
  static OrientationSet AboutAxis(const Eigen::Matrix3d& R_WH0, const Eigen::Vector3d& axis_W,
                                  double tolerance_rad, int level = So3Grid::kDefaultLevel);

  /// Cells whose center lies within tolerance_rad of at least one listed rotation, plus the
  /// nearest cell of each listed rotation (so no listed rotation is ever left out).
  static OrientationSet FromRotations(const std::vector<Eigen::Quaterniond>& rotations_WH,
                                      double tolerance_rad, int level = So3Grid::kDefaultLevel);

  /// Exactly the listed cells. @throws std::invalid_argument on an index out of range.
  static OrientationSet FromCells(const std::vector<int>& cells, int level);

  const So3Grid& grid() const { return *grid_; }
  int level() const { return grid_->level(); }
  int cell_count() const { return grid_->size(); }

  OrientationSet And(const OrientationSet& other) const;
  OrientationSet Or(const OrientationSet& other) const;
  /// True iff this ∩ other ≠ ∅; stops at the first shared word, allocates nothing.
  bool Intersects(const OrientationSet& other) const;
  bool Empty() const;
  /// Number of cells in the set.
  int Count() const;

  bool Contains(int cell) const;
  /// True iff the nearest cell of q_WH is in the set.
  bool ContainsRotation(const Eigen::Quaterniond& q_WH) const;
  void Insert(int cell);
  /// The cells in increasing order.
  std::vector<int> Cells() const;

  bool operator==(const OrientationSet& other) const;
  bool operator!=(const OrientationSet& other) const { return !(*this == other); }

 private:
  void CheckSameLevel(const OrientationSet& other) const;
  void CheckCell(int cell) const;

  const So3Grid* grid_;
  std::vector<std::uint64_t> words_;  // bit c%64 of word c/64 <=> cell c; unused tail bits 0
};

}  // namespace ecgrasp::core
