// The examples of docs/own-renderer.md, run through adsx: the example ray tracer and the
// textbook-convention shaders pass; their planted mistakes fail on the right term, and
// the attribution and the highlight check say what is wrong.

#include "backends/registry.h"
#include "common/scratch.h"
#include "compare/compare.h"
#include "compare/report.h"
#include "diagnosis/diagnose.h"
#include "render/renderer.h"
#include "scene/load.h"
#include "suite/diagnose.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace adsx {
namespace {

// A comparison record of the reference against backend `b` on `scene`, for its table.
ComparisonRecord record_of(const std::string& scene, const std::string& b, const ComparisonResult& result) {
  ComparisonRecord r;
  r.scene = scene;
  r.backend_a = "reference";
  r.backend_b = b;
  r.result = result;
  return r;
}

const std::string source = ADSX_SOURCE_DIR;

// The suite's tolerance sets (golden/suite.json gives every number's reason).
ToleranceSet float_set() {
  ToleranceSet t = tolerance_preset("mesh");
  for (Component c : all_components()) {
    t[c].fail_percent = 0.05;
    t[c].edge = EdgePolicy::ignore;
  }
  t.geometry.max_pixels = 16;
  return t;
}

// The example tracer's backend file, pointing at this build's tracer.
std::string tracer_file(const std::string& name, const std::string& bug = "", const std::string& output = "png",
                        bool isolate = true) {
  const std::string dir = adsx::testing::fresh_dir("tracer-" + name);
  const std::string path = dir + "/" + name + ".json";
  std::ofstream(path) << R"({ "adsx_backend": 1, "name": ")" << name << R"(", "command": [")" << ADSX_EXAMPLE_TRACER
                      << R"(", "{scene}", "{mesh}", "{out}")" << (bug.empty() ? "" : R"(, "--bug", ")" + bug + "\"")
                      << R"(], "input": "obj", "output": ")" << output << R"(", "terms": "combined", "isolate_terms": )"
                      << (isolate ? "true" : "false") << " }";
  return path;
}

struct Judged {
  ComparisonResult result;
  std::string table;  // what adsx compare prints
};

Judged judge(const std::string& backend_file, const std::string& scene_name, bool diagnose = true) {
  const Scene scene = load_scene(source + "/golden/scenes/" + scene_name + ".json");
  const std::unique_ptr<Backend> b = create_backend(backend_file);
  const BackendRun run = b->render({scene}, adsx::testing::fresh_dir("run-" + b->name() + "-" + scene_name)).at(0);
  EXPECT_EQ(run.outcome, RunOutcome::ok) << run.message;
  const Scene compared = b->reference_scene(scene);
  const Image reference = render(compared);
  CompareOptions o;
  o.components.clear();
  for (Component c : all_components())
    if (run.terms.renders(c)) o.components.push_back(c);
  Judged j;
  j.result = compare_images(reference, run.image, float_set(), o);
  if (diagnose && highlight_check_applies(j.result)) {  // as the suite does
    const HighlightCheck h = check_highlight(compared, reference, run.image, j.result.attribution);
    if (h.present) j.result.notes.push_back(h.line);
  }
  j.table = format_table(record_of(scene_name, b->name(), j.result));
  return j;
}

std::vector<Component> failing(const ComparisonResult& r) {
  std::vector<Component> out;
  for (const ComponentResult& c : r.components)
    if (c.verdict == Verdict::fail) out.push_back(c.component);
  return out;
}

using C = Component;

TEST(ExampleTracer, PassesThroughAnEightBitPngWithIsolatedTerms) {
  for (const char* scene : {"phong-positional", "spot-attenuation", "two-lights-coloured", "backlit"}) {
    const Judged j = judge(tracer_file("tracer"), scene);
    EXPECT_NE(j.result.verdict, Verdict::fail) << scene << "\n" << j.table;
    EXPECT_EQ(j.result.domain, "srgb8") << "judged in its code values";
    EXPECT_EQ(j.result.components.size(), 5u) << "every term, from the isolated runs";
    EXPECT_EQ(j.table.find("highlight:"), std::string::npos) << "a pass is not diagnosed\n" << j.table;
  }
}

