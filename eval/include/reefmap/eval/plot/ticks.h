#pragma once
// Axis ticks at "nice" numbers: steps of 1, 2 or 5 times a power of ten.

#include <string>
#include <vector>

namespace reefmap {

struct AxisTicks {
  double min = 0.0;             // axis limits, multiples of step enclosing the data range
  double max = 1.0;
  double step = 0.2;            // 1, 2 or 5 × 10^k
  std::vector<double> values;   // min, min + step, …, max
  int decimals = 1;             // digits after the point that show every tick exactly
};

// Ticks for the data range [lo, hi] with about `target_intervals` steps (at least 1). The limits
// are the nearest multiples of the step outside the range. A zero-width range is widened
// (around 0: to [-1, 1]; otherwise by 10 % of |lo| on each side). lo > hi is swapped. Non-finite
// bounds give the ticks of [0, 1].
AxisTicks NiceTicks(double lo, double hi, int target_intervals = 5);

// Ticks of a step chosen for [lo, hi] that lie inside [lo, hi]; min/max are lo/hi exactly
// (used where the limits are fixed, e.g. equal-scale axes).
AxisTicks TicksWithin(double lo, double hi, int target_intervals = 5);

// A tick label: `decimals` digits after the point, "-0" printed as "0"; %g notation for values
// of magnitude ≥ 1e6 or more than 4 decimals.
std::string FormatTick(double value, int decimals);

}  // namespace reefmap
