#pragma once
// Attribution (docs/comparing.md, "Attribution"): which term of B's combined image is
// wrong, and by how much, from B's combined image alone. Over the interior pixels (both
// covered, and their neighbours), all three colour channels pooled, least squares:
//   B.R/G/B ≈ a · A.ambient + d · A.diffuse + s · A.specular
// with A the reference. A correct renderer gives a = d = s = 1 and a residual at its
// float noise; a highlight at half strength gives s = 0.5; a missing term gives 0. A term
// that is zero everywhere in A is not fitted (its gain is reported as "—"). B stored as
// 8-bit is decoded to linear first (sRGB or linear, Image::quantisation), and its pixels
// at code 255 in any channel are left out (clamped: what was above 1 is lost); its
// rounding then shows in the residual.

#include "image/image.h"

#include <string>
#include <vector>

namespace adsx {

struct Attribution {
  bool present = false;    // false when A lacks the terms, B its combined, or no interior pixel
  double gain[3] = {0.0, 0.0, 0.0};  // ambient, diffuse, specular
  bool fitted[3] = {false, false, false};
  double residual_rms = 0.0;         // of B − the fit, linear
  long pixels = 0;
  // "attribution: ambient ×1.00, diffuse ×1.00, specular ×0.50 (residual 3.1e-04, 24184 pixels)"
  std::string line() const;
};

// `interior` has width·height entries, nonzero where a pixel is interior.
Attribution attribute(const Image& a, const Image& b, const std::vector<std::uint8_t>& interior);

}  // namespace adsx
