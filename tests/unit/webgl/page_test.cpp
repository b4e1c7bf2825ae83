// The webgl page without a browser: the GLSL ES programs, the page's text, the results
// read from a DOM dump, and the backend's expressibility and refusals.

#include "backends/registry.h"
#include "core/error.h"
#include "exporters/opengl/shaders.h"
#include "exporters/webgl/page.h"
#include "exporters/webgl/textbook.h"
#include "gl_test_util.h"

#include <gtest/gtest.h>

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
  const std::string page = webgl_page({R"({"name":"a</script><b>"})"});
  const std::size_t data = page.find("<script id=\"adsx-jobs\"");
  ASSERT_NE(data, std::string::npos);
  EXPECT_NE(page.find(R"({"name":"a<\/script><b>"})"), std::string::npos) << "\"</\" cannot end the element";
  EXPECT_NE(page.find("adsx-out-"), std::string::npos) << "page.js is in it";
}

// A DOM as the page leaves it: base64 status, a space, base64 packed floats.
std::string dom_with(const std::string& status_b64, const std::string& data_b64) {
  return "<html><body><pre id=\"adsx-renderer\" hidden=\"\">ANGLE (SwiftShader); WebGL 2.0; Mozilla/5.0</pre>"
         "<pre id=\"adsx-out-0\" hidden=\"\">" + status_b64 + " " + data_b64 + "</pre></body></html>";
}

std::string base64(const std::string& bytes) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 2]);
    const std::size_t n = bytes.size() - i;
    out += alphabet[(v >> 18) & 63];
    out += alphabet[(v >> 12) & 63];
    out += n > 1 ? alphabet[(v >> 6) & 63] : '=';
    out += n > 2 ? alphabet[v & 63] : '=';
  }
  return out;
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

TEST(WebglPage, ResultsAreReadFromTheDomAndUnpacked) {
  const std::string status = base64(R"({"outcome":"ok","message":"","seconds":{"draw":0.5}})");
  const PageResult r = page_result(dom_with(status, base64(packed_middle_pixel())), 0, 3, 1);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.outcome, "ok");
  ASSERT_EQ(r.targets.size(), 4u * 3 * 4);
  EXPECT_EQ(r.targets[0], 0.0f) << "an unset pixel is 0";
  EXPECT_EQ(r.targets[4], 1.5f) << "combined R of pixel 1";
  EXPECT_EQ(r.targets[3 * 12 + 4 + 3], -2.0f) << "specular A of pixel 1";
  EXPECT_EQ(r.targets[12 + 4 + 1], 0.25f * 5) << "ambient G of pixel 1";
  ASSERT_EQ(r.seconds.size(), 1u);
  EXPECT_EQ(r.seconds[0].first, "draw");
  EXPECT_FALSE(page_result(dom_with(status, "-"), 1, 3, 1).found) << "a job the page did not reach";
  EXPECT_EQ(page_renderer(dom_with(status, "-")), "ANGLE (SwiftShader); WebGL 2.0; Mozilla/5.0");
  EXPECT_THROW(page_result(dom_with(status, "AA!A"), 0, 3, 1), ExternalError) << "not base64";
  EXPECT_THROW(page_result(dom_with(status, base64(packed_middle_pixel().substr(0, 60))), 0, 3, 1), ExternalError)
      << "truncated";
  EXPECT_THROW(page_result(dom_with(status, base64(packed_middle_pixel())), 0, 9, 1), ExternalError)
      << "a size whose mask takes two bytes";
  EXPECT_THROW(page_result(dom_with(base64("{}"), "-"), 0, 3, 1), ExternalError) << "{} has no outcome";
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
