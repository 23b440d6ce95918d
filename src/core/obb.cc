#include "ecgrasp/core/obb.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "ecgrasp/core/check.h"

namespace ecgrasp::core {
namespace {

// Added to |R_AB| so that an edge-edge axis built from (nearly) parallel edges, whose cross
// product is (nearly) zero, never reports a separation (Ericsson 2005, p. 105).
constexpr double kParallelEpsilon = 1e-9;

bool IsRotation(const Eigen::Matrix3d& R) {
  return R.allFinite() &&
         (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
         R.determinant() > 0.0;
}

}  // namespace

Obb::Obb()
    : p_WBo_(Eigen::Vector3d::Zero()),
      R_WB_(Eigen::Matrix3d::Identity()),
      half_extents_m_(Eigen::Vector3d::Zero()) {}

Obb::Obb(const Eigen::Vector3d& p_WBo, const Eigen::Matrix3d& R_WB,
         const Eigen::Vector3d& half_extents_m)
    : p_WBo_(p_WBo), R_WB_(R_WB), half_extents_m_(half_extents_m) {
  ECGRASP_THROW_UNLESS(p_WBo.allFinite(), "Obb: center must be finite");
  ECGRASP_THROW_UNLESS(IsRotation(R_WB), "Obb: rotation must be orthonormal with det +1");
  ECGRASP_THROW_UNLESS(
      half_extents_m.allFinite() && half_extents_m.minCoeff() >= 0.0,
      "Obb: half extents must be finite and >= 0, got [" << half_extents_m.transpose() << "]");
}

UprightAxes UprightAxesOf(const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& sizes,
                          const Eigen::Vector3d& up) {
  UprightAxes axes;
  axes.vertical = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(R_WB.col(k).dot(up)) > std::abs(R_WB.col(axes.vertical).dot(up))) {
      axes.vertical = k;
    }
  }
  axes.longer = (axes.vertical + 1) % 3;
  axes.shorter = (axes.vertical + 2) % 3;
  if (sizes[axes.longer] < sizes[axes.shorter]) std::swap(axes.longer, axes.shorter);
  return axes;
}

Obb Obb::AxisAligned(const Eigen::Vector3d& p_WBo, const Eigen::Vector3d& half_extents_m) {
  return Obb(p_WBo, Eigen::Matrix3d::Identity(), half_extents_m);
}

std::array<Eigen::Vector3d, 8> Obb::Corners() const {
  std::array<Eigen::Vector3d, 8> corners;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d sign((k & 1) ? -1.0 : 1.0, (k & 2) ? -1.0 : 1.0, (k & 4) ? -1.0 : 1.0);
    corners[k] = p_WBo_ + R_WB_ * sign.cwiseProduct(half_extents_m_);
  }
  return corners;
}

bool Obb::Contains(const Eigen::Vector3d& p_W, double tolerance_m) const {
  const Eigen::Vector3d p_B = R_WB_.transpose() * (p_W - p_WBo_);
  return (p_B.cwiseAbs() - half_extents_m_).maxCoeff() <= tolerance_m;
}

bool Obb::IntersectsSegment(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W,
                            double margin_m) const {
  const Eigen::Vector3d a = R_WB_.transpose() * (a_W - p_WBo_);
  const Eigen::Vector3d d = R_WB_.transpose() * (b_W - a_W);
  const Eigen::Vector3d half = half_extents_m_.array() + margin_m + kObbTolerance_m;
  // The segment a + t d, t in [0, 1], clipped by each slab |x_k| <= half_k.
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (std::abs(a[k]) > half[k]) return false;
      continue;
    }
    double lo = (-half[k] - a[k]) / d[k];
    double hi = (half[k] - a[k]) / d[k];
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(t0, lo);
    t1 = std::min(t1, hi);
    if (t0 > t1) return false;
  }
  return true;
}

