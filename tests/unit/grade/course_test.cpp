// The course block of a suite file (suite/course.h): what parses, and every error names
// the file, the pointer and what was expected.

#include "suite/suite.h"

#include <gtest/gtest.h>

#include <string>

namespace adsx {
namespace {

// A course with one tolerance set; `course` and `cases` are spliced in as JSON.
std::string course_file(const std::string& course, const std::string& cases) {
  return R"({"adsx_suite": 1,
    "tolerance_sets": {"t8": {"base": {"value": "mesh", "reason": "the same triangles"},
                              "default": {"code_values": {"value": 2, "reason": "sRGB rounding, twice"}}},
                       "exact": {"base": {"value": "exact", "reason": "bits"}}},
    "course": )" + course + R"(, "cases": )" + cases + "}";
}

const std::string basic = R"({"title": "A3", "tolerances": "t8", "points": {"ambient": 1, "diffuse": 2, "specular": 2, "coverage": 1}})";

std::string error_of(const std::string& text) {
  try {
    parse_suite(text, "/c/golden/suite.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Course, DefaultsAndOverrides) {
  const SuiteFile s = parse_suite(
      course_file(basic, R"([{"scene": "scenes/a.json"},
                             {"scene": "scenes/b.json", "grade": {"points": 4, "visibility": "hidden", "tolerances": "exact"}},
                             {"scene": "scenes/c.json", "grade": false}])"),
      "/c/golden/suite.json");
  ASSERT_TRUE(s.is_course);
  EXPECT_EQ(s.course.title, "A3");
  EXPECT_EQ(s.course.backend_file, "backend.json");
  EXPECT_TRUE(s.course.isolate_terms);
  EXPECT_EQ(s.course.partial_credit, PartialCredit::per_term);
  ASSERT_EQ(s.cases.size(), 3u);
  const SuiteCase& a = s.cases[0];
  EXPECT_TRUE(a.graded);
  EXPECT_TRUE(a.backends.empty());
  EXPECT_FALSE(a.grading.points.whole);
  EXPECT_DOUBLE_EQ(a.grading.points.max(), 6.0);
  EXPECT_EQ(a.grading.points.graded(),
            (std::vector<Component>{Component::ambient, Component::diffuse, Component::specular, Component::coverage}));
  EXPECT_EQ(a.grading.tolerance_name, "t8");
  // The numbers of the set with their reasons, for the student's page.
  ASSERT_EQ(a.grading.tolerance_reasons.size(), 2u);
  EXPECT_EQ(a.grading.tolerance_reasons[1], "default.code_values: 2 — sRGB rounding, twice");
  const SuiteCase& b = s.cases[1];
  EXPECT_TRUE(b.grading.points.whole);
  EXPECT_DOUBLE_EQ(b.grading.points.max(), 4.0);
  EXPECT_EQ(b.grading.visibility, Visibility::hidden);
  EXPECT_EQ(b.grading.tolerance_name, "exact");
  EXPECT_FALSE(s.cases[2].graded);
}

TEST(Course, SubmissionBuildAndCredit) {
  const SuiteFile s = parse_suite(
      course_file(R"({"title": "A3", "tolerances": "t8", "points": 3, "partial_credit": "all-or-nothing",
                      "submission": {"shaders": {"vertex": "ads.vert", "fragment": "src/ads.frag"}, "isolate_terms": false},
                      "build": {"command": ["make", "-s"], "timeout_s": 30}, "timeout_s": 20, "visibility": "after_due_date"})",
                  R"([{"scene": "scenes/a.json"}])"),
      "/c/golden/suite.json");
  EXPECT_TRUE(s.course.shaders);
  EXPECT_EQ(s.course.vertex_shader, "ads.vert");
  EXPECT_EQ(s.course.fragment_shader, "src/ads.frag");
  EXPECT_FALSE(s.course.isolate_terms);
  EXPECT_EQ(s.course.build_command, (std::vector<std::string>{"make", "-s"}));
  EXPECT_DOUBLE_EQ(s.course.build_timeout_seconds, 30.0);
  EXPECT_DOUBLE_EQ(s.course.case_timeout_seconds, 20.0);
  EXPECT_EQ(s.course.partial_credit, PartialCredit::all_or_nothing);
  EXPECT_EQ(s.cases[0].grading.visibility, Visibility::after_due_date);
}

TEST(Course, ErrorsNameTheFileThePointerAndWhatWasExpected) {
  const std::string one = R"([{"scene": "scenes/a.json"}])";
  auto expect_error = [&](const std::string& course, const std::string& cases, const std::string& part) {
    const std::string e = error_of(course_file(course, cases));
    EXPECT_NE(e.find("/c/golden/suite.json: "), std::string::npos) << e;
    EXPECT_NE(e.find(part), std::string::npos) << "expected \"" << part << "\" in: " << e;
  };
  expect_error(R"({"title": "A3", "tolerances": "t8", "points": 1, "pionts": 2})", one, "/course/pionts: unknown key");
  expect_error(R"({"title": "A3", "tolerances": "t9", "points": 1})", one, "/course/tolerances: no tolerance set \"t9\"");
  expect_error(R"({"title": "A3", "tolerances": "t8"})", one, "/course: missing \"points\"");
  expect_error(R"({"title": "A3", "tolerances": "t8", "points": {"ambeint": 1}})", one, "ambeint");
  expect_error(R"({"title": "A3", "tolerances": "t8", "points": -1})", one, "/course/points: must be a non-negative number");
  expect_error(R"({"title": "A3", "tolerances": "t8", "points": 1, "visibility": "secret"})", one,
               "/course/visibility: must be \"visible\", \"hidden\", \"after_due_date\" or \"after_published\"");
  expect_error(R"({"title": "A3", "tolerances": "t8", "points": 1, "submission": {"backend_file": "../other/b.json"}})", one,
               "/course/submission/backend_file: must be a path inside the submission's folder");
  expect_error(R"({"title": "A3", "tolerances": "t8", "points": 1, "build": {"command": []}})", one,
               "/course/build/command: must be a non-empty argv list");
  expect_error(R"({"title": "A3", "tolerances": "t8", "points": 1, "partial_credit": "some"})", one,
               "/course/partial_credit: must be \"per-term\" or \"all-or-nothing\"");
  expect_error(basic, R"([{"scene": "scenes/a.json", "grade": {"visibility": "hidden", "weight": 2}}])",
               "/cases/0/grade/weight: unknown key");
  // A suite without a course block takes no "grade" in its cases.
  EXPECT_NE(error_of(R"({"adsx_suite": 1, "cases": [{"scene": "a.json", "backends": {"reference": {"tolerances": "exact", "expect": "pass"}}, "grade": {}}]})")
                .find("/cases/0/grade: unknown key"),
            std::string::npos);
}

}  // namespace
}  // namespace adsx
