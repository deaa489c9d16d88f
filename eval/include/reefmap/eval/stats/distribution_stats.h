#pragma once
// Summary statistics of a list of values (distances, errors, stage times), and the mean ± std of
// one quantity over seeds that results tables and figures both print.

#include <cstddef>
#include <vector>

namespace reefmap {

// Every field is NaN when count == 0.
struct DistributionStats {
  std::size_t count = 0;
  double mean = 0.0;
  double std_dev = 0.0;  // population standard deviation (divides by count), as numpy.std
  double rmse = 0.0;     // sqrt(mean of squares): the RMSE when the values are errors
  double min = 0.0;
  double median = 0.0;
  double p90 = 0.0;      // 90th percentile
  double p95 = 0.0;      // 95th percentile
  double max = 0.0;
};

// Percentile q ∈ [0, 100] of `sorted` (ascending) with linear interpolation between the closest
// ranks, numpy's default; NaN for an empty list.
double PercentileOfSorted(const std::vector<double>& sorted, double q);

// Statistics of `values` (taken by value: it is sorted in place).
DistributionStats ComputeDistributionStats(std::vector<double> values);

// One quantity over seeds (or repeats) of a run: the table cell "mean ± std" and a figure's bar
// with its error bar. NaN values (a seed without the quantity) are left out.
struct SeedSummary {
  std::size_t count = 0;
  double mean = 0.0;     // NaN when count = 0
  double std_dev = 0.0;  // sample standard deviation (n − 1); 0 for fewer than two values
};
SeedSummary SummariseOverSeeds(const std::vector<double>& values);

}  // namespace reefmap
