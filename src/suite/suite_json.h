#pragma once
// The strict reading of suite files (suite_file.cpp, course.cpp): every error names the
// file and the JSON pointer (RFC 6901) of what is wrong. Internal to the suite module.

#include "core/error.h"

#include <nlohmann/json.hpp>

#include "suite/course.h"

#include <map>
#include <set>
#include <string>
#include <vector>

namespace adsx::suite_json {

using nlohmann::json;

[[noreturn]] inline void fail_at(const std::string& file, const std::string& pointer, const std::string& what) {
  throw InputError(file + ": " + pointer + ": " + what);
}

// Pointer tokens escape ~ and / (RFC 6901).
inline std::string token(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

// Throws for any key not in `allowed`, with the nearest allowed one as a suggestion.
void check_keys(const json& object, const std::set<std::string>& allowed, const std::string& file,
                const std::string& pointer);

inline const json& required(const json& object, const std::string& key, const std::string& file,
                            const std::string& pointer) {
  auto it = object.find(key);
  if (it == object.end()) fail_at(file, pointer, "missing \"" + key + "\"");
  return *it;
}

inline std::string required_string(const json& object, const std::string& key, const std::string& file,
                                   const std::string& pointer) {
  const json& value = required(object, key, file, pointer);
  if (!value.is_string() || value.get<std::string>().empty())
    fail_at(file, pointer + "/" + token(key), "must be a non-empty string");
  return value.get<std::string>();
}

// The tolerance sets of a suite file, with the reasons of their numbers.
struct ToleranceSets {
  std::map<std::string, ToleranceSet> sets;
  std::map<std::string, std::vector<std::string>> reasons;  // "default.fail: 5e-05 — why"
};

// "key: value — reason" for every reasoned value of a set as written in the file.
std::vector<std::string> tolerance_reason_lines(const json& set);

// The "course" block (course.cpp).
Course parse_course(const json& block, const ToleranceSets& sets, const std::string& file);
// A case's grading from its optional "grade" block (nullptr: the course's defaults);
// false when the case is not graded ("grade": false).
bool parse_case_grading(const json* block, const Course& course, const ToleranceSets& sets,
                        const std::string& file, const std::string& pointer, CaseGrading& grading);

}  // namespace adsx::suite_json
