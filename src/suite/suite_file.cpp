// golden/suite.json: parsing, filtering and sharding (docs/suite.md, "The suite file").

#include "suite/suite.h"

#include "diagnosis/catalogue.h"

#include "backends/registry.h"
#include "core/error.h"
#include "core/own_files.h"
#include "json/strict.h"
#include "suite/suite_json.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fnmatch.h>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace adsx {

void suite_json::check_keys(const json& object, const std::set<std::string>& allowed, const std::string& file,
                            const std::string& pointer) {
  if (!object.is_object()) fail_at(file, pointer.empty() ? "/" : pointer, "must be an object");
  for (const auto& item : object.items())
    if (!allowed.count(item.key()))
      fail_at(file, pointer + "/" + token(item.key()),
              "unknown key" + strict::suggestion(item.key(), {allowed.begin(), allowed.end()}));
}

namespace {

using namespace suite_json;

// golden/suite.json is tens of kilobytes; a file near this is not one.
constexpr std::uintmax_t max_suite_file_bytes = 16 << 20;

// {"value": v, "reason": "why"} → v; anything else is an error at `pointer`.
json reasoned_value(const json& entry, const std::string& file, const std::string& pointer) {
  if (!entry.is_object())
    fail_at(file, pointer, "must be {\"value\": ..., \"reason\": \"...\"}: every tolerance needs its reason");
  check_keys(entry, {"value", "reason"}, file, pointer);
  const json& value = required(entry, "value", file, pointer);
  auto reason = entry.find("reason");
  if (reason == entry.end() || !reason->is_string() || reason->get<std::string>().empty())
    fail_at(file, pointer + "/reason", "missing reason (a non-empty string)");
  return value;
}

// A block of reasoned values ({"fail": {...}, ...}) → the plain block parse_tolerances reads.
json strip_reasons(const json& block, const std::string& file, const std::string& pointer) {
  if (!block.is_object()) fail_at(file, pointer, "must be an object");
  json plain = json::object();
  for (const auto& item : block.items())
    plain[item.key()] = reasoned_value(item.value(), file, pointer + "/" + token(item.key()));
  return plain;
}

ToleranceSet parse_tolerance_set(const std::string& name, const json& set, const std::string& file,
                                 const std::string& pointer) {
  check_keys(set, {"base", "default", "components", "geometry"}, file, pointer);
  json plain = json::object();
  plain["name"] = name;
  if (set.contains("base")) plain["base"] = reasoned_value(set["base"], file, pointer + "/base");
  if (set.contains("default")) plain["default"] = strip_reasons(set["default"], file, pointer + "/default");
  if (set.contains("geometry")) plain["geometry"] = strip_reasons(set["geometry"], file, pointer + "/geometry");
  if (set.contains("components")) {
    const json& components = set["components"];
    if (!components.is_object()) fail_at(file, pointer + "/components", "must be an object");
    plain["components"] = json::object();
    for (const auto& item : components.items())
      plain["components"][item.key()] =
          strip_reasons(item.value(), file, pointer + "/components/" + token(item.key()));
  }
  // parse_tolerances checks key names, types and ranges; its pointers are within the set.
  return parse_tolerances(plain.dump(), file + "#" + pointer);
}

Expectation parse_expectation(const json& entry, const std::string& file, const std::string& pointer) {
  Expectation expected;
  const std::string kind = required_string(entry, "expect", file, pointer);
  if (kind == "pass") {
    expected.kind = ExpectedKind::pass;
    if (entry.contains("reason") || entry.contains("components") || entry.contains("diagnosis"))
      fail_at(file, pointer,
              "\"reason\"/\"components\"/\"diagnosis\" only go with \"not expressible\" or \"known disagreement\"");
    return expected;
  }
  if (kind == "not expressible") expected.kind = ExpectedKind::not_expressible;
  else if (kind == "known disagreement") expected.kind = ExpectedKind::known_disagreement;
  else fail_at(file, pointer + "/expect",
               "must be \"pass\", \"not expressible\" or \"known disagreement\", got \"" + kind + "\"");
  expected.reason = required_string(entry, "reason", file, pointer);
  if (expected.kind == ExpectedKind::known_disagreement) {
    const json& components = required(entry, "components", file, pointer);
    if (!components.is_array() || components.empty())
      fail_at(file, pointer + "/components", "must be a non-empty list of components");
    for (std::size_t i = 0; i < components.size(); ++i) {
      const std::string at = pointer + "/components/" + std::to_string(i);
      if (!components[i].is_string()) fail_at(file, at, "must be a component name");
      expected.components.push_back(component_from_name(components[i].get<std::string>(), file + ": " + at));
    }
  } else if (entry.contains("components")) {
    fail_at(file, pointer + "/components", "only a known disagreement lists components");
  }
  if (auto d = entry.find("diagnosis"); d != entry.end()) {
    if (expected.kind != ExpectedKind::known_disagreement)
      fail_at(file, pointer + "/diagnosis", "only a known disagreement expects a diagnosis");
    const json list = d->is_string() ? json::array({*d}) : *d;
    if (!list.is_array() || list.empty())
      fail_at(file, pointer + "/diagnosis", "must be a mistake's id or a list of them (adsx mistakes)");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string at = pointer + "/diagnosis" + (d->is_string() ? "" : "/" + std::to_string(i));
      if (!list[i].is_string()) fail_at(file, at, "must be a mistake's id (adsx mistakes)");
      const std::string id = list[i].get<std::string>();
      if (id != "term-gains" && !find_mistake(id))
        fail_at(file, at, "no mistake \"" + id + "\" in the catalogue; expected \"term-gains\" or one of " + mistake_ids());
      expected.diagnosis.push_back(id);
    }
    std::sort(expected.diagnosis.begin(), expected.diagnosis.end());
  }
  return expected;
}