// Each planted mistake fails on its term ("fail <term>: ..." in the table), and the
// attribution says by how much.
TEST(ExampleTracer, PlantedMistakesFailOnTheRightTerm) {
  struct Bug {
    const char* name;
    const char* scene;
    std::vector<Component> fails;
    int term;  // the attribution's gain that shows it (-1: none), and its value
    double gain;
  };
  const std::vector<Bug> bugs = {
      {"no-ambient", "phong-positional", {C::ambient, C::combined}, 0, 0.0},
      {"half-specular", "phong-positional", {C::specular, C::combined}, 2, 0.5},
      {"diffuse-gain", "phong-positional", {C::diffuse, C::combined}, 1, 1.03},
      {"blinn-for-phong", "phong-positional", {C::specular, C::combined}, -1, 0.0},
      {"no-attenuation", "spot-attenuation", {C::diffuse, C::specular, C::combined}, -1, 0.0},
      {"no-spot", "spot-attenuation", {C::diffuse, C::specular, C::combined}, -1, 0.0},
  };
  for (const Bug& bug : bugs) {
    const Judged j = judge(tracer_file(std::string("tracer-") + bug.name, bug.name), bug.scene);
    EXPECT_EQ(failing(j.result), bug.fails) << bug.name << "\n" << j.table;
    for (C c : bug.fails)
      EXPECT_NE(j.table.find(std::string("fail ") + component_name(c) + ": "), std::string::npos) << bug.name;
    if (bug.term >= 0) {
      ASSERT_TRUE(j.result.attribution.present) << bug.name;
      EXPECT_NEAR(j.result.attribution.gain[bug.term], bug.gain, 0.02) << bug.name << ": " << j.result.attribution.line();
    }
  }
  // The wrong highlight model is named by the highlight check, with its exponent; the
  // right one at half strength is the scene's own at ×0.50.
  const Judged blinn = judge(tracer_file("tracer-blinn", "blinn-for-phong"), "phong-positional");
  EXPECT_NE(blinn.table.find("highlight: looks like Blinn–Phong with n ≈ 40 (strength ×1.00, residual "), std::string::npos)
      << blinn.table;
  const Judged half = judge(tracer_file("tracer-half", "half-specular"), "phong-positional");
  EXPECT_NE(half.table.find("highlight: Phong with n ≈ 40 (strength ×0.50, residual "), std::string::npos) << half.table;
  EXPECT_NE(half.table.find("specular ×0.50±0.00 ("), std::string::npos) << half.table;
  // Each term on its own channel: the mistake in ambient leaves the other gains at 1.00.
  const Judged ambient = judge(tracer_file("tracer-ambient", "no-ambient"), "phong-positional");
  EXPECT_NE(ambient.table.find("attribution: ambient ×0.00±0.00, diffuse ×1.00±0.01, specular ×1.00±0.01 (each term on "
                               "its own channel"),
            std::string::npos)
      << ambient.table;
}

// The tracer casts no shadow rays: on a scene with shadows it refuses (the protocol of
// docs/own-renderer.md), so the lit terms are not expressible with its reason, and the
// ambient term, drawn alone, is still judged and passes. Without isolation the whole
// scene is not expressible.
TEST(ExampleTracer, RefusesShadowsAsNotExpressible) {
  const Scene scene = load_scene(source + "/golden/scenes/interlocked-shadows.json");
  const std::unique_ptr<Backend> b = create_backend(tracer_file("tracer-shadows"));
  const BackendRun run = b->render({scene}, adsx::testing::fresh_dir("run-tracer-shadows")).at(0);
  ASSERT_EQ(run.outcome, RunOutcome::ok) << run.message;
  EXPECT_EQ(run.terms.absent(), (std::vector<C>{C::diffuse, C::specular, C::combined}));
  EXPECT_NE(run.terms[C::specular].reason.find("adsx-tracer casts no shadow rays"), std::string::npos)
      << run.terms[C::specular].reason;
  const Image reference = render(b->reference_scene(scene));
  CompareOptions o;
  o.components = {C::ambient, C::coverage};
  const ComparisonResult r = compare_images(reference, run.image, float_set(), o);
  EXPECT_NE(r.verdict, Verdict::fail) << format_table(record_of("interlocked-shadows", b->name(), r));
  const std::unique_ptr<Backend> whole = create_backend(tracer_file("tracer-shadows-whole", "", "png", false));
  const BackendRun refused = whole->render({scene}, adsx::testing::fresh_dir("run-tracer-shadows-whole")).at(0);
  EXPECT_EQ(refused.outcome, RunOutcome::not_expressible) << refused.message;
  EXPECT_EQ(refused.message, "adsx-tracer casts no shadow rays (the scene asks for shadows)");
}

