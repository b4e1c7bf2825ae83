#pragma once
// OpenImageIO's own numbers for one component over the whole image, from
// ImageBufAlgo::compare (the returning form). adsx decides nothing with them: they are
// an independent check of the "all" class metrics (same definitions: mean and RMS over
// pixels x channels, a pixel counted once when any channel exceeds).

#include "compare/tolerances.h"
#include "image/image.h"

namespace adsx {

struct OiioCompareNumbers {
  double mean = 0.0, rms = 0.0, max_error = 0.0;
  int max_x = -1, max_y = -1;
  long warn_pixels = 0, fail_pixels = 0;
};

OiioCompareNumbers oiio_compare(const Image& a, const Image& b, Component component,
                                const Tolerance& tolerance);

}  // namespace adsx
