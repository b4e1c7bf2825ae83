#pragma once
// A user's WebGL shaders in the WebGL textbook's uniform convention (Angel and Shreiner,
// *Interactive Computer Graphics*; docs/own-renderer.md, "WebGL shaders"), chosen in the
// backend file by "uniforms": "webgl-textbook". Conventions:
// - Attributes: aPosition (location 0, vec3 or vec4: w = 1) and aNormal (location 1, vec3
//   or vec4: w = 0), in object space; vPosition/vNormal and the desktop names
//   vertPos/vertNormal are bound to the same locations.
// - Uniforms: modelViewMatrix (mat4, view · model), projectionMatrix (mat4, this pass's),
//   normalMatrix (mat3, the inverse transpose of modelViewMatrix's upper 3x3),
//   lightPosition (vec4, eye space, w = 1), ambientProduct, diffuseProduct,
//   specularProduct (vec4: the light's colour × the material's, A = 1; the ambient
//   light is the scene's global ambient plus the light's own), shininess (float).
// - Term isolation, as for the desktop names: each term drawn alone with the other two
//   products zeroed (after each object's own uniforms), plus adsx's coverage pass.
// The job is the desktop one (gl_user_job_files) with these names added; the desktop
// names stay (the coverage program uses mv_matrix).

#include <string>

namespace adsx {

// The page job (JSON text) of a desktop user-shader job, in the WebGL textbook's names.
std::string webgl_textbook_job(const std::string& desktop_job);

}  // namespace adsx
