// Suite outputs: progress lines, results.json, junit.xml, index.html (docs/suite.md).

#include "compare/grid_html.h"
#include "compare/report.h"
#include "diagnosis/catalogue.h"
#include "suite/suite.h"
#include "suite/suite_grid.h"

#include "core/text.h"

#include "image/image.h"

#include <nlohmann/json.hpp>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>

namespace adsx {

namespace {

using nlohmann::json;

// PASS (met, compared or as expected), SKIP (renderer missing), FAIL (not met).
const char* unit_word(const UnitResult& unit) {
  if (unit.skipped) return "SKIP";
  return unit.meets ? "PASS" : "FAIL";
}

std::string fixed(double value, int digits) { return fixed_digits(value, digits); }

// The matrix cell of one unit and component: its verdict, or the unit's status.
struct TermCell {
  GridState state;
  std::string text;
};

TermCell term_cell(const UnitResult& unit, Component component) {
  if (unit.status != UnitStatus::compared) {
    if (unit.skipped) return {GridState::skip, "skip"};
    return {unit.meets ? GridState::not_expressible : GridState::fail, unit_status_name(unit.status)};
  }
  const ComponentResult* c = unit.record->result.find(component);
  if (!c) {
    if (!unit.terms.renders(component)) return {GridState::not_expressible, "not expressible"};
    return {GridState::skip, "-"};
  }
  return {grid_state(c->verdict), verdict_name(c->verdict)};
}

// The named mistake in the catalogue's words ("a + b" for a pair); term gains as the
// diagnosis said them ("specular x0.50").
std::string mistake_titles(const UnitResult& unit) {
  std::string out;
  for (const std::string& id : unit.diagnosed) {
    const Mistake* m = find_mistake(id);
    std::string title = m ? m->title : id;
    if (!m && unit.record && !unit.record->diagnosis_named.empty()) title = unit.record->diagnosis_named;
    out += (out.empty() ? "" : " + ") + title;
  }
  return out;
}

// Letters of the five terms in a cell, in component order.
const char* term_letter(Component c) {
  switch (c) {
    case Component::ambient: return "a";
    case Component::diffuse: return "d";
    case Component::specular: return "s";
    case Component::combined: return "c";
    case Component::coverage: return "v";
  }
  return "?";
}

std::string matrix_html(const SuiteResult& result) {
  std::ostringstream out;
  out << "<section id=\"suite-matrix\"><h2>Suite: " << result.met() << " of " << result.units.size()
      << " units meet their expectation (" << result.skipped() << " skipped), " << fixed(result.seconds, 1)
      << " s</h2>\n"
      << suite_grid_html(result.units, [&](std::size_t i) {
           return "#" + unit_anchor(result.units[i].case_name, result.units[i].backend);
         })
      << "<style>#suite-table td.pass{background:#9e9}#suite-table td.warn{background:#ee9}"
         "#suite-table td.fail{background:#e99}#suite-table td.skip{background:#ddd}"
         "#suite-table td.nx{background:#bcf}#suite-table td{padding:2px 6px;text-align:center}"
         "</style>\n<table id=\"suite-table\"><tr><th>scene</th><th>backend</th><th>expected</th><th>met</th>";
  for (Component c : all_components()) out << "<th>" << component_name(c) << "</th>";
  out << "<th>why</th></tr>\n";
  for (const UnitResult& unit : result.units) {
    out << "<tr id=\"" << unit_anchor(unit.case_name, unit.backend) << "\"><td>" << xml_escape(unit.case_name)
        << "</td><td>" << xml_escape(unit.backend) << "</td><td>" << expected_kind_name(unit.expected.kind)
        << "</td><td class=\"" << (unit.skipped ? "skip" : unit.meets ? "pass" : "fail") << "\">"
        << unit_word(unit) << "</td>";
    for (Component c : all_components()) {
      const TermCell t = term_cell(unit, c);
      out << "<td class=\"" << grid_state_class(t.state) << "\">" << xml_escape(t.text) << "</td>";
    }
    out << "<td style=\"text-align:left\">" << xml_escape(unit.judgement) << "</td></tr>\n";
  }
  out << "</table></section>\n";
  return out.str();
}

}  // namespace

std::string unit_anchor(const std::string& scene, const std::string& backend) {
  std::string id = "unit-" + scene + "." + backend;
  for (char& c : id)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '_' && c != ':') c = '_';
  return id;
}

GridCell unit_grid_cell(const UnitResult& unit, const std::string& href) {
  GridCell cell;
  cell.state = unit.skipped ? GridState::skip
               : !unit.meets ? GridState::fail
               : unit.status == UnitStatus::not_expressible ? GridState::not_expressible
                                                            : GridState::pass;
  for (Component c : all_components()) {
    const TermCell t = term_cell(unit, c);
    cell.marks.push_back({term_letter(c), t.state, std::string(component_name(c)) + ": " + t.text});
  }
  cell.note = mistake_titles(unit);
  cell.href = href;
  cell.title = unit.case_name + " x " + unit.backend + ": " + unit_word(unit) + ", " + unit.judgement;
  if (!unit.diagnosis_line.empty()) cell.title += "\n" + unit.diagnosis_line;
  return cell;
}

std::string suite_grid_html(const std::vector<UnitResult>& units,
                            const std::function<std::string(std::size_t)>& href) {
  Grid grid;
  grid.id = "suite-grid";
  grid.corner = "scene \\ backend";
  std::map<std::string, std::size_t> row_of, column_of;
  for (const UnitResult& unit : units) {
    if (row_of.emplace(unit.case_name, grid.rows.size()).second) grid.rows.push_back(unit.case_name);
    if (column_of.emplace(unit.backend, grid.columns.size()).second) grid.columns.push_back(unit.backend);
  }
  grid.cells.assign(grid.rows.size(), std::vector<GridCell>(grid.columns.size()));
  for (std::size_t i = 0; i < units.size(); ++i)
    grid.cells[row_of[units[i].case_name]][column_of[units[i].backend]] = unit_grid_cell(units[i], href(i));
  return "<p>At a glance: a cell per scene and backend, its marks the terms (a ambient, d diffuse, s specular, "
         "c combined, v coverage), under them the mistake the diagnosis named; a cell links to its unit.</p>\n" +
         grid_html(grid);
}

