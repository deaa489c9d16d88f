#pragma once
// Deterministic hash-based noise for the procedural scenes (private to datasets/scenes).
// Everything is a pure function of integer coordinates and a seed: no global state, and the
// same numbers on every platform (no std:: distributions, whose output is implementation-defined).

#include <cmath>
#include <cstdint>

namespace reefmap::procedural {

inline std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Uniform in [0, 1) from a 64-bit value.
inline double ToUnit(std::uint64_t bits) { return (bits >> 11) * (1.0 / 9007199254740992.0); }

// A tiny seeded generator with portable uniform draws.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(SplitMix64(seed)) {}
  double Uniform() { return ToUnit(Next()); }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Uniform integer in [lo, hi_inclusive] (the modulo bias is below 1e-18 for small ranges).
  int UniformInt(int lo, int hi_inclusive) {
    return lo + static_cast<int>(Next() % static_cast<std::uint64_t>(hi_inclusive - lo + 1));
  }
  std::uint64_t Next() { return state_ = SplitMix64(state_); }

 private:
  std::uint64_t state_;
};

// Value noise in [−1, 1] at lattice point (ix, iy).
inline double Lattice(std::int64_t ix, std::int64_t iy, std::uint64_t seed) {
  const std::uint64_t h = SplitMix64(seed ^ SplitMix64(static_cast<std::uint64_t>(ix) * 0x9E37ull +
                                                       SplitMix64(static_cast<std::uint64_t>(iy))));
  return 2.0 * ToUnit(h) - 1.0;
}

// Smooth (quintic-interpolated) value noise in [−1, 1] with unit lattice spacing.
inline double ValueNoise(double x, double y, std::uint64_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  auto fade = [](double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); };
  const double tx = fade(x - fx), ty = fade(y - fy);
  const double a = Lattice(ix, iy, seed), b = Lattice(ix + 1, iy, seed);
  const double c = Lattice(ix, iy + 1, seed), d = Lattice(ix + 1, iy + 1, seed);
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

// Fractal Brownian motion: `octaves` of value noise, wavelength halving and amplitude × gain per
// octave; normalised to roughly [−1, 1].
inline double Fbm(double x, double y, double wavelength, int octaves, double gain,
                  std::uint64_t seed) {
  double sum = 0.0, amplitude = 1.0, norm = 0.0, frequency = 1.0 / wavelength;
  for (int k = 0; k < octaves; ++k) {
    sum += amplitude * ValueNoise(x * frequency, y * frequency, seed + 1013u * k);
    norm += amplitude;
    amplitude *= gain;
    frequency *= 2.0;
  }
  return sum / norm;
}

// Albedo jittered by ±jitter (0..255 units), deterministic in `key`.
inline std::uint8_t JitterChannel(std::uint8_t base, double jitter, std::uint64_t key) {
  const double v = base + jitter * (2.0 * ToUnit(SplitMix64(key)) - 1.0);
  return static_cast<std::uint8_t>(std::lround(v < 0.0 ? 0.0 : (v > 255.0 ? 255.0 : v)));
}

}  // namespace reefmap::procedural
