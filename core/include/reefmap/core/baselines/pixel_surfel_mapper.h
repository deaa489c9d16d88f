#pragma once
// Pixel-surfel ablation: the surfel pipeline of SurfelMapper with one surfel per
// stride×stride pixel block instead of one per SLIC superpixel — the comparison that shows what
// superpixels buy.
//
// Each block of pixel_stride × pixel_stride pixels (the blocks at the right and bottom borders
// may be smaller) becomes one Superpixel:
//   position  the back-projection of the block's centre pixel, or the mean of its valid pixels;
//   normal    cross product of central differences of back-projected pixels around the centre
//             pixel, h = max(1, ⌊stride/2⌋) pixels to each side (one-sided where a neighbour is
//             missing or across a depth step), facing the camera;
//   radius    the block's footprint, Keller et al. 2013: r = √2·z·stride / (2·f), f the mean of
//             |fx| and |fy|, divided by the view cosine, the factor capped at
//             max_radius_view_factor (the footprint of an oblique block is larger);
//   labels    the histogram (or mean probabilities) of the block's pixels: SurfelMapper measures
//             them through the assignment image, which maps every pixel to its block.
// Rejected blocks — centre pixel without depth, too few valid pixels, a depth discontinuity
// inside the block, a grazing view or no normal — leave their pixels unassigned (−1).
//
// Everything after the blocks (association, fusion by eq. 4.3, keyframes, loop closure, pruning,
// semantics) is SurfelMapper's, driven by the same options. Stages reported per frame: those of
// SurfelMapper, where "superpixels" times the block extraction.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "reefmap/core/mapping/mapper.h"
#include "reefmap/core/mapping/surfel_mapper.h"
#include "reefmap/core/superpixel/superpixel.h"
#include "reefmap/core/enum_names.h"

namespace reefmap {

// Where a block's surfel sits.
enum class PixelSurfelPosition {
  kCentrePixel,  // "centre_pixel": the centre pixel back-projected with its own depth
  kValidMean,    // "valid_mean": the mean of the block's back-projected valid pixels
};
template <>
struct EnumNames<PixelSurfelPosition> {
  static constexpr const char* kWhat = "pixel surfel position";
  static constexpr EnumNameEntry<PixelSurfelPosition> kTable[] = {
      {PixelSurfelPosition::kCentrePixel, "centre_pixel"},
      {PixelSurfelPosition::kValidMean, "valid_mean"},
  };
};

struct PixelSurfelMapperOptions {
  // Block edge in pixels: one surfel candidate per stride×stride block; 1 = one per pixel.
  int pixel_stride = 4;
  PixelSurfelPosition position = PixelSurfelPosition::kCentrePixel;
  // A block needs at least this fraction of its pixels with valid depth (and always its centre
  // pixel, where the normal is computed). Depth outside [surfel.fusion.min_depth_m,
  // surfel.fusion.max_depth_m] counts as missing.
  float min_valid_fraction = 0.5f;
  // Depth discontinuity: two 4-neighbouring pixels of a block whose depths differ by more than
  // this fraction of the nearer depth reject the block; a normal neighbour h pixels from the
  // centre is ignored when it differs by more than h times this. 0.03 per pixel is a view angle
  // of ~86° at f = 525 px, far beyond RGB-D noise.
  float max_depth_step_ratio = 0.03f;
  // Blocks seen with |cos| of the angle between normal and viewing ray below this are rejected.
  float min_view_cos = 0.1f;
  // Cap of the 1/cos growth of the radius (2 = at most twice the fronto-parallel radius).
  float max_radius_view_factor = 2.0f;
  // The rest of the pipeline: fusion, pruning, keyframes, loop closure, semantics. Its
  // `superpixels` block is not used.
  SurfelMapperOptions surfel;

  // Checks every field; nested surfel-pipeline fields with their path (e.g. "fusion.…").
  Status Validate() const;
};

// The pixel-block "superpixels" of one frame from frame.depth_m (and frame.rgb for colours; grey
// when absent) into `out`, whose buffers are reused. Only accepted blocks enter
// out->superpixels, in row-major block order; out->assignment maps each pixel to its block's
// index there, or −1. `options` must be valid and frame.depth_m match `camera`.
void ExtractPixelBlocks(const Frame& frame, const PinholeCamera& camera,
                        const PixelSurfelMapperOptions& options, SuperpixelImage* out);

class PixelSurfelMapper final : public Mapper {
 public:
  // Throws InputError when `options` or `camera` are invalid (message names the field).
  PixelSurfelMapper(const PinholeCamera& camera, const ClassList& classes,
                    const PixelSurfelMapperOptions& options, std::uint64_t seed = 0);

  std::string Name() const override { return "pixel_surfel"; }
  void Finish() override { surfels_.Finish(); }
  MapCloud ExportCloud() const override { return surfels_.ExportCloud(); }
  MapMesh ExportMesh() const override { return surfels_.ExportMesh(); }
  std::vector<KeyframePose> KeyframeTrajectory() const override {
    return surfels_.KeyframeTrajectory();
  }

  const SurfelMapper& surfel_mapper() const { return surfels_; }
  // The blocks of the last integrated frame.
  const SuperpixelImage& last_blocks() const { return surfels_.last_superpixels(); }
  const PixelSurfelMapperOptions& options() const { return options_; }

 private:
  IntegrateResult DoIntegrate(const Frame& frame) override;
  MapperStats MapSize() const override { return surfels_.Stats(); }

  PixelSurfelMapperOptions options_;
  SurfelMapper surfels_;
  SuperpixelImage blocks_;  // reused between frames
};

}  // namespace reefmap
