#pragma once
// A ray is origin + t·dir for t in [t_min, t_max]. dir is not required to be unit
// length unless a function says so; t is measured in units of |dir|.

#include "core/vec.h"

#include <limits>

namespace adsx {

struct Ray {
  Vec3 origin{0.0};
  Vec3 dir{0.0, 0.0, -1.0};

  Vec3 at(double t) const { return origin + t * dir; }
};

constexpr double infinity = std::numeric_limits<double>::infinity();

}  // namespace adsx
