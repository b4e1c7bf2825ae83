// A case's points from its unit (score.h).

#include "grade/score.h"

#include "diagnosis/catalogue.h"

#include <algorithm>

namespace adsx {

namespace {

const ComponentResult* find_component(const UnitResult& unit, Component c) {
  if (!unit.record) return nullptr;
  for (const ComponentResult& r : unit.record->result.components)
    if (r.component == c) return &r;
  return nullptr;
}

bool earns(const TermScore& t) { return t.verdict == "pass" || t.verdict == "warn"; }

// Every component the comparison looked at or the course grades, in component order.
std::vector<Component> shown_components(const UnitResult& unit, const CasePoints& points) {
  std::vector<Component> shown;
  for (Component c : all_components()) {
    const bool graded = points.whole ? false : points.per_component[static_cast<int>(c)] > 0.0;
    if (graded || find_component(unit, c)) shown.push_back(c);
  }
  return shown;
}

TermScore term_score(const UnitResult& unit, Component c, double max_points) {
  TermScore t;
  t.component = c;
  t.max_points = max_points;
  if (unit.status != UnitStatus::compared) {
    t.verdict = "not run";
    t.reason = unit.message;
  } else if (const ComponentResult* r = find_component(unit, c)) {
    t.verdict = verdict_name(r->verdict);
    t.reason = r->reason;
  } else {
    t.verdict = "not rendered";
    t.reason = unit.terms[c].reason.empty() ? "your renderer did not give this term" : unit.terms[c].reason;
  }
  if (earns(t)) t.points = max_points;
  return t;
}

}  // namespace

std::string diagnosis_in_words(const UnitResult& unit) {
  if (unit.diagnosed.empty()) return unit.diagnosis_line;
  std::string words;
  for (const std::string& id : unit.diagnosed) {
    const Mistake* m = find_mistake(id);
    words += words.empty() ? "" : "; and ";
    words += m ? std::string(m->title) + " (" + m->looks_like + ")"
               : "the model is right but a term has the wrong strength: " + unit.diagnosis_line;
  }
  return words;
}

CaseScore score_case(const SuiteCase& suite_case, PartialCredit credit, const UnitResult& unit) {
  const CaseGrading& g = suite_case.grading;
  CaseScore s;
  s.name = suite_case.name;
  s.visibility = g.visibility;
  s.max_points = g.points.max();
  s.outcome = unit.outcome.empty() ? unit_status_name(unit.status) : unit.outcome;
  if (unit.status != UnitStatus::compared) s.message = unit.message;
  s.tolerance_name = g.tolerance_name;
  s.tolerance_reasons = g.tolerance_reasons;
  s.diagnosed = unit.diagnosed;
  s.diagnosis = diagnosis_in_words(unit);
  s.seconds = unit.seconds;
  bool all_earn = unit.status == UnitStatus::compared;
  double earned = 0.0;
  for (Component c : shown_components(unit, g.points)) {
    const double max = g.points.whole ? 0.0 : g.points.per_component[static_cast<int>(c)];
    TermScore t = term_score(unit, c, max);
    // A whole case needs every term it compared; a per-term case the ones with points.
    if ((g.points.whole || max > 0.0) && !earns(t)) all_earn = false;
    earned += t.points;
    s.terms.push_back(std::move(t));
  }
  if (g.points.whole) {
    // A renderer that left out a term the scene has cannot pass the case as a whole.
    for (Component c : {Component::ambient, Component::diffuse, Component::specular})
      if (unit.status == UnitStatus::compared && !unit.terms.renders(c)) all_earn = false;
  }
  s.passed = all_earn;
  if (g.points.whole || credit == PartialCredit::all_or_nothing) s.points = all_earn ? s.max_points : 0.0;
  else s.points = earned;
  return s;
}

}  // namespace adsx
