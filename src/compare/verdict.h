#pragma once
// The verdict of one component, from its judged metrics and its tolerance, in ONE
// order (docs/comparing.md "Verdict order"); the first step that applies decides:
//   1. invalid input            → InputError before any metric (compare.h)
//   2. geometry                 → fail   (coverage only: disagreements > max_pixels)
//   3. hard_max                 → fail   (the largest judged error > hard_max)
//   4. fail_percent             → fail   (% of judged pixels failing > fail_percent)
//   5. ulp_max                  → fail   (half data only: largest judged ULP > ulp_max)
//   6. warn_percent             → warn   (% of judged pixels warning > warn_percent)
//   7. otherwise                → pass
// Judged pixels: every pixel except caller masks, edge pixels under the `ignore`
// policy, and edge pixels that a match within 1 px forgives (`position_tolerance`).
// Unlike idiff there is no allow-failures short cut: zero failing pixels do not skip
// the hard_max, ULP and warn checks.

#include "compare/compare.h"

namespace adsx {

struct VerdictDecision {
  Verdict verdict = Verdict::pass;
  std::string decided_by;  // "geometry", "hard_max", "fail_percent", "ulp_max", "warn_percent", "pass"
  std::string reason;      // one line with the numbers that decided it
};

// `geometry` is consulted only for the coverage component.
VerdictDecision decide_verdict(Component component, const ClassMetrics& judged,
                               const Tolerance& tolerance, bool half,
                               const GeometryResult& geometry,
                               const GeometryTolerance& geometry_tolerance);

}  // namespace adsx
