#pragma once
// What the helper is asked to draw (docs/exporters.md, "OpenGL"): a manifest of jobs,
// each a JSON file (camera passes, uniforms, lights) and an OBJ mesh, both written by
// adsx (exporters/opengl/gl_job.h) or by `adsx export --to opengl`. Conventions:
// - The mesh is in eye space (the camera at the origin looking down −z, +y up), already
//   transformed in double by adsx: the textbook's mv_matrix and norm_matrix are the
//   identity. Positions and normals are float values written exactly.
// - passes[k].proj_matrix is column-major, one per sample offset; the outputs of all
//   passes are averaged in double, in order.
// - Paths inside a job are relative to the job file. Every problem throws JobError
//   with one line naming the file and the key.

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace adsx_gl {

struct JobError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Uniform {
  std::string name;       // e.g. "lights[0].position", "material.shininess"
  std::string type;       // int, float, vec3, vec4, mat4
  std::vector<float> value;
};

struct DrawObject {
  std::string group;  // the OBJ group ("g name") holding its triangles
  std::vector<Uniform> uniforms;  // set before drawing it (material.*)
};

struct Pass {
  std::array<float, 2> offset{0.0f, 0.0f};  // the sample's sub-pixel offset (for the log)
  std::array<float, 16> proj_matrix{};
};

// The classic GL 1.x lighting of one output (fixed-function mode).
struct FixedLight {
  std::array<float, 4> position{}, ambient{}, diffuse{}, specular{};
  std::array<float, 3> spot_direction{0.0f, 0.0f, -1.0f};
  float spot_cutoff = 180.0f, spot_exponent = 0.0f;
  std::array<float, 3> attenuation{1.0f, 0.0f, 0.0f};
};
struct FixedMaterial {
  std::array<float, 4> ambient{}, diffuse{}, specular{}, emission{};
  float shininess = 0.0f;
};
struct FixedTerm {
  std::array<float, 4> light_model_ambient{};
  std::vector<FixedLight> lights;
  std::vector<FixedMaterial> materials;  // per object
};

struct Job {
  std::string path;  // the job file
  std::string name;
  int width = 0, height = 0;
  bool fixed_function = false;
  std::string mesh_path;
  std::string vertex_source, fragment_source;  // glsl
  std::vector<std::string> outputs;            // target k holds outputs[k]
  std::vector<Pass> passes;
  std::vector<Uniform> uniforms;
  // When not empty: one draw per output (its uniforms set over the job's), each into its
  // own target, for shaders with a single output (a user's).
  std::vector<std::vector<Uniform>> output_uniforms;
  bool coverage_pass = false;  // A of target 0 from a pass of adsx's own: 1 where a triangle covers
  bool user_shaders = false;   // shader errors are the user's (outcome "invalid input")
  std::string vertex_path, fragment_path;  // for messages
  std::vector<DrawObject> objects;
  std::vector<FixedTerm> fixed_terms;  // fixed-function: one per output
  // Fixed function: GL_LIGHT_MODEL_LOCAL_VIEWER (false: GL's initial state, the viewer
  // at infinity: the scene's convention "viewer-at-infinity").
  bool local_viewer = true;
};

// Triangles of one OBJ group, expanded (three vertices each).
struct MeshGroup {
  std::string name;
  std::vector<float> positions;  // xyz per vertex
  std::vector<float> normals;
};

Job read_job(const std::string& path);
std::vector<MeshGroup> read_obj(const std::string& path);

struct ManifestEntry {
  std::string job, output, status;
};
struct Manifest {
  bool fixed_function = false;  // the profile every job of the manifest needs
  int gl_major = 4, gl_minor = 5;  // the context version asked for
  std::vector<ManifestEntry> jobs;
};
Manifest read_manifest(const std::string& path);

}  // namespace adsx_gl
