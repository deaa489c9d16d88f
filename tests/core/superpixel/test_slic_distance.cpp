// The SLIC assignment distance (thesis eq. 4.2 with Wang et al.'s inverse-depth term) against
// numbers worked out by hand from the documented meaning of the options, not from the code's
// scales:
//   D = (d_xy / (spatial_scale_grid·S))² + (d_I / intensity_scale)² + (d_invz /
//   inverse_depth_scale_per_m)²
// Eq. 4.2, D_s = d_lab + (m/S)·d_xy, weighs colour against pixel distance; written in squared
// form with the grey value for d_lab, m/S = intensity_scale / (spatial_scale_grid·S). Each option
// is the difference that costs 1 in D: spatial_scale_grid·S pixels, intensity_scale grey levels,
// inverse_depth_scale_per_m of inverse depth. The defaults are Wang et al.'s constants
// d_xy²/(S/2)², d_I²/100 and 400·d_invz².
//
// A uniform change of all three weights leaves every assignment as it is (the argmin of a scaled
// distance), so the first tests check the distance itself; the assignment tests check the
// balance between the terms, which any single changed weight breaks.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "reefmap/core/superpixel/internal/slic_steps.h"
#include "synthetic_views.h"

namespace reefmap {
namespace {

using testing::SmallCamera;

struct Terms {
  double spatial = 0.0, intensity = 0.0, inverse_depth = 0.0;
  double Sum() const { return spatial + intensity + inverse_depth; }
};

// Two pixels of a 16×16 image: p = (5, 2) grey 100 at 2 m, q = (9, 5) grey 130 at 1.25 m, so
// d_xy² = 4² + 3² = 25 px², d_I = 30 and d_invz = 1/1.25 − 1/2 = 0.3 per metre.
constexpr int kSize = 16;
constexpr int kPx = 5, kPy = 2, kQx = 9, kQy = 5;

SlicPlanes TwoPixelPlanes(const SlicOptions& options) {
  const PinholeCamera camera = SmallCamera(kSize, kSize);
  cv::Mat rgb(kSize, kSize, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::Mat depth(kSize, kSize, CV_32FC1, cv::Scalar(1.0f));
  rgb.at<cv::Vec3b>(kPy, kPx) = cv::Vec3b(100, 100, 100);
  depth.at<float>(kPy, kPx) = 2.0f;
  rgb.at<cv::Vec3b>(kQy, kQx) = cv::Vec3b(130, 130, 130);
  depth.at<float>(kQy, kQx) = 1.25f;
  SlicPlanes planes;
  PrepareSlicPlanes(rgb, depth, camera, options, &planes);
  return planes;
}

// D between p and q from the planes' features, term by term, as slic_steps.h defines it: squared
// differences of u·scale, v·scale, grey·scale and inverse depth·scale.
Terms CodeTerms(const SlicPlanes& planes) {
  const int p = kPy * kSize + kPx, q = kQy * kSize + kQx;
  const double du = planes.u_feature[kQx] - planes.u_feature[kPx];
  const double dv = double(kQy - kPy) * planes.scales.spatial;
  const double di = planes.intensity_feature[q] - planes.intensity_feature[p];
  const double dz = planes.inv_depth_feature[q] - planes.inv_depth_feature[p];
  return {du * du + dv * dv, di * di, dz * dz};
}

void ExpectTerms(const Terms& hand, const Terms& code, const std::string& what) {
  EXPECT_NEAR(code.spatial, hand.spatial, 1e-5 * hand.spatial) << what << ": spatial term";
  EXPECT_NEAR(code.intensity, hand.intensity, 1e-5 * hand.intensity) << what << ": intensity term";
  EXPECT_NEAR(code.inverse_depth, hand.inverse_depth, 1e-5 * hand.inverse_depth)
      << what << ": inverse-depth term";
  EXPECT_NEAR(code.Sum(), hand.Sum(), 1e-5 * hand.Sum()) << what << ": D";
}

TEST(SlicDistance, DefaultOptionsGiveWangEtAlsWeightsOnAHandComputedPair) {
  // S = 8: 25 / (8/2)² = 1.5625; 30² / 100 = 9; 400 · 0.3² = 36; D = 46.5625.
  const SlicOptions defaults;
  ASSERT_EQ(defaults.grid_size_px, 8);
  ExpectTerms({1.5625, 9.0, 36.0}, CodeTerms(TwoPixelPlanes(defaults)), "default options");
}

TEST(SlicDistance, EachOptionIsTheDifferenceThatCostsOne) {
  SlicOptions o;
  o.grid_size_px = 6;
  o.spatial_scale_grid = 1.0f;         // 6 px cost 1:      25 / 36
  o.intensity_scale = 20.0f;           // 20 grey levels:   900 / 400 = 2.25
  o.inverse_depth_scale_per_m = 0.1f;  // 0.1 per metre:    0.09 / 0.01 = 9
  ExpectTerms({25.0 / 36.0, 2.25, 9.0}, CodeTerms(TwoPixelPlanes(o)), "S = 6, 1.0, 20, 0.1");
  o.grid_size_px = 10;
  o.spatial_scale_grid = 0.25f;         // 2.5 px cost 1:    25 / 6.25 = 4
  o.intensity_scale = 5.0f;             // 900 / 25 = 36
  o.inverse_depth_scale_per_m = 0.03f;  // 0.09 / 0.0009 = 100
  ExpectTerms({4.0, 36.0, 100.0}, CodeTerms(TwoPixelPlanes(o)), "S = 10, 0.25, 5, 0.03");
}

// A uniform image (grey 100 at 2 m) and one pixel of interest, (8, 8), inside the search window
// of every seed. Three seeds differ from the pixel in one term each; the pixel must join the one
// whose term costs 1 rather than the two whose terms cost 1.1. Doubling (or halving) any one
// weight changes the winner; every other seed is far away (an inverse-depth offset of 0.2/m).
enum class Term { kSpatial, kIntensity, kInverseDepth };

int AssignedSeed(const SlicOptions& o, Term winner, int winner_index) {
  const PinholeCamera camera = SmallCamera(kSize, kSize);
  const cv::Mat rgb(kSize, kSize, CV_8UC3, cv::Scalar(100, 100, 100));
  const cv::Mat depth(kSize, kSize, CV_32FC1, cv::Scalar(2.0f));
  SlicPlanes planes;
  PrepareSlicPlanes(rgb, depth, camera, o, &planes);
  const SlicGrid grid = MakeSlicGrid(kSize, kSize, o.grid_size_px);
  // The unit of each term: the option values as documented, not the code's scales.
  const double spatial_unit_px = o.spatial_scale_grid * o.grid_size_px;
  const double intensity_unit = o.intensity_scale;
  const double inverse_depth_unit = o.inverse_depth_scale_per_m;
  auto seed_at_pixel = [] {
    SlicSeed s;
    s.u_px = 8.0f;
    s.v_px = 8.0f;
    s.intensity = 100.0f;
    s.depth_m = 2.0f;
    s.inv_depth_per_m = 0.5f;
    s.has_depth = true;
    return s;
  };
  std::vector<SlicSeed> seeds(std::size_t(grid.num_cells()), seed_at_pixel());
  for (SlicSeed& s : seeds) s.inv_depth_per_m = 0.7f;  // far: (0.2 / unit)² ≥ 4
  for (SlicSeed& s : seeds) s.depth_m = 1.0f / s.inv_depth_per_m;
  const Term terms[] = {Term::kSpatial, Term::kIntensity, Term::kInverseDepth};
  for (int t = 0; t < 3; ++t) {
    // The winner at index winner_index, the other two after it (wrapping), so ties are not at play.
    const int index = (winner_index + t) % 3;
    const Term term = terms[(int(winner) + t) % 3];
    const double cost = t == 0 ? 1.0 : 1.1;
    SlicSeed s = seed_at_pixel();
    if (term == Term::kSpatial) s.v_px = float(8.0 + spatial_unit_px * std::sqrt(cost));
    if (term == Term::kIntensity) s.intensity = float(100.0 + intensity_unit * std::sqrt(cost));
    if (term == Term::kInverseDepth) {
      s.inv_depth_per_m = float(0.5 + inverse_depth_unit * std::sqrt(cost));
      s.depth_m = 1.0f / s.inv_depth_per_m;
    }
    seeds[std::size_t(index)] = s;
  }
  std::vector<std::int32_t> assignment;
  AssignSlicPixels(planes, grid, seeds, o, &assignment);
  return assignment[8 * kSize + 8];
}

TEST(SlicDistance, AssignmentWeighsTheThreeTermsAsTheOptionsSay) {
  SlicOptions other;
  other.grid_size_px = 6;
  other.spatial_scale_grid = 1.0f;
  other.intensity_scale = 20.0f;
  other.inverse_depth_scale_per_m = 0.1f;
  for (const SlicOptions& o : {SlicOptions(), other}) {
    const std::string what = "S = " + std::to_string(o.grid_size_px);
    EXPECT_EQ(AssignedSeed(o, Term::kSpatial, 2), 2) << what << ": spatial term costs 1";
    EXPECT_EQ(AssignedSeed(o, Term::kIntensity, 0), 0) << what << ": intensity term costs 1";
    EXPECT_EQ(AssignedSeed(o, Term::kInverseDepth, 1), 1) << what << ": inverse-depth term costs 1";
  }
}

}  // namespace
}  // namespace reefmap