// One combined float image (a PFM, no alpha, no term channels): the attribution alone
// finds a highlight at half strength.
TEST(ExampleTracer, AttributionFromOneCombinedFloatImage) {
  const Judged ok = judge(tracer_file("tracer-float", "", "pfm", false), "phong-positional");
  EXPECT_NE(ok.result.verdict, Verdict::fail) << ok.table;
  EXPECT_EQ(ok.result.find(C::coverage), nullptr) << "no alpha: coverage not judged";
  const Judged half = judge(tracer_file("tracer-float-half", "half-specular", "pfm", false), "phong-positional");
  ASSERT_TRUE(half.result.attribution.present) << half.table;
  const Attribution& a = half.result.attribution;
  EXPECT_NEAR(a.gain[2], 0.50, 0.05) << a.line();
  EXPECT_NEAR(a.gain[0], 1.00, 0.02) << a.line();
  EXPECT_NEAR(a.gain[1], 1.00, 0.02) << a.line();
  EXPECT_NE(half.table.find("attribution: ambient ×1.00±0.00, diffuse ×1.00±0.00, specular ×0.50±0.00 (fitted to the "
                            "combined image"),
            std::string::npos)
      << half.table;
  EXPECT_EQ(failing(half.result), (std::vector<C>{C::combined}));
}

bool gl_available() {
  static const bool available = !create_backend("opengl")->version().empty();
  return available;
}

#define ADSX_NEED_GL()                                                                    \
  do {                                                                                    \
    if (!gl_available()) {                                                                \
      const char* v = std::getenv("ADSX_REQUIRE_RENDERERS");                              \
      if (v && std::string(v) == "1") FAIL() << "adsx-gl cannot get an OpenGL 4.5 context"; \
      GTEST_SKIP() << "adsx-gl cannot get an OpenGL 4.5 context";                         \
    }                                                                                     \
  } while (0)

TEST(TextbookShaders, ConformAtTheOpenglTolerance) {
  ADSX_NEED_GL();
  const std::string shaders = source + "/examples/shaders/";
  for (const auto& [file, scene] : {std::pair{"phong.json", "phong-positional"}, std::pair{"phong.json", "backlit"},
                                    std::pair{"blinn-phong.json", "blinn-phong"},
                                    std::pair{"gouraud.json", "gouraud-textbook"}}) {
    const Judged j = judge(shaders + file, scene);
    EXPECT_NE(j.result.verdict, Verdict::fail) << file << " on " << scene << "\n" << j.table;
  }
}

TEST(TextbookShaders, CommonMistakesFail) {
  ADSX_NEED_GL();
  const std::string mistakes = source + "/examples/shaders/mistakes/";
  struct Mistake {
    const char* file;
    const char* scene;
    std::vector<Component> fails;
  };
  for (const Mistake& m : {Mistake{"no-renormalise.json", "phong-positional", {C::diffuse, C::specular, C::combined}},
                           Mistake{"reflect-sign.json", "phong-positional", {C::specular, C::combined}},
                           Mistake{"ungated-specular.json", "backlit", {C::specular, C::combined}},
                           Mistake{"viewer-at-infinity-gouraud.json", "gouraud-textbook", {C::diffuse, C::specular, C::combined}}}) {
    const Judged j = judge(mistakes + m.file, m.scene);
    EXPECT_EQ(failing(j.result), m.fails) << m.file << "\n" << j.table;
    // The interpolated normal not renormalised changes the highlight's shape: no model
    // explains it (it used to read "looks like Blinn–Phong with n ≈ 156").
    if (std::string(m.file) == "no-renormalise.json") {
      EXPECT_NE(j.table.find("highlight: no highlight model explains B (best: "), std::string::npos) << j.table;
      EXPECT_NE(j.table.find("(its shape differs: the fit leaves "), std::string::npos) << j.table;
    }
  }
  // A shader that does not compile is the user's input: invalid input, with file and line.
  const std::string dir = adsx::testing::fresh_dir("bad-shader");
  std::ofstream(dir + "/bad.frag") << "#version 430\nout vec4 c;\nvoid main() { c = undeclared; }\n";
  std::ofstream(dir + "/bad.json") << R"({ "adsx_backend": 1, "name": "bad", "backend": "opengl", "shaders": { "vertex": ")"
                                   << source << R"(/examples/shaders/textbook.vert", "fragment": "bad.frag" } })";
  const Scene scene = load_scene(source + "/golden/scenes/phong-positional.json");
  const BackendRun run = create_backend(dir + "/bad.json")->render({scene}, adsx::testing::fresh_dir("bad-run")).at(0);
  EXPECT_EQ(run.outcome, RunOutcome::invalid_input) << run.message;
  EXPECT_NE(run.message.find(dir + "/bad.frag:3:"), std::string::npos) << run.message;
  EXPECT_NE(run.message.find("undeclared"), std::string::npos) << run.message;
}

