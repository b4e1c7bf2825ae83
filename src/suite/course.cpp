// The "course" block of a suite file and its cases' "grade" blocks (docs/grading.md).

#include "suite/course.h"
#include "suite/suite_json.h"

#include <cmath>
#include <filesystem>

namespace adsx {

const char* visibility_name(Visibility v) {
  switch (v) {
    case Visibility::visible: return "visible";
    case Visibility::hidden: return "hidden";
    case Visibility::after_due_date: return "after_due_date";
    case Visibility::after_published: return "after_published";
  }
  return "?";
}

const char* partial_credit_name(PartialCredit p) {
  return p == PartialCredit::per_term ? "per-term" : "all-or-nothing";
}

double CasePoints::max() const {
  if (whole) return whole_points;
  double sum = 0.0;
  for (double p : per_component) sum += p;
  return sum;
}

std::vector<Component> CasePoints::graded() const {
  std::vector<Component> out;
  for (Component c : all_components())
    if (whole || per_component[static_cast<int>(c)] > 0.0) out.push_back(c);
  return out;
}

namespace suite_json {

namespace {

double points_value(const json& v, const std::string& file, const std::string& pointer) {
  if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0.0)
    fail_at(file, pointer, "must be a non-negative number of points");
  return v.get<double>();
}

CasePoints parse_points(const json& v, const std::string& file, const std::string& pointer) {
  CasePoints points;
  if (v.is_number()) {
    points.whole = true;
    points.whole_points = points_value(v, file, pointer);
    return points;
  }
  if (!v.is_object() || v.empty())
    fail_at(file, pointer, "must be a number (the case as a whole) or {\"ambient\": 1, \"diffuse\": 2, ...} (per term)");
  for (const auto& item : v.items()) {
    const std::string at = pointer + "/" + token(item.key());
    const Component c = component_from_name(item.key(), file + ": " + at);
    points.per_component[static_cast<int>(c)] = points_value(item.value(), file, at);
  }
  return points;
}

Visibility parse_visibility(const json& v, const std::string& file, const std::string& pointer) {
  for (Visibility x : {Visibility::visible, Visibility::hidden, Visibility::after_due_date, Visibility::after_published})
    if (v.is_string() && v.get<std::string>() == visibility_name(x)) return x;
  fail_at(file, pointer, "must be \"visible\", \"hidden\", \"after_due_date\" or \"after_published\" (Gradescope's four)");
}

void set_tolerances(const json& v, const ToleranceSets& sets, const std::string& file, const std::string& pointer,
                    CaseGrading& grading) {
  if (!v.is_string()) fail_at(file, pointer, "must name a set of \"tolerance_sets\"");
  const std::string name = v.get<std::string>();
  auto it = sets.sets.find(name);
  if (it == sets.sets.end()) fail_at(file, pointer, "no tolerance set \"" + name + "\"");
  grading.tolerance_name = name;
  grading.tolerances = it->second;
  auto reasons = sets.reasons.find(name);
  grading.tolerance_reasons = reasons == sets.reasons.end() ? std::vector<std::string>{} : reasons->second;
}

// A path inside a submission: relative, and never above it.
std::string submission_path(const json& v, const std::string& file, const std::string& pointer) {
  if (!v.is_string() || v.get<std::string>().empty()) fail_at(file, pointer, "must be a file name (a non-empty string)");
  const std::filesystem::path p = std::filesystem::path(v.get<std::string>()).lexically_normal();
  if (p.is_absolute() || p.empty() || *p.begin() == "..")
    fail_at(file, pointer, "must be a path inside the submission's folder, got \"" + v.get<std::string>() + "\"");
  return p.string();
}

void parse_submission(const json& v, const std::string& file, const std::string& pointer, Course& course) {
  check_keys(v, {"backend_file", "shaders", "isolate_terms"}, file, pointer);
  if (v.contains("backend_file") && v.contains("shaders"))
    fail_at(file, pointer, "names both \"backend_file\" and \"shaders\": a submission holds one or the other");
  if (auto b = v.find("backend_file"); b != v.end()) course.backend_file = submission_path(*b, file, pointer + "/backend_file");
  if (auto s = v.find("shaders"); s != v.end()) {
    check_keys(*s, {"vertex", "fragment"}, file, pointer + "/shaders");
    course.shaders = true;
    if (s->contains("vertex")) course.vertex_shader = submission_path((*s)["vertex"], file, pointer + "/shaders/vertex");
    course.fragment_shader = submission_path(required(*s, "fragment", file, pointer + "/shaders"), file,
                                             pointer + "/shaders/fragment");
  }
  if (auto i = v.find("isolate_terms"); i != v.end()) {
    if (!i->is_boolean()) fail_at(file, pointer + "/isolate_terms", "must be true or false");
    course.isolate_terms = i->get<bool>();
  }
}

double seconds_value(const json& v, const std::string& file, const std::string& pointer) {
  if (!v.is_number() || !(v.get<double>() > 0.0) || !std::isfinite(v.get<double>()))
    fail_at(file, pointer, "must be a positive number of seconds");
  return v.get<double>();
}

void parse_build(const json& v, const std::string& file, const std::string& pointer, Course& course) {
  check_keys(v, {"command", "timeout_s"}, file, pointer);
  const json& command = required(v, "command", file, pointer);
  if (!command.is_array() || command.empty())
    fail_at(file, pointer + "/command", "must be a non-empty argv list, e.g. [\"make\"]");
  for (std::size_t i = 0; i < command.size(); ++i) {
    if (!command[i].is_string() || command[i].get<std::string>().empty())
      fail_at(file, pointer + "/command/" + std::to_string(i), "must be a non-empty string");
    course.build_command.push_back(command[i].get<std::string>());
  }
  if (auto t = v.find("timeout_s"); t != v.end()) course.build_timeout_seconds = seconds_value(*t, file, pointer + "/timeout_s");
}

void flatten_reasons(const json& node, const std::string& prefix, std::vector<std::string>& lines) {
  if (!node.is_object()) return;
  if (node.contains("value") && node.contains("reason") && node["reason"].is_string()) {
    lines.push_back(prefix + ": " + node["value"].dump() + " — " + node["reason"].get<std::string>());
    return;
  }
  for (const auto& item : node.items()) flatten_reasons(item.value(), prefix.empty() ? item.key() : prefix + "." + item.key(), lines);
}

}  // namespace

std::vector<std::string> tolerance_reason_lines(const json& set) {
  std::vector<std::string> lines;
  flatten_reasons(set, "", lines);
  return lines;
}

Course parse_course(const json& block, const ToleranceSets& sets, const std::string& file) {
  const std::string p = "/course";
  check_keys(block, {"title", "submission", "build", "tolerances", "points", "partial_credit", "visibility", "timeout_s"},
             file, p);
  Course course;
  course.title = required_string(block, "title", file, p);
  if (auto s = block.find("submission"); s != block.end()) parse_submission(*s, file, p + "/submission", course);
  if (auto b = block.find("build"); b != block.end()) parse_build(*b, file, p + "/build", course);
  set_tolerances(required(block, "tolerances", file, p), sets, file, p + "/tolerances", course.defaults);
  course.defaults.points = parse_points(required(block, "points", file, p), file, p + "/points");
  if (auto c = block.find("partial_credit"); c != block.end()) {
    if (*c == "per-term") course.partial_credit = PartialCredit::per_term;
    else if (*c == "all-or-nothing") course.partial_credit = PartialCredit::all_or_nothing;
    else fail_at(file, p + "/partial_credit", "must be \"per-term\" or \"all-or-nothing\"");
  }
  if (auto v = block.find("visibility"); v != block.end())
    course.defaults.visibility = parse_visibility(*v, file, p + "/visibility");
  if (auto t = block.find("timeout_s"); t != block.end()) course.case_timeout_seconds = seconds_value(*t, file, p + "/timeout_s");
  return course;
}

bool parse_case_grading(const json* block, const Course& course, const ToleranceSets& sets, const std::string& file,
                        const std::string& pointer, CaseGrading& grading) {
  grading = course.defaults;
  if (!block) return true;
  if (block->is_boolean()) return block->get<bool>();
  check_keys(*block, {"points", "visibility", "tolerances"}, file, pointer);
  if (auto p = block->find("points"); p != block->end()) grading.points = parse_points(*p, file, pointer + "/points");
  if (auto v = block->find("visibility"); v != block->end()) grading.visibility = parse_visibility(*v, file, pointer + "/visibility");
  if (auto t = block->find("tolerances"); t != block->end()) set_tolerances(*t, sets, file, pointer + "/tolerances", grading);
  return true;
}

}  // namespace suite_json

}  // namespace adsx
