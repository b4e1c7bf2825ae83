// The accuracy study (bench/accuracy.h, bench/pareto.h): the Pareto front on hand-made
// points, the sweep on a tiny scene (rows, exact zeros, tessellation convergence) and
// the well-formedness of its CSV and JSON. Nothing here asserts a time.

#include "accuracy/accuracy.h"
#include "accuracy/pareto.h"
#include "backends/registry.h"
#include "common/scratch.h"
#include "core/error.h"
#include "exporters/common/process.h"
#include "scene/load.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace adsx {
namespace {

TEST(ParetoFront, HandMadePoints) {
  const std::vector<TimeErrorPoint> points = {
      {1.0, 10.0},  // fastest: on the front
      {2.0, 5.0},   // on the front
      {3.0, 7.0},   // dominated by (2, 5)
      {2.0, 5.0},   // equal to a front point: neither dominates, both on the front
      {4.0, 1.0},   // most accurate: on the front
      {5.0, 1.0},   // same error, slower: dominated by (4, 1)
      {NAN, 0.0},   // never on the front, never dominates
      {0.5, NAN},
  };
  const std::vector<bool> expected = {true, true, false, true, true, false, false, false};
  EXPECT_EQ(pareto_front(points), expected);
}

TEST(ParetoFront, DominanceNeedsAStrictImprovement) {
  EXPECT_TRUE(dominates({1.0, 1.0}, {1.0, 2.0}));
  EXPECT_TRUE(dominates({1.0, 1.0}, {2.0, 1.0}));
  EXPECT_FALSE(dominates({1.0, 1.0}, {1.0, 1.0}));
  EXPECT_FALSE(dominates({1.0, 3.0}, {2.0, 1.0}));  // a trade-off: neither dominates
  EXPECT_FALSE(dominates({2.0, 1.0}, {1.0, 3.0}));
}

TEST(ParetoFront, SeededRandomPointsObeyTheDefinition) {
  unsigned state = 12345u;  // fixed seed: every failure reproduces
  const auto next = [&state] {
    state = state * 1103515245u + 12345u;
    return static_cast<double>((state >> 8) % 1000) / 100.0;
  };
  std::vector<TimeErrorPoint> points(40);
  for (TimeErrorPoint& p : points) p = {next(), next()};
  const std::vector<bool> front = pareto_front(points);
  for (std::size_t i = 0; i < points.size(); ++i) {
    bool dominated = false;
    for (const TimeErrorPoint& q : points)
      dominated = dominated || (q.seconds <= points[i].seconds && q.error <= points[i].error &&
                                (q.seconds < points[i].seconds || q.error < points[i].error));
    EXPECT_EQ(front[i], !dominated) << "point " << i;
  }
}

TEST(TimingStats, MedianAndSpread) {
  const TimingStats odd = timing_stats({3.0, 1.0, 2.0});
  EXPECT_EQ(odd.median_s, 2.0);
  EXPECT_EQ(odd.min_s, 1.0);
  EXPECT_EQ(odd.max_s, 3.0);
  EXPECT_EQ(odd.runs, 3);
  EXPECT_EQ(timing_stats({4.0, 1.0, 2.0, 10.0}).median_s, 3.0);
  EXPECT_EQ(timing_stats({}).runs, 0);
}

// A small Phong torus, seen obliquely, with a highlight and a silhouette.
Scene tiny_scene(const std::string& name = "tiny") {
  return parse_scene(R"({
    "adsx": 1, "name": ")" + name + R"(",
    "image": { "width": 32, "height": 32 },
    "camera": { "eye": [0, 1.5, 4], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 45 },
    "global_ambient": [0.2, 0.2, 0.2],
    "lights": [ { "type": "positional", "position": [3, 4, 5] } ],
    "materials": { "m": { "ambient": [0.2, 0.2, 0.6], "diffuse": [0.2, 0.3, 0.8],
                          "specular": [0.7, 0.7, 0.7], "shininess": 40 } },
    "objects": [ { "type": "torus", "major_radius": 1.0, "minor_radius": 0.4, "material": "m",
                   "transform": { "rotate_deg": [30, 0, 0] } } ]
  })", "tiny.json");
}

// The ground truth's own sampling for every knob, so the reference point of a knob
// renders exactly the ground truth.
AccuracyOptions tiny_options() {
  AccuracyOptions o;
  o.width = 32;
  o.height = 32;
  o.repeats = 1;
  o.threads = 2;
  o.ground_truth_spp = 16;
  o.knob_spp = 16;
  return o;
}

const AccuracyReport& tiny_report() {
  static const AccuracyReport report = run_accuracy_study(tiny_scene(), tiny_options());
  return report;
}