std::string progress_line(const UnitResult& unit, int done, int total) {
  std::string line = "[" + std::to_string(done) + "/" + std::to_string(total) + "] " + unit.case_name +
                     " " + unit.backend + " " + unit_word(unit) + " " +
                     fixed(unit.seconds, 1) + " s ";
  if (unit.status == UnitStatus::compared) {
    for (const ComponentResult& c : unit.record->result.components)
      line += std::string(" ") + component_name(c.component) + "=" + verdict_name(c.verdict);
    for (Component c : unit.terms.absent()) line += std::string(" ") + component_name(c) + "=not-expressible";
    if (!unit.meets) line += "  (" + unit.judgement + ")";
  } else {
    line += " " + unit.judgement;
  }
  return line;
}

std::string suite_results_json(const SuiteResult& result, const std::string& command) {
  std::vector<ComparisonRecord> records;
  json units = json::array();
  for (const UnitResult& unit : result.units) {
    json u;
    u["scene"] = unit.case_name;
    u["backend"] = unit.backend;
    u["expected"] = expected_kind_name(unit.expected.kind);
    if (!unit.expected.reason.empty()) u["expected_reason"] = unit.expected.reason;
    u["status"] = unit_status_name(unit.status);
    u["outcome"] = unit.outcome;
    u["message"] = unit.message;
    u["meets"] = unit.meets;
    u["skipped"] = unit.skipped;
    u["judgement"] = unit.judgement;
    u["seconds"] = unit.seconds;
    if (!unit.expected.diagnosis.empty()) u["expected_diagnosis"] = unit.expected.diagnosis;
    if (!unit.diagnosis_json.empty()) u["diagnosis"] = json::parse(unit.diagnosis_json);
    if (unit.record) {
      u["comparison"] = static_cast<int>(records.size());  // index into "comparisons"
      json verdicts = json::object();
      for (const ComponentResult& c : unit.record->result.components)
        verdicts[component_name(c.component)] = verdict_name(c.verdict);
      u["verdicts"] = verdicts;
      json absent = json::object();
      for (Component c : unit.terms.absent()) absent[component_name(c)] = unit.terms[c].reason;
      if (!absent.empty()) u["terms_not_expressible"] = absent;
      records.push_back(*unit.record);
    } else {
      u["comparison"] = nullptr;
    }
    units.push_back(u);
  }
  json root;
  root["command"] = command;
  root["units"] = result.units.size();
  root["met"] = result.met();
  root["skipped"] = result.skipped();
  root["all_met"] = result.all_met();
  root["seconds"] = result.seconds;
  root["results"] = units;
  // The compare module's records, unchanged (docs/comparing.md, "JSON").
  root["comparisons"] = json::parse(report_json(records));
  return root.dump(2) + "\n";
}

std::string suite_junit(const SuiteResult& result) {
  std::ostringstream out;
  int failures = 0;
  for (const UnitResult& unit : result.units) failures += !unit.meets;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"adsx suite\" tests=\""
      << result.units.size() << "\" failures=\"" << failures << "\" skipped=\"" << result.skipped()
      << "\" time=\"" << fixed(result.seconds, 3) << "\">\n  <testsuite name=\"adsx suite\" tests=\""
      << result.units.size() << "\" failures=\"" << failures << "\" skipped=\"" << result.skipped() << "\">\n";
  for (const UnitResult& unit : result.units) {
    out << "    <testcase classname=\"suite." << unit.backend << "\" name=\""
        << xml_escape(unit.case_name) << "\" time=\"" << fixed(unit.seconds, 3) << "\">";
    if (unit.skipped) out << "<skipped message=\"" << xml_escape(unit.judgement) << "\"/>";
    else if (!unit.meets) out << "<failure message=\"" << xml_escape(unit.judgement) << "\"/>";
    if (unit.record) {
      out << "<system-out>";
      for (const ComponentResult& c : unit.record->result.components)
        out << xml_escape(std::string(component_name(c.component)) + ": " + verdict_name(c.verdict) + ", " +
                          c.reason) << "\n";
      out << "</system-out>";
    }
    out << "</testcase>\n";
  }
  out << "  </testsuite>\n</testsuites>\n";
  return out.str();
}

std::string suite_html(const SuiteResult& result, const std::string& html_path, const std::string& command) {
  std::vector<ComparisonRecord> records;
  for (const UnitResult& unit : result.units)
    if (unit.record) records.push_back(*unit.record);
  std::string page = report_html(records, html_path, command);
  const std::string matrix = matrix_html(result);
  const std::size_t body = page.find("<body");
  const std::size_t insert = body == std::string::npos ? std::string::npos : page.find('>', body);
  if (insert == std::string::npos) return matrix + page;  // not expected from report_html
  return page.insert(insert + 1, "\n" + matrix);
}

void write_suite_reports(const SuiteResult& result, const std::string& out_dir, const std::string& command) {
  std::filesystem::create_directories(out_dir);
  write_file_atomic(out_dir + "/results.json", suite_results_json(result, command));
  write_file_atomic(out_dir + "/junit.xml", suite_junit(result));
  const std::string html = out_dir + "/index.html";
  write_file_atomic(html, suite_html(result, html, command));
}

}  // namespace adsx
