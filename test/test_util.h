#pragma once

#include <random>

#include <Eigen/Geometry>

namespace ecgrasp::test {

/// A uniform random rotation (Shoemake's method), from a seeded engine.
inline Eigen::Quaterniond RandomQuaternion(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double u1 = u(rng);
  const double u2 = 2.0 * M_PI * u(rng);
  const double u3 = 2.0 * M_PI * u(rng);
  const double a = std::sqrt(1.0 - u1);
  const double b = std::sqrt(u1);
  return Eigen::Quaterniond(a * std::sin(u2), a * std::cos(u2), b * std::sin(u3), b * std::cos(u3));
}

inline Eigen::Vector3d RandomVector(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  return Eigen::Vector3d(u(rng), u(rng), u(rng));
}

}  // namespace ecgrasp::test
