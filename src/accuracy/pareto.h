#pragma once
// The Pareto front of (time, error) points, for the accuracy/time study
// (docs/accuracy.md). Conventions: both coordinates are minimised; a point is on the
// front when no other point is at least as good in both and strictly better in one.
// Equal points are all on the front (neither dominates the other). NaN coordinates
// never dominate and are never on the front. Nothing here allocates beyond the result
// or throws.

#include <vector>

namespace adsx {

struct TimeErrorPoint {
  double seconds = 0.0;
  double error = 0.0;
};

// true for `a` dominating `b`: no worse in both coordinates, better in one.
bool dominates(const TimeErrorPoint& a, const TimeErrorPoint& b);

// One flag per input point, in input order: true when it is on the front.
std::vector<bool> pareto_front(const std::vector<TimeErrorPoint>& points);

}  // namespace adsx
