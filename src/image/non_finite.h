#pragma once
// Non-finite values of an image, located (image.h's Image): what compare and the command
// backend say when they refuse an image for them (docs/comparing.md, section 1).

#include "image/image.h"

#include <cstdint>
#include <string>
#include <vector>

namespace adsx {

// Where the values of some channels of an image are not finite: how many, of which kind,
// in how many pixels, their bounding box and the first in scan order (y, x, channel).
// `bad` marks each pixel with a non-finite value among the channels (width·height
// entries; empty when there is none). describe() is one line, e.g.
// "1234 non-finite values (1234 NaN) in 1234 pixels within x 10..200, y 30..90, the first
// nan at (10, 30) channel specular.G".
struct NonFinite {
  long values = 0, pixels = 0, nan = 0, plus_inf = 0, minus_inf = 0;
  int x_min = 0, x_max = 0, y_min = 0, y_max = 0;
  int first_x = -1, first_y = -1;
  std::string first_channel;
  float first_value = 0.0f;
  std::vector<std::uint8_t> bad;
  bool any() const { return values > 0; }
  std::string describe() const;
};
// The channels are looked up by name; absent ones are skipped.
NonFinite find_non_finite(const Image& image, const std::vector<std::string>& channels);

}  // namespace adsx
