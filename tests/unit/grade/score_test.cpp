// A case's points (grade/score.h): each rule, and that a failing term never earns.

#include "grade/score.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace adsx {
namespace {

SuiteCase graded_case(CasePoints points) {
  SuiteCase c;
  c.name = "blinn-phong";
  c.graded = true;
  c.grading.points = points;
  c.grading.tolerance_name = "t8";
  return c;
}

CasePoints per_term(double a, double d, double s, double g) {
  CasePoints p;
  p.per_component[static_cast<int>(Component::ambient)] = a;
  p.per_component[static_cast<int>(Component::diffuse)] = d;
  p.per_component[static_cast<int>(Component::specular)] = s;
  p.per_component[static_cast<int>(Component::coverage)] = g;
  return p;
}

CasePoints whole(double n) {
  CasePoints p;
  p.whole = true;
  p.whole_points = n;
  return p;
}

// A compared unit: every component with a verdict, `missing` left out of the comparison.
UnitResult unit_with(const std::vector<std::pair<Component, Verdict>>& verdicts, std::vector<Component> missing = {}) {
  UnitResult u;
  u.status = UnitStatus::compared;
  u.outcome = "ok";
  ComparisonRecord record;
  for (Component c : all_components()) {
    if (std::find(missing.begin(), missing.end(), c) != missing.end()) {
      u.terms[c] = Expressibility::not_expressible("writes the combined image only");
      continue;
    }
    ComponentResult r;
    r.component = c;
    r.reason = "all within tolerance";
    for (const auto& [component, verdict] : verdicts)
      if (component == c) r.verdict = verdict, r.reason = "12 % of pixels beyond 2 code values";
    record.result.components.push_back(r);
  }
  u.record = record;
  return u;
}

TEST(Score, PerTermAddsTheTermsThatPass) {
  const SuiteCase c = graded_case(per_term(1, 2, 2, 1));
  const CaseScore all = score_case(c, PartialCredit::per_term, unit_with({}));
  EXPECT_DOUBLE_EQ(all.points, 6.0);
  EXPECT_DOUBLE_EQ(all.max_points, 6.0);
  EXPECT_TRUE(all.passed);
  // A warn earns; a fail does not, and says why.
  const CaseScore s = score_case(c, PartialCredit::per_term,
                                 unit_with({{Component::diffuse, Verdict::warn}, {Component::specular, Verdict::fail}}));
  EXPECT_DOUBLE_EQ(s.points, 4.0);
  EXPECT_FALSE(s.passed);
  const auto spec = std::find_if(s.terms.begin(), s.terms.end(), [](const TermScore& t) { return t.component == Component::specular; });
  ASSERT_NE(spec, s.terms.end());
  EXPECT_EQ(spec->verdict, "fail");
  EXPECT_DOUBLE_EQ(spec->points, 0.0);
  EXPECT_NE(spec->reason.find("code values"), std::string::npos);
  // A failing component without points (combined) costs nothing per term.
  EXPECT_DOUBLE_EQ(score_case(c, PartialCredit::per_term, unit_with({{Component::combined, Verdict::fail}})).points, 6.0);
}

TEST(Score, AllOrNothingAndWholeCases) {
  const SuiteCase c = graded_case(per_term(1, 2, 2, 1));
  EXPECT_DOUBLE_EQ(score_case(c, PartialCredit::all_or_nothing, unit_with({})).points, 6.0);
  EXPECT_DOUBLE_EQ(score_case(c, PartialCredit::all_or_nothing, unit_with({{Component::ambient, Verdict::fail}})).points, 0.0);
  const SuiteCase w = graded_case(whole(5));
  EXPECT_DOUBLE_EQ(score_case(w, PartialCredit::per_term, unit_with({})).points, 5.0);
  // A whole case needs every compared component, combined included.
  EXPECT_DOUBLE_EQ(score_case(w, PartialCredit::per_term, unit_with({{Component::combined, Verdict::fail}})).points, 0.0);
  // ... and every term: a renderer that gave only the combined image cannot pass it.
  EXPECT_DOUBLE_EQ(score_case(w, PartialCredit::per_term, unit_with({}, {Component::specular})).points, 0.0);
}

TEST(Score, ATermNotRenderedAndACaseNotRunEarnNothingWithWhy) {
  const SuiteCase c = graded_case(per_term(1, 2, 2, 1));
  const CaseScore s = score_case(c, PartialCredit::per_term, unit_with({}, {Component::ambient, Component::specular}));
  EXPECT_DOUBLE_EQ(s.points, 3.0);
  const auto amb = std::find_if(s.terms.begin(), s.terms.end(), [](const TermScore& t) { return t.component == Component::ambient; });
  ASSERT_NE(amb, s.terms.end());
  EXPECT_EQ(amb->verdict, "not rendered");
  EXPECT_EQ(amb->reason, "writes the combined image only");
  UnitResult timeout;
  timeout.status = UnitStatus::run_failed;
  timeout.outcome = "timeout";
  timeout.message = "my-renderer timed out after 20 s";
  const CaseScore t = score_case(c, PartialCredit::per_term, timeout);
  EXPECT_DOUBLE_EQ(t.points, 0.0);
  EXPECT_DOUBLE_EQ(t.max_points, 6.0);
  EXPECT_EQ(t.outcome, "timeout");
  EXPECT_EQ(t.message, "my-renderer timed out after 20 s");
  for (const TermScore& term : t.terms) EXPECT_EQ(term.verdict, "not run");
}

TEST(Score, TheDiagnosisInTheAuthorsWords) {
  UnitResult u = unit_with({{Component::specular, Verdict::fail}});
  u.diagnosed = {"no-renormalise"};
  u.diagnosis_line = "diagnosis: no-renormalise explains B";
  const CaseScore s = score_case(graded_case(per_term(1, 2, 2, 1)), PartialCredit::per_term, u);
  EXPECT_EQ(s.diagnosed, std::vector<std::string>{"no-renormalise"});
  EXPECT_NE(s.diagnosis.find("interpolated normal not renormalised"), std::string::npos) << s.diagnosis;
  u.diagnosed = {};
  u.diagnosis_line = "diagnosis: nothing in the catalogue explains B";
  EXPECT_EQ(diagnosis_in_words(u), u.diagnosis_line);  // never a made-up cause
}

}  // namespace
}  // namespace adsx
