#pragma once
// POV-Ray's own answers to first-hit ray queries against analytic tori, the way its
// trace() function gives them (`adsx trace --backend povray`, docs/numerics.md):
// one SDL file with a trace() loop per torus, rendered once at 1×1 pixel; the #write
// output holds "hit px py pz nx ny nz" or "miss" per ray. Conventions: object space of
// each torus (centred at the origin, axis +y, as geometry/torus.h); t is the distance
// along dir in units of |dir|, recovered from POV-Ray's hit point; normals are unit.
// Failures (POV-Ray missing, a timeout, a crash, too few or unreadable results) throw
// ExternalError whose message starts with the outcome's name.

#include "core/ray.h"
#include "geometry/torus.h"

#include <string>
#include <vector>

namespace adsx {

struct TorusRayQuery {
  Torus torus;
  Ray ray;
  double t_min = 0.0;  // honoured by starting the ray at origin + t_min·dir
};

// A first-hit answer; hit == false is a miss.
struct TorusRayHit {
  bool hit = false;
  double t = 0.0;
  Vec3 normal{0.0};
};

struct PovrayTraceOptions {
  bool sturm = false;              // the torus gets POV-Ray's sturm keyword
  double timeout_seconds = 120.0;  // the whole POV-Ray run
  std::string scratch;             // its files stay here; "" = a temporary directory, removed
};

std::vector<TorusRayHit> povray_first_hits(const std::vector<TorusRayQuery>& queries,
                                           const PovrayTraceOptions& options);

}  // namespace adsx
