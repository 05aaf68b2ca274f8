// The distribution functions behind the t-test, against published table values.
#include <gtest/gtest.h>

#include <cmath>

#include "harness/statistics.h"

namespace lanes {
namespace {

TEST(Statistics, IncompleteBetaKnownValues) {
  EXPECT_NEAR(RegularizedIncompleteBeta(1, 1, 0.3), 0.3, 1e-12);           // uniform
  EXPECT_NEAR(RegularizedIncompleteBeta(2, 3, 0.4), 0.5248, 1e-4);         // 1 - (1-x)^3 (1+3x) ... tabulated
  EXPECT_NEAR(RegularizedIncompleteBeta(0.5, 0.5, 0.5), 0.5, 1e-12);       // symmetric
  EXPECT_EQ(RegularizedIncompleteBeta(3, 2, 0), 0.0);
  EXPECT_EQ(RegularizedIncompleteBeta(3, 2, 1), 1.0);
}

TEST(Statistics, StudentTPValuesMatchTables) {
  // Two-sided critical values: t(0.05, 10) = 2.228, t(0.01, 5) = 4.032, t(0.05, 1) = 12.706.
  EXPECT_NEAR(StudentTTwoSidedPValue(2.228, 10), 0.05, 2e-4);
  EXPECT_NEAR(StudentTTwoSidedPValue(4.032, 5), 0.01, 2e-5);
  EXPECT_NEAR(StudentTTwoSidedPValue(12.706, 1), 0.05, 2e-5);
  // Large dof approaches the normal: p(1.96) = 0.05.
  EXPECT_NEAR(StudentTTwoSidedPValue(1.959964, 1e6), 0.05, 1e-5);
  EXPECT_NEAR(StudentTTwoSidedPValue(0, 20), 1.0, 1e-12);
}

TEST(Statistics, RunningStatsMergeEqualsSequential) {
  RunningStats all, a, b;
  for (int i = 0; i < 1000; ++i) {
    const double x = std::sin(i * 0.37) * 3 + i * 0.001;
    all.Add(x);
    (i < 400 ? a : b).Add(x);
  }
  a.Merge(b);
  EXPECT_EQ(a.count, all.count);
  EXPECT_NEAR(a.mean, all.mean, 1e-12);
  EXPECT_NEAR(a.Variance(), all.Variance(), 1e-10);
}

}  // namespace
}  // namespace lanes
