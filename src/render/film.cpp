// The film (film.h).

#include "render/film.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace adsx::render_detail {

namespace {

// Doubles become float32 once per channel; values beyond the float range saturate at
// the largest float so that the canonical image never holds inf (docs/model.md).
float to_float(double value) {
  // std::clamp(value, -FLT_MAX, FLT_MAX), NaN included: below = largest < value ?
  // largest : value, then -largest > below ? -largest : below. SSE2's min and max are
  // exactly these (GCC turns the ternaries into two branches).
  constexpr double largest = FLT_MAX;
#if defined(__SSE2__)
  const __m128d below = _mm_min_sd(_mm_set_sd(largest), _mm_set_sd(value));
  return static_cast<float>(_mm_cvtsd_f64(_mm_max_sd(_mm_set_sd(-largest), below)));
#else
  const double below = largest < value ? largest : value;
  return static_cast<float>(-largest > below ? -largest : below);
#endif
}

// Copies n floats to dst; where dst is 16-byte aligned and n a multiple of 4, with
// streaming stores. Those do not first read the lines they write, and the core runs on
// while the lines drain to memory: the canonical image (~54 MB at 1024²) is far larger
// than the caches, and ordinary stores would first read every line they write
// (docs/performance-log.md has the measurement). Streaming stores are weakly ordered; each render thread
// fences when it is done (store_fence).
void store_floats(float* dst, const float* src, std::size_t n) {
#if defined(__SSE2__)
  if (reinterpret_cast<std::uintptr_t>(dst) % 16 == 0 && n % 4 == 0) {
    for (std::size_t k = 0; k < n; k += 4) _mm_stream_ps(dst + k, _mm_loadu_ps(src + k));
    return;
  }
#endif
  std::memcpy(dst, src, n * sizeof(float));
}

// The optional channels of a pixel, from its first covered sample.
void extra_channels(const SampleHit& hit, const ShadedSample& shaded, float* pixel) {
  for (int c = 0; c < 3; ++c) pixel[channel::normal + c] = static_cast<float>(shaded.normal[c]);
  pixel[channel::depth] = static_cast<float>(shaded.depth);
  pixel[channel::id] = static_cast<float>(hit.object + 1);
}

// The 13 canonical floats of a pixel from the sums of its `covered` samples' terms.
void pixel_from_sums(const AdsTerms& sum, int covered, double inv_spp, float* pixel) {
  const Rgb ambient = sum.ambient * inv_spp, diffuse = sum.diffuse * inv_spp,
            specular = sum.specular * inv_spp;
  const Rgb combined = ambient + diffuse + specular;
  for (int c = 0; c < 3; ++c) {
    pixel[channel::r + c] = to_float(combined[c]);
    pixel[channel::ambient + c] = to_float(ambient[c]);
    pixel[channel::diffuse + c] = to_float(diffuse[c]);
    pixel[channel::specular + c] = to_float(specular[c]);
  }
  pixel[channel::a] = static_cast<float>(covered * inv_spp);
}

#if defined(__SSE2__)
// The 13 floats of a pixel that its one sample covers, from the sample's terms in
// memory, two doubles at a time: the same sums as write_tile_rows' loop (0 + each term,
// then (ambient + diffuse) + specular), with to_float's clamp and rounding
// (MINPD, MAXPD and CVTPD2PS decide and round per value as their scalar forms).
void one_sample_pixel(const AdsTerms& terms, float* pixel) {
  static_assert(sizeof(AdsTerms) == 9 * sizeof(double), "ambient, diffuse, specular: 9 doubles");
  const double* term = &terms.ambient[0];
  const __m128d zero = _mm_setzero_pd(), high = _mm_set1_pd(FLT_MAX), low = _mm_set1_pd(-FLT_MAX);
  const auto to_floats = [&](__m128d v) { return _mm_cvtpd_ps(_mm_max_pd(low, _mm_min_pd(high, v))); };
  const auto pair = [&](int k) { return _mm_add_pd(zero, _mm_loadu_pd(term + k)); };
  const auto single = [&](int k) { return _mm_add_sd(zero, _mm_load_sd(term + k)); };
  for (int k = 0; k < 8; k += 2)
    _mm_storel_pi(reinterpret_cast<__m64*>(pixel + channel::ambient + k), to_floats(pair(k)));
  pixel[channel::ambient + 8] = _mm_cvtss_f32(to_floats(single(8)));
  const __m128d combined01 = _mm_add_pd(_mm_add_pd(pair(0), pair(3)), pair(6));
  const __m128d combined2 = _mm_add_sd(_mm_add_sd(single(2), single(5)), single(8));
  _mm_storel_pi(reinterpret_cast<__m64*>(pixel + channel::r), to_floats(combined01));
  pixel[channel::r + 2] = _mm_cvtss_f32(to_floats(combined2));
  pixel[channel::a] = 1.0f;
}
#endif

}  // namespace

void store_fence() {
#if defined(__SSE2__)
  _mm_sfence();
#endif
}

