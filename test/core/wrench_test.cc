#include "ecgrasp/core/wrench.h"

#include <gtest/gtest.h>

namespace ecgrasp::core {
namespace {

TEST(WrenchTest, DiffersUsesThePerComponentTolerance) {
  const Wrench zero = Wrench::Zero();
  EXPECT_FALSE(Differs(zero, zero));
  EXPECT_FALSE(Differs(zero, Wrench::Force({0, 0, 0.5 * kWrenchTolerance})));
  EXPECT_TRUE(Differs(zero, Wrench::Force({0, 0, 2 * kWrenchTolerance})));
  Wrench torque;
  torque.torque_Nm = {0, 1e-3, 0};
  EXPECT_TRUE(Differs(zero, torque));
  EXPECT_FALSE(Differs(torque, torque));
  // Same magnitude, other direction: a change of contact.
  EXPECT_TRUE(Differs(Wrench::Force({0, 0, 5}), Wrench::Force({0, 5, 0})));
  EXPECT_FALSE(Differs(Wrench::Force({0, 0, 5}), Wrench::Force({0, 0, 5.5}), 1.0));
}

TEST(WrenchTest, AsVectorStacksForceThenTorque) {
  Wrench w;
  w.force_N = {1, 2, 3};
  w.torque_Nm = {4, 5, 6};
  const Eigen::Matrix<double, 6, 1> v = w.AsVector();
  for (int i = 0; i < 6; ++i) EXPECT_EQ(v[i], i + 1);
  EXPECT_TRUE(w.IsFinite());
  w.torque_Nm.x() = NAN;
  EXPECT_FALSE(w.IsFinite());
}

}  // namespace
}  // namespace ecgrasp::core
