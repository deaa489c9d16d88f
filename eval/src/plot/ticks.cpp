#include "reefmap/eval/plot/ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace reefmap {

namespace {

// 1, 2 or 5 × 10^k closest above raw / 1.5-ish thresholds (Heckbert's "nice numbers").
double NiceStep(double raw) {
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / magnitude;
  double nice = 10.0;
  if (fraction < 1.5) {
    nice = 1.0;
  } else if (fraction < 3.0) {
    nice = 2.0;
  } else if (fraction < 7.0) {
    nice = 5.0;
  }
  return nice * magnitude;
}

int DecimalsFor(double step) {
  return std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
}

// Normalises [lo, hi]: swapped if needed, non-finite → [0, 1], zero width widened.
void Normalise(double* lo, double* hi) {
  if (!std::isfinite(*lo) || !std::isfinite(*hi)) {
    *lo = 0.0;
    *hi = 1.0;
  }
  if (*lo > *hi) std::swap(*lo, *hi);
  if (*hi - *lo <= 1e-12 * std::max(std::abs(*lo), std::abs(*hi))) {
    const double pad = *lo == 0.0 ? 1.0 : 0.1 * std::abs(*lo);
    *lo -= pad;
    *hi += pad;
  }
}

}  // namespace

AxisTicks NiceTicks(double lo, double hi, int target_intervals) {
  Normalise(&lo, &hi);
  AxisTicks t;
  t.step = NiceStep((hi - lo) / std::max(1, target_intervals));
  // A tolerance keeps limits that sit on a multiple (up to rounding) from growing a step.
  const double eps = 1e-9 * t.step;
  t.min = std::floor((lo + eps) / t.step) * t.step;
  t.max = std::ceil((hi - eps) / t.step) * t.step;
  t.decimals = DecimalsFor(t.step);
  const long n = std::lround((t.max - t.min) / t.step);
  for (long i = 0; i <= n; ++i) {
    // Multiples of the step computed from integers, so 0.1 + 0.2 never prints as 0.30000004.
    t.values.push_back(std::round(t.min / t.step + static_cast<double>(i)) * t.step);
  }
  return t;
}

AxisTicks TicksWithin(double lo, double hi, int target_intervals) {
  Normalise(&lo, &hi);
  AxisTicks t;
  t.min = lo;
  t.max = hi;
  t.step = NiceStep((hi - lo) / std::max(1, target_intervals));
  t.decimals = DecimalsFor(t.step);
  const double eps = 1e-9 * t.step;
  for (double k = std::ceil((lo - eps) / t.step); k * t.step <= hi + eps; k += 1.0) {
    t.values.push_back(k * t.step);
  }
  return t;
}

std::string FormatTick(double value, int decimals) {
  char text[64];
  const double magnitude = std::abs(value);
  if (magnitude >= 1e6 || decimals > 4) {
    std::snprintf(text, sizeof(text), "%g", value);
  } else {
    std::snprintf(text, sizeof(text), "%.*f", std::clamp(decimals, 0, 12), value);
  }
  std::string s = text;
  // "-0", "-0.00": a rounding artefact, not a negative tick.
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

}  // namespace reefmap
