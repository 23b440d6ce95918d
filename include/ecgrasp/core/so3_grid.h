#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ecgrasp::core {

/// One global grid of cells on SO(3), built from the Hopf fibration SO(3) -> S^2 (Yershova,
/// Jain, LaValle, Mitchell 2010, "Generating uniform incremental grids on SO(3) using the Hopf
/// fibration"): a HEALPix grid on the base S^2 (12·4^k equal-area pixels, Gorski et al. 2005)
/// times a uniform grid on the fiber S^1 (6·2^k points), 72·8^k cells of equal volume.
///
/// Our fibration map is R ↦ R·e_z: the base point is the hand's approach axis (hand z) and the
/// fiber coordinate is the roll about it. A cell center is R = Rz(φ)·Ry(θ)·Rz(ψ) with (θ, φ)
/// the HEALPix pixel center and ψ = 2π (j + 1/2) / (6·2^k); the Haar measure in these
/// coordinates is sinθ dθ dφ dψ, so HEALPix's equal areas give equal cell volumes, as in the
/// paper's Hopf coordinates. Cell index = pixel · (6·2^k) + j, pixels in HEALPix ring order.
///
/// Levels: 0 → 72 cells, 1 → 576, 2 → 4608 (the default), 3 → 36864.
class So3Grid {
 public:
  static constexpr int kMinLevel = 0;
  static constexpr int kMaxLevel = 3;
  static constexpr int kDefaultLevel = 2;

  /// The grid of one level, built once on first use (thread-safe) and shared by every set.
  /// @throws std::invalid_argument unless kMinLevel <= level <= kMaxLevel.
  static const So3Grid& ForLevel(int level);

  /// The level whose grid has `cell_count` cells (72, 576, 4608 or 36864).
  /// @throws std::invalid_argument for any other count.
  static int LevelForCellCount(int cell_count);

  /// 72·8^level.
  static int CellCount(int level);

  int level() const { return level_; }
  int size() const { return static_cast<int>(quaternions_.cols()); }
  int pixel_count() const { return pixel_count_; }
  int roll_count() const { return roll_count_; }

  /// Cell center as a unit quaternion (w >= 0 not guaranteed; q and -q are the same rotation).
  Eigen::Quaterniond CellQuaternion(int cell) const;
  /// Cell center as a rotation matrix R_WH (hand frame H in W).
  Eigen::Matrix3d CellRotation(int cell) const;
  /// Hand z axis of the cell center, R_WH·e_z.
  Eigen::Vector3d CellApproachAxis(int cell) const { return approach_axes_.col(cell); }

  /// The cell whose center is nearest to R in the bi-invariant metric
  /// d(R1, R2) = angle of R1^T R2 = 2 acos |<q1, q2>| (exact, by comparing all centers; ties go
  /// to the lower index). @throws std::invalid_argument on a non-finite or zero quaternion.
  int NearestCell(const Eigen::Quaterniond& q_WH) const;

  /// Largest distance from any rotation to its nearest cell center [rad]: 0.90, 0.49, 0.245,
  /// 0.12 for levels 0–3, measured over 10^6 seeded uniform random rotations and rounded up
  /// (so3_grid_test.cc re-measures it). A set built with a tolerance at least this large holds
  /// the nearest cell of every rotation it promises.
  double covering_radius_rad() const;

  /// Distance between two rotations [rad], in [0, π].
  static double Distance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

 private:
  explicit So3Grid(int level);

  int level_;
  int pixel_count_;
  int roll_count_;
  Eigen::Matrix<double, 4, Eigen::Dynamic> quaternions_;  // columns (w, x, y, z), unit norm
  Eigen::Matrix<double, 3, Eigen::Dynamic> approach_axes_;
};

/// HEALPix ring-scheme pixel centers for nside (a power of two): 12·nside² unit vectors.
/// Exposed for tests.
std::vector<Eigen::Vector3d> HealpixPixelCenters(int nside);

}  // namespace ecgrasp::core