const AccuracyPoint* find_point(const AccuracyReport& r, const std::string& knob,
                                const std::string& setting) {
  for (const AccuracyPoint& p : r.points)
    if (p.knob == knob && p.setting == setting) return &p;
  return nullptr;
}

TEST(AccuracySweep, ProducesTheExpectedRows) {
  const AccuracyReport& r = tiny_report();
  std::map<std::string, int> per_knob;
  for (const AccuracyPoint& p : r.points) {
    ++per_knob[p.knob];
    EXPECT_EQ(p.errors.size(), 15u) << p.knob << " " << p.setting;  // 5 components x 3 classes
    EXPECT_EQ(p.time.runs, 1);
  }
  const std::map<std::string, int> expected = {{"samples", 5},        {"tessellation", 8},
                                               {"solver", 3},         {"solver-isolated", 3},
                                               {"precision", 2},      {"specular-model", 3},
                                               {"gouraud", 6}};
  EXPECT_EQ(per_knob, expected);
  // Float's point is its own render: close to double's, not the same.
  const AccuracyPoint* d = find_point(r, "precision", "double");
  const AccuracyPoint* f = find_point(r, "precision", "float");
  ASSERT_TRUE(d && f);
  EXPECT_TRUE(d->default_setting);
  EXPECT_NE(d->find("combined", "all")->rms, f->find("combined", "all")->rms);
  EXPECT_NEAR(f->find("combined", "all")->rms, d->find("combined", "all")->rms, 1e-3);
  EXPECT_EQ(r.width, 32);
  ASSERT_NE(find_point(r, "tessellation", "512x256"), nullptr);
  ASSERT_NE(find_point(r, "samples", "64 spp"), nullptr);
  EXPECT_EQ(find_point(r, "samples", "64 spp")->samples_per_pixel, 64);
}

TEST(AccuracySweep, GroundTruthAgainstItselfIsExactlyZero) {
  const AccuracyReport& r = tiny_report();
  for (const auto& [knob, setting] : std::vector<std::pair<std::string, std::string>>{
           {"samples", "16 spp"}, {"tessellation", "analytic"}, {"solver", "robust"},
           {"specular-model", "phong n"}}) {
    const AccuracyPoint* p = find_point(r, knob, setting);
    ASSERT_NE(p, nullptr) << knob << " " << setting;
    for (const ErrorRow& e : p->errors) {
      EXPECT_EQ(e.rms, 0.0) << knob << " " << setting << " " << e.component << " " << e.pixel_class;
      EXPECT_EQ(e.max, 0.0) << knob << " " << setting << " " << e.component;
    }
  }
  // Negative controls: a different sampling, a coarse mesh and the unmatched model differ.
  EXPECT_GT(find_point(r, "samples", "1 spp")->find("combined", "all")->rms, 0.0);
  EXPECT_GT(find_point(r, "tessellation", "8x4")->find("combined", "all")->rms, 0.0);
  EXPECT_GT(find_point(r, "specular-model", "blinn n (unmatched)")->find("specular", "all")->rms,
            0.0);
}

TEST(AccuracySweep, ClassesArePopulated) {
  const ErrorRow* interior =
      find_point(tiny_report(), "samples", "1 spp")->find("combined", "interior");
  const ErrorRow* edge = find_point(tiny_report(), "samples", "1 spp")->find("combined", "edge");
  ASSERT_NE(interior, nullptr);
  ASSERT_NE(edge, nullptr);
  EXPECT_GT(interior->pixels, 0);
  EXPECT_GT(edge->pixels, 0);
}

// Would fail if the tessellation knob were ignored (every mesh point would equal the
// analytic ground truth) or applied the wrong way round.
TEST(AccuracySweep, InteriorErrorFallsWithTessellation) {
  const AccuracyReport& r = tiny_report();
  double previous = INFINITY;
  for (const char* setting : {"8x4", "16x8", "32x16", "64x32", "128x64"}) {
    const double rms = find_point(r, "tessellation", setting)->find("combined", "interior")->rms;
    EXPECT_LT(rms, previous) << setting;
    EXPECT_GT(rms, 0.0) << setting;
    previous = rms;
  }
}

TEST(AccuracySweep, MatchedBlinnIsCloserThanUnmatched) {
  const AccuracyReport& r = tiny_report();
  EXPECT_LT(find_point(r, "specular-model", "blinn 4n (matched)")->find("specular", "all")->rms,
            find_point(r, "specular-model", "blinn n (unmatched)")->find("specular", "all")->rms);
}

