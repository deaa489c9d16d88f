#pragma once
// Colours for figures: 8-bit RGB and the colour-blind-safe series palette of Okabe & Ito
// ("Color Universal Design", 2008), which stays distinguishable under protanopia,
// deuteranopia and tritanopia.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace reefmap {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
  bool operator!=(const Rgb& o) const { return !(*this == o); }
};

// Okabe–Ito, ordered for series: blue, orange, bluish green, vermillion, reddish purple,
// sky blue, yellow, black (8 colours).
const std::vector<Rgb>& SeriesPalette();

// SeriesPalette()[index % 8].
Rgb SeriesColour(std::size_t index);

// `c` mixed with white: t = 0 keeps c, t = 1 gives white.
Rgb Lighten(Rgb c, double t);

}  // namespace reefmap
