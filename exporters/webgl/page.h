#pragma once
// The page the webgl backend hands to Chromium (docs/exporters.md, "WebGL"). Conventions:
// - A page job is the opengl backend's GLSL job (exporters/opengl/gl_job.h: eye-space
//   mesh, uniforms, one pass per sample offset with its projection) with the mesh's OBJ
//   text and the two shaders' sources in it ("obj", "vertex", "fragment"), so both
//   backends draw the same triangles with the same numbers.
// - adsx's GLSL 4.50 programs become GLSL ES 3.00 by their first line alone (glsl_es):
//   the code is the same text, with highp floats and ints (IEEE float: 23-bit mantissa).
// - The page (webgl_page) is one self-contained HTML file: the jobs as JSON in
//   <script id="adsx-jobs">, then page.js, which draws them all while the page loads and
//   leaves per job a status and the float average of its passes (page.js, at its top).

#include "exporters/opengl/gl_job.h"
#include "image/image.h"

#include <string>
#include <vector>

namespace adsx {

// `source` (a GLSL 4.50 core shader of exporters/opengl/shaders.h) as GLSL ES 3.00.
std::string glsl_es(const std::string& source);

// The page job (JSON text) of a GL job's files, the shaders' sources given whole.
std::string page_job(const GlJobFiles& files, const std::string& vertex_source,
                                const std::string& fragment_source);

// The HTML page drawing `jobs` in order.
std::string webgl_page(const std::vector<std::string>& jobs);

// A user's page (docs/own-renderer.md, "Your own page") made adsx's: `html` with
// <base href="file://FOLDER/"> first in its head (its relative URLs still find its own
// files), and before </body> the calls ({"scene", "obj"} JSON texts) and page.js, which
// calls window.adsxRender for each once the page has loaded.
std::string user_page(const std::string& html, const std::string& folder, const std::vector<std::string>& calls);

// What the page left for one job in Chromium's DOM dump.
struct PageResult {
  bool found = false;       // the job's element was there
  std::string outcome;      // "ok", "invalid input", "renderer missing", "crash", ...
  std::string message;
  std::vector<std::pair<std::string, double>> seconds;
  std::vector<float> targets;  // 4 × height × width × RGBA when ok
};

// Job `index`'s result in `dom` (a width × height image), unpacked (page.js, `pack`);
// found = false when the page did not get to it. Throws ExternalError for a result that
// is there but unreadable.
PageResult page_result(const std::string& dom, std::size_t index, int width, int height);

// The renderer line the page wrote ("ANGLE (…SwiftShader…); WebGL 2.0 …; Mozilla/5.0 …"), or "".
std::string page_renderer(const std::string& dom);

}  // namespace adsx