// "terms_not_expressible": {"combined": "why", ...} → the absent terms, in component order.
std::vector<std::pair<Component, std::string>> parse_absent_terms(const json& entry, const std::string& file,
                                                                  const std::string& pointer) {
  std::vector<std::pair<Component, std::string>> absent;
  if (!entry.is_object() || entry.empty())
    fail_at(file, pointer, "must be an object from term name to the reason it is not expressible");
  for (Component c : all_components()) {
    auto it = entry.find(component_name(c));
    if (it == entry.end()) continue;
    if (!it->is_string() || it->get<std::string>().empty())
      fail_at(file, pointer + "/" + component_name(c), "must be the reason (a non-empty string)");
    absent.emplace_back(c, it->get<std::string>());
  }
  for (const auto& item : entry.items())
    component_from_name(item.key(), file + ": " + pointer + "/" + token(item.key()));
  return absent;
}

BackendCase parse_backend_case(const std::string& case_name, const std::string& backend, const json& entry,
                               const std::map<std::string, ToleranceSet>& sets,
                               const std::string& file, const std::string& pointer) {
  check_keys(entry, {"tolerances", "expect", "reason", "components", "terms_not_expressible", "diagnosis"}, file,
             pointer);
  BackendCase result;
  result.backend = backend;
  result.expected = parse_expectation(entry, file, pointer);
  if (auto absent = entry.find("terms_not_expressible"); absent != entry.end()) {
    if (result.expected.kind == ExpectedKind::not_expressible)
      fail_at(file, pointer + "/terms_not_expressible", "a case that is not expressible lists no terms");
    result.expected.absent_terms = parse_absent_terms(*absent, file, pointer + "/terms_not_expressible");
  }
  auto tolerances = entry.find("tolerances");
  if (tolerances == entry.end()) {
    if (result.expected.kind != ExpectedKind::not_expressible)
      fail_at(file, pointer, "missing \"tolerances\" (a set name or an inline set)");
    return result;  // never compared
  }
  if (tolerances->is_string()) {
    auto it = sets.find(tolerances->get<std::string>());
    if (it == sets.end())
      fail_at(file, pointer + "/tolerances", "no tolerance set \"" + tolerances->get<std::string>() + "\"");
    result.tolerance_name = it->first;
    result.tolerances = it->second;
  } else {
    result.tolerance_name = case_name + "/" + backend;
    result.tolerances = parse_tolerance_set(result.tolerance_name, *tolerances, file, pointer + "/tolerances");
  }
  return result;
}

