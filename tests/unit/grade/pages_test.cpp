// What adsx grade writes (grade/pages.h, grade.h): Gradescope's fields, hidden cases kept
// hidden, the gradebook's quoting, grade.json's round trip, nothing written once
// interrupted.

#include "grade/pages.h"

#include "common/scratch.h"
#include "core/error.h"
#include "core/files.h"
#include "image/image.h"

#include <nlohmann/json.hpp>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <iterator>

namespace adsx {
namespace {

namespace fs = std::filesystem;

CaseScore case_score(const std::string& name, double points, double max, Visibility v) {
  CaseScore s;
  s.name = name;
  s.points = points;
  s.max_points = max;
  s.passed = points == max;
  s.visibility = v;
  s.outcome = "ok";
  s.terms = {{Component::specular, points == max ? 2.0 : 0.0, 2.0, points == max ? "pass" : "fail", "0.41 beyond 2 code values"}};
  s.diagnosed = points == max ? std::vector<std::string>{} : std::vector<std::string>{"no-renormalise"};
  s.diagnosis = points == max ? "" : "interpolated normal not renormalised (dimmer, wider highlights)";
  s.tolerance_name = "t8";
  s.tolerance_reasons = {"default.code_values: 2 — sRGB rounding"};
  s.images = {"cases/units/" + name + ".s/combined.a.png", "cases/units/" + name + ".s/combined.b.png",
              "cases/units/" + name + ".s/combined.diff.png", 0.25, ""};
  return s;
}

SubmissionResult submission() {
  SubmissionResult r;
  r.id = "=alice,1";
  r.outcome = SubmissionOutcome::graded;
  r.cases = {case_score("blinn-phong", 4, 6, Visibility::visible), case_score("secret-scene", 0, 3, Visibility::hidden),
             case_score("backlit", 6, 6, Visibility::after_due_date)};
  for (const CaseScore& s : r.cases) r.points += s.points, r.max_points += s.max_points;
  r.seconds = 2.5;
  return r;
}

SuiteFile course() {
  SuiteFile s;
  s.is_course = true;
  s.course.title = "A3 <lighting>";
  return s;
}

TEST(GradePages, GradescopeResultsHaveTheSpecsFields) {
  const nlohmann::json j = nlohmann::json::parse(gradescope_results_json(course(), submission()));
  EXPECT_DOUBLE_EQ(j.at("score").get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(j.at("execution_time").get<double>(), 2.5);
  EXPECT_EQ(j.at("stdout_visibility"), "hidden");
  ASSERT_EQ(j.at("tests").size(), 3u);
  const auto& t = j["tests"];
  EXPECT_EQ(t[0]["name"], "blinn-phong");
  EXPECT_DOUBLE_EQ(t[0]["score"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(t[0]["max_score"].get<double>(), 6.0);
  EXPECT_EQ(t[0]["status"], "failed");
  EXPECT_EQ(t[2]["status"], "passed");
  EXPECT_EQ(t[1]["visibility"], "hidden");
  EXPECT_EQ(t[2]["visibility"], "after_due_date");
  EXPECT_NE(t[0]["output"].get<std::string>().find("interpolated normal not renormalised"), std::string::npos);
  EXPECT_NE(t[0]["output"].get<std::string>().find("sRGB rounding"), std::string::npos);
}

TEST(GradePages, FeedbackShowsAHiddenCasesPointsOnly) {
  const std::string html = feedback_html(course(), submission());
  EXPECT_NE(html.find("A3 &lt;lighting&gt;"), std::string::npos);  // escaped
  EXPECT_NE(html.find("cases/units/blinn-phong.s/combined.b.png"), std::string::npos);
  EXPECT_NE(html.find("interpolated normal not renormalised"), std::string::npos);
  // The hidden case: its heading and points, nothing of its images, terms or diagnosis.
  EXPECT_NE(html.find("secret-scene — 0 of 3 points"), std::string::npos);
  EXPECT_EQ(html.find("secret-scene.s/"), std::string::npos);
  const std::size_t hidden = html.find("<h2 id=\"secret-scene\"");
  const std::size_t next = html.find("<h2", hidden + 1);
  ASSERT_NE(hidden, std::string::npos);
  const std::string section = html.substr(hidden, next - hidden);
  EXPECT_EQ(section.find("<table"), std::string::npos) << section;
  EXPECT_EQ(section.find("renormalised"), std::string::npos) << section;
}

TEST(GradePages, GradebookQuotesAndDefusesFormulas) {
  ClassResult c;
  SuiteCase a, b;
  a.name = "blinn-phong";
  b.name = "backlit";
  c.cases = {&a, &b};
  SubmissionResult r = submission();
  r.message = "said \"hi\"";
  c.submissions = {r};
  const std::string csv = gradebook_csv(c);
  EXPECT_EQ(csv, "id,total,max,blinn-phong,backlit,outcome,message\n"
                 "\"'=alice,1\",10,15,4,6,graded,\"said \"\"hi\"\"\"\n");
}

TEST(GradePages, GradeJsonRoundTripsAndChecksItsFingerprint) {
  const std::string path = testing::fresh_dir("grade-json") + "/grade.json";
  const SubmissionResult r = submission();
  write_file_atomic(path, submission_to_json(r, "abc"));
  SubmissionResult back;
  EXPECT_FALSE(submission_from_json(path, "abd", back));  // the course or a file changed: graded again
  ASSERT_TRUE(submission_from_json(path, "abc", back));
  EXPECT_EQ(submission_to_json(back, "abc"), submission_to_json(r, "abc"));
  write_file_atomic(path, "{\"adsx_grade\": 1, \"fingerprint\": \"abc\"");  // torn
  EXPECT_FALSE(submission_from_json(path, "abc", back));
  // adsx's own failure is not kept: --resume grades that submission again.
  SubmissionResult failed = submission();
  failed.outcome = SubmissionOutcome::error;
  write_file_atomic(path, submission_to_json(failed, "abc"));
  EXPECT_FALSE(submission_from_json(path, "abc", back));
  failed.outcome = SubmissionOutcome::build_failed;  // the student's: kept
  write_file_atomic(path, submission_to_json(failed, "abc"));
  EXPECT_TRUE(submission_from_json(path, "abc", back));
}

// After the interrupt handler's mark (core/files.h) nothing is renamed into place: the
// old file stays, no temporary is left. In a child process: the mark is for good.
TEST(GradePages, NothingIsWrittenOnceInterrupted) {
  const std::string dir = testing::fresh_dir("interrupted");
  write_file_atomic(dir + "/grade.json", "old");
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        mark_interrupted();
        try {
          write_file_atomic(dir + "/grade.json", "new");
        } catch (const InputError& e) {
          ::_exit(std::string(e.what()).find("not written: adsx was interrupted") != std::string::npos ? 0 : 2);
        }
        ::_exit(1);
      },
      ::testing::ExitedWithCode(0), "");
  EXPECT_EQ(read_text_file(dir + "/grade.json"), "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

}  // namespace
}  // namespace adsx
