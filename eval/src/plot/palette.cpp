#include "reefmap/eval/plot/palette.h"

#include <algorithm>
#include <cmath>

namespace reefmap {

const std::vector<Rgb>& SeriesPalette() {
  static const std::vector<Rgb> kPalette = {
      {0, 114, 178},    // blue
      {230, 159, 0},    // orange
      {0, 158, 115},    // bluish green
      {213, 94, 0},     // vermillion
      {204, 121, 167},  // reddish purple
      {86, 180, 233},   // sky blue
      {240, 228, 66},   // yellow
      {0, 0, 0},        // black
  };
  return kPalette;
}

Rgb SeriesColour(std::size_t index) {
  const auto& p = SeriesPalette();
  return p[index % p.size()];
}

Rgb Lighten(Rgb c, double t) {
  t = std::clamp(t, 0.0, 1.0);
  const auto mix = [t](std::uint8_t v) {
    return static_cast<std::uint8_t>(std::lround(v + (255.0 - v) * t));
  };
  return {mix(c.r), mix(c.g), mix(c.b)};
}

}  // namespace reefmap
