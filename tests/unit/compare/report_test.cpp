// Reports: JSON carries every number, JUnit one testcase per comparison x component, the
// HTML page renders (headless chromium screenshot, skipped when chromium is absent).

#include "compare/compare.h"
#include "compare/report.h"
#include "synthetic.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace adsx {
namespace {

namespace fs = std::filesystem;

ComparisonRecord record_of(const std::string& scene, const Image& a, const Image& b,
                           const std::string& preset) {
  ComparisonRecord r;
  r.scene = scene;
  r.backend_a = "reference";
  r.backend_b = "faulty";
  r.path_a = scene + "/reference.exr";
  r.path_b = scene + "/faulty.exr";
  r.command = "adsx compare " + r.path_a + " " + r.path_b + " --tolerances " + preset;
  r.result = compare_images(a, b, tolerance_preset(preset));
  return r;
}

ComparisonRecord specular_fault() {
  test::TorusScene s;
  s.shininess += 1;
  return record_of("torus_phong", test::render_torus({}), test::render_torus(s), "half");
}

TEST(ReportJson, HoldsEveryComponentWithItsNumbers) {
  const ComparisonRecord rec = specular_fault();
  const auto j = nlohmann::json::parse(report_json({rec}));
  EXPECT_EQ(j["schema"], "adsx-compare-report");
  EXPECT_EQ(j["verdict"], "fail");
  ASSERT_EQ(j["comparisons"].size(), 1u);
  const auto& c = j["comparisons"][0];
  EXPECT_EQ(c["components"].size(), 5u);
  const ComponentResult& spec = *rec.result.find(Component::specular);
  for (const auto& comp : c["components"]) {
    if (comp["component"] != "specular") continue;
    EXPECT_EQ(comp["verdict"], "fail");
    EXPECT_DOUBLE_EQ(comp["judged"]["rms"].get<double>(), spec.judged.rms);
    EXPECT_EQ(comp["judged"]["max"]["x"].get<int>(), spec.judged.max.x);
    EXPECT_EQ(comp["classes"]["interior"]["pixels"].get<long>(), spec.find("interior")->pixels);
    EXPECT_TRUE(comp["classes"].contains("edge"));
    EXPECT_TRUE(comp["classes"].contains("background"));
  }
  // Identical images: PSNR is infinite, written as null, never as a bare token.
  const Image a = test::render_torus({});
  const auto same = nlohmann::json::parse(report_json({record_of("same", a, a, "exact")}));
  EXPECT_TRUE(same["comparisons"][0]["components"][0]["judged"]["psnr"].is_null());
}

TEST(ReportJunit, OneTestcasePerComponentAndFailuresCarryNumbers) {
  const std::string xml = report_junit({specular_fault()});
  std::regex testcase("<testcase ");
  EXPECT_EQ(std::distance(std::sregex_iterator(xml.begin(), xml.end(), testcase), std::sregex_iterator()), 5);
  EXPECT_NE(xml.find("tests=\"5\""), std::string::npos);
  EXPECT_NE(xml.find("name=\"specular\""), std::string::npos);
  const auto fail_at = xml.find("<failure");
  ASSERT_NE(fail_at, std::string::npos);
  EXPECT_NE(xml.find("rms", fail_at), std::string::npos);
  EXPECT_NE(xml.find("adsx compare torus_phong/reference.exr"), std::string::npos);
}

TEST(ReportTable, HasARowPerComponentAndClass) {
  const std::string table = format_table(specular_fault());
  for (const char* word : {"ambient", "diffuse", "specular", "combined", "coverage", "interior",
                           "edge", "background", "judged", "verdict: FAIL"})
    EXPECT_NE(table.find(word), std::string::npos) << word;
}

bool have_chromium() { return std::system("command -v chromium > /dev/null 2>&1") == 0; }

// The heat map: per pixel the largest difference over the component's channels, scaled
// by the largest of all, through the colour map (black at 0, pale yellow at the scale).
TEST(ReportImages, HeatMapIsTheLargestChannelDifferenceOverItsScale) {
  Image a(3, 1, canonical_channels()), b = a;
  b.at(0, 0, b.channel_index("specular.G")) = 0.25f;  // pixel 0: G differs by 0.25
  b.at(1, 0, b.channel_index("specular.R")) = -0.5f;  // pixel 1: R by 0.5, B by 0.125
  b.at(1, 0, b.channel_index("specular.B")) = 0.125f;
  b.at(2, 0, b.channel_index("diffuse.R")) = 1.0f;     // pixel 2: another term only
  EXPECT_EQ(max_abs_difference(a, b, Component::specular), (std::vector<float>{0.25f, 0.5f, 0.0f}));
  const fs::path dir = fs::temp_directory_path() / ("adsx_heat_" + std::to_string(::getpid()));
  ComparisonRecord record = record_of("heat", a, b, "exact");
  write_report_images(a, b, record, dir.string(), "");
  for (const ComponentImages& img : record.images) {
    if (img.component != Component::specular) continue;
    EXPECT_EQ(img.diff_scale, 0.5);
    const Image heat = read_any_image(img.diff_png);
    EXPECT_GT(heat.at(1, 0, 0) + heat.at(1, 0, 1), 1.5f);  // the largest: pale yellow
    EXPECT_LT(heat.at(2, 0, 0) + heat.at(2, 0, 1) + heat.at(2, 0, 2), 0.1f);  // none: black
    EXPECT_GT(heat.at(0, 0, 0), heat.at(2, 0, 0));  // half the largest: between
    EXPECT_LT(heat.at(0, 0, 1), heat.at(1, 0, 1));
  }
  fs::remove_all(dir);
}

TEST(ReportHtml, PageRendersWithImagesTableAndControls) {
  const fs::path dir = fs::temp_directory_path() / ("adsx_html_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // Two comparisons on one page, as the suite will feed them.
  test::TorusScene moved;
  moved.light_to = test::normalized({0.5, 0.5, 0.7});
  const Image good = test::render_torus({}), bad_spec = [] {
    test::TorusScene s;
    s.shininess += 1;
    return test::render_torus(s);
  }();
  std::vector<ComparisonRecord> records = {
      record_of("torus_phong", good, bad_spec, "half"),
      record_of("torus_light", good, test::render_torus(moved), "mesh")};
  write_report_images(good, bad_spec, records[0], (dir / "img").string(), "phong_");
  write_report_images(good, test::render_torus(moved), records[1], (dir / "img").string(), "light_");
  const std::string html_path = (dir / "report.html").string();
  const std::string html = report_html(records, html_path, "adsx compare (test)");
  std::ofstream(html_path) << html;
  // Structure: 2 comparisons x 5 components, each with three images, relative paths.
  std::regex group("<tbody class=\"rec\"");
  EXPECT_EQ(std::distance(std::sregex_iterator(html.begin(), html.end(), group), std::sregex_iterator()), 10);
  EXPECT_NE(html.find("<img src=\"img/phong_specular.diff.png\""), std::string::npos);
  EXPECT_NE(html.find("data-component=\"specular\""), std::string::npos);
  EXPECT_NE(html.find("id=\"f-status\""), std::string::npos);
  EXPECT_NE(html.find("data-key=\"rms\""), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos);  // no network
  EXPECT_TRUE(fs::exists(dir / "img" / "light_diffuse.a.png"));
  if (!have_chromium()) {
    fs::remove_all(dir);
    GTEST_SKIP() << "chromium not installed: the page was not rendered";
  }
  const fs::path shot = dir / "shot.png";
  const fs::path profile = dir / "profile";
  const std::string cmd =
      "chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
      "--disable-component-update --disable-sync --no-first-run --user-data-dir=" +
      profile.string() + " --screenshot=" + shot.string() + " --window-size=1200,900 file://" +
      html_path + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  ASSERT_TRUE(fs::exists(shot));
  const Image png = read_any_image(shot.string());
  EXPECT_EQ(png.width, 1200);
  // Not a single colour: count distinct pixel colours.
  std::set<std::array<float, 3>> colours;
  for (int y = 0; y < png.height; y += 3)
    for (int x = 0; x < png.width; x += 3)
      colours.insert({png.at(x, y, 0), png.at(x, y, 1), png.at(x, y, 2)});
  EXPECT_GT(colours.size(), 50u);
  if (const char* keep = std::getenv("ADSX_KEEP_SCREENSHOT")) fs::copy_file(shot, keep, fs::copy_options::overwrite_existing);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace adsx
