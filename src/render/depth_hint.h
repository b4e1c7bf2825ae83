#pragma once
// Private to src/render: where a primary ray's coherent path starts (renderer.cpp).
// Depths are world distances along unit camera rays; "earlier" samples are the ones
// above in the same column of a tile, nearest first, all on the same object.

#include <cmath>

namespace adsx {

// The depth of the next sample on the polynomial through the depths of `count` earlier
// samples one pixel apart, t[0] the nearest: constant for 1, linear for 2, quadratic for
// 3 or more (the first three are used); NaN (no hint) for 0. Depth along a column of
// pixels is smooth, so the line is off by the depth's second or third difference where
// the nearest depth alone is off by its first: Newton starts closer and needs a step
// fewer (docs/numerics.md, "The coherent path").
inline double continued_depth(const double t[3], int count) {
  if (count <= 0) return std::nan("");
  if (count == 1) return t[0];
  if (count == 2) return 2.0 * t[0] - t[1];
  return 3.0 * (t[0] - t[1]) + t[2];
}

}  // namespace adsx
