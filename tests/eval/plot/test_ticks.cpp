// Nice axis ticks: 1-2-5 steps, limits on multiples of the step enclosing the data.

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "reefmap/eval/plot/ticks.h"

namespace reefmap {
namespace {

void ExpectTicks(const AxisTicks& t, double min, double max, double step) {
  EXPECT_DOUBLE_EQ(t.min, min);
  EXPECT_DOUBLE_EQ(t.max, max);
  EXPECT_DOUBLE_EQ(t.step, step);
  ASSERT_EQ(t.values.size(), static_cast<std::size_t>(std::lround((max - min) / step)) + 1);
  for (std::size_t i = 0; i < t.values.size(); ++i) {
    EXPECT_NEAR(t.values[i], min + step * static_cast<double>(i), 1e-12) << "tick " << i;
  }
}

TEST(NiceTicks, KnownRanges) {
  ExpectTicks(NiceTicks(0.0, 9.3, 5), 0.0, 10.0, 2.0);
  ExpectTicks(NiceTicks(0.013, 0.087, 4), 0.0, 0.1, 0.02);
  ExpectTicks(NiceTicks(-3.2, 7.7, 5), -4.0, 8.0, 2.0);
  ExpectTicks(NiceTicks(120.0, 4830.0, 5), 0.0, 5000.0, 1000.0);
  ExpectTicks(NiceTicks(0.0, 1.0, 4), 0.0, 1.0, 0.2);  // 0.25 is not a 1-2-5 step
  ExpectTicks(NiceTicks(2.0, 38.0, 8), 0.0, 40.0, 5.0);
}

TEST(NiceTicks, LimitsOnAMultipleDoNotGrowAStep) {
  ExpectTicks(NiceTicks(0.0, 10.0, 5), 0.0, 10.0, 2.0);
  ExpectTicks(NiceTicks(0.1, 0.3, 2), 0.1, 0.3, 0.1);
}

TEST(NiceTicks, DegenerateInputs) {
  ExpectTicks(NiceTicks(0.0, 0.0, 5), -1.0, 1.0, 0.5);
  const AxisTicks five = NiceTicks(5.0, 5.0, 5);  // widened by 10 % of |5| on each side
  EXPECT_LE(five.min, 4.5);
  EXPECT_GE(five.max, 5.5);
  ExpectTicks(NiceTicks(9.3, 0.0, 5), 0.0, 10.0, 2.0);  // swapped
  ExpectTicks(NiceTicks(NAN, 3.0, 5), 0.0, 1.0, 0.2);
}

TEST(NiceTicks, EveryStepIsOneTwoOrFiveTimesAPowerOfTenAndEnclosesTheData) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> exponent(-6.0, 6.0), unit(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const double scale = std::pow(10.0, exponent(rng));
    const double a = unit(rng) * scale, b = unit(rng) * scale;
    const int target = 2 + i % 8;
    const AxisTicks t = NiceTicks(a, b, target);
    const double mantissa = t.step / std::pow(10.0, std::floor(std::log10(t.step) + 1e-9));
    EXPECT_TRUE(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 ||
                std::abs(mantissa - 5) < 1e-9)
        << "step " << t.step << " for [" << a << ", " << b << "]";
    EXPECT_LE(t.min, std::min(a, b));
    EXPECT_GE(t.max, std::max(a, b));
    const double intervals = (t.max - t.min) / t.step;
    EXPECT_GE(intervals, target / 2.5 - 1e-9) << a << " " << b << " target " << target;
    EXPECT_LE(intervals, target * 2.5 + 2.0) << a << " " << b << " target " << target;
  }
}

TEST(TicksWithin, KeepsTheLimitsAndListsTheMultiplesInside) {
  const AxisTicks t = TicksWithin(0.3, 1.7, 5);
  EXPECT_DOUBLE_EQ(t.min, 0.3);
  EXPECT_DOUBLE_EQ(t.max, 1.7);
  EXPECT_DOUBLE_EQ(t.step, 0.2);
  ASSERT_EQ(t.values.size(), 7u);
  EXPECT_NEAR(t.values.front(), 0.4, 1e-12);
  EXPECT_NEAR(t.values.back(), 1.6, 1e-12);
}

TEST(FormatTick, DecimalsOfTheStepAndNoNegativeZero) {
  const AxisTicks t = NiceTicks(0.013, 0.087, 4);
  EXPECT_EQ(t.decimals, 2);
  EXPECT_EQ(FormatTick(t.values[3], t.decimals), "0.06");
  EXPECT_EQ(FormatTick(-0.0001, 2), "0.00");
  EXPECT_EQ(FormatTick(-0.0, 0), "0");
  EXPECT_EQ(FormatTick(2000.0, NiceTicks(0, 5000, 5).decimals), "2000");
  EXPECT_EQ(FormatTick(3e7, 0), "3e+07");
}

}  // namespace
}  // namespace reefmap
