#include <cmath>

#include <gtest/gtest.h>

#include "reefmap/eval/navigation/navigation_metrics.h"
#include "support/expect_error.h"

namespace reefmap {
namespace {

TEST(NavigationMetrics, AltitudeErrorOfAKnownSeries) {
  // Desired 1.75 m above the terrain; errors +0.25, −0.25, 0, +0.5.
  const TrackingErrorResult r =
      AltitudeError({-1.0, -1.5, -1.25, -0.5}, {-3.0, -3.0, -3.0, -2.75}, 1.75);
  EXPECT_EQ(r.num_samples, 4u);
  EXPECT_NEAR(r.rmse_m, std::sqrt((0.0625 + 0.0625 + 0.25) / 4.0), 1e-12);
  EXPECT_NEAR(r.mean_m, 0.125, 1e-12);
  EXPECT_NEAR(r.max_abs_m, 0.5, 1e-12);
}

TEST(NavigationMetrics, FollowingDistanceError) {
  const TrackingErrorResult r = FollowingDistanceError(
      {{0, 0, 0}, {0, 0, 0}}, {{3, 4, 0}, {0, 0, 1}}, 2.0);  // distances 5 and 1
  EXPECT_NEAR(r.rmse_m, std::sqrt((9.0 + 1.0) / 2.0), 1e-12);
  EXPECT_NEAR(r.mean_m, 1.0, 1e-12);
  EXPECT_NEAR(r.max_abs_m, 3.0, 1e-12);
}

TEST(NavigationMetrics, DiverInViewFraction) {
  EXPECT_DOUBLE_EQ(DiverInViewFraction({1, 0, 1, 1}), 0.75);
}

TEST(NavigationMetrics, MismatchedOrEmptySeriesAreInputErrors) {
  testing::ExpectInputError([] { AltitudeError({1.0}, {1.0, 2.0}, 1.0); },
                            {"altitude", "1 vs 2"});
  testing::ExpectInputError([] { DiverInViewFraction({}); }, {"empty"});
}

}  // namespace
}  // namespace reefmap
