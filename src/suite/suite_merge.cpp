// `adsx suite merge`: joins the results.json of several shards (adsx suite --shard K/N)
// into one results.json, junit.xml and index.html. The units are taken as each shard
// judged them; nothing is re-rendered or re-compared. The merged page shows the
// at-a-glance grid of all shards (suite/suite_grid.h) and links each unit to its row in
// the full report of its shard, where its images are.

#include "compare/report.h"
#include "core/error.h"
#include "json/strict.h"
#include "suite/suite_grid.h"
#include "suite/suite_merge.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

namespace adsx {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json read_shard(const std::string& dir) {
  const std::string path = (fs::path(dir) / "results.json").string();
  if (!fs::is_regular_file(path)) throw InputError(path + ": cannot read (is " + dir + " an adsx suite --out directory?)");
  // A suite's results are a few megabytes; a shard of a much larger suite still fits.
  constexpr std::uintmax_t max_results_bytes = 1ull << 30;
  const json j = strict::load_document(path, max_results_bytes, "suite results file");
  if (!j.is_object() || !j.contains("results") || !j["results"].is_array())
    throw InputError(path + ": /results: missing, expected the array of units");
  for (const json& unit : j["results"])
    for (const char* key : {"scene", "backend", "meets", "skipped", "judgement"})
      if (!unit.contains(key)) throw InputError(path + ": a unit lacks \"" + key + "\"");
  return j;
}

// The JUnit file of one run's shape (suite_report.cpp, suite_junit): a test case per
// unit, classname "suite.<backend>", name the scene, so that a CI dashboard shows the
// merged shards exactly as it shows one run.
std::string junit(const json& units) {
  int failures = 0, skipped = 0;
  for (const json& u : units) {
    failures += !u["meets"].get<bool>();
    skipped += u["skipped"].get<bool>();
  }
  const std::string counts = "tests=\"" + std::to_string(units.size()) + "\" failures=\"" +
                             std::to_string(failures) + "\" skipped=\"" + std::to_string(skipped) + "\"";
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"adsx suite\" " << counts
      << ">\n  <testsuite name=\"adsx suite (merged)\" " << counts << ">\n";
  for (const json& u : units) {
    out << "    <testcase classname=\"suite." << xml_escape(u["backend"].get<std::string>())
        << "\" name=\"" << xml_escape(u["scene"].get<std::string>()) << "\" time=\""
        << u.value("seconds", 0.0) << "\">";
    const std::string why = xml_escape(u["judgement"].get<std::string>());
    if (u["skipped"].get<bool>())
      out << "<skipped message=\"" << why << "\"/>";
    else if (!u["meets"].get<bool>())
      out << "<failure message=\"" << why << "\"/>";
    out << "</testcase>\n";
  }
  out << "  </testsuite>\n</testsuites>\n";
  return out.str();
}

// The verdict named `name` ("pass", "warn", "fail"), or nothing for another word.
std::optional<Verdict> verdict_named(const std::string& name) {
  for (Verdict v : {Verdict::pass, Verdict::warn, Verdict::fail})
    if (name == verdict_name(v)) return v;
  return std::nullopt;
}

// A unit's diagnosis as its results.json holds it (diagnosis_to_json): its line and
// what it named, as suite_run records them.
void read_diagnosis(const json& d, UnitResult& unit) {
  unit.diagnosis_line = d.value("line", "");
  if (d.value("outcome", "") != "named" || !d.contains("ranked") || d["ranked"].empty()) return;
  const json& named = d["ranked"][0];
  unit.diagnosed = named.value("mistakes", std::vector<std::string>{});
  if (unit.diagnosed.empty()) unit.diagnosed = {"term-gains"};
  std::sort(unit.diagnosed.begin(), unit.diagnosed.end());
  unit.record->diagnosis_named = named.value("title", "");
}

// A unit as its shard's results.json wrote it (suite_results_json), as far as the grid
// draws it: status, verdicts, terms not expressible, diagnosis, judgement.
UnitResult grid_unit(const json& u) {
  UnitResult unit;
  unit.case_name = u["scene"].get<std::string>();
  unit.backend = u["backend"].get<std::string>();
  unit.meets = u["meets"].get<bool>();
  unit.skipped = u["skipped"].get<bool>();
  unit.judgement = u["judgement"].get<std::string>();
  const std::string status = u.value("status", "");
  for (UnitStatus s : {UnitStatus::compared, UnitStatus::not_expressible, UnitStatus::renderer_missing,
                       UnitStatus::run_failed})
    if (status == unit_status_name(s)) unit.status = s;
  if (unit.status != UnitStatus::compared) return unit;
  unit.record.emplace();
  const json verdicts = u.value("verdicts", json::object());
  const json absent = u.value("terms_not_expressible", json::object());
  for (Component c : all_components()) {
    const std::optional<Verdict> v = verdict_named(verdicts.value(component_name(c), ""));
    if (v) {
      ComponentResult r;
      r.component = c;
      r.verdict = *v;
      unit.record->result.components.push_back(r);
    }
    if (absent.contains(component_name(c))) unit.terms[c].fidelity = Fidelity::not_expressible;
  }
  if (u.contains("diagnosis") && u["diagnosis"].is_object()) read_diagnosis(u["diagnosis"], unit);
  return unit;
}

// The grid of every shard's units (suite/suite_grid.h), each cell linking to its row in
// its shard's page, then the shard reports.
std::string html(const json& units, const std::vector<std::string>& shard_links) {
  std::vector<UnitResult> grid_units;
  for (const json& u : units) grid_units.push_back(grid_unit(u));
  std::ostringstream out;
  out << "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>adsx suite (merged)</title>"
         "<style>body{font-family:sans-serif}</style></head><body>\n<h1>adsx suite: "
      << units.size() << " units from " << shard_links.size() << " shards</h1>\n"
      << suite_grid_html(grid_units, [&](std::size_t i) {
           return units[i].value("shard_report", "") + "#" + unit_anchor(grid_units[i].case_name, grid_units[i].backend);
         })
      << "<h2>Shard reports</h2><ul>\n";
  for (const std::string& link : shard_links)
    out << "<li><a href=\"" << xml_escape(link) << "\">" << xml_escape(link) << "</a></li>\n";
  out << "</ul></body></html>\n";
  return out.str();
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!(f << text)) throw InputError(path.string() + ": cannot write");
}

}  // namespace