// A scene of meshes only: the knobs of the analytic solver do not apply and say so.
TEST(AccuracySweep, KnobsThatDoNotApplyAreSkippedWithTheReason) {
  Scene meshes = tiny_scene();
  for (TorusObject& o : meshes.objects) o.tessellation = Tessellation{16, 8};
  AccuracyOptions o = tiny_options();
  o.knobs = {"samples", "solver", "precision"};
  const AccuracyReport r = run_accuracy_study(meshes, o);
  for (const AccuracyPoint& p : r.points) EXPECT_EQ(p.knob, "samples");
  int skipped = 0;
  for (const std::string& note : r.notes) skipped += note.find("every object is a mesh") != std::string::npos;
  EXPECT_EQ(skipped, 2);
}

TEST(AccuracySweep, BadOptionsAreInputErrors) {
  AccuracyOptions o = tiny_options();
  o.knobs = {"no-such-knob"};
  EXPECT_THROW(run_accuracy_study(tiny_scene(), o), InputError);
  o = tiny_options();
  o.knob_spp = 5;
  EXPECT_THROW(run_accuracy_study(tiny_scene(), o), InputError);
  o = tiny_options();
  o.repeats = 0;
  EXPECT_THROW(run_accuracy_study(tiny_scene(), o), InputError);
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, separator)) parts.push_back(part);
  return parts;
}

TEST(AccuracyOutput, CsvHasOneWellFormedLinePerRow) {
  const AccuracyReport& r = tiny_report();
  const std::vector<std::string> lines = split(accuracy_csv(r), '\n');
  std::size_t rows = 0;
  for (const AccuracyPoint& p : r.points) rows += p.errors.size();
  ASSERT_EQ(lines.size(), rows + 1);
  EXPECT_EQ(lines[0],
            "knob,setting,spp,reference,median_s,min_s,max_s,runs,component,class,pixels,rms,max,"
            "pareto,startup_s,render_s");
  for (const std::string& line : lines) {
    std::vector<std::string> fields = split(line, ',');
    if (line.back() == ',') fields.emplace_back();  // getline drops a last empty field
    ASSERT_EQ(fields.size(), 16u) << line;
  }
  // Row order follows the points: the first row is the first point's first error.
  const std::vector<std::string> first = split(lines[1], ',');
  EXPECT_EQ(first[0], r.points[0].knob);
  EXPECT_EQ(first[8], r.points[0].errors[0].component);
  EXPECT_EQ(std::stod(first[11]), r.points[0].errors[0].rms);
  // A reference point renders in this process: no start-up, its render is its time.
  EXPECT_EQ(std::stod(first[14]), 0.0);
  EXPECT_EQ(std::stod(first[15]), r.points[0].time.median_s);
}

// A point whose renderer reports no time of its own leaves start-up and render empty
// (CSV) and null (JSON); one that does reports both, start-up = median − render.
TEST(AccuracyOutput, StartupAndRenderAreSplitWhereKnown) {
  AccuracyReport r;
  r.scene_name = "split";
  AccuracyPoint known, unknown;
  known.knob = unknown.knob = "peer";
  known.setting = "known";
  unknown.setting = "unknown";
  known.time = unknown.time = {0.75, 0.5, 1.0, 3};
  known.render_s = 0.25;
  known.errors = unknown.errors = {{"combined", "all", 10, 0.1, 0.2}};
  r.points = {known, unknown};
  EXPECT_EQ(known.startup_s(), 0.5);
  const std::vector<std::string> lines = split(accuracy_csv(r), '\n');
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[1].substr(lines[1].size() - 9), ",0.5,0.25") << lines[1];
  EXPECT_EQ(lines[2].substr(lines[2].size() - 2), ",,") << lines[2];
  const nlohmann::json j = nlohmann::json::parse(accuracy_json(r));
  EXPECT_EQ(j.at("points").at(0).at("startup_s").get<double>(), 0.5);
  EXPECT_EQ(j.at("points").at(0).at("render_s").get<double>(), 0.25);
  EXPECT_TRUE(j.at("points").at(1).at("render_s").is_null());
  EXPECT_NE(accuracy_markdown(r, "").find("| 500.0 / 250.0 |"), std::string::npos);
}

