#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "reefmap/experiments/load_monitor.h"

namespace reefmap {
namespace {

TEST(LoadWarning, OnlyWhenTheLoadExceedsTheCores) {
  const auto warning = LoadWarning(3.14, 2);
  ASSERT_TRUE(warning.has_value());
  EXPECT_NE(warning->find("3.1"), std::string::npos) << *warning;
  EXPECT_NE(warning->find("2 cores"), std::string::npos) << *warning;
  EXPECT_NE(warning->find("frame CPU time"), std::string::npos) << *warning;
  EXPECT_EQ(warning->find('\n'), std::string::npos) << "one line";
  EXPECT_FALSE(LoadWarning(2.0, 2).has_value()) << "a load equal to the cores is not an overload";
  EXPECT_FALSE(LoadWarning(1.2, 2).has_value());
  EXPECT_TRUE(LoadWarning(2.01, 2).has_value());
  EXPECT_FALSE(LoadWarning(-1.0, 2).has_value()) << "unknown load";
  EXPECT_FALSE(LoadWarning(std::numeric_limits<double>::quiet_NaN(), 2).has_value());
}

TEST(LoadMonitor, KeepsTheHighestSampleAndStopsOnce) {
  const double now = OneMinuteLoadAverage();
  ASSERT_GE(now, 0.0) << "Linux reports a load average";
  LoadMonitor monitor(0.01);
  const double max_load = monitor.Stop();
  EXPECT_GE(max_load, 0.0);
  EXPECT_EQ(monitor.Stop(), max_load);
}

}  // namespace
}  // namespace reefmap