MergeSummary merge_suite_results(const std::vector<std::string>& shard_dirs,
                                 const std::string& out_dir) {
  if (shard_dirs.empty()) throw InputError("suite merge: give at least one shard directory");
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir + ": cannot create directory: " + ec.message());
  json units = json::array();
  std::vector<std::string> links;
  std::set<std::pair<std::string, std::string>> seen;
  for (const std::string& dir : shard_dirs) {
    const json shard = read_shard(dir);
    const std::string link =
        fs::relative(fs::absolute(dir) / "index.html", fs::absolute(out_dir), ec).string();
    links.push_back(link);
    for (json unit : shard["results"]) {
      const auto key = std::make_pair(unit["scene"].get<std::string>(), unit["backend"].get<std::string>());
      if (!seen.insert(key).second)
        throw InputError(dir + ": unit " + key.first + " " + key.second +
                         " is in two shards (were they made with the same --shard N?)");
      unit["shard"] = dir;
      unit["shard_report"] = link;
      units.push_back(std::move(unit));
    }
  }
  std::sort(units.begin(), units.end(), [](const json& a, const json& b) {
    return std::make_pair(a["scene"].get<std::string>(), a["backend"].get<std::string>()) <
           std::make_pair(b["scene"].get<std::string>(), b["backend"].get<std::string>());
  });
  MergeSummary summary;
  summary.units = static_cast<int>(units.size());
  for (const json& u : units) {
    summary.met += u["meets"].get<bool>();
    summary.skipped += u["skipped"].get<bool>();
  }
  json merged = {{"merged_from", shard_dirs}, {"units", summary.units}, {"met", summary.met},
                 {"skipped", summary.skipped}, {"all_met", summary.all_met()}, {"results", units}};
  const fs::path out(out_dir);
  write_text(out / "results.json", merged.dump(2) + "\n");
  write_text(out / "junit.xml", junit(units));
  write_text(out / "index.html", html(units, links));
  return summary;
}

}  // namespace adsx