void store_zero_rows(int x0, int y0, int x1, int y1, Image& image) {
  alignas(64) static const float zeros[tile_size * channel::count_extra] = {};
  const std::size_t row_floats = static_cast<std::size_t>(x1 - x0) * image.channels.size();
  for (int y = y0; y < y1; ++y) store_floats(&image.at(x0, y, 0), zeros, row_floats);
}

template <bool OneSample>
void write_tile_rows(const Prepared& prep, const SampleHit* hits, const ShadedSample* shaded,
                     int x0, int y0, int x1, int y1, const Target& target) {
  const std::size_t spp = OneSample ? 1 : prep.offsets.size();
  const double inv_spp = OneSample ? 1.0 : 1.0 / static_cast<double>(spp);
  const bool extra = prep.extra_channels;
  const std::size_t stride = extra ? channel::count_extra : channel::count;
  const std::size_t row_floats = static_cast<std::size_t>(x1 - x0) * stride;
  alignas(64) float row[tile_size * channel::count_extra];
  std::size_t s = 0;
  for (int y = y0; y < y1; ++y) {
    std::fill(row, row + row_floats, 0.0f);
    bool any_covered = false;
    for (float* pixel = row; pixel < row + row_floats; pixel += stride) {
#if defined(__SSE2__)
      if constexpr (OneSample) {
        const std::size_t sample = s++;
        if (hits[sample].object < 0) continue;
        any_covered = true;
        one_sample_pixel(shaded[sample].terms, pixel);
        if (extra) extra_channels(hits[sample], shaded[sample], pixel);
        continue;
      }
#endif
      AdsTerms sum;
      int covered = 0;
      std::size_t first = 0;  // the first covered sample
      for (std::size_t k = 0; k < spp; ++k, ++s) {
        if (hits[s].object < 0) continue;
        if (covered++ == 0) first = s;
        sum.ambient += shaded[s].terms.ambient;
        sum.diffuse += shaded[s].terms.diffuse;
        sum.specular += shaded[s].terms.specular;
      }
      if (covered == 0) continue;
      any_covered = true;
      pixel_from_sums(sum, covered, inv_spp, pixel);
      if (extra) extra_channels(hits[first], shaded[first], pixel);
    }
    if (any_covered || !target.zeroed) store_floats(&target.image.at(x0, y, 0), row, row_floats);
  }
}

template void write_tile_rows<true>(const Prepared&, const SampleHit*, const ShadedSample*, int, int, int,
                                    int, const Target&);
template void write_tile_rows<false>(const Prepared&, const SampleHit*, const ShadedSample*, int, int,
                                     int, int, const Target&);

std::vector<float> coverage_pixels(const Prepared& prep, const Rgb& ambient) {
  const std::size_t spp = prep.offsets.size();
  const double inv_spp = 1.0 / static_cast<double>(spp);
  std::vector<float> pixels((spp + 1) * channel::count, 0.0f);
  AdsTerms sum;  // write_tile_rows' sums: each covered sample's terms added in turn
  for (std::size_t covered = 1; covered <= spp; ++covered) {
    sum.ambient += ambient;  // diffuse and specular stay 0, as 0 + 0 in write_tile_rows
    pixel_from_sums(sum, static_cast<int>(covered), inv_spp, &pixels[covered * channel::count]);
  }
  return pixels;
}

void write_coverage_rows(const Prepared& prep, const std::uint8_t* covered_samples, int x0,
                         int y0, int x1, int y1, const Target& target) {
  const std::size_t spp = prep.offsets.size();
  const std::size_t row_floats = static_cast<std::size_t>(x1 - x0) * channel::count;
  alignas(64) float row[tile_size * channel::count];
  std::size_t s = 0;
  for (int y = y0; y < y1; ++y) {
    bool any_covered = false;
    for (float* pixel = row; pixel < row + row_floats; pixel += channel::count) {
      std::size_t covered = 0;
      for (std::size_t k = 0; k < spp; ++k, ++s) covered += covered_samples[s];
      any_covered = any_covered || covered > 0;
      std::memcpy(pixel, &prep.coverage_pixels[covered * channel::count],
                  channel::count * sizeof(float));
    }
    if (any_covered || !target.zeroed) store_floats(&target.image.at(x0, y, 0), row, row_floats);
  }
}

std::vector<std::string> output_channels(bool extra) {
  std::vector<std::string> names = canonical_channels();
  if (extra)
    for (const std::string& n : canonical_optional_channels()) names.push_back(n);
  return names;
}

void check_channel_layout(const Image& image, bool extra) {
  const bool layout_holds =
      image.channel_count() == (extra ? channel::count_extra : channel::count) &&
      image.channel_index("R") == channel::r && image.channel_index("A") == channel::a &&
      image.channel_index("ambient.R") == channel::ambient &&
      image.channel_index("diffuse.R") == channel::diffuse &&
      image.channel_index("specular.R") == channel::specular &&
      (!extra || (image.channel_index("N.X") == channel::normal &&
                  image.channel_index("Z") == channel::depth && image.channel_index("id") == channel::id));
  if (!layout_holds) throw std::logic_error("render: the canonical channels moved; update `channel`");
}

}  // namespace adsx::render_detail