bool Obb::Overlaps(const Obb& other) const {
  const Eigen::Vector3d& a = half_extents_m_;
  const Eigen::Vector3d& b = other.half_extents_m_;
  // Everything in the frame A of this box: R = R_AB, t = p_ABo.
  const Eigen::Matrix3d R = R_WB_.transpose() * other.R_WB_;
  const Eigen::Vector3d t = R_WB_.transpose() * (other.p_WBo_ - p_WBo_);
  const Eigen::Matrix3d abs_R = R.cwiseAbs().array() + kParallelEpsilon;
  constexpr double tol = kObbTolerance_m;

  // Face normals of A.
  for (int i = 0; i < 3; ++i) {
    if (std::abs(t[i]) > a[i] + b.dot(abs_R.row(i)) + tol) return false;
  }
  // Face normals of B.
  for (int j = 0; j < 3; ++j) {
    if (std::abs(t.dot(R.col(j))) > a.dot(abs_R.col(j)) + b[j] + tol) return false;
  }
  // Edge-edge axes A_i x B_j.
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3;
    const int i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3;
      const int j2 = (j + 2) % 3;
      const double ra = a[i1] * abs_R(i2, j) + a[i2] * abs_R(i1, j);
      const double rb = b[j1] * abs_R(i, j2) + b[j2] * abs_R(i, j1);
      const double distance = t[i2] * R(i1, j) - t[i1] * R(i2, j);
      if (std::abs(distance) > ra + rb + tol) return false;
    }
  }
  return true;
}

std::optional<ObbIntersection> Intersect(const Obb& a, const Obb& b) {
  // The 12 half-spaces n·p <= d bounding a ∩ b.
  std::array<Eigen::Vector3d, 12> normals;
  std::array<double, 12> offsets;
  int plane = 0;
  for (const Obb* box : {&a, &b}) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d u = box->rotation().col(k);
      const double c = u.dot(box->center());
      normals[plane] = u;
      offsets[plane++] = c + box->half_extents()[k];
      normals[plane] = -u;
      offsets[plane++] = -c + box->half_extents()[k];
    }
  }
  // Slack allowed when testing a candidate vertex against the half-spaces; scaled with the
  // boxes so that rounding in the 3x3 solves never drops a real vertex.
  const double scale = 1.0 + a.center().cwiseAbs().maxCoeff() + b.center().cwiseAbs().maxCoeff() +
                       a.half_extents().maxCoeff() + b.half_extents().maxCoeff();
  const double slack = kObbTolerance_m * scale;

  std::vector<Eigen::Vector3d> vertices;
  for (int i = 0; i < 12; ++i) {
    for (int j = i + 1; j < 12; ++j) {
      for (int k = j + 1; k < 12; ++k) {
        Eigen::Matrix3d N;
        N.row(0) = normals[i];
        N.row(1) = normals[j];
        N.row(2) = normals[k];
        if (std::abs(N.determinant()) < 1e-9) continue;  // Planes meet in no single point.
        const Eigen::Vector3d p =
            N.partialPivLu().solve(Eigen::Vector3d(offsets[i], offsets[j], offsets[k]));
        bool inside = true;
        for (int m = 0; m < 12 && inside; ++m) inside = normals[m].dot(p) <= offsets[m] + slack;
        if (!inside) continue;
        bool duplicate = false;
        for (const Eigen::Vector3d& v : vertices) {
          if ((v - p).cwiseAbs().maxCoeff() <= slack) {
            duplicate = true;
            break;
          }
        }
        if (!duplicate) vertices.push_back(p);
      }
    }
  }
  if (vertices.empty()) return std::nullopt;

  const Eigen::Matrix3d& R_WA = a.rotation();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : vertices) {
    const Eigen::Vector3d v_A = R_WA.transpose() * v;
    lo = lo.cwiseMin(v_A);
    hi = hi.cwiseMax(v_A);
    sum += v;
  }
  ObbIntersection result;
  result.vertices_W = std::move(vertices);
  result.bounds = Obb(R_WA * (0.5 * (lo + hi)), R_WA, 0.5 * (hi - lo));
  result.center_estimate_W = sum / static_cast<double>(result.vertices_W.size());
  return result;
}

}  // namespace ecgrasp::core
