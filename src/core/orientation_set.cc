#include "ecgrasp/core/orientation_set.h"

#include <algorithm>
#include <cmath>

#include "ecgrasp/core/check.h"

namespace ecgrasp::core {
namespace {

size_t WordCount(int cells) { return static_cast<size_t>((cells + 63) / 64); }

void CheckTolerance(double tolerance_rad) {
  ECGRASP_THROW_UNLESS(std::isfinite(tolerance_rad) && tolerance_rad >= 0.0,
                       "orientation tolerance must be finite and >= 0 rad, got " << tolerance_rad);
}

Eigen::Vector3d UnitOrThrow(const Eigen::Vector3d& v, const char* what) {
  const double norm = v.norm();
  ECGRASP_THROW_UNLESS(std::isfinite(norm) && norm > 1e-12,
                       what << " must be a finite non-zero vector, got [" << v.transpose() << "]");
  return v / norm;
}

}  // namespace

OrientationSet::OrientationSet() : OrientationSet(So3Grid::kDefaultLevel) {}

OrientationSet::OrientationSet(int level)
    : grid_(&So3Grid::ForLevel(level)), words_(WordCount(grid_->size()), 0) {}

OrientationSet OrientationSet::All(int level) {
  OrientationSet set(level);
  std::fill(set.words_.begin(), set.words_.end(), ~std::uint64_t{0});
  const int tail = set.cell_count() % 64;
  if (tail != 0) set.words_.back() = (std::uint64_t{1} << tail) - 1;
  return set;
}

OrientationSet OrientationSet::None(int level) { return OrientationSet(level); }

OrientationSet OrientationSet::ApproachWithin(const Eigen::Vector3d& direction_W,
                                              double tolerance_rad, int level) {
  CheckTolerance(tolerance_rad);
  const Eigen::Vector3d d = UnitOrThrow(direction_W, "approach direction");
  OrientationSet set(level);
  const So3Grid& grid = set.grid();
  // angle <= t  <=>  cos(angle) >= cos(t) for angles and t in [0, π]: no acos per cell.
  const double cos_tolerance = std::cos(std::min(tolerance_rad, M_PI));
  for (int cell = 0; cell < grid.size(); ++cell) {
    if (grid.CellApproachAxis(cell).dot(d) >= cos_tolerance) set.Insert(cell);
  }
  return set;
}

OrientationSet OrientationSet::AboutAxis(const Eigen::Matrix3d& R_WH0,
                                         const Eigen::Vector3d& axis_W, double tolerance_rad,
                                         int level) {
  CheckTolerance(tolerance_rad);
  const Eigen::Vector3d a = UnitOrThrow(axis_W, "rotation axis");
  ECGRASP_THROW_UNLESS(
      R_WH0.allFinite() && (R_WH0.transpose() * R_WH0 - Eigen::Matrix3d::Identity()).norm() < 1e-6,
      "AboutAxis: R_WH0 must be a rotation matrix");
  const Eigen::Quaterniond q0_inverse = Eigen::Quaterniond(R_WH0).conjugate();
  const double cos_half_tolerance = std::cos(0.5 * std::min(tolerance_rad, 2.0 * M_PI));
  OrientationSet set(level);
  const So3Grid& grid = set.grid();
  for (int cell = 0; cell < grid.size(); ++cell) {
    const Eigen::Quaterniond p = grid.CellQuaternion(cell) * q0_inverse;
    const double along = p.vec().dot(a);
    // 2 acos(c) <= t  <=>  c >= cos(t / 2).
    if (std::sqrt(p.w() * p.w() + along * along) >= cos_half_tolerance) set.Insert(cell);
  }
  return set;
}

OrientationSet OrientationSet::FromRotations(const std::vector<Eigen::Quaterniond>& rotations_WH,
                                             double tolerance_rad, int level) {
  CheckTolerance(tolerance_rad);
  OrientationSet set(level);
  const So3Grid& grid = set.grid();
  for (const Eigen::Quaterniond& q : rotations_WH) {
    const double norm = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()).norm();
    ECGRASP_THROW_UNLESS(std::isfinite(norm) && norm > 1e-12,
                         "FromRotations needs finite non-zero quaternions");
    set.Insert(grid.NearestCell(q));
  }
  const double cos_half_tolerance = std::cos(0.5 * std::min(tolerance_rad, M_PI));
  for (int cell = 0; cell < grid.size(); ++cell) {
    if (set.Contains(cell)) continue;
    const Eigen::Quaterniond c = grid.CellQuaternion(cell);
    for (const Eigen::Quaterniond& q : rotations_WH) {
      // d <= t  <=>  |<c, q>| >= cos(t/2) for t in [0, π].
      if (std::abs(c.dot(q.normalized())) >= cos_half_tolerance) {
        set.Insert(cell);
        break;
      }
    }
  }
  return set;
}