SuiteCase parse_case(const json& entry, const ToleranceSets& tolerance_sets, const Course* course,
                     const std::string& file, const std::string& pointer) {
  const auto& sets = tolerance_sets.sets;
  check_keys(entry, course ? std::set<std::string>{"scene", "backends", "grade"} : std::set<std::string>{"scene", "backends"},
             file, pointer);
  SuiteCase result;
  const std::string scene = required_string(entry, "scene", file, pointer);
  const std::filesystem::path base = std::filesystem::path(file).parent_path();
  result.scene_path = (base / scene).lexically_normal().string();
  result.name = std::filesystem::path(scene).stem().string();
  if (course) {
    auto grade = entry.find("grade");
    result.graded = parse_case_grading(grade == entry.end() ? nullptr : &*grade, *course, tolerance_sets, file,
                                       pointer + "/grade", result.grading);
    if (!entry.contains("backends")) return result;  // a course's case: the submission is its backend
  }
  const json& backends = required(entry, "backends", file, pointer);
  if (!backends.is_object()) fail_at(file, pointer + "/backends", "must be an object");
  for (const auto& item : backends.items()) {
    const std::string at = pointer + "/backends/" + token(item.key());
    if (!is_backend_spec(item.key()))
      fail_at(file, at, "unknown backend (expected one of " + backend_name_list() +
                            ", optionally with :mode, or a backend file ending in .json)");
    // A backend file is named relative to the suite file, and known by its name.
    const bool from_file = is_backend_file_spec(item.key());
    const std::string spec = from_file ? (base / item.key()).lexically_normal().string() : item.key();
    const std::unique_ptr<Backend> backend = create_backend(spec, {}, file + ": " + at);  // checks modes, files
    result.backends.push_back(parse_backend_case(result.name, backend->spec(), item.value(), sets, file, at));
    if (from_file) result.backends.back().file = spec;
  }
  if (result.backends.empty() && !course) fail_at(file, pointer + "/backends", "names no backend");
  std::stable_sort(result.backends.begin(), result.backends.end(), [](const BackendCase& a, const BackendCase& b) {
    return std::make_pair(backend_order(a.backend), a.backend) < std::make_pair(backend_order(b.backend), b.backend);
  });
  return result;
}

}  // namespace

const char* expected_kind_name(ExpectedKind kind) {
  switch (kind) {
    case ExpectedKind::pass: return "pass";
    case ExpectedKind::not_expressible: return "not expressible";
    case ExpectedKind::known_disagreement: return "known disagreement";
  }
  return "?";
}

const BackendCase* SuiteCase::find(const std::string& backend) const {
  for (const BackendCase& b : backends)
    if (b.backend == backend) return &b;
  return nullptr;
}

SuiteFile parse_suite(const std::string& json_text, const std::string& file) {
  const json root = strict::parse_document(json_text, file, max_suite_file_bytes, "suite file");
  check_keys(root, {"adsx_suite", "description", "tolerance_sets_from", "tolerance_sets", "course", "cases"}, file, "");
  const json& version = required(root, "adsx_suite", file, "");
  if (version != 1) fail_at(file, "/adsx_suite", "must be 1");
  ToleranceSets tolerance_sets;
  auto& sets = tolerance_sets.sets;
  // Another suite file's sets (beside this one), so that two suites of one folder judge
  // alike without writing each number and its reason twice; this file's own sets add
  // to them (a set of the same name is an error).
  if (auto from = root.find("tolerance_sets_from"); from != root.end()) {
    if (!from->is_string() || from->get<std::string>().empty())
      fail_at(file, "/tolerance_sets_from", "must name a suite file beside this one");
    const std::string other = (std::filesystem::path(file).parent_path() / from->get<std::string>()).string();
    const json them = strict::parse_document(strict::read_file_limited(other, max_suite_file_bytes, "suite file"), other,
                                             max_suite_file_bytes, "suite file");
    if (them.contains("tolerance_sets_from"))
      fail_at(file, "/tolerance_sets_from", other + " takes its sets from another file itself (one step only)");
    if (auto all = them.find("tolerance_sets"); all != them.end() && all->is_object())
      for (const auto& item : all->items())
      {
        sets[item.key()] = parse_tolerance_set(item.key(), item.value(), other, "/tolerance_sets/" + token(item.key()));
        tolerance_sets.reasons[item.key()] = tolerance_reason_lines(item.value());
      }
  }
  if (root.contains("tolerance_sets")) {
    const json& all = root["tolerance_sets"];
    if (!all.is_object()) fail_at(file, "/tolerance_sets", "must be an object");
    for (const auto& item : all.items()) {
      if (sets.count(item.key()))
        fail_at(file, "/tolerance_sets/" + token(item.key()), "is also a set of the tolerance_sets_from file");
      sets[item.key()] = parse_tolerance_set(item.key(), item.value(), file, "/tolerance_sets/" + token(item.key()));
      tolerance_sets.reasons[item.key()] = tolerance_reason_lines(item.value());
    }
  }
  const json& cases = required(root, "cases", file, "");
  if (!cases.is_array()) fail_at(file, "/cases", "must be a list");
  SuiteFile suite;
  suite.path = file;
  if (auto course = root.find("course"); course != root.end()) {
    suite.is_course = true;
    suite.course = parse_course(*course, tolerance_sets, file);
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string pointer = "/cases/" + std::to_string(i);
    SuiteCase c = parse_case(cases[i], tolerance_sets, suite.is_course ? &suite.course : nullptr, file, pointer);
    if (!names.insert(c.name).second) fail_at(file, pointer + "/scene", "case \"" + c.name + "\" appears twice");
    suite.cases.push_back(std::move(c));
  }
  std::sort(suite.cases.begin(), suite.cases.end(),
            [](const SuiteCase& a, const SuiteCase& b) { return a.name < b.name; });
  return suite;
}

