// Text reports: the stdout table, JSON (schema in docs/comparing.md), JUnit XML.
// The HTML page is in report_html.cpp.

#include "compare/report.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>

namespace adsx {

using ojson = nlohmann::ordered_json;

namespace {

ojson finite_or_null(double v) { return std::isfinite(v) ? ojson(v) : ojson(nullptr); }

std::string g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

ojson metrics_json(const ClassMetrics& m) {
  ojson j;
  j["pixels"] = m.pixels;
  j["mean"] = m.mean;
  j["rms"] = m.rms;
  j["psnr"] = finite_or_null(m.psnr);
  if (m.max.error >= 0.0)
    j["max"] = {{"error", m.max.error}, {"x", m.max.x}, {"y", m.max.y},
                {"channel", m.max.channel}, {"a", m.max.a}, {"b", m.max.b}};
  else
    j["max"] = nullptr;
  j["warn_pixels"] = m.warn_pixels;
  j["warn_percent"] = m.warn_percent;
  j["fail_pixels"] = m.fail_pixels;
  j["fail_percent"] = m.fail_percent;
  if (m.ulp.present)
    j["ulp"] = {{"max", m.ulp.max},
                {"x", m.ulp.x},
                {"y", m.ulp.y},
                {"channel", m.ulp.channel},
                {"histogram", {{"0", m.ulp.histogram[0]}, {"1", m.ulp.histogram[1]},
                               {"2", m.ulp.histogram[2]}, {"more", m.ulp.histogram[3]}}}};
  else
    j["ulp"] = nullptr;
  return j;
}

ojson component_json(const ComponentResult& c, const ComparisonRecord& r) {
  ojson j;
  j["component"] = component_name(c.component);
  j["channels"] = c.channels;
  j["verdict"] = verdict_name(c.verdict);
  j["decided_by"] = c.decided_by;
  j["reason"] = c.reason;
  j["half"] = c.half;
  j["edge_policy"] = edge_policy_name(r.result.tolerances[c.component].edge);
  j["edge_unjudged"] = c.edge_unjudged;
  j["position_tolerance_passes"] = c.position_tolerance_passes;
  j["judged"] = metrics_json(c.judged);
  ojson classes = ojson::object();
  for (const ClassMetrics& m : c.classes) classes[m.name] = metrics_json(m);
  j["classes"] = classes;
  for (const ComponentImages& img : r.images)
    if (img.component == c.component)
      j["images"] = {{"a", img.a_png}, {"b", img.b_png}, {"diff", img.diff_png},
                     {"diff_colour_map", "inferno"}, {"diff_scale", img.diff_scale}};
  return j;
}

ojson record_json(const ComparisonRecord& r) {
  ojson j;
  j["scene"] = r.scene;
  j["backend_a"] = r.backend_a;
  j["backend_b"] = r.backend_b;
  j["file_a"] = r.path_a;
  j["file_b"] = r.path_b;
  j["command"] = r.command;
  j["width"] = r.result.width;
  j["height"] = r.result.height;
  j["verdict"] = verdict_name(r.result.verdict);
  j["domain"] = r.result.domain;
  j["notes"] = r.result.notes;
  if (r.result.attribution.present) {
    const Attribution& at = r.result.attribution;
    ojson gains = ojson::object(), errors = ojson::object(), fitted_on = ojson::object();
    const char* names[3] = {"ambient", "diffuse", "specular"};
    for (int k = 0; k < 3; ++k) {  // null: not fitted, or not determined
      gains[names[k]] = at.determined[k] ? ojson(at.gain[k]) : ojson(nullptr);
      errors[names[k]] = at.determined[k] ? ojson(at.error[k]) : ojson(nullptr);
      fitted_on[names[k]] = !at.fitted[k] ? ojson(nullptr) : ojson(at.own_channel[k] ? "own channel" : "combined");
    }
    j["attribution"] = {{"gains", gains}, {"errors", errors}, {"fitted_on", fitted_on},
                        {"residual_rms", at.residual_rms}, {"pixels", at.pixels},
                        {"interior_pixels", at.interior_pixels}, {"unavailable", at.unavailable}, {"line", at.line()}};
  }
  if (!r.diagnosis_json.empty()) j["diagnosis"] = ojson::parse(r.diagnosis_json);
  else if (!r.diagnosis.empty()) j["diagnosis"] = {{"line", r.diagnosis}};
  j["tolerances"] = ojson::parse(tolerances_to_json(r.result.tolerances));
  ojson listed = ojson::array();
  for (const CoverageDisagreement& d : r.result.geometry.listed)
    listed.push_back({{"x", d.x}, {"y", d.y}, {"a", d.a}, {"b", d.b}});
  j["geometry"] = {{"disagreements", r.result.geometry.disagreements},
                   {"raw_disagreements", r.result.geometry.raw_disagreements},
                   {"listed", listed}};
  ojson comps = ojson::array();
  for (const ComponentResult& c : r.result.components) comps.push_back(component_json(c, r));
  j["components"] = comps;
  return j;
}


std::string class_row(const std::string& component, const ClassMetrics& m,
                      const std::string& verdict) {
  char buf[320];
  const std::string at = m.max.error >= 0.0 ? "(" + std::to_string(m.max.x) + "," +
                                                  std::to_string(m.max.y) + "," + m.max.channel + ")"
                                            : "-";
  const std::string ulp = m.ulp.present ? std::to_string(m.ulp.max) : "-";
  std::snprintf(buf, sizeof buf,
                "%-9s %-12s %8ld %10s %10s %10s %-20s %10s %10s %7s %7s %7s %5s %s\n",
                component.c_str(), m.name.c_str(), m.pixels, g(m.mean).c_str(), g(m.rms).c_str(),
                m.max.error >= 0.0 ? g(m.max.error).c_str() : "-", at.c_str(),
                m.max.error >= 0.0 ? g(m.max.a).c_str() : "-",
                m.max.error >= 0.0 ? g(m.max.b).c_str() : "-",
                std::isfinite(m.psnr) ? g(m.psnr).c_str() : "inf", g(m.warn_percent).c_str(),
                g(m.fail_percent).c_str(), ulp.c_str(), verdict.c_str());
  return buf;
}

}  // namespace

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string format_table(const ComparisonRecord& record) {
  const ComparisonResult& r = record.result;
  std::ostringstream out;
  out << "adsx compare: " << record.path_a << " vs " << record.path_b << " (" << r.width << "x"
      << r.height << ", tolerances " << r.tolerances.name << ")\n";
  char head[320];
  std::snprintf(head, sizeof head,
                "%-9s %-12s %8s %10s %10s %10s %-20s %10s %10s %7s %7s %7s %5s %s\n", "component",
                "class", "pixels", "mean", "rms", "max", "@ (x,y,ch)", "a", "b", "psnr", "%>warn",
                "%>fail", "ulp", "verdict");
  out << head;
  for (const ComponentResult& c : r.components) {
    const std::string name = component_name(c.component);
    out << class_row(name, c.judged, std::string(verdict_name(c.verdict)) + " (" + c.decided_by + ")");
    for (const ClassMetrics& m : c.classes)
      if (m.pixels > 0 || m.name == "all") out << class_row("", m, "");
  }
  out << "geometry: " << r.geometry.disagreements << " coverage disagreements";
  if (r.geometry.raw_disagreements != r.geometry.disagreements)
    out << " (" << r.geometry.raw_disagreements << " before position tolerance)";
  for (const CoverageDisagreement& d : r.geometry.listed)
    out << (&d == &r.geometry.listed.front() ? ": " : ", ") << "(" << d.x << "," << d.y << ") "
        << d.a << " vs " << d.b;
  out << "\n";
  for (const std::string& note : r.notes) out << "note: " << note << "\n";
  if (r.attribution.present) out << r.attribution.line() << "\n";
  for (const ComponentResult& c : r.components)
    if (c.verdict != Verdict::pass)
      out << verdict_name(c.verdict) << " " << component_name(c.component) << ": " << c.reason
          << "\n";
  std::string verdict = verdict_name(r.verdict);
  for (char& ch : verdict) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  out << "verdict: " << verdict << "\n";
  return out.str();
}

std::string report_json(const std::vector<ComparisonRecord>& records) {
  ojson root;
  root["schema"] = "adsx-compare-report";
  root["schema_version"] = 1;
  Verdict overall = Verdict::pass;
  ojson list = ojson::array();
  for (const ComparisonRecord& r : records) {
    overall = std::max(overall, r.result.verdict);
    list.push_back(record_json(r));
  }
  root["verdict"] = verdict_name(overall);
  root["comparisons"] = list;
  return root.dump(2) + "\n";
}

std::string report_junit(const std::vector<ComparisonRecord>& records) {
  long tests = 0, failures = 0;
  std::ostringstream suites;
  for (const ComparisonRecord& r : records) {
    const std::string suite = r.scene + "." + r.backend_a + "_vs_" + r.backend_b;
    long suite_failures = 0;
    std::ostringstream cases;
    for (const ComponentResult& c : r.result.components) {
      ++tests;
      cases << "    <testcase classname=\"adsx.compare." << xml_escape(suite) << "\" name=\""
            << component_name(c.component) << "\" time=\"0\">\n";
      const ClassMetrics& m = c.judged;
      std::ostringstream numbers;
      numbers << "judged pixels " << m.pixels << ", mean " << m.mean << ", rms " << m.rms
              << ", max " << (m.max.error < 0 ? 0.0 : m.max.error);
      if (m.max.error >= 0)
        numbers << " at (" << m.max.x << ", " << m.max.y << ", " << m.max.channel << ") "
                << m.max.a << " vs " << m.max.b;
      numbers << ", warn " << m.warn_pixels << " (" << m.warn_percent << "%), fail "
              << m.fail_pixels << " (" << m.fail_percent << "%)";
      if (m.ulp.present) numbers << ", max half ULP " << m.ulp.max;
      if (c.component == Component::coverage)
        numbers << ", coverage disagreements " << r.result.geometry.disagreements;
      if (c.verdict == Verdict::fail) {
        ++failures;
        ++suite_failures;
        cases << "      <failure type=\"" << c.decided_by << "\" message=\"" << xml_escape(c.reason)
              << "\">" << xml_escape(numbers.str()) << "\nfiles: " << xml_escape(r.path_a) << " vs "
              << xml_escape(r.path_b) << "\nreproduce: " << xml_escape(r.command) << "</failure>\n";
      } else {
        cases << "      <system-out>" << verdict_name(c.verdict) << ": " << xml_escape(c.reason)
              << "; " << xml_escape(numbers.str()) << "</system-out>\n";
      }
      cases << "    </testcase>\n";
    }
    suites << "  <testsuite name=\"" << xml_escape(suite) << "\" tests=\""
           << r.result.components.size() << "\" failures=\"" << suite_failures
           << "\" errors=\"0\">\n"
           << cases.str() << "  </testsuite>\n";
  }
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<testsuites name=\"adsx compare\" tests=\"" << tests << "\" failures=\"" << failures
      << "\" errors=\"0\">\n"
      << suites.str() << "</testsuites>\n";
  return out.str();
}

}  // namespace adsx