// POV-Ray as a peer: its own trace time (the term renders summed) is the render, the
// rest of the whole run its start-up; both positive, and they add up to the median.
TEST(AccuracyPeers, PovrayTimeSplitsIntoStartupAndRender) {
  if (find_executable("povray").empty()) {
    const char* v = std::getenv("ADSX_REQUIRE_RENDERERS");
    if (v && std::string(v) == "1") FAIL() << "povray not found on PATH";
    GTEST_SKIP() << "povray not found on PATH";
  }
  AccuracyOptions o = tiny_options();
  o.knobs = {"samples"};
  o.peers = {"povray"};
  o.peer_repeats = 1;
  o.scratch_directory = adsx::testing::scratch_path("accuracy-povray-split");
  const AccuracyReport r = run_accuracy_study(tiny_scene(), o);
  int povray_points = 0;
  for (const AccuracyPoint& p : r.points) {
    if (p.knob == "samples") {
      EXPECT_EQ(p.startup_s(), 0.0) << p.setting;
    }
    if (p.knob != "povray") continue;
    ++povray_points;
    ASSERT_FALSE(std::isnan(p.render_s)) << p.setting;
    EXPECT_GT(p.render_s, 0.0) << p.setting;
    EXPECT_GT(p.startup_s(), 0.0) << p.setting;
    EXPECT_DOUBLE_EQ(p.startup_s() + p.render_s, p.time.median_s) << p.setting;
  }
  EXPECT_GT(povray_points, 0);
  // One chart with every renderer: the reference's samples and POV-Ray's anti-aliasing,
  // the same measurements under the knob "renderers".
  int reference = 0, povray = 0;
  for (const AccuracyPoint& p : r.points) {
    if (p.knob != "renderers") continue;
    reference += p.setting.rfind("reference ", 0) == 0;
    povray += p.setting.rfind("povray ", 0) == 0;
    EXPECT_EQ(p.setting.find("sturm"), std::string::npos);
  }
  EXPECT_EQ(reference, 5);
  EXPECT_EQ(povray, 3);  // 1 spp, AA1 n=2, n=3
}

TEST(AccuracyOutput, JsonParsesAndMatchesThePoints) {
  AccuracyReport r = tiny_report();
  r.scene_name = "quote \" and backslash \\ and tab \t";
  r.notes.push_back("a note with \"quotes\"");
  const nlohmann::json j = nlohmann::json::parse(accuracy_json(r));
  EXPECT_EQ(j.at("scene").get<std::string>(), r.scene_name);
  ASSERT_EQ(j.at("points").size(), r.points.size());
  const nlohmann::json& p = j.at("points").at(2);
  EXPECT_EQ(p.at("knob").get<std::string>(), r.points[2].knob);
  EXPECT_EQ(p.at("setting").get<std::string>(), r.points[2].setting);
  ASSERT_EQ(p.at("errors").size(), r.points[2].errors.size());
  EXPECT_EQ(p.at("errors").at(3).at("rms").get<double>(), r.points[2].errors[3].rms);
  EXPECT_EQ(j.at("notes").back().get<std::string>(), "a note with \"quotes\"");
}

TEST(AccuracyOutput, GnuplotScriptDrawsTheFrontInTimeOrder) {
  AccuracyReport r;
  r.scene_name = "hand";
  const auto point = [](const std::string& setting, double seconds, double rms) {
    AccuracyPoint p;
    p.knob = "k";
    p.setting = setting;
    p.time = {seconds, seconds, seconds, 1};
    p.errors = {{"combined", "all", 10, rms, rms}};
    return p;
  };
  r.points = {point("slow-good", 0.004, 0.001), point("dominated", 0.003, 0.5),
              point("fast-bad", 0.001, 0.1)};
  const std::string gp = accuracy_gnuplot_script(r, "k", "r.csv", "k.png");
  EXPECT_NE(gp.find("$front << EOD\n1,0.1\n4,0.001\nEOD\n"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set logscale xy"), std::string::npos);
}

// A renderer that leaves terms out (OpenGL has no shadows) has no combined error: it
// stays off the renderers chart, with a note, while the reference is on it.
TEST(AccuracyPeers, ARendererThatLeavesTermsOutIsNotOnTheChart) {
  if (create_backend("opengl")->version().empty()) {
    const char* v = std::getenv("ADSX_REQUIRE_RENDERERS");
    if (v && std::string(v) == "1") FAIL() << "no OpenGL (adsx-gl and Mesa)";
    GTEST_SKIP() << "no OpenGL (adsx-gl and Mesa)";
  }
  Scene scene = tiny_scene("shadowed");
  scene.effects.shadows = true;
  AccuracyOptions o = tiny_options();
  o.knobs = {"samples"};
  o.peers = {"opengl"};
  o.peer_repeats = 1;
  o.scratch_directory = adsx::testing::scratch_path("accuracy-partial");
  const AccuracyReport r = run_accuracy_study(scene, o);
  int on_chart = 0;
  for (const AccuracyPoint& p : r.points)
    if (p.knob == "renderers") {
      EXPECT_EQ(p.setting.rfind("opengl", 0), std::string::npos) << p.setting;
      ++on_chart;
    }
  int notes = 0;
  for (const std::string& note : r.notes) notes += note.find("renderers: opengl") != std::string::npos;
  EXPECT_EQ(notes, 1);
  EXPECT_EQ(on_chart, 0);  // the reference alone makes no chart
}

}  // namespace
}  // namespace adsx