SuiteFile load_suite(const std::string& path) {
  return parse_suite(strict::read_file_limited(path, max_suite_file_bytes, "suite file"), path);
}

std::vector<SuiteCase> filter_cases(const std::vector<SuiteCase>& cases, const std::string& glob) {
  if (glob.empty()) return cases;
  std::vector<SuiteCase> kept;
  for (const SuiteCase& c : cases)
    if (fnmatch(glob.c_str(), c.name.c_str(), 0) == 0) kept.push_back(c);
  return kept;
}

std::vector<SuiteCase> shard_cases(const std::vector<SuiteCase>& cases, int k, int n) {
  if (n < 1 || k < 1 || k > n)
    throw InputError("--shard: expected K/N with 1 <= K <= N, got " + std::to_string(k) + "/" + std::to_string(n));
  std::vector<SuiteCase> sorted = cases;
  std::sort(sorted.begin(), sorted.end(), [](const SuiteCase& a, const SuiteCase& b) { return a.name < b.name; });
  std::vector<SuiteCase> shard;
  for (std::size_t i = 0; i < sorted.size(); ++i)
    if (static_cast<int>(i % n) == k - 1) shard.push_back(sorted[i]);
  return shard;
}

std::pair<int, int> parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    std::size_t used_k = 0, used_n = 0;
    const int k = std::stoi(text.substr(0, slash), &used_k);
    const int n = std::stoi(text.substr(slash + 1), &used_n);
    if (used_k != slash || used_n != text.size() - slash - 1) throw std::invalid_argument("junk");
    if (n < 1 || k < 1 || k > n) throw std::invalid_argument("range");
    return {k, n};
  } catch (const std::exception&) {
    throw InputError("--shard: expected K/N with 1 <= K <= N, got \"" + text + "\"");
  }
}

SuiteLocation locate_suite(const std::string& option, const std::string& cwd) {
  namespace fs = std::filesystem;
  if (option == "builtin") {
    const std::string data = own_data_dir();
    if (data.empty())
      throw InputError("--suite builtin: adsx's own suite is not installed beside this program (looked in " +
                       installed_data_dir() + ")");
    return {(fs::path(data) / "golden" / "suite.json").string(), "builtin"};
  }
  std::error_code ec;
  const fs::path here = cwd.empty() ? fs::current_path(ec) : fs::path(cwd);
  if (ec) throw InputError("the current folder cannot be read (" + ec.message() + "): name the suite with --suite FILE");
  if (!option.empty()) return {(here / option).lexically_normal().string(), "--suite"};
  const fs::path start = (here.is_absolute() ? here : fs::absolute(here)).lexically_normal();
  for (fs::path dir = start;; dir = dir.parent_path()) {
    const fs::path candidate = dir / "golden" / "suite.json";
    if (fs::is_regular_file(candidate, ec)) return {candidate.string(), "the nearest golden/suite.json"};
    if (dir == dir.root_path() || dir.parent_path() == dir) break;
  }
  throw InputError("no golden/suite.json in " + start.string() +
                   " or any folder above it: make a project with `adsx init DIR`, name a file with "
                   "--suite FILE, or run adsx's own suite with --suite builtin");
}

}  // namespace adsx
