#include "accuracy/pareto.h"

#include <cmath>
#include <cstddef>

namespace adsx {

namespace {
bool finite_point(const TimeErrorPoint& p) {
  return std::isfinite(p.seconds) && std::isfinite(p.error);
}
}  // namespace

bool dominates(const TimeErrorPoint& a, const TimeErrorPoint& b) {
  if (!finite_point(a) || !finite_point(b)) return false;
  const bool no_worse = a.seconds <= b.seconds && a.error <= b.error;
  const bool better = a.seconds < b.seconds || a.error < b.error;
  return no_worse && better;
}

// Quadratic, which is fine for the tens of points a sweep has.
std::vector<bool> pareto_front(const std::vector<TimeErrorPoint>& points) {
  std::vector<bool> on_front(points.size(), false);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!finite_point(points[i])) continue;
    bool dominated = false;
    for (std::size_t j = 0; j < points.size() && !dominated; ++j)
      dominated = j != i && dominates(points[j], points[i]);
    on_front[i] = !dominated;
  }
  return on_front;
}

}  // namespace adsx
