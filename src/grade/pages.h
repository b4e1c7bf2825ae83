#pragma once
// What adsx grade writes (docs/grading.md, "Outputs"): Gradescope's results.json, a
// student's feedback page, the gradebook and the class overview. Conventions: pages are
// self-contained HTML (inline CSS and JS, images by relative path, no network); every
// text from a submission or a course is escaped; a hidden case shows its points only.

#include "grade/grade.h"

#include <string>

namespace adsx {

// Gradescope's results format (https://gradescope-autograders.readthedocs.io/en/latest/specs/):
// one test per graded case, with its visibility; the score the sum of the cases'.
std::string gradescope_results_json(const SuiteFile& suite, const SubmissionResult& result);

// A case's result in plain text, as a Gradescope test's output and in the feedback page.
std::string case_feedback_text(const CaseScore& score);

// The student's page: OUT/submissions/<id>/feedback.html (images relative to it).
std::string feedback_html(const SuiteFile& suite, const SubmissionResult& result);

// One row per submission: id, total, max, one column per case, outcome, message.
std::string gradebook_csv(const ClassResult& result);

// The class overview: OUT/index.html, links to each submission's feedback page.
std::string class_overview_html(const ClassResult& result);

}  // namespace adsx
