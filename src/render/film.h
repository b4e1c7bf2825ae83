#pragma once
// The film: how the samples of a tile become pixels of the canonical image. Each pixel
// averages its samples' terms, combined = (ambient + diffuse) + specular, each channel
// clamped into the float range; a tile row is built on the stack and stored whole with
// streaming stores. Internal to src/render.

#include "image/image.h"
#include "render/sample_path.h"

#include <cstdint>
#include <string>
#include <vector>

namespace adsx::render_detail {

// Tiles are tile_size × tile_size pixels; the film writes at most one tile row at once.
constexpr int tile_size = 16;

// Where each channel lies in a pixel of render()'s image: canonical_channels(), then
// canonical_optional_channels() (image/image.h); render() checks the names.
namespace channel {
constexpr int r = 0, a = 3, ambient = 4, diffuse = 7, specular = 10;  // .R of each triple
constexpr int normal = 13, depth = 16, id = 17;                        // the optional ones
constexpr int count = 13, count_extra = 18;
}  // namespace channel

// The image render() writes into, and whether its pixels start as zeros (else they hold
// an earlier image's values: PixelBuffer::for_overwrite).
struct Target {
  Image& image;
  bool zeroed;
};

// Zeros into the tile's rows of the image; for a target that does not start as zeros.
void store_zero_rows(int x0, int y0, int x1, int y1, Image& image);

// Averages each pixel's samples into the image, a tile row at a time: the row is built
// on the stack, then stored whole. Rows that no sample covers are stored only when the
// image does not start as zeros. OneSample: spp is 1, the same sums with the loop
// unrolled away.
template <bool OneSample>
void write_tile_rows(const Prepared& prep, const SampleHit* hits, const ShadedSample* shaded,
                     int x0, int y0, int x1, int y1, const Target& target);

// A coverage-only image's pixel for each count of covered samples, 0 to spp
// (channel::count floats each): write_tile_rows' sums and rounding for samples whose
// terms are (ambient, 0, 0).
std::vector<float> coverage_pixels(const Prepared& prep, const Rgb& ambient);

// write_tile_rows for a coverage-only image (Prepared::coverage_only), from one 0 or 1
// per sample in the tile's order: each pixel is Prepared::coverage_pixels' entry for
// its count of covered samples.
void write_coverage_rows(const Prepared& prep, const std::uint8_t* covered_samples, int x0,
                         int y0, int x1, int y1, const Target& target);

// Ends a render thread's streaming stores into the image (they are weakly ordered): each
// thread calls it when it is done, before the join.
void store_fence();

// canonical_channels(), then canonical_optional_channels() when `extra`.
std::vector<std::string> output_channels(bool extra);
// Throws std::logic_error when `channel` no longer matches the image's channel names.
void check_channel_layout(const Image& image, bool extra);

}  // namespace adsx::render_detail
