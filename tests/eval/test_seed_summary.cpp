// Mean ± std over seeds (SummariseOverSeeds): the one computation behind the results tables'
// cells and the figures' bars and error bars.

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "reefmap/eval/stats/distribution_stats.h"

namespace reefmap {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(SeedSummary, HandComputedMeanAndSampleStandardDeviation) {
  // 2 4 4 4 5 5 7 9: mean 5, squared deviations 9+1+1+1+0+0+4+16 = 32; the sample variance
  // divides by n − 1 = 7 (the population one, 32/8 = 4, would give a std of exactly 2).
  const SeedSummary s = SummariseOverSeeds({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_EQ(s.count, 8u);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_NEAR(s.std_dev, std::sqrt(32.0 / 7.0), 1e-12);
  EXPECT_NEAR(s.std_dev, 2.1380899352993950, 1e-12);
}

TEST(SeedSummary, MissingSeedsAreLeftOut) {
  const SeedSummary s = SummariseOverSeeds({1.0, kNaN, 2.0, 3.0, 4.0, kNaN});
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.std_dev, std::sqrt(5.0 / 3.0), 1e-12);
}

TEST(SeedSummary, OneSeedHasNoSpreadAndNoSeedHasNoMean) {
  const SeedSummary one = SummariseOverSeeds({0.25});
  EXPECT_EQ(one.count, 1u);
  EXPECT_DOUBLE_EQ(one.mean, 0.25);
  EXPECT_EQ(one.std_dev, 0.0);
  for (const std::vector<double>& none : {std::vector<double>{}, std::vector<double>{kNaN, kNaN}}) {
    const SeedSummary s = SummariseOverSeeds(none);
    EXPECT_EQ(s.count, 0u);
    EXPECT_TRUE(std::isnan(s.mean));
    EXPECT_EQ(s.std_dev, 0.0);
  }
}

}  // namespace
}  // namespace reefmap
