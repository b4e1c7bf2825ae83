#pragma once
// A case's points from its unit's result (docs/grading.md, "The course block").
// Conventions: a term earns its points when its component's verdict is pass or warn; a
// term the submission did not render, and every term of a case that did not finish
// (timeout, crash, bad output, limit), earns nothing, with why. per-term: the earned
// terms add up; all-or-nothing: the case's points only when every graded term earns.
// A pure function of the verdicts: no clock, no order, no randomness.

#include "suite/course.h"
#include "suite/suite.h"

#include <string>
#include <vector>

namespace adsx {

struct TermScore {
  Component component = Component::combined;
  double points = 0.0, max_points = 0.0;  // max 0: shown, not graded
  std::string verdict;  // "pass", "warn", "fail", "not rendered", "not run"
  std::string reason;   // the comparison's reason, or why it was not rendered
};

// Report images of one component, paths relative to the submission's folder.
struct CaseImages {
  std::string expected, produced, difference;
  double difference_scale = 0.0;  // the error the difference picture shows brightest
  std::string named_mistake;  // the reference rendered with the named mistake, when one was named
};

struct CaseScore {
  std::string name;
  Visibility visibility = Visibility::visible;
  double points = 0.0, max_points = 0.0;
  bool passed = false;       // every graded term earned its points
  std::string outcome;       // the run's outcome: "ok", "timeout", "crash", "not expressible", ...
  std::string message;       // for a case that did not finish: why, in one line
  std::vector<TermScore> terms;  // every compared or graded component, in component order
  std::string diagnosis;     // in plain words: the named mistake, or what adsx could say
  std::vector<std::string> diagnosed;  // catalogue ids named (sorted), or {"term-gains"}
  std::string tolerance_name;
  std::vector<std::string> tolerance_reasons;
  CaseImages images;         // the combined image's (empty for hidden cases)
  double seconds = 0.0;
};

// The score of `suite_case` (graded) from its unit.
CaseScore score_case(const SuiteCase& suite_case, PartialCredit credit, const UnitResult& unit);

// The diagnosis of a unit in a student's words: the named mistake's title and what it
// looks like, or "" when nothing failed; an unexplained failure says so.
std::string diagnosis_in_words(const UnitResult& unit);

}  // namespace adsx