// What the textbook convention carries: one positional light; the rest is named.
TEST(TextbookShaders, ScenesBeyondTheConventionAreNotExpressible) {
  const std::unique_ptr<Backend> b = create_backend(source + "/examples/shaders/phong.json");
  const TermSupport spot = b->expressibility(load_scene(source + "/golden/scenes/spot-attenuation.json"));
  EXPECT_EQ(spot.absent(), (std::vector<C>{C::diffuse, C::specular, C::combined}));
  EXPECT_NE(spot[C::diffuse].reason.find("a spot light"), std::string::npos) << spot[C::diffuse].reason;
  const TermSupport two = b->expressibility(load_scene(source + "/golden/scenes/two-lights-coloured.json"));
  EXPECT_NE(two[C::specular].reason.find("2 lights"), std::string::npos) << two[C::specular].reason;
  EXPECT_TRUE(b->expressibility(load_scene(source + "/golden/scenes/phong-positional.json")).absent().empty());
}


// ---- The textbook's chapter-7 shaders as printed (examples/shaders/chapter7) ---------

// Every golden scene lit per pixel, with `conventions` (none: adsx's default), each
// with the chapter-7 shader of its highlight form, rendered by the opengl backend in
// one batch per shader and compared as the suite does; the failing ones diagnosed.
struct BookRun {
  std::string scene;
  Judged judged;
  TermSupport terms;
  std::string diagnosis;  // the line, for a failing comparison
  std::vector<std::string> named;
};

std::vector<BookRun> run_book_shaders(const std::vector<std::string>& scene_names, const char* conventions,
                                      const std::string& phong = "chapter7/phong.json",
                                      const std::string& blinn = "chapter7/blinn-phong.json") {
  std::vector<BookRun> out;
  for (const std::string& file : {phong, blinn}) {
    std::vector<Scene> scenes;
    for (const std::string& name : scene_names) {
      Scene scene = load_scene(source + "/golden/scenes/" + name + ".json");
      const bool blinn_scene = scene.specular_model == SpecularModel::blinn_phong;
      if (scene.interpolation == Interpolation::gouraud || blinn_scene != (file == blinn)) continue;
      if (conventions) {
        strict::Problems p;
        read_conventions(nlohmann::json(conventions), "", p, scene.conventions);
      }
      scenes.push_back(scene);
    }
    if (scenes.empty()) continue;
    const std::unique_ptr<Backend> b = create_backend(source + "/examples/shaders/" + file);
    const std::vector<BackendRun> runs = b->render(scenes, adsx::testing::fresh_dir("book-" + b->name()));
    for (std::size_t i = 0; i < scenes.size(); ++i) {
      EXPECT_EQ(runs[i].outcome, RunOutcome::ok) << scenes[i].name << ": " << runs[i].message;
      if (runs[i].outcome != RunOutcome::ok) continue;
      const Scene compared = b->reference_scene(scenes[i]);
      const Image reference = render(compared);
      CompareOptions o;
      o.components.clear();
      for (Component c : all_components())
        if (runs[i].terms.renders(c)) o.components.push_back(c);
      BookRun r;
      r.scene = scenes[i].name;
      r.terms = runs[i].terms;
      r.judged.result = compare_images(reference, runs[i].image, float_set(), o);
      r.judged.table = format_table(record_of(r.scene, b->name(), r.judged.result));
      if (r.judged.result.verdict == Verdict::fail) {
        DiagnoseOptions d;
        d.components = o.components;
        const Diagnosis diagnosis = diagnose(compared, reference, runs[i].image, float_set(), d);
        r.diagnosis = diagnosis.line;
        if (diagnosis.outcome == DiagnosisOutcome::named) r.named = diagnosis.ranked.front().mistakes;
      }
      out.push_back(std::move(r));
    }
  }
  return out;
}

