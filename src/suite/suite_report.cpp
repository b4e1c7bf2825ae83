// Suite outputs: progress lines, results.json, junit.xml, index.html (docs/suite.md).

#include "compare/report.h"
#include "suite/suite.h"

#include "core/text.h"

#include "image/image.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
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
std::string cell(const UnitResult& unit, Component component, std::string& css) {
  if (unit.status != UnitStatus::compared) {
    css = unit.skipped ? "skip" : (unit.meets ? "nx" : "fail");
    return unit.skipped ? "skip" : unit_status_name(unit.status);
  }
  const ComponentResult* c = unit.record->result.find(component);
  if (!c) {
    const bool absent = !unit.terms.renders(component);
    css = absent ? "nx" : "skip";
    return absent ? "not expressible" : "-";
  }
  css = verdict_name(c->verdict);
  return verdict_name(c->verdict);
}

std::string matrix_html(const SuiteResult& result) {
  std::ostringstream out;
  out << "<section id=\"suite-matrix\"><h2>Suite: " << result.met() << " of " << result.units.size()
      << " units meet their expectation (" << result.skipped() << " skipped), " << fixed(result.seconds, 1)
      << " s</h2>\n<style>#suite-matrix td.pass{background:#9e9}#suite-matrix td.warn{background:#ee9}"
         "#suite-matrix td.fail{background:#e99}#suite-matrix td.skip{background:#ddd}"
         "#suite-matrix td.nx{background:#bcf}#suite-matrix td{padding:2px 6px;text-align:center}"
         "</style>\n<table><tr><th>scene</th><th>backend</th><th>expected</th><th>met</th>";
  for (Component c : all_components()) out << "<th>" << component_name(c) << "</th>";
  out << "<th>why</th></tr>\n";
  for (const UnitResult& unit : result.units) {
    out << "<tr><td>" << xml_escape(unit.case_name) << "</td><td>" << unit.backend
        << "</td><td>" << expected_kind_name(unit.expected.kind) << "</td><td class=\""
        << (unit.skipped ? "skip" : unit.meets ? "pass" : "fail") << "\">" << unit_word(unit) << "</td>";
    for (Component c : all_components()) {
      std::string css;
      const std::string text = cell(unit, c, css);
      out << "<td class=\"" << css << "\">" << xml_escape(text) << "</td>";
    }
    out << "<td style=\"text-align:left\">" << xml_escape(unit.judgement) << "</td></tr>\n";
  }
  out << "</table></section>\n";
  return out.str();
}

}  // namespace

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
