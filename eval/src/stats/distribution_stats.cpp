#include "reefmap/eval/stats/distribution_stats.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace reefmap {

double PercentileOfSorted(const std::vector<double>& sorted, double q) {
  assert(q >= 0.0 && q <= 100.0);
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double rank = q / 100.0 * static_cast<double>(sorted.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double fraction = rank - static_cast<double>(lo);
  return sorted[lo] + fraction * (sorted[hi] - sorted[lo]);
}

DistributionStats ComputeDistributionStats(std::vector<double> values) {
  DistributionStats s;
  s.count = values.size();
  if (values.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.mean = s.std_dev = s.rmse = s.min = s.median = s.p90 = s.p95 = s.max = nan;
    return s;
  }
  std::sort(values.begin(), values.end());
  double sum = 0.0, sum_sq = 0.0;
  for (double v : values) {
    sum += v;
    sum_sq += v * v;
  }
  const double n = static_cast<double>(values.size());
  s.mean = sum / n;
  double centred_sq = 0.0;  // two-pass variance: no cancellation for large means
  for (double v : values) centred_sq += (v - s.mean) * (v - s.mean);
  s.std_dev = std::sqrt(centred_sq / n);
  s.rmse = std::sqrt(sum_sq / n);
  s.min = values.front();
  s.max = values.back();
  s.median = PercentileOfSorted(values, 50.0);
  s.p90 = PercentileOfSorted(values, 90.0);
  s.p95 = PercentileOfSorted(values, 95.0);
  return s;
}

SeedSummary SummariseOverSeeds(const std::vector<double>& values) {
  SeedSummary s;
  double sum = 0.0;
  for (double v : values) {
    if (std::isnan(v)) continue;
    sum += v;
    ++s.count;
  }
  if (s.count == 0) {
    s.mean = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  s.mean = sum / s.count;
  if (s.count > 1) {
    double sq = 0.0;
    for (double v : values) {
      if (!std::isnan(v)) sq += (v - s.mean) * (v - s.mean);
    }
    s.std_dev = std::sqrt(sq / (s.count - 1));
  }
  return s;
}

}  // namespace reefmap
