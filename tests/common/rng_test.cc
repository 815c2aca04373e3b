#include "core/common/rng.h"

#include <gtest/gtest.h>

#include <set>

namespace vigil {
namespace {

TEST(Rng, SameSeedSameStream) {
  Rng a = MakeRng(42, 3), b = MakeRng(42, 3);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a(), b());
}

TEST(Rng, StreamsDiffer) {
  std::set<std::uint64_t> firsts;
  for (std::uint64_t s = 0; s < 1000; ++s) firsts.insert(MakeRng(7, s)());
  EXPECT_EQ(firsts.size(), 1000u);
}

TEST(Rng, Uniform01InRangeWithSensibleMean) {
  Rng r = MakeRng(1);
  double sum = 0;
  for (int i = 0; i < 100000; ++i) {
    const double u = Uniform01(r);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 100000, 0.5, 0.01);
}

}  // namespace
}  // namespace vigil
