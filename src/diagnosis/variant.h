#pragma once
// Rendering the model as a renderer with some catalogued mistakes would (catalogue.h).
// Conventions: the result is a canonical image (image/image.h) of the scene's size with
// the reference's channels (R G B A and the three terms), linear, float32, coverage as
// the reference's. Scene edits go through the reference renderer (render/renderer.h),
// so the correct model and every edit keep its bits and shadows. Model switches re-shade
// the reference's own samples (the same sample pattern, hits, points and normals, taken
// once per VariantRenderer with probe_samples) with a plain scalar light loop written
// here, never in the renderer's hot path; with no switch on it gives the reference's
// terms to rounding (a test holds it to 1e-12). That loop follows the scene's
// conventions too (scene/conventions.h), composed with the plan's switches, as the
// renderer does. Image transforms apply last.
// Deterministic: one thread, a fixed order. Throws InputError for conflicting mistakes.

#include "diagnosis/catalogue.h"
#include "image/image.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "shading/ads.h"

#include <memory>
#include <vector>

namespace adsx {

class VariantRenderer {
 public:
  explicit VariantRenderer(const Scene& scene);
  ~VariantRenderer();

  // The scene as drawn with these mistakes (none: the reference render itself).
  Image render(const std::vector<const Mistake*>& mistakes);
  // The same for an already made plan.
  Image render(const MistakePlan& plan);

  // The terms of these pixels (y·width + x) re-shaded under the plan, each its samples'
  // average as in render(): for fits that try many plans on a few pixels.
  std::vector<AdsTerms> shade_pixels(const MistakePlan& plan, const std::vector<std::size_t>& pixels);

  const Scene& scene() const { return scene_; }

 private:
  struct Samples;  // the reference's samples, taken on first use
  const Samples& samples();
  Image shade(const MistakePlan& plan);
  AdsTerms shade_sample(const MistakePlan& plan, const SampleProbe& probe) const;
  AdsTerms shade_pixel(const MistakePlan& plan, std::size_t pixel, int* covered) const;

  Scene scene_;
  std::unique_ptr<Samples> samples_;
};

// Mean |a − b| over the combined channels R G B of every pixel: how much a mistake
// changes an image, for tables.
double mean_abs_difference(const Image& a, const Image& b);

// The image as an 8-bit sRGB picture of it reads back (read_comparable_image): R G B
// (and A) as code/255, quantisation "srgb8"; with `terms`, the term channels too, each
// as the picture of a run of that term alone (a renderer with isolate_terms). For the
// mistakes of an 8-bit writer, and for judging the catalogue as an 8-bit renderer's.
Image as_srgb8_picture(const Image& image, bool terms = false);

// One image transform of the catalogue, in place, on every colour channel (R G B and
// the terms); coverage stays.
void apply_image_transform(MistakePlan::Transform transform, Image& image);

}  // namespace adsx
