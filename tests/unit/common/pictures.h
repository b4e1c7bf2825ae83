#pragma once
// Images as a renderer that writes one picture gives them, for the tests of what adsx
// says of such a renderer (the attribution, the highlight check).

#include "image/image.h"

namespace adsx::testing {

// Only the combined image and the coverage of `full`.
inline Image combined_only(const Image& full) {
  Image out(full.width, full.height, {"R", "G", "B", "A"});
  for (int c = 0; c < 4; ++c) {
    const int from = full.channel_index(out.channels[static_cast<std::size_t>(c)]);
    for (int y = 0; y < full.height; ++y)
      for (int x = 0; x < full.width; ++x) out.at(x, y, c) = full.at(x, y, from);
  }
  return out;
}

}  // namespace adsx::testing
