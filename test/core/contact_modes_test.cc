#include "ecgrasp/core/contact_modes.h"

#include <algorithm>
#include <set>

#include <gtest/gtest.h>

namespace ecgrasp::core {
namespace {

std::set<int> AsSet(std::uint8_t bits) {
  std::set<int> s;
  for (int m = 0; m < 3; ++m) {
    if (bits & (1u << m)) s.insert(m);
  }
  return s;
}

std::set<int> AsSet(ContactModes modes) {
  std::set<int> s;
  for (ContactMode m : modes.Modes()) s.insert(static_cast<int>(m));
  return s;
}

// All 8 × 8 pairs of subsets against std::set algebra.
TEST(ContactModesTest, SetOperationsMatchStdSet) {
  for (std::uint8_t a = 0; a < 8; ++a) {
    for (std::uint8_t b = 0; b < 8; ++b) {
      const ContactModes ma = ContactModes::FromBits(a);
      const ContactModes mb = ContactModes::FromBits(b);
      const std::set<int> sa = AsSet(a);
      const std::set<int> sb = AsSet(b);
      std::set<int> both, either, minus;
      std::set_intersection(sa.begin(), sa.end(), sb.begin(), sb.end(),
                            std::inserter(both, both.end()));
      std::set_union(sa.begin(), sa.end(), sb.begin(), sb.end(),
                     std::inserter(either, either.end()));
      std::set_difference(sa.begin(), sa.end(), sb.begin(), sb.end(),
                          std::inserter(minus, minus.end()));
      EXPECT_EQ(AsSet(ma.And(mb)), both);
      EXPECT_EQ(AsSet(ma.Or(mb)), either);
      EXPECT_EQ(AsSet(ma.Minus(mb)), minus);
      EXPECT_EQ(ma.Empty(), sa.empty());
      EXPECT_EQ(ma == mb, sa == sb);
    }
  }
}

TEST(ContactModesTest, NamesRoundTripAndBadNamesThrow) {
  for (ContactMode m : {ContactMode::kAway, ContactMode::kCaged, ContactMode::kGrasped}) {
    EXPECT_EQ(ContactModeFromString(ToString(m)), m);
  }
  EXPECT_THROW(ContactModeFromString("held"), std::invalid_argument);
  EXPECT_THROW(ContactModeFromString(""), std::invalid_argument);
  EXPECT_EQ((ContactModes{ContactMode::kGrasped, ContactMode::kAway}).ToString(),
            "{away, grasped}");
  EXPECT_EQ(ContactModes{}.ToString(), "{}");
  EXPECT_TRUE((ContactModes{ContactMode::kCaged}).Contains(ContactMode::kCaged));
  EXPECT_FALSE((ContactModes{ContactMode::kCaged}).Contains(ContactMode::kAway));
  EXPECT_EQ(ContactModes::FromBits(0xff).bits(), 0b111);
}

}  // namespace
}  // namespace ecgrasp::core