OrientationSet OrientationSet::FromCells(const std::vector<int>& cells, int level) {
  OrientationSet set(level);
  for (int cell : cells) set.Insert(cell);
  return set;
}

void OrientationSet::CheckSameLevel(const OrientationSet& other) const {
  ECGRASP_THROW_UNLESS(grid_ == other.grid_, "orientation sets of SO(3) levels "
                                                 << level() << " and " << other.level()
                                                 << " cannot be combined");
}

void OrientationSet::CheckCell(int cell) const {
  ECGRASP_THROW_UNLESS(cell >= 0 && cell < cell_count(),
                       "SO(3) cell " << cell << " out of range [0, " << cell_count() << ")");
}

OrientationSet OrientationSet::And(const OrientationSet& other) const {
  CheckSameLevel(other);
  OrientationSet result(*this);
  for (size_t w = 0; w < words_.size(); ++w) result.words_[w] &= other.words_[w];
  return result;
}

OrientationSet OrientationSet::Or(const OrientationSet& other) const {
  CheckSameLevel(other);
  OrientationSet result(*this);
  for (size_t w = 0; w < words_.size(); ++w) result.words_[w] |= other.words_[w];
  return result;
}

bool OrientationSet::Intersects(const OrientationSet& other) const {
  CheckSameLevel(other);
  const std::uint64_t* a = words_.data();
  const std::uint64_t* b = other.words_.data();
  for (size_t w = 0; w < words_.size(); ++w) {
    if ((a[w] & b[w]) != 0) return true;
  }
  return false;
}

bool OrientationSet::Empty() const {
  return std::all_of(words_.begin(), words_.end(), [](std::uint64_t w) { return w == 0; });
}

int OrientationSet::Count() const {
  int count = 0;
  for (std::uint64_t w : words_) count += __builtin_popcountll(w);
  return count;
}

bool OrientationSet::Contains(int cell) const {
  CheckCell(cell);
  return (words_[static_cast<size_t>(cell / 64)] >> (cell % 64)) & 1u;
}

bool OrientationSet::ContainsRotation(const Eigen::Quaterniond& q_WH) const {
  return Contains(grid_->NearestCell(q_WH));
}

void OrientationSet::Insert(int cell) {
  CheckCell(cell);
  words_[static_cast<size_t>(cell / 64)] |= std::uint64_t{1} << (cell % 64);
}

std::vector<int> OrientationSet::Cells() const {
  std::vector<int> cells;
  cells.reserve(static_cast<size_t>(Count()));
  for (size_t w = 0; w < words_.size(); ++w) {
    std::uint64_t bits = words_[w];
    while (bits != 0) {
      cells.push_back(static_cast<int>(w * 64) + __builtin_ctzll(bits));
      bits &= bits - 1;
    }
  }
  return cells;
}

bool OrientationSet::operator==(const OrientationSet& other) const {
  return grid_ == other.grid_ && words_ == other.words_;
}

}  // namespace ecgrasp::core
