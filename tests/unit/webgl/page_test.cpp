// The webgl page without a browser: the GLSL ES programs, the page's text, the results
// read from the page's download, and the backend's expressibility and refusals.

#include "backends/registry.h"
#include "core/error.h"
#include "exporters/opengl/shaders.h"
#include "exporters/webgl/page.h"
#include "exporters/webgl/textbook.h"
#include "gl_test_util.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <map>

#include <nlohmann/json.hpp>

namespace adsx {
namespace {

TEST(WebglPage, AdsxProgramsBecomeGlslEsByTheirFirstLine) {
  const std::string fragment = glsl_fragment_shader(GlslOptions{});
  const std::string es = glsl_es(fragment);
  EXPECT_EQ(es.rfind("#version 300 es\nprecision highp float;\nprecision highp int;\n", 0), 0u) << es.substr(0, 80);
  EXPECT_EQ(es.find("#version 450"), std::string::npos);
  // Everything after the first line is the desktop program's text.
  EXPECT_EQ(es.substr(es.find('\n', es.find("int;")) + 1), fragment.substr(fragment.find('\n') + 1));
  EXPECT_EQ(glsl_es("#version 300 es\nvoid main() {}\n"), "#version 300 es\nvoid main() {}\n") << "a user's, as given";
}

TEST(WebglPage, ThePageCarriesItsJobsInsideOneScriptElement) {
  const std::string page = webgl_page({{R"({"name":"a</script><b>"})", R"({"m":1})"}});
  const std::size_t data = page.find("<script id=\"adsx-jobs\"");
  ASSERT_NE(data, std::string::npos);
  EXPECT_NE(page.find(R"({"name":"a<\/script><b>","mesh":0})"), std::string::npos) << "\"</\" cannot end the element";
  EXPECT_NE(page.find("adsx-results"), std::string::npos) << "page.js is in it";
}

// Each distinct mesh once, each job with the index of its own.
TEST(WebglPage, EachMeshIsInThePageOnce) {
  const std::string page = webgl_page({{R"({"a":1})", R"({"m":"first"})"},
                                       {R"({"b":2})", R"({"m":"second"})"},
                                       {"{}", R"({"m":"first"})"}});
  const std::size_t start = page.find('>', page.find("<script id=\"adsx-jobs\"")) + 1;
  const nlohmann::json data = nlohmann::json::parse(page.substr(start, page.find("</script>", start) - start));
  EXPECT_EQ(data.at("meshes"), nlohmann::json::parse(R"([{"m":"first"},{"m":"second"}])"));
  EXPECT_EQ(data.at("jobs"), nlohmann::json::parse(R"([{"a":1,"mesh":0},{"b":2,"mesh":1},{"mesh":0}])"));
}

std::string u32(std::uint32_t n) {
  std::string b(4, '\0');
  for (int k = 0; k < 4; ++k) b[k] = static_cast<char>((n >> (8 * k)) & 0xFF);
  return b;
}
std::string block(const std::string& bytes) { return u32(static_cast<std::uint32_t>(bytes.size())) + bytes; }

// Results as page.js delivers them: "ADSX", count, renderer, then status and pixels each.
std::string results_with(const std::vector<std::pair<std::string, std::string>>& jobs) {
  std::string bytes = "ADSX" + u32(static_cast<std::uint32_t>(jobs.size())) + block("ANGLE (SwiftShader); WebGL 2.0");
  for (const auto& [status, pixels] : jobs) bytes += block(status) + block(pixels);
  return bytes;
}

// A 3x1 image whose middle pixel alone is covered: mask 0b010, then its 16 floats.
std::string packed_middle_pixel() {
  std::string bytes(1, '\x02');
  for (int k = 0; k < 16; ++k) {
    const float v = k == 0 ? 1.5f : k == 15 ? -2.0f : 0.25f * static_cast<float>(k);
    bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  return bytes;
}

TEST(WebglPage, ResultsAreReadAndUnpacked) {
  const std::string ok = R"({"outcome":"ok","message":"","seconds":{"draw":0.5}})";
  const std::string refused = R"({"outcome":"renderer missing","message":"no WebGL 2"})";
  const PageResults page = read_page_results(results_with({{ok, packed_middle_pixel()}, {refused, ""}}));
  EXPECT_EQ(page.renderer, "ANGLE (SwiftShader); WebGL 2.0");
  ASSERT_EQ(page.results.size(), 2u);
  EXPECT_EQ(page.results[0].outcome, "ok");
  ASSERT_EQ(page.results[0].seconds.size(), 1u);
  EXPECT_EQ(page.results[0].seconds[0].first, "draw");
  EXPECT_EQ(page.results[1].outcome, "renderer missing");
  EXPECT_EQ(page.results[1].message, "no WebGL 2");
  const std::vector<float> t = unpack_targets(page.results[0].packed, 3, 1);
  ASSERT_EQ(t.size(), 4u * 3 * 4);
  EXPECT_EQ(t[0], 0.0f) << "an unset pixel is 0";
  EXPECT_EQ(t[4], 1.5f) << "combined R of pixel 1";
  EXPECT_EQ(t[3 * 12 + 4 + 3], -2.0f) << "specular A of pixel 1";
  EXPECT_EQ(t[12 + 4 + 1], 0.25f * 5) << "ambient G of pixel 1";
  EXPECT_THROW(unpack_targets(packed_middle_pixel().substr(0, 60), 3, 1), ExternalError) << "truncated";
  EXPECT_THROW(unpack_targets(packed_middle_pixel(), 9, 1), ExternalError) << "a size whose mask takes two bytes";
}

TEST(WebglPage, ResultsThatAreNotThePagesAreRefused) {
  const std::string ok = R"({"outcome":"ok","message":""})";
  const std::string whole = results_with({{ok, packed_middle_pixel()}});
  EXPECT_NO_THROW(read_page_results(whole));
  EXPECT_THROW(read_page_results("XDSX" + whole.substr(4)), ExternalError) << "not page.js's";
  EXPECT_THROW(read_page_results(whole.substr(0, whole.size() - 1)), ExternalError) << "truncated";
  EXPECT_THROW(read_page_results(whole + "x"), ExternalError) << "bytes after the last result";
  EXPECT_THROW(read_page_results(results_with({{"{}", ""}})), ExternalError) << "{} has no outcome";
  EXPECT_THROW(read_page_results(results_with({{"not json", ""}})), ExternalError);
  std::string huge = whole;
  huge.replace(8, 4, u32(0xFFFFFFF0u));  // a renderer line longer than the bytes
  EXPECT_THROW(read_page_results(huge), ExternalError);
}

TEST(WebglBackend, ExpressibilityMatchesTheRasteriser) {
  const std::unique_ptr<Backend> b = create_backend("webgl");
  EXPECT_EQ(b->name(), "webgl");
  EXPECT_TRUE(b->renders_tessellated());
  EXPECT_FALSE(b->reproducible_across_machines());
  const Scene plain = gltest::scene(gltest::control_json());
  EXPECT_TRUE(b->expressibility(plain).renders(Component::specular));
  const Scene shadows = gltest::scene(gltest::control_json(R"({ "specular": "phong" })", 48, 24,
                                                           R"("effects": ["ambient", "diffuse", "specular", "shadows"],)"));
  const TermSupport t = b->expressibility(shadows);
  EXPECT_FALSE(t.renders(Component::diffuse));
  EXPECT_TRUE(t.renders(Component::ambient)) << "the ambient term needs no visibility";
  BackendSettings s;
  s.fault = "no_such_fault";
  EXPECT_THROW(create_backend("webgl", s), InputError);
  EXPECT_THROW(create_backend("webgl:fixed-function"), InputError);
}

TEST(WebglBackend, AMissingBrowserIsNamedWithoutALaunch) {
  BackendSettings s;
  s.executable = "adsx-no-such-chromium";
  const std::vector<BackendRun> runs =
      create_backend("webgl", s)->render({gltest::scene(gltest::control_json())}, ::testing::TempDir() + "/webgl-missing");
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].outcome, RunOutcome::renderer_missing);
  EXPECT_NE(runs[0].message.find("chromium not found"), std::string::npos) << runs[0].message;
  EXPECT_TRUE(create_backend("webgl", s)->version().empty());
}

}  // namespace
}  // namespace adsx

