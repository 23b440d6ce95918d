#include "ecgrasp/core/so3_grid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <mutex>

#include "ecgrasp/core/check.h"

namespace ecgrasp::core {
namespace {

// Largest nearest-center distance seen over 10^6 seeded uniform random rotations (3·10^6 at
// level 3): 0.8851, 0.4783, 0.2373, 0.1170 rad; rounded up by about 2 % because sampling only
// approaches the true maximum from below. So3GridTest.CoveringRadius re-measures it.
constexpr std::array<double, 4> kCoveringRadius_rad = {0.90, 0.49, 0.245, 0.12};

}  // namespace

std::vector<Eigen::Vector3d> HealpixPixelCenters(int nside) {
  ECGRASP_THROW_UNLESS(nside >= 1 && (nside & (nside - 1)) == 0,
                       "HEALPix nside must be a power of two, got " << nside);
  std::vector<Eigen::Vector3d> centers;
  centers.reserve(static_cast<size_t>(12 * nside * nside));
  const double n = nside;
  // Rings i = 1 .. 4·nside − 1 from north to south (Gorski et al. 2005, eqs. 4–9).
  for (int ring = 1; ring < 4 * nside; ++ring) {
    double z = 0.0;
    int pixels_in_ring = 0;
    double phi_step = 0.0;
    double phi_shift = 0.0;
    if (ring < nside) {  // North polar cap.
      z = 1.0 - ring * ring / (3.0 * n * n);
      pixels_in_ring = 4 * ring;
      phi_step = M_PI / (2.0 * ring);
      phi_shift = 0.5;
    } else if (ring <= 3 * nside) {  // Equatorial belt.
      z = 4.0 / 3.0 - 2.0 * ring / (3.0 * n);
      pixels_in_ring = 4 * nside;
      phi_step = M_PI / (2.0 * n);
      phi_shift = ((ring - nside + 1) % 2) * 0.5;
    } else {  // South polar cap, mirror of the north.
      const int mirror = 4 * nside - ring;
      z = -(1.0 - mirror * mirror / (3.0 * n * n));
      pixels_in_ring = 4 * mirror;
      phi_step = M_PI / (2.0 * mirror);
      phi_shift = 0.5;
    }
    const double sin_theta = std::sqrt(std::max(0.0, 1.0 - z * z));
    for (int j = 1; j <= pixels_in_ring; ++j) {
      const double phi = phi_step * (j - phi_shift);
      centers.emplace_back(sin_theta * std::cos(phi), sin_theta * std::sin(phi), z);
    }
  }
  return centers;
}

So3Grid::So3Grid(int level) : level_(level) {
  const int nside = 1 << level;
  roll_count_ = 6 * nside;
  const std::vector<Eigen::Vector3d> pixels = HealpixPixelCenters(nside);
  pixel_count_ = static_cast<int>(pixels.size());
  const int count = pixel_count_ * roll_count_;
  quaternions_.resize(4, count);
  approach_axes_.resize(3, count);
  for (int p = 0; p < pixel_count_; ++p) {
    const Eigen::Vector3d& axis = pixels[p];
    const double theta = std::acos(std::clamp(axis.z(), -1.0, 1.0));
    const double phi = std::atan2(axis.y(), axis.x());
    for (int j = 0; j < roll_count_; ++j) {
      const double psi = 2.0 * M_PI * (j + 0.5) / roll_count_;
      const Eigen::Quaterniond q = Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ());
      const int cell = p * roll_count_ + j;
      quaternions_.col(cell) << q.w(), q.x(), q.y(), q.z();
      approach_axes_.col(cell) = q.toRotationMatrix().col(2);
    }
  }
}

const So3Grid& So3Grid::ForLevel(int level) {
  ECGRASP_THROW_UNLESS(
      level >= kMinLevel && level <= kMaxLevel,
      "SO(3) grid level must be in [" << kMinLevel << ", " << kMaxLevel << "], got " << level);
  static std::array<std::unique_ptr<So3Grid>, kMaxLevel + 1> grids;
  static std::array<std::once_flag, kMaxLevel + 1> once;
  std::call_once(once[level], [level] { grids[level].reset(new So3Grid(level)); });
  return *grids[level];
}

int So3Grid::CellCount(int level) {
  ECGRASP_THROW_UNLESS(
      level >= kMinLevel && level <= kMaxLevel,
      "SO(3) grid level must be in [" << kMinLevel << ", " << kMaxLevel << "], got " << level);
  return 72 << (3 * level);
}

int So3Grid::LevelForCellCount(int cell_count) {
  for (int level = kMinLevel; level <= kMaxLevel; ++level) {
    if (CellCount(level) == cell_count) return level;
  }
  ECGRASP_THROW_UNLESS(false,
                       "SO(3) grid cell count must be 72, 576, 4608 or 36864, got " << cell_count);
  return -1;
}

Eigen::Quaterniond So3Grid::CellQuaternion(int cell) const {
  ECGRASP_THROW_UNLESS(cell >= 0 && cell < size(),
                       "SO(3) cell " << cell << " out of range [0, " << size() << ")");
  const auto c = quaternions_.col(cell);
  return Eigen::Quaterniond(c[0], c[1], c[2], c[3]);
}

Eigen::Matrix3d So3Grid::CellRotation(int cell) const {
  return CellQuaternion(cell).toRotationMatrix();
}

int So3Grid::NearestCell(const Eigen::Quaterniond& q_WH) const {
  const Eigen::Vector4d q(q_WH.w(), q_WH.x(), q_WH.y(), q_WH.z());
  const double norm = q.norm();
  ECGRASP_THROW_UNLESS(std::isfinite(norm) && norm > 1e-12,
                       "NearestCell needs a finite non-zero quaternion");
  int best = 0;
  (quaternions_.transpose() * (q / norm)).cwiseAbs().maxCoeff(&best);
  return best;
}

double So3Grid::covering_radius_rad() const { return kCoveringRadius_rad[level_]; }

double So3Grid::Distance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const double dot = std::abs(a.normalized().dot(b.normalized()));
  return 2.0 * std::acos(std::min(1.0, dot));
}

}  // namespace ecgrasp::core
