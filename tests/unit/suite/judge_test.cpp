// Expectation logic: each unit status x expected kind meets its expectation or not.

#include "suite/suite.h"

#include <gtest/gtest.h>

namespace adsx {
namespace {

// A compared unit whose components have the given verdicts (others pass).
UnitResult compared(const std::vector<std::pair<Component, Verdict>>& verdicts, Expectation expected) {
  UnitResult unit;
  unit.status = UnitStatus::compared;
  unit.expected = std::move(expected);
  ComparisonRecord record;
  for (Component c : all_components()) {
    ComponentResult result;
    result.component = c;
    for (const auto& [component, verdict] : verdicts)
      if (component == c) result.verdict = verdict;
    record.result.components.push_back(result);
  }
  unit.record = record;
  return unit;
}

Expectation pass() { return {}; }
Expectation not_expressible() { return {ExpectedKind::not_expressible, "why", {}, {}, {}}; }
Expectation known(std::vector<Component> components) {
  return {ExpectedKind::known_disagreement, "explained", std::move(components), {}, {}};
}

bool meets(UnitResult unit, bool require = false) {
  judge_unit(unit, require);
  return unit.meets;
}

TEST(SuiteJudge, PassExpectationMeetsOnlyWithoutFailingComponents) {
  EXPECT_TRUE(meets(compared({}, pass())));
  EXPECT_TRUE(meets(compared({{Component::specular, Verdict::warn}}, pass())));
  UnitResult failing = compared({{Component::diffuse, Verdict::fail}}, pass());
  judge_unit(failing, false);
  EXPECT_FALSE(failing.meets);
  EXPECT_NE(failing.judgement.find("diffuse"), std::string::npos) << failing.judgement;
  EXPECT_EQ(failing.judgement.find("specular"), std::string::npos) << failing.judgement;
}

TEST(SuiteJudge, NotExpressibleMeetsOnlyWhenExpected) {
  UnitResult unit;
  unit.status = UnitStatus::not_expressible;
  unit.message = "shadows";
  unit.expected = not_expressible();
  EXPECT_TRUE(meets(unit));
  unit.expected = pass();
  EXPECT_FALSE(meets(unit));
  unit.expected = known({Component::diffuse});
  EXPECT_FALSE(meets(unit));
  // Expected not expressible but it rendered (and even passed): the expectation is stale.
  EXPECT_FALSE(meets(compared({}, not_expressible())));
}

TEST(SuiteJudge, KnownDisagreementNeedsExactlyTheListedFailures) {
  const Expectation listed = known({Component::specular, Component::combined});
  EXPECT_TRUE(meets(compared({{Component::specular, Verdict::fail}}, listed)));
  EXPECT_TRUE(meets(compared({{Component::specular, Verdict::fail}, {Component::combined, Verdict::fail}}, listed)));
  EXPECT_FALSE(meets(compared({}, listed))) << "a fixed disagreement must be noticed";
  EXPECT_FALSE(meets(compared({{Component::specular, Verdict::warn}}, listed)));
  EXPECT_FALSE(meets(compared({{Component::specular, Verdict::fail}, {Component::diffuse, Verdict::fail}}, listed)));
}

// A known disagreement that expects a diagnosis meets only when exactly that is named.
TEST(SuiteJudge, ExpectedDiagnosisMustBeTheNamedOne) {
  Expectation expected = known({Component::specular});
  expected.diagnosis = {"specular-not-gated"};
  UnitResult unit = compared({{Component::specular, Verdict::fail}}, expected);
  unit.diagnosis_line = "diagnosis: likely \"specular not gated on N·L > 0\"";
  unit.diagnosed = {"specular-not-gated"};
  EXPECT_TRUE(meets(unit));
  unit.diagnosed = {"reflect-sign"};
  judge_unit(unit, false);
  EXPECT_FALSE(unit.meets);
  EXPECT_NE(unit.judgement.find("does not name specular-not-gated"), std::string::npos) << unit.judgement;
  unit.diagnosed = {};  // ambiguous or unexplained: nothing named
  EXPECT_FALSE(meets(unit));
  unit.diagnosed = {"gamma-twice", "specular-not-gated"};  // one more than expected
  EXPECT_FALSE(meets(unit));
}

TEST(SuiteJudge, MissingRendererSkipsUnlessRequired) {
  UnitResult unit;
  unit.status = UnitStatus::renderer_missing;
  unit.expected = pass();
  judge_unit(unit, false);
  EXPECT_TRUE(unit.meets);
  EXPECT_TRUE(unit.skipped);
  judge_unit(unit, true);
  EXPECT_FALSE(unit.meets);
  EXPECT_FALSE(unit.skipped);
}

TEST(SuiteJudge, CrashNeverMeets) {
  for (Expectation expected : {pass(), not_expressible(), known({Component::diffuse})}) {
    UnitResult unit;
    unit.status = UnitStatus::run_failed;
    unit.outcome = "crash";
    unit.expected = expected;
    judge_unit(unit, false);
    EXPECT_FALSE(unit.meets) << expected_kind_name(expected.kind);
    EXPECT_FALSE(unit.skipped);
    EXPECT_NE(unit.judgement.find("crash"), std::string::npos);
  }
}

TEST(SuiteJudge, SuiteResultCounts) {
  SuiteResult result;
  EXPECT_FALSE(result.all_skipped()) << "an empty run skipped nothing";
  UnitResult skipped;
  skipped.status = UnitStatus::renderer_missing;
  judge_unit(skipped, false);
  result.units = {skipped, skipped};
  EXPECT_TRUE(result.all_skipped());
  EXPECT_TRUE(result.all_met());
  result.units.push_back(compared({{Component::ambient, Verdict::fail}}, pass()));
  judge_unit(result.units.back(), false);
  EXPECT_FALSE(result.all_skipped());
  EXPECT_FALSE(result.all_met());
  EXPECT_EQ(result.met(), 2);
  EXPECT_EQ(result.skipped(), 2);
}

// A backend that left terms out: the unit meets its expectation only when suite.json
// lists exactly those terms as not expressible.
TEST(SuiteJudge, AbsentTermsMustBeTheListedOnes) {
  UnitResult unit = compared({}, pass());
  unit.terms[Component::combined] = Expressibility::not_expressible("two colour ratios");
  unit.terms[Component::specular] = Expressibility::not_expressible("two colour ratios");
  // Not listed at all: fails, naming the first absent term and the backend's reason.
  judge_unit(unit, false);
  EXPECT_FALSE(unit.meets);
  EXPECT_NE(unit.judgement.find("specular not expressible (two colour ratios)"), std::string::npos) << unit.judgement;
  // Listed exactly: meets, and the judgement says which terms were left out.
  unit.expected.absent_terms = {{Component::specular, "why"}, {Component::combined, "why"}};
  judge_unit(unit, false);
  EXPECT_TRUE(unit.meets) << unit.judgement;
  EXPECT_NE(unit.judgement.find("specular, combined not expressible, as expected"), std::string::npos) << unit.judgement;
  // Listed but rendered after all: the expectation is stale.
  unit.terms[Component::specular] = Expressibility::exactly();
  judge_unit(unit, false);
  EXPECT_FALSE(unit.meets);
  EXPECT_NE(unit.judgement.find("specular was rendered"), std::string::npos) << unit.judgement;
  // A failing present term still fails.
  UnitResult failing = compared({{Component::diffuse, Verdict::fail}}, pass());
  failing.terms[Component::combined] = Expressibility::not_expressible("x");
  failing.expected.absent_terms = {{Component::combined, "why"}};
  EXPECT_FALSE(meets(failing));
}

}  // namespace
}  // namespace adsx
