#pragma once
// The torus hit test in single precision: what the reference's intersection costs and
// loses in float, for the accuracy study's precision knob and `adsx render --precision
// float` (never the default; render/float_lane.h is the shading's half). Conventions as geometry/torus.h (object space, the torus
// around +y, t along the ray as given), in float throughout: the same frame (origin
// moved to the point closest to the centre, lengths divided by R + r; here with plain
// float products), the same depressed quartic and the same closed form
// (quartic_closed_form.h, instantiated for float), each root polished by Newton on the
// factored form. There is no certificate and no isolating fallback: their margins are
// double's, and what float loses without them is what the knob measures.

#include "geometry/torus.h"

#include <glm/vec3.hpp>

#include <optional>

namespace adsx {

struct RayF {
  glm::vec3 origin{0.0f};
  glm::vec3 dir{0.0f, 0.0f, -1.0f};
};

// The first root t with t_min < t < t_max, or nullopt.
std::optional<float> intersect_torus_float(const Torus& torus, const RayF& ray, float t_min,
                                           float t_max);

}  // namespace adsx
