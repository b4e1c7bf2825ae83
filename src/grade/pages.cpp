// The feedback page, the gradebook and the class overview (pages.h).

#include "grade/pages.h"

#include "compare/report.h"
#include "core/text.h"
#include "diagnosis/catalogue.h"

#include <cstdio>
#include <map>
#include <set>
#include <sstream>

namespace adsx {

namespace {

std::string esc(const std::string& s) { return xml_escape(s); }

std::string pts(double p) { return format_double("%g", p); }

// Three significant digits: a scale a student reads.
std::string short_number(double v) { return format_double("%.3g", v); }

// "full", "part" or "none": the colour of a score.
const char* score_class(double points, double max) {
  if (max <= 0.0) return "none";
  return points >= max ? "full" : points > 0.0 ? "part" : "none";
}

const char* page_style() {
  return "<style>body{font:14px system-ui,sans-serif;margin:1.5em;color:#222}table{border-collapse:collapse}"
         "td,th{border:1px solid #ccc;padding:3px 7px;text-align:left;vertical-align:top}"
         "th{background:#f2f2f2;cursor:pointer}.full{background:#d4f4d4}.part{background:#fff2b3}.none{background:#f8d0d0}"
         ".muted{color:#777}.small{font-size:12px}pre{background:#f6f6f6;padding:8px;white-space:pre-wrap}"
         "figure{display:inline-block;margin:0 10px 0 0}figcaption{font-size:12px;color:#555}"
         "img{image-rendering:pixelated;border:1px solid #ccc;max-width:300px}.box{border:1px solid #c99;"
         "background:#fdf0f0;padding:8px;margin:8px 0}</style>\n";
}

// What a case cell says under its points: the named mistake, or why it did not run.
std::string case_note(const CaseScore& s) {
  if (!s.message.empty()) return s.outcome;
  std::string note;
  for (const std::string& id : s.diagnosed) {
    const Mistake* m = find_mistake(id);
    note += (note.empty() ? "" : " + ") + std::string(m ? m->title : "a term's strength");
  }
  return note;
}

std::string figure(const std::string& src, const std::string& caption) {
  if (src.empty()) return "";
  return "<figure><img src=\"" + esc(src) + "\" alt=\"" + esc(caption) + "\"><figcaption>" + esc(caption) +
         "</figcaption></figure>";
}

std::string case_section(const CaseScore& s) {
  std::ostringstream h;
  h << "<h2 id=\"" << esc(s.name) << "\">" << esc(s.name) << " — " << pts(s.points) << " of " << pts(s.max_points)
    << " points</h2>\n";
  if (s.visibility == Visibility::hidden) {
    h << "<p class=\"muted\">A hidden case: only its points are shown.</p>\n";
    return h.str();
  }
  if (!s.message.empty())
    h << "<div class=\"box\">This case did not finish (" << esc(s.outcome) << "): " << esc(s.message) << "</div>\n";
  h << "<table><tr><th>term</th><th>verdict</th><th>points</th><th>why</th></tr>\n";
  for (const TermScore& t : s.terms)
    h << "<tr><td>" << component_name(t.component) << "</td><td class=\""
      << (t.verdict == "pass" || t.verdict == "warn" ? "full" : "none") << "\">" << esc(t.verdict) << "</td><td>"
      << (t.max_points > 0.0 ? pts(t.points) + " / " + pts(t.max_points) : "—") << "</td><td class=\"small\">"
      << esc(t.verdict == "pass" ? "" : t.reason) << "</td></tr>\n";
  h << "</table>\n";
  if (!s.diagnosis.empty()) h << "<p><b>What adsx sees:</b> " << esc(s.diagnosis) << "</p>\n";
  h << "<div>" << figure(s.images.expected, "expected (adsx's reference)") << figure(s.images.produced, "yours")
    << figure(s.images.difference, "difference (brightest: " + short_number(s.images.difference_scale) + ")") << figure(s.images.named_mistake, "the reference with that mistake")
    << "</div>\n";
  if (!s.tolerance_name.empty()) {
    h << "<details><summary class=\"small\">How it is judged: the tolerance set “" << esc(s.tolerance_name)
      << "”</summary><ul class=\"small\">";
    for (const std::string& r : s.tolerance_reasons) h << "<li>" << esc(r) << "</li>";
    h << "</ul></details>\n";
  }
  return h.str();
}

// RFC 4180 quoting; a text cell a spreadsheet would run as a formula gets a leading '.
std::string csv_text(const std::string& s) {
  std::string v = s;
  if (!v.empty() && std::string("=+-@").find(v[0]) != std::string::npos) v = "'" + v;
  if (v.find_first_of(",\"\n\r") == std::string::npos) return v;
  std::string q = "\"";
  for (char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

const char* sort_script() {
  return "<script>document.querySelectorAll('table.sortable th').forEach((th,i)=>th.onclick=()=>{"
         "const t=th.closest('table'),rows=[...t.querySelectorAll('tr')].slice(1),up=th.dataset.up!=='1';"
         "th.dataset.up=up?'1':'0';rows.sort((a,b)=>{const x=a.cells[i].dataset.v,y=b.cells[i].dataset.v;"
         "const nx=parseFloat(x),ny=parseFloat(y);const c=isNaN(nx)||isNaN(ny)?x.localeCompare(y):nx-ny;"
         "return up?c:-c});rows.forEach(r=>t.appendChild(r))});</script>\n";
}

}  // namespace

std::string feedback_html(const SuiteFile& suite, const SubmissionResult& r) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" << esc(suite.course.title) << ": " << esc(r.id)
    << "</title>" << page_style() << "</head><body>\n<h1>" << esc(suite.course.title) << "</h1>\n<p>Submission <b>"
    << esc(r.id) << "</b>: <b>" << pts(r.points) << " of " << pts(r.max_points) << " points</b> ("
    << submission_outcome_name(r.outcome) << ").</p>\n";
  if (!r.message.empty()) h << "<div class=\"box\">" << esc(r.message) << "</div>\n";
  if (!r.build_log_tail.empty()) h << "<p>The last lines of the build's output:</p><pre>" << esc(r.build_log_tail) << "</pre>\n";
  if (!r.cases.empty()) {
    h << "<table><tr><th>case</th><th>points</th><th>what adsx sees</th></tr>\n";
    for (const CaseScore& s : r.cases)
      h << "<tr><td><a href=\"#" << esc(s.name) << "\">" << esc(s.name) << "</a></td><td class=\""
        << score_class(s.points, s.max_points) << "\">" << pts(s.points) << " / " << pts(s.max_points) << "</td><td>"
        << esc(s.visibility == Visibility::hidden ? "hidden case" : case_note(s)) << "</td></tr>\n";
    h << "</table>\n";
  }
  for (const CaseScore& s : r.cases) h << case_section(s);
  h << "</body></html>\n";
  return h.str();
}

std::string gradebook_csv(const ClassResult& c) {
  std::ostringstream out;
  out << "id,total,max";
  for (const SuiteCase* sc : c.cases) out << "," << csv_text(sc->name);
  out << ",outcome,message\n";
  for (const SubmissionResult& r : c.submissions) {
    out << csv_text(r.id) << "," << pts(r.points) << "," << pts(r.max_points);
    for (const SuiteCase* sc : c.cases) {
      double p = 0.0;
      for (const CaseScore& s : r.cases)
        if (s.name == sc->name) p = s.points;
      out << "," << pts(p);
    }
    out << "," << csv_text(submission_outcome_name(r.outcome)) << "," << csv_text(r.message) << "\n";
  }
  return out.str();
}

std::string class_overview_html(const ClassResult& c) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" << esc(c.course_title) << ": the class</title>"
    << page_style() << "</head><body>\n<h1>" << esc(c.course_title) << "</h1>\n<p>" << c.submissions.size()
    << " submissions, " << c.cases.size() << " cases. Click a column to sort by it; a submission's name opens its feedback.</p>\n";
  // Which mistakes the class makes most: submissions per named mistake.
  std::map<std::string, std::set<std::string>> by_mistake;
  std::map<std::string, int> outcomes;
  for (const SubmissionResult& r : c.submissions) {
    ++outcomes[submission_outcome_name(r.outcome)];
    for (const CaseScore& s : r.cases)
      for (const std::string& id : s.diagnosed) by_mistake[id].insert(r.id);
  }
  std::vector<std::pair<std::size_t, std::string>> ranked;
  for (const auto& [id, who] : by_mistake) ranked.emplace_back(who.size(), id);
  std::sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first != b.first ? a.first > b.first : a.second < b.second; });
  h << "<h2>The mistakes the class makes most</h2>\n";
  if (ranked.empty()) h << "<p class=\"muted\">adsx named no mistake.</p>\n";
  else {
    h << "<table><tr><th>mistake</th><th>submissions</th></tr>\n";
    for (const auto& [n, id] : ranked) {
      const Mistake* m = find_mistake(id);
      h << "<tr><td>" << esc(m ? m->title : "a term's strength off (term gains)") << " <span class=\"muted small\">" << esc(id)
        << "</span></td><td>" << n << "</td></tr>\n";
    }
    h << "</table>\n";
  }
  h << "<p class=\"small\">Outcomes:";
  for (const auto& [name, n] : outcomes) h << " " << esc(name) << " " << n << ";";
  h << "</p>\n<h2>Submissions × cases</h2>\n<table class=\"sortable\"><tr><th>submission</th><th>total</th>";
  for (const SuiteCase* sc : c.cases)
    h << "<th>" << esc(sc->name) << "<br><span class=\"muted small\">" << pts(sc->grading.points.max()) << " pts, "
      << visibility_name(sc->grading.visibility) << "</span></th>";
  h << "<th>outcome</th></tr>\n";
  for (const SubmissionResult& r : c.submissions) {
    h << "<tr><td data-v=\"" << esc(r.id) << "\"><a href=\"submissions/" << esc(r.id) << "/feedback.html\">" << esc(r.id)
      << "</a></td><td data-v=\"" << pts(r.points) << "\" class=\"" << score_class(r.points, r.max_points) << "\">"
      << pts(r.points) << " / " << pts(r.max_points) << "</td>";
    for (const SuiteCase* sc : c.cases) {
      const CaseScore* s = nullptr;
      for (const CaseScore& x : r.cases)
        if (x.name == sc->name) s = &x;
      if (!s) {
        h << "<td data-v=\"-1\" class=\"none muted small\">—</td>";
        continue;
      }
      h << "<td data-v=\"" << pts(s->points) << "\" class=\"" << score_class(s->points, s->max_points) << "\">"
        << pts(s->points) << "<br><span class=\"small\">" << esc(case_note(*s)) << "</span></td>";
    }
    h << "<td data-v=\"" << submission_outcome_name(r.outcome) << "\" class=\"small\" title=\"" << esc(r.message) << "\">"
      << submission_outcome_name(r.outcome) << "</td></tr>\n";
  }
  h << "</table>\n" << sort_script() << "</body></html>\n";
  return h.str();
}

}  // namespace adsx
