#pragma once
// The Scene: plain data read from a scene file (docs/scene-format.md), already
// validated, with every default filled in and every derived quantity computed once.
// Conventions: world space right-handed, +y up; colours linear RGB; angles in degrees
// only where the member name ends in _deg. Nothing here does I/O or rendering; loading
// lives in scene/load.h. A Scene is a value: copy it freely.

#include "core/transform.h"
#include "core/vec.h"
#include "scene/conventions.h"

#include <optional>
#include <string>
#include <vector>

namespace adsx {

enum class LightType { directional, positional, spot };

// Every light type with its name in scene files, in one table (scene.cpp): the loader
// reads these names, the writer writes them, backends name the type in their reasons.
struct LightTypeName {
  LightType type;
  const char* name;
};
extern const LightTypeName light_type_names[3];
// "directional", "positional", "spot"; "unknown" for a value the table does not hold.
const char* light_type_name(LightType type);

struct Attenuation {
  double constant = 1.0;   // kc
  double linear = 0.0;     // kl
  double quadratic = 0.0;  // kq
  bool is_identity() const { return constant == 1.0 && linear == 0.0 && quadratic == 0.0; }
};

struct Light {
  LightType type = LightType::directional;
  Vec3 direction{0.0, -1.0, 0.0};  // directional: direction the light travels; spot: axis
  Vec3 position{0.0};              // positional and spot
  Rgb ambient{0.0};                // La
  Rgb diffuse{1.0};                // Ld
  Rgb specular{1.0};               // Ls
  Attenuation attenuation;         // positional and spot only
  double cutoff_deg = 90.0;        // spot only, in (0, 90]
  double exponent = 0.0;           // spot only, >= 0
};

struct Material {
  std::string name;
  Rgb ambient{0.0};   // Ka
  Rgb diffuse{0.0};   // Kd
  Rgb specular{0.0};  // Ks
  double shininess = 0.0;  // n, >= 0
};

struct Tessellation {
  int rings = 0;  // around the symmetry axis (+y), >= 3
  int sides = 0;  // around the tube, >= 3
};

struct ObjectTransform {
  Vec3 scale{1.0};
  Vec3 rotate_deg{0.0};
  Vec3 translate{0.0};
};

struct TorusObject {
  double major_radius = 1.0;  // R > 0
  double minor_radius = 0.25;  // r > 0; r >= R (horn, spindle) is legal
  int material = 0;            // index into Scene::materials
  ObjectTransform transform;   // as written in the file
  Transform world_from_object; // translate · Rz · Ry · Rx · scale
  std::optional<Tessellation> tessellation;  // absent: the analytic torus
};

struct Camera {
  Vec3 eye{0.0, 0.0, 4.0};
  Vec3 target{0.0};
  Vec3 up{0.0, 1.0, 0.0};
  double fov_y_deg = 45.0;  // vertical field of view, in (0, 180)
};

enum class SamplePattern {
  grid,         // n×n grid inside the pixel
  grid_centre,  // POV-Ray's AA method 1: the centre plus the n×n grid, n*n+1 samples
};

struct ImageSettings {
  int width = 256;
  int height = 256;
  int samples_per_pixel = 1;  // 1 or a perfect square n*n
  SamplePattern sample_pattern = SamplePattern::grid;
};

enum class SpecularModel { phong, blinn_phong };

// Where the light loop runs (docs/model.md, "Gouraud"): at every shading point (per
// pixel sample), or at the mesh's vertices, the terms then interpolated across each
// triangle with the hit's barycentrics. Gouraud needs every object tessellated.
enum class Interpolation { per_pixel, gouraud };

// What the renderer simulates (docs/model.md, "Effects"): derived from the content and
// narrowed by the scene's "effects" list. A false flag means the term costs nothing.
struct Effects {
  bool ambient = false;
  bool diffuse = false;
  bool specular = false;
  bool attenuation = false;  // some positional/spot light has kc != 1, kl or kq != 0
  bool spot = false;         // some light is a spot light
  bool shadows = false;      // only when the scene's "effects" asks for "shadows"

  bool operator==(const Effects& o) const {
    return ambient == o.ambient && diffuse == o.diffuse && specular == o.specular &&
           attenuation == o.attenuation && spot == o.spot && shadows == o.shadows;
  }
  // "ambient+diffuse+specular+attenuation", in that fixed order; "none" when empty.
  std::string to_string() const;
};

struct Scene {
  int format_version = 1;
  std::string name;
  std::string description;
  std::string source_path;  // the file it was loaded from ("" for a string)
  // FNV-1a 64 of the file's canonical JSON (keys sorted, no whitespace), 16 hex digits:
  // the same for a reformatted file, different when any key or value changes.
  std::string content_hash;
  ImageSettings image;
  Camera camera;
  Rgb global_ambient{0.0};
  std::vector<Light> lights;
  std::vector<Material> materials;  // only those the objects use, plus any defined
  std::vector<TorusObject> objects;
  SpecularModel specular_model = SpecularModel::phong;
  Interpolation interpolation = Interpolation::per_pixel;
  // The "effects" list exactly as written, if any (names: ambient, diffuse, specular,
  // shadows).
  std::optional<std::vector<std::string>> effects_requested;
  Effects effects;  // derived: see derive_effects
  // The catalogue entries the scene adopts as its model (scene/conventions.h; the
  // "conventions" key); none: docs/model.md's model.
  Conventions conventions;
};

// The exponent the model raises a material's highlight to: its shininess, times 3 for a
// Blinn–Phong scene that adopts "blinn-exponent-times-3" (scene/conventions.h).
double model_shininess(const Scene& scene, const Material& material);

// The effect set of a scene: content first (docs/model.md), then the "effects" list
// narrows the three terms and switches shadows on.
Effects derive_effects(const Scene& scene);

// One word per object, its tessellation ("96x48") or "analytic": which of a scene's
// tessellated copies this is (backends compare against the reference render of the
// mesh they drew, exporters/common/backend.h).
std::string tessellation_key(const Scene& scene);
// The scene with each object tessellated as `key` (tessellation_key's form) says;
// InputError naming `what` when the key does not fit the scene's objects.
Scene with_tessellation_key(const Scene& scene, const std::string& key, const std::string& what);

// The classic OpenGL material table (gold, silver, bronze, copper, jade, pearl, ruby,
// emerald, chrome, obsidian); nullopt for any other name.
std::optional<Material> classic_material(const std::string& name);
std::vector<std::string> classic_material_names();

}  // namespace adsx
