#pragma once
// The page the webgl backend hands to Chromium (docs/exporters.md, "WebGL"). Conventions:
// - A page job is the opengl backend's GLSL job (exporters/opengl/gl_job.h: eye-space
//   mesh, uniforms, one pass per sample offset with its projection) with the mesh and
//   the two shaders' sources in it ("mesh", "vertex", "fragment"), so both backends draw
//   the same triangles with the same numbers. The mesh is the OBJ's floats in binary
//   (mesh_json): a fifth of the text, and no parsing in the page.
// - adsx's GLSL 4.50 programs become GLSL ES 3.00 by their first line alone (glsl_es):
//   the code is the same text, with highp floats and ints (IEEE float: 23-bit mantissa).
// - The page (webgl_page) is one self-contained HTML file: the meshes and the jobs as
//   JSON in <script id="adsx-jobs">, then page.js, which draws them all while the page loads and
//   hands back, as one download, per job a status and the float average of its passes
//   (page.js, at its top).

#include "exporters/opengl/gl_job.h"
#include "image/image.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace adsx {

// `source` (a GLSL 4.50 core shader of exporters/opengl/shaders.h) as GLSL ES 3.00.
std::string glsl_es(const std::string& source);

// The OBJ of exporters/common/mesh_obj.h as {"positions", "normals": base64 of float32
// x y z per vertex, "groups": {name: base64 of u32 vertex indices, 3 per triangle}}, the
// floats exactly the OBJ's. Throws InputError for a face outside a group.
nlohmann::ordered_json mesh_json(const std::string& obj);

// A page job: the job's JSON text without its mesh, and the mesh's (mesh_json).
struct PageJob {
  std::string job;
  std::string mesh;
};

// The page job of a GL job's files, the shaders' sources given whole.
PageJob page_job(const GlJobFiles& files, const std::string& vertex_source, const std::string& fragment_source);

// The HTML page drawing `jobs` in order. Each distinct mesh is in it once: the data is
// {"meshes": [mesh_json…], "jobs": [job…]}, each job's "mesh" the index of its own (the
// golden scenes' 25 jobs have 17 meshes; one of them is 9 jobs').
std::string webgl_page(const std::vector<PageJob>& jobs);

// A user's page (docs/own-renderer.md, "Your own page") made adsx's: `html` with
// <base href="file://FOLDER/"> first in its head (its relative URLs still find its own
// files), and before </body> the calls ({"scene", "mesh"} JSON texts, mesh_json) and page.js, which
// calls window.adsxRender for each once the page has loaded.
std::string user_page(const std::string& html, const std::string& folder, const std::vector<std::string>& calls);

// What the page gave back for one job.
struct PageResult {
  std::string outcome;  // "ok", "invalid input", "renderer missing", "crash", ...
  std::string message;
  std::vector<std::pair<std::string, double>> seconds;
  std::string packed;  // the job's pixels when ok (page.js, `pack`): see unpack_targets
};

// The page's one download, "adsx-results.bin" (page.js, at its top).
struct PageResults {
  std::string renderer;  // "ANGLE (…SwiftShader…); WebGL 2.0; Mozilla/5.0 …" (a user's page: the user agent)
  std::vector<PageResult> results;  // one per job, in order
};

// Reads the results' bytes. Throws ExternalError for bytes that are not page.js's.
PageResults read_page_results(const std::string& bytes);

// A job's packed pixels as 4 × height × width × RGBA floats (a width × height image).
// Throws ExternalError when they do not fit that size.
std::vector<float> unpack_targets(const std::string& packed, int width, int height);

}  // namespace adsx
