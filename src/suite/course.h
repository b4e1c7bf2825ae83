#pragma once
// A course (docs/grading.md): the "course" block of a suite file and the "grade" block
// of its cases — what a submission holds, how it is built, and what each case is worth.
// Conventions:
//   - Points are non-negative and finite; a case's points are per term (a component:
//     ambient, diffuse, specular, combined, coverage) or one number for the whole case.
//   - A term earns its points when its component's verdict is pass or warn; a term the
//     submission did not render earns nothing (grade/score.h decides, not this file).
//   - Paths in a submission are relative to the submission's folder and may not leave it.
//   - Parsed by parse_suite (suite.h) in the same strict format: an unknown key, a bad
//     value or a missing tolerance set throws InputError naming the file and the pointer.

#include "compare/tolerances.h"
#include "image/components.h"

#include <array>
#include <string>
#include <vector>

namespace adsx {

// Gradescope's four visibilities, per case.
enum class Visibility { visible, hidden, after_due_date, after_published };
const char* visibility_name(Visibility v);  // "visible", "hidden", "after_due_date", "after_published"

enum class PartialCredit {
  per_term,        // each term's points when that term passes
  all_or_nothing,  // the case's points only when every graded term passes
};
const char* partial_credit_name(PartialCredit p);

struct CasePoints {
  bool whole = false;                      // one number for the case as a whole
  double whole_points = 0.0;               // when whole
  std::array<double, 5> per_component{};   // indexed by Component, when not whole
  double max() const;                      // what the case is worth
  // The components that carry points, in component order (whole: every rendered one).
  std::vector<Component> graded() const;
};

struct CaseGrading {
  CasePoints points;
  Visibility visibility = Visibility::visible;
  std::string tolerance_name;  // the set of tolerance_sets it is judged with
  ToleranceSet tolerances;
  // "key: value — reason" for every number of that set, as suite.json gives them: the
  // tolerance and its reason shown beside the result.
  std::vector<std::string> tolerance_reasons;
};

struct Course {
  std::string title;
  // What a submission holds: a backend file, or shaders adsx writes the backend file for.
  bool shaders = false;
  std::string backend_file = "backend.json";   // relative to the submission
  std::string vertex_shader, fragment_shader;  // relative to the submission, when shaders
  bool isolate_terms = true;  // run a combined-only renderer once per term (docs/own-renderer.md)
  // Optional build, run sandboxed in the submission's folder first.
  std::vector<std::string> build_command;
  double build_timeout_seconds = 120.0;
  PartialCredit partial_credit = PartialCredit::per_term;
  double case_timeout_seconds = 0.0;  // 0: the backend file's timeout_s
  CaseGrading defaults;               // points, visibility and tolerances of every case
};

}  // namespace adsx