namespace adsx {
namespace {

// The WebGL textbook's names from a desktop job: light × material products per object,
// the normal matrix's 3x3, the projection's name, each term alone.
TEST(WebglTextbook, ProductsMatricesAndTermIsolation) {
  const std::string desktop = R"({"uniforms": [
      {"name": "globalAmbient", "type": "vec4", "value": [0.5, 0.25, 1, 1]},
      {"name": "light.diffuse", "type": "vec4", "value": [1, 0.5, 0.25, 1]},
      {"name": "light.specular", "type": "vec4", "value": [2, 2, 2, 1]},
      {"name": "light.position", "type": "vec3", "value": [1, 2, 3]}],
    "objects": [{"group": "object0", "uniforms": [
      {"name": "material.ambient", "type": "vec4", "value": [0.5, 0.5, 0.5, 1]},
      {"name": "material.diffuse", "type": "vec4", "value": [0.5, 1, 2, 1]},
      {"name": "material.specular", "type": "vec4", "value": [0.25, 0.25, 0.25, 1]},
      {"name": "material.shininess", "type": "float", "value": [40]},
      {"name": "mv_matrix", "type": "mat4", "value": [1,2,3,4, 5,6,7,8, 9,10,11,12, 13,14,15,16]},
      {"name": "norm_matrix", "type": "mat4", "value": [1,2,3,4, 5,6,7,8, 9,10,11,12, 13,14,15,16]}]}]})";
  const nlohmann::json job = nlohmann::json::parse(webgl_textbook_job(desktop));
  std::map<std::string, nlohmann::json> u;
  for (const auto& x : job["objects"][0]["uniforms"]) u[x["name"]] = x["value"];
  for (const auto& x : job["uniforms"]) u[x["name"]] = x["value"];
  EXPECT_EQ(u["ambientProduct"], nlohmann::json({0.25, 0.125, 0.5, 1.0}));
  EXPECT_EQ(u["diffuseProduct"], nlohmann::json({0.5, 0.5, 0.5, 1.0}));
  EXPECT_EQ(u["specularProduct"], nlohmann::json({0.5, 0.5, 0.5, 1.0}));
  EXPECT_EQ(u["shininess"], nlohmann::json({40}));
  EXPECT_EQ(u["lightPosition"], nlohmann::json({1, 2, 3, 1.0}));
  EXPECT_EQ(u["normalMatrix"], nlohmann::json({1, 2, 3, 5, 6, 7, 9, 10, 11})) << "the upper 3x3, column-major";
  EXPECT_EQ(u["modelViewMatrix"], u["mv_matrix"]);
  EXPECT_EQ(job["projection_uniform"], "projectionMatrix");
  ASSERT_EQ(job["output_uniforms"].size(), 4u);
  EXPECT_TRUE(job["output_uniforms"][0].empty()) << "combined: nothing zeroed";
  EXPECT_EQ(job["output_uniforms"][1][0]["name"], "diffuseProduct") << "ambient alone";
  EXPECT_EQ(job["output_uniforms"][3][1]["name"], "diffuseProduct") << "specular alone";
}

}  // namespace
}  // namespace adsx
