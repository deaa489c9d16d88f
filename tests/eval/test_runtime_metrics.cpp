#include <cmath>
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>

#include "reefmap/eval/runtime/runtime_metrics.h"
#include "reefmap/eval/stats/distribution_stats.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

TEST(DistributionStats, KnownListMatchesNumpy) {
  // numpy: mean 5.5, std 2.8722813, percentile(…, 90) 9.1, 95 → 9.55, median 5.5.
  const DistributionStats s = ComputeDistributionStats({10, 1, 9, 2, 8, 3, 7, 4, 6, 5});
  EXPECT_EQ(s.count, 10u);
  EXPECT_DOUBLE_EQ(s.mean, 5.5);
  EXPECT_NEAR(s.std_dev, 2.8722813232690143, 1e-12);
  EXPECT_NEAR(s.rmse, std::sqrt(38.5), 1e-12);
  EXPECT_DOUBLE_EQ(s.median, 5.5);
  EXPECT_NEAR(s.p90, 9.1, 1e-12);
  EXPECT_NEAR(s.p95, 9.55, 1e-12);
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 10.0);
}

TEST(DistributionStats, EmptyListIsNaN) {
  const DistributionStats s = ComputeDistributionStats({});
  EXPECT_EQ(s.count, 0u);
  EXPECT_TRUE(std::isnan(s.mean));
  EXPECT_TRUE(std::isnan(s.p95));
}

std::vector<StageTimings> KnownTimings() {
  std::vector<StageTimings> frames(4);
  const double superpixel[] = {10.0, 20.0, 30.0, 40.0};
  for (int f = 0; f < 4; ++f) {
    frames[f].Add("superpixel", superpixel[f]);
    frames[f].Add("fusion", 5.0);
  }
  frames[2].Add("loop_closure", 100.0);
  frames[3].Add("fusion", 1.0);  // a stage listed twice in a frame is summed
  return frames;
}

TEST(RuntimeMetrics, PerStageStatisticsOnAKnownList) {
  MapperStats stats;
  stats.map_bytes = 4096;
  stats.num_elements = 64;
  stats.bytes_per_element = 64;
  const RuntimeResult r = SummariseRuntime(KnownTimings(), stats, 123);
  EXPECT_EQ(r.num_frames, 4u);
  ASSERT_EQ(r.stages.size(), 3u);
  EXPECT_EQ(r.stages[0].stage, "superpixel");
  EXPECT_DOUBLE_EQ(r.stages[0].ms.median, 25.0);
  EXPECT_DOUBLE_EQ(r.stages[0].ms.mean, 25.0);
  EXPECT_DOUBLE_EQ(r.stages[0].ms.max, 40.0);
  EXPECT_NEAR(r.stages[0].ms.p95, 38.5, 1e-12);  // 30 + 0.85 · 10
  EXPECT_EQ(r.stages[1].stage, "fusion");
  EXPECT_DOUBLE_EQ(r.stages[1].ms.max, 6.0);
  EXPECT_EQ(r.stages[2].stage, "loop_closure");
  EXPECT_EQ(r.stages[2].num_frames, 1u);
  // Frame totals 15, 25, 135, 46 → 221 ms.
  EXPECT_NEAR(r.total_time_s, 0.221, 1e-12);
  EXPECT_NEAR(r.frames_per_second, 4.0 / 0.221, 1e-9);
  EXPECT_DOUBLE_EQ(r.frame_ms.median, 35.5);
  EXPECT_EQ(r.map_bytes, 4096u);
  EXPECT_EQ(r.peak_rss_bytes, 123);
}

TEST(RuntimeMetrics, TimingsCsvHasOneRowPerFrameAndEmptyCellsForMissingStages) {
  const std::string expected =
      "frame,superpixel_ms,fusion_ms,loop_closure_ms,total_ms,superpixel_cpu_ms,fusion_cpu_ms,"
      "loop_closure_cpu_ms,total_cpu_ms\n"
      "0,10,5,,15,,,,\n"
      "1,20,5,,25,,,,\n"
      "2,30,5,100,135,,,,\n"
      "3,40,6,,46,,,,\n";
  EXPECT_EQ(TimingsCsv(KnownTimings()), expected);

  testing::TempDir dir;
  const auto file = dir / "timings.csv";
  WriteTimingsCsv(file, KnownTimings());
  EXPECT_EQ(testing::ReadTextFile(file), expected);
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".tmp"));
}

