#include "compare/verdict.h"

#include <sstream>

namespace adsx {

namespace {

std::string pixel_count(long n, double percent) {
  std::ostringstream s;
  s << n << " pixel" << (n == 1 ? "" : "s") << " (" << percent << "%)";
  return s.str();
}

std::string where(const MaxError& m) {
  std::ostringstream s;
  s << m.error << " at (" << m.x << ", " << m.y << ", " << m.channel << ") " << m.a << " vs "
    << m.b;
  return s.str();
}

VerdictDecision decision(Verdict v, const char* step, const std::string& reason) {
  return VerdictDecision{v, step, reason};
}

}  // namespace

VerdictDecision decide_verdict(Component component, const ClassMetrics& judged,
                               const Tolerance& t, bool half, const GeometryResult& geometry,
                               const GeometryTolerance& g) {
  std::ostringstream s;
  // Step 1 (invalid input) has already thrown in validate_inputs.
  if (component == Component::coverage && geometry.disagreements > g.max_pixels) {  // step 2
    s << geometry.disagreements << " pixels disagree on coverage by more than "
      << g.coverage_threshold << (g.position_tolerance ? " (after 1-px position tolerance)" : "")
      << " > max_pixels " << g.max_pixels;
    return decision(Verdict::fail, "geometry", s.str());
  }
  if (judged.max.error > t.hard_max) {  // step 3
    s << "max error " << where(judged.max) << " > hard_max " << t.hard_max;
    return decision(Verdict::fail, "hard_max", s.str());
  }
  if (judged.fail_percent > t.fail_percent) {  // step 4
    s << pixel_count(judged.fail_pixels, judged.fail_percent) << " over fail " << t.fail
      << " / relative " << t.fail_relative << " > fail_percent " << t.fail_percent;
    return decision(Verdict::fail, "fail_percent", s.str());
  }
  if (half && t.ulp_max && judged.ulp.max > *t.ulp_max) {  // step 5
    s << "max " << judged.ulp.max << " half ULPs at (" << judged.ulp.x << ", " << judged.ulp.y
      << ", " << judged.ulp.channel << ") > ulp_max " << *t.ulp_max;
    return decision(Verdict::fail, "ulp_max", s.str());
  }
  if (judged.warn_percent > t.warn_percent) {  // step 6
    s << pixel_count(judged.warn_pixels, judged.warn_percent) << " over warn " << t.warn
      << " / relative " << t.warn_relative << " > warn_percent " << t.warn_percent;
    return decision(Verdict::warn, "warn_percent", s.str());
  }
  s << "max error " << (judged.max.error < 0 ? 0.0 : judged.max.error) << ", "
    << pixel_count(judged.fail_pixels, judged.fail_percent) << " over fail";
  return decision(Verdict::pass, "pass", s.str());
}

}  // namespace adsx