std::vector<std::string> golden_scene_names() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(source + "/golden/scenes"))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

// The acceptance of docs/model.md's "textbook" profile: the book's printed equations
// pass under it on every golden scene lit per pixel, on every term the textbook's
// shader convention can express there (one positional light without attenuation).
TEST(BookShaders, PassUnderTheTextbookProfile) {
  ADSX_NEED_GL();
  const std::vector<BookRun> runs = run_book_shaders(golden_scene_names(), "textbook");
  int lit = 0;
  for (const BookRun& r : runs) {
    EXPECT_NE(r.judged.result.verdict, Verdict::fail) << r.scene << ": " << r.diagnosis << "\n" << r.judged.table;
    lit += r.terms.renders(C::specular);
  }
  EXPECT_GE(runs.size(), 25u);
  EXPECT_GE(lit, 14) << "scenes whose highlight the book's shaders draw";
}

// Under adsx's default conventions the same shaders fail where a light is behind the
// surface, the camera sees back faces, or the highlight is Blinn–Phong; the diagnosis
// names the book's choices, each as a convention of the textbook profile.
TEST(BookShaders, FailTheDefaultConventionsAndTheDiagnosisSaysTheyAreConventions) {
  ADSX_NEED_GL();
  const std::vector<std::string> scenes = {"backlit", "diagnostic-backlit-grazing", "diagnostic-inside-tube",
                                           "camera-inside-tube", "blinn-phong", "diagnostic-rotated-camera"};
  const std::vector<BookRun> runs = run_book_shaders(scenes, nullptr);
  ASSERT_EQ(runs.size(), scenes.size());
  for (const BookRun& r : runs) {
    EXPECT_EQ(r.judged.result.verdict, Verdict::fail) << r.scene << "\n" << r.judged.table;
    if (r.scene == "camera-inside-tube") {
      // The light is inside the tube too, behind every outward normal: no diffuse, and
      // the ungated highlight of −N is the gated one of N (R = 2(N·L)N − L is the same).
      // The book's image is exactly "no diffuse term", the simpler explanation, named.
      EXPECT_NE(r.diagnosis.find("diagnosis: likely \"diffuse term ×0.00\""), std::string::npos) << r.diagnosis;
      continue;
    }
    ASSERT_FALSE(r.named.empty()) << r.scene << ": " << r.diagnosis;
    for (const std::string& id : r.named) {
      const ConventionProfile& textbook = convention_profiles().front();
      EXPECT_NE(std::find_if(textbook.ids.begin(), textbook.ids.end(), [&](const char* x) { return id == x; }),
                textbook.ids.end())
          << r.scene << ": " << r.diagnosis;
    }
    // ("… of the "textbook" profile", or of both profiles for the one-sided normal alone.)
    EXPECT_NE(r.diagnosis.find(" of the \"textbook\""), std::string::npos) << r.diagnosis;
    EXPECT_NE(r.diagnosis.find("with \"conventions\": \"textbook\""), std::string::npos) << r.diagnosis;
  }
}

// The negative control: the book's Phong shader with one more mistake (N·L < 0 not
// clamped in the diffuse term) fails under the textbook profile too, and is named.
TEST(BookShaders, OneMoreMistakeFailsUnderTheTextbookProfile) {
  ADSX_NEED_GL();
  const std::vector<BookRun> runs = run_book_shaders({"backlit", "diagnostic-backlit-grazing"}, "textbook",
                                                     "chapter7/mistakes/diffuse-not-clamped.json");
  ASSERT_EQ(runs.size(), 2u);
  for (const BookRun& r : runs) {
    EXPECT_EQ(r.judged.result.verdict, Verdict::fail) << r.scene << "\n" << r.judged.table;
    EXPECT_EQ(r.named, std::vector<std::string>{"diffuse-not-clamped"}) << r.scene << ": " << r.diagnosis;
  }
}

}  // namespace
}  // namespace adsx