// Stages timed with a StageLap carry their CPU time beside the wall time: per-stage statistics,
// the frame total, and the CSV's CPU columns. A frame with a stage lacking CPU time has no CPU
// total (it is left out, not counted as 0).
std::vector<StageTimings> TimingsWithCpu() {
  std::vector<StageTimings> frames(3);
  frames[0].Add("superpixel", StageLap{10.0, 4.0});
  frames[0].Add("fusion", StageLap{5.0, 5.0});
  frames[1].Add("superpixel", StageLap{20.0, 8.0});
  frames[1].Add("fusion", StageLap{5.0, 1.0});
  frames[1].Add("fusion", StageLap{1.0, 0.5});
  frames[2].Add("superpixel", StageLap{30.0, 6.0});
  frames[2].Add("fusion", 2.0);  // wall time only
  return frames;
}

TEST(RuntimeMetrics, CpuTimePerStageAndFrameBesideWallTime) {
  const RuntimeResult r = SummariseRuntime(TimingsWithCpu(), MapperStats{}, -1);
  ASSERT_EQ(r.stages.size(), 2u);
  EXPECT_EQ(r.stages[0].cpu_ms.count, 3u);
  EXPECT_DOUBLE_EQ(r.stages[0].cpu_ms.median, 6.0);
  EXPECT_DOUBLE_EQ(r.stages[0].ms.median, 20.0);
  // fusion: 5, 1 + 0.5; the third frame's fusion has no CPU time.
  EXPECT_EQ(r.stages[1].cpu_ms.count, 2u);
  EXPECT_DOUBLE_EQ(r.stages[1].cpu_ms.max, 5.0);
  EXPECT_DOUBLE_EQ(r.stages[1].cpu_ms.min, 1.5);
  // Frame CPU totals 9 and 9.5; the third frame is left out.
  EXPECT_EQ(r.frame_cpu_ms.count, 2u);
  EXPECT_DOUBLE_EQ(r.frame_cpu_ms.median, 9.25);
  EXPECT_DOUBLE_EQ(r.frame_ms.median, 26.0);
  const std::string expected =
      "frame,superpixel_ms,fusion_ms,total_ms,superpixel_cpu_ms,fusion_cpu_ms,total_cpu_ms\n"
      "0,10,5,15,4,5,9\n"
      "1,20,6,26,8,1.5,9.5\n"
      "2,30,2,32,6,,\n";
  EXPECT_EQ(TimingsCsv(TimingsWithCpu()), expected);
}

TEST(RuntimeMetrics, PeakRssIsAHighWaterMark) {
  const std::int64_t before = ReadPeakRssBytes();
  ASSERT_GT(before, 0);
  std::vector<char> block(64 << 20, 1);  // touched: resident
  const std::int64_t after = ReadPeakRssBytes();
  EXPECT_GE(after, before);
  EXPECT_GE(after, static_cast<std::int64_t>(block.size()));
}

// After the block is freed, a reset lowers the peak below the block's size again, and a new
// allocation raises it: the peak of one run, not of everything the process did before it.
TEST(RuntimeMetrics, ResetPeakRssForgetsWhatWasFreed) {
  {
    std::vector<char> block(256 << 20, 1);
    ASSERT_GE(ReadPeakRssBytes(), static_cast<std::int64_t>(block.size()));
  }
  if (!ResetPeakRss()) GTEST_SKIP() << "this kernel cannot reset the peak resident set";
  const std::int64_t after_reset = ReadPeakRssBytes();
  EXPECT_LT(after_reset, std::int64_t{256} << 20);
  std::vector<char> smaller(64 << 20, 1);
  EXPECT_GE(ReadPeakRssBytes(), after_reset + (std::int64_t{48} << 20));
}

}  // namespace
}  // namespace reefmap
