// grade.json (for --resume), Gradescope's results.json and a case's text (pages.h).

#include "grade/pages.h"

#include "core/text.h"
#include "json/strict.h"

#include <nlohmann/json.hpp>

#include <cstdio>

namespace adsx {

using nlohmann::json;

namespace {

std::string points_text(double p) { return format_double("%g", p); }

json term_json(const TermScore& t) {
  return {{"component", component_name(t.component)}, {"points", t.points}, {"max_points", t.max_points},
          {"verdict", t.verdict}, {"reason", t.reason}};
}

json case_json(const CaseScore& s) {
  json terms = json::array();
  for (const TermScore& t : s.terms) terms.push_back(term_json(t));
  return {{"name", s.name}, {"visibility", visibility_name(s.visibility)}, {"points", s.points},
          {"max_points", s.max_points}, {"passed", s.passed}, {"outcome", s.outcome}, {"message", s.message},
          {"terms", terms}, {"diagnosis", s.diagnosis}, {"diagnosed", s.diagnosed},
          {"tolerance_name", s.tolerance_name}, {"tolerance_reasons", s.tolerance_reasons},
          {"images", {{"expected", s.images.expected}, {"produced", s.images.produced},
                      {"difference", s.images.difference}, {"difference_scale", s.images.difference_scale},
                      {"named_mistake", s.images.named_mistake}}},
          {"seconds", s.seconds}, {"diagnosis_seconds", s.diagnosis_seconds}};
}

CaseScore case_from_json(const json& j) {
  CaseScore s;
  s.name = j.at("name").get<std::string>();
  const std::string v = j.at("visibility").get<std::string>();
  for (Visibility x : {Visibility::visible, Visibility::hidden, Visibility::after_due_date, Visibility::after_published})
    if (v == visibility_name(x)) s.visibility = x;
  s.points = j.at("points").get<double>();
  s.max_points = j.at("max_points").get<double>();
  s.passed = j.at("passed").get<bool>();
  s.outcome = j.at("outcome").get<std::string>();
  s.message = j.at("message").get<std::string>();
  for (const json& t : j.at("terms")) {
    TermScore term;
    term.component = component_from_name(t.at("component").get<std::string>(), "grade.json");
    term.points = t.at("points").get<double>();
    term.max_points = t.at("max_points").get<double>();
    term.verdict = t.at("verdict").get<std::string>();
    term.reason = t.at("reason").get<std::string>();
    s.terms.push_back(term);
  }
  s.diagnosis = j.at("diagnosis").get<std::string>();
  s.diagnosed = j.at("diagnosed").get<std::vector<std::string>>();
  s.tolerance_name = j.at("tolerance_name").get<std::string>();
  s.tolerance_reasons = j.at("tolerance_reasons").get<std::vector<std::string>>();
  const json& i = j.at("images");
  s.images = {i.at("expected").get<std::string>(), i.at("produced").get<std::string>(),
              i.at("difference").get<std::string>(), i.at("difference_scale").get<double>(),
              i.at("named_mistake").get<std::string>()};
  s.seconds = j.at("seconds").get<double>();
  s.diagnosis_seconds = j.at("diagnosis_seconds").get<double>();
  return s;
}

}  // namespace

std::string submission_to_json(const SubmissionResult& r, const std::string& fingerprint) {
  json cases = json::array();
  for (const CaseScore& s : r.cases) cases.push_back(case_json(s));
  const json j = {{"adsx_grade", 1}, {"fingerprint", fingerprint}, {"id", r.id},
                  {"outcome", submission_outcome_name(r.outcome)}, {"message", r.message},
                  {"build_log_tail", r.build_log_tail}, {"points", r.points}, {"max_points", r.max_points},
                  {"seconds", r.seconds}, {"build_seconds", r.build_seconds}, {"cases", cases}};
  return j.dump(2) + "\n";
}

bool submission_from_json(const std::string& path, const std::string& fingerprint, SubmissionResult& r) {
  try {
    const json j = json::parse(read_text_file(path));
    if (j.at("adsx_grade") != 1 || j.at("fingerprint") != fingerprint) return false;
    SubmissionResult out;
    out.id = j.at("id").get<std::string>();
    const std::string outcome = j.at("outcome").get<std::string>();
    bool known = false;
    for (SubmissionOutcome o : {SubmissionOutcome::graded, SubmissionOutcome::partly_graded, SubmissionOutcome::no_submission,
                                SubmissionOutcome::invalid_backend_file, SubmissionOutcome::build_failed, SubmissionOutcome::error})
      if (outcome == submission_outcome_name(o)) out.outcome = o, known = true;
    // adsx's own failure (an interrupt, a full disk) says nothing of the submission.
    if (!known || out.outcome == SubmissionOutcome::error) return false;
    out.message = j.at("message").get<std::string>();
    out.build_log_tail = j.at("build_log_tail").get<std::string>();
    out.points = j.at("points").get<double>();
    out.max_points = j.at("max_points").get<double>();
    out.seconds = j.at("seconds").get<double>();
    out.build_seconds = j.at("build_seconds").get<double>();
    for (const json& c : j.at("cases")) out.cases.push_back(case_from_json(c));
    r = std::move(out);
    return true;
  } catch (const std::exception&) {
    return false;  // missing, torn or from another version: graded again
  }
}

std::string case_feedback_text(const CaseScore& s) {
  std::string text = points_text(s.points) + " of " + points_text(s.max_points) + " points.\n";
  if (!s.message.empty()) text += "This case did not finish (" + s.outcome + "): " + s.message + "\n";
  for (const TermScore& t : s.terms) {
    char line[96];
    std::snprintf(line, sizeof line, "  %-9s %-13s %-7s", component_name(t.component), t.verdict.c_str(),
                  t.max_points > 0.0 ? (points_text(t.points) + "/" + points_text(t.max_points)).c_str() : "");
    std::string row = line;
    if (t.verdict != "pass" && !t.reason.empty()) row += " " + t.reason;
    text += row.substr(0, row.find_last_not_of(' ') + 1) + "\n";
  }
  if (!s.diagnosis.empty()) text += "What adsx sees: " + s.diagnosis + "\n";
  if (!s.tolerance_name.empty()) {
    text += "Judged with the tolerance set \"" + s.tolerance_name + "\":\n";
    for (const std::string& r : s.tolerance_reasons) text += "  " + r + "\n";
  }
  return text;
}

std::string gradescope_results_json(const SuiteFile& suite, const SubmissionResult& r) {
  json tests = json::array();
  int number = 0;
  for (const CaseScore& s : r.cases)
    tests.push_back({{"name", s.name}, {"number", std::to_string(++number)}, {"score", s.points},
                     {"max_score", s.max_points}, {"status", s.passed ? "passed" : "failed"},
                     {"output", case_feedback_text(s)}, {"output_format", "text"},
                     {"visibility", visibility_name(s.visibility)}});
  std::string output = suite.course.title + ": " + points_text(r.points) + " of " + points_text(r.max_points) +
                       " points (" + submission_outcome_name(r.outcome) + ").";
  if (!r.message.empty()) output += "\n" + r.message;
  if (!r.build_log_tail.empty()) output += "\n\nThe last lines of the build's output:\n" + r.build_log_tail;
  const json j = {{"score", r.points}, {"execution_time", r.seconds}, {"output", output}, {"output_format", "text"},
                  {"stdout_visibility", "hidden"}, {"tests", tests}};
  return j.dump(2) + "\n";
}

}  // namespace adsx
