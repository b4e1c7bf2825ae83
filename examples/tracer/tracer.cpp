// adsx-tracer: an example of a renderer a user brings to adsx (docs/own-renderer.md).
//   adsx-tracer SCENE.json MESH.obj OUT.png|OUT.pfm [--bug NAME[,NAME...]]
// It ray-traces the triangles of the OBJ (world space, one group per scene object, the
// way adsx writes {mesh}), shades them with the ambient/diffuse/specular model of the
// scene file, one ray per sample of the scene's pattern, and writes an 8-bit sRGB PNG
// with the coverage in alpha, or (OUT.pfm) linear float RGB without alpha. It is deliberately plain: a median-split BVH, doubles,
// no SIMD. --bug plants a mistake (or several, comma-separated), so that adsx can be seen
// to catch it. Each is written the way a student would write it, in the tracer's own code;
// the names of the mistake catalogue (docs/own-renderer.md, "Planted mistakes"):
//   gamma-twice                  the colour sRGB-encoded before the PNG writer encodes it again
//   gamma-never                  the linear colour written into the PNG as it is
//   alpha-premultiplied          the PNG's colour averaged over all samples (times coverage)
//                                although its alpha is straight
//   specular-not-gated           the highlight added even where N·L <= 0
//   specular-times-ndotl         the highlight multiplied by N·L
//   reflect-sign                 reflect(L, N) where reflect(-L, N) was meant
//   diffuse-not-clamped          N·L < 0 not clamped: diffuse goes negative
//   viewer-at-infinity           V fixed at the camera's backward vector in the highlight
//   view-sign                    the highlight uses P − eye for V
//   blinn-for-phong              Blinn–Phong's half vector where the scene asks for Phong
//   phong-for-blinn              Phong's reflection vector where the scene asks for Blinn–Phong
//   halfway-not-normalised       N·(L + V) without normalising the half vector
//   blinn-exponent-times-3       the Blinn–Phong exponent tripled (the textbook's listing)
//   no-attenuation               lights never fade with distance
//   attenuation-after-normalise  the distance measured on the normalised L (always 1)
//   attenuation-linear-for-quadratic  kq·d where kq·d² was meant
//   attenuation-reversed         kc and kq swapped
//   ambient-attenuated           each light's ambient faded with its distance
//   spot-cutoff-radians          cos(cutoff) of the cutoff in degrees
//   spot-cutoff-as-cosine        cosθ compared with the cutoff angle itself
//   spot-cone-ignored            spot lights shine everywhere, like point lights (alias no-spot)
//   specular-tinted              the highlight multiplied by the diffuse colour
//   one-sided                    the normal not turned toward the viewer
//   directional-sign             a directional light's direction not negated
//   light-in-eye-space           light positions and directions taken as eye-space values
//   lighting-in-object-space     each object lit by the lights as if written in its own space
// and three that are not catalogue entries but term gains (the diagnosis fits them):
//   no-ambient        the ambient term left out
//   half-specular     the highlight at half strength
//   diffuse-gain      diffuse 3% too bright
// It follows the scene's "conventions" (docs/model.md, "Conventions"): each is one of
// the catalogue's entries above, which the scene adopts as its model, and the tracer
// draws it with the same code as the mistake of that name.
// It casts no shadow rays: a scene that asks for shadows and has light that could cast
// one (a light with a diffuse or specular colour) is refused the way docs/own-renderer.md
// says, with the line "adsx: not expressible: <reason>" and exit status 1, so adsx
// reports the term not expressible instead of a wrong picture or a crash. (Run by
// adsx with "isolate_terms", the ambient term alone is still drawn and judged.)

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>
#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

using glm::dvec3;
using json = nlohmann::json;

// ---- the scene -----------------------------------------------------------------------

struct Light {
  std::string type;
  dvec3 position{0.0}, direction{0.0, -1.0, 0.0};
  dvec3 ambient{0.0}, diffuse{1.0}, specular{1.0};
  double kc = 1.0, kl = 0.0, kq = 0.0;
  double cutoff_deg = 90.0, exponent = 0.0;
};

struct Material {
  dvec3 ambient{0.0}, diffuse{0.0}, specular{0.0};
  double shininess = 0.0;
};

struct Scene {
  int width = 0, height = 0, samples = 1;
  bool grid_centre = false;
  dvec3 eye, target, up;
  double fov_y_deg = 45.0;
  dvec3 global_ambient{0.0};
  std::vector<Light> lights;
  std::vector<Material> object_materials;  // per object, in order
  std::vector<glm::dmat4> world_from_object;  // per object: translate · Rz · Ry · Rx · scale
  bool blinn = false;
  bool ambient = true, diffuse = true, specular = true;  // the "effects" list
  bool shadows = false;
  std::vector<std::string> conventions;  // catalogue ids the scene adopts as its model
};

dvec3 vec(const json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }

Scene read_scene(const std::string& path) {
  std::ifstream in(path);
  const json j = json::parse(in);
  Scene s;
  s.width = j["image"]["width"];
  s.height = j["image"]["height"];
  s.samples = j["image"].value("samples_per_pixel", 1);
  s.grid_centre = j["image"].value("sample_pattern", "grid") == "grid+centre";
  s.eye = vec(j["camera"]["eye"]);
  s.target = vec(j["camera"]["target"]);
  s.up = vec(j["camera"]["up"]);
  s.fov_y_deg = j["camera"]["fov_y_deg"];
  s.global_ambient = vec(j["global_ambient"]);
  if (j.contains("conventions"))
    for (const json& c : j["conventions"]) s.conventions.push_back(c.get<std::string>());
  for (const json& l : j["lights"]) {
    Light light;
    light.type = l["type"];
    if (l.contains("position")) light.position = vec(l["position"]);
    if (l.contains("direction")) light.direction = vec(l["direction"]);
    light.ambient = vec(l["ambient"]);
    light.diffuse = vec(l["diffuse"]);
    light.specular = vec(l["specular"]);
    if (l.contains("attenuation")) {
      light.kc = l["attenuation"]["constant"];
      light.kl = l["attenuation"]["linear"];
      light.kq = l["attenuation"]["quadratic"];
    }
    light.cutoff_deg = l.value("cutoff_deg", 90.0);
    light.exponent = l.value("exponent", 0.0);
    s.lights.push_back(light);
  }
  for (const json& o : j["objects"]) {
    const json& m = j["materials"][o["material"].get<std::string>()];
    s.object_materials.push_back({vec(m["ambient"]), vec(m["diffuse"]), vec(m["specular"]), m["shininess"]});
    const json t = o.value("transform", json::object());
    const dvec3 scale = t.contains("scale") ? vec(t["scale"]) : dvec3(1.0);
    const dvec3 angle = (t.contains("rotate_deg") ? vec(t["rotate_deg"]) : dvec3(0.0)) * (M_PI / 180.0);
    const dvec3 move = t.contains("translate") ? vec(t["translate"]) : dvec3(0.0);
    glm::dmat4 m4 = glm::translate(glm::dmat4(1.0), move);
    m4 = glm::rotate(m4, angle.z, dvec3(0, 0, 1));
    m4 = glm::rotate(m4, angle.y, dvec3(0, 1, 0));
    m4 = glm::rotate(m4, angle.x, dvec3(1, 0, 0));
    s.world_from_object.push_back(glm::scale(m4, scale));
  }
  s.blinn = j["shading"]["specular"] == "blinn-phong";
  if (j.contains("effects")) {
    const auto has = [&](const char* e) {
      return std::find(j["effects"].begin(), j["effects"].end(), e) != j["effects"].end();
    };
    s.ambient = has("ambient");
    s.diffuse = has("diffuse");
    s.specular = has("specular");
    s.shadows = has("shadows");
  }
  return s;
}

// ---- the mesh and its BVH ------------------------------------------------------------

struct Triangle {
  dvec3 p[3], n[3];
  int object = 0;
};

std::vector<Triangle> read_obj(const std::string& path) {
  std::ifstream in(path);
  std::vector<dvec3> v, vn;
  std::vector<Triangle> triangles;
  int object = -1;
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string tag;
    words >> tag;
    if (tag == "v" || tag == "vn") {
      dvec3 x;
      words >> x.x >> x.y >> x.z;
      (tag == "v" ? v : vn).push_back(x);
    } else if (tag == "g") {
      ++object;
    } else if (tag == "f") {
      Triangle t;
      t.object = std::max(object, 0);
      for (int k = 0; k < 3; ++k) {
        std::string corner;
        words >> corner;
        const std::size_t slashes = corner.find("//");
        t.p[k] = v.at(std::stoul(corner.substr(0, slashes)) - 1);
        t.n[k] = vn.at(std::stoul(corner.substr(slashes + 2)) - 1);
      }
      triangles.push_back(t);
    }
  }
  return triangles;
}

struct Box {
  dvec3 lo{1e300}, hi{-1e300};
  void grow(const dvec3& p) { lo = glm::min(lo, p); hi = glm::max(hi, p); }
};

struct Node {
  Box box;
  int first = 0, count = 0;  // a leaf's triangles
  std::unique_ptr<Node> left, right;
};

std::unique_ptr<Node> build(std::vector<Triangle>& t, int first, int count) {
  auto node = std::make_unique<Node>();
  for (int i = first; i < first + count; ++i)
    for (const dvec3& p : t[i].p) node->box.grow(p);
  if (count <= 4) {
    node->first = first;
    node->count = count;
    return node;
  }
  const dvec3 size = node->box.hi - node->box.lo;
  const int axis = size.x > size.y && size.x > size.z ? 0 : size.y > size.z ? 1 : 2;
  const int mid = first + count / 2;
  std::nth_element(t.begin() + first, t.begin() + mid, t.begin() + first + count, [axis](const Triangle& a, const Triangle& b) {
    return a.p[0][axis] + a.p[1][axis] + a.p[2][axis] < b.p[0][axis] + b.p[1][axis] + b.p[2][axis];
  });
  node->left = build(t, first, mid - first);
  node->right = build(t, mid, first + count - mid);
  return node;
}

bool hits_box(const Box& b, const dvec3& o, const dvec3& inv, double t_max) {
  double t0 = 0.0, t1 = t_max;
  for (int a = 0; a < 3; ++a) {
    double near = (b.lo[a] - o[a]) * inv[a], far = (b.hi[a] - o[a]) * inv[a];
    if (near > far) std::swap(near, far);
    t0 = std::max(t0, near);
    t1 = std::min(t1, far);
    if (t0 > t1) return false;
  }
  return true;
}

struct Hit {
  double t = 1e300;
  int triangle = -1;
  double u = 0.0, v = 0.0;  // barycentrics of p[1] and p[2]
};

// Möller–Trumbore.
void intersect(const std::vector<Triangle>& t, const Node& node, const dvec3& o, const dvec3& d, const dvec3& inv,
               Hit& hit) {
  if (!hits_box(node.box, o, inv, hit.t)) return;
  if (!node.left) {
    for (int i = node.first; i < node.first + node.count; ++i) {
      const dvec3 e1 = t[i].p[1] - t[i].p[0], e2 = t[i].p[2] - t[i].p[0], pv = glm::cross(d, e2);
      const double det = glm::dot(e1, pv);
      if (det == 0.0) continue;
      const dvec3 tv = o - t[i].p[0];
      const double u = glm::dot(tv, pv) / det;
      const dvec3 qv = glm::cross(tv, e1);
      const double v = glm::dot(d, qv) / det, dist = glm::dot(e2, qv) / det;
      if (u < 0.0 || v < 0.0 || u + v > 1.0 || dist <= 0.0 || dist >= hit.t) continue;
      hit = {dist, i, u, v};
    }
    return;
  }
  intersect(t, *node.left, o, d, inv, hit);
  intersect(t, *node.right, o, d, inv, hit);
}

// ---- shading ---------------------------------------------------------------------------

// The planted mistakes asked for on the command line, by name.
struct Bugs {
  std::set<std::string> names;
  bool operator()(const char* name) const { return names.count(name) > 0; }
};

struct Terms {
  dvec3 ambient{0.0}, diffuse{0.0}, specular{0.0};
};

double power(double c, double n) { return n == 0.0 ? 1.0 : (c <= 0.0 ? 0.0 : std::pow(std::min(c, 1.0), n)); }

// GLSL's reflect(): the incident direction i mirrored about n.
dvec3 reflect(const dvec3& i, const dvec3& n) { return i - 2.0 * glm::dot(n, i) * n; }

// The camera's backward unit vector (eye space +z), for the viewer-at-infinity mistake.
dvec3 backward(const Scene& s) { return glm::normalize(s.eye - s.target); }

Terms shade(const Scene& s, const std::vector<Light>& lights, const Material& m, const dvec3& p, dvec3 n,
            const dvec3& v, const Bugs& bug) {
  Terms t;
  if (!bug("one-sided"))
    if (glm::dot(n, v) < 0.0) n = -n;  // normals face the viewer
  dvec3 ambient_light = s.global_ambient;
  for (const Light& l : lights) {
    if (bug("ambient-attenuated") && l.type != "directional") {
      const double d = glm::length(l.position - p);
      ambient_light += l.ambient / (l.kc + l.kl * d + l.kq * d * d);
    } else {
      ambient_light += l.ambient;
    }
  }
  if (s.ambient && !bug("no-ambient")) t.ambient = ambient_light * m.ambient;
  for (const Light& light : lights) {
    dvec3 l = bug("directional-sign") ? glm::normalize(light.direction) : -glm::normalize(light.direction);
    double f = 1.0;
    if (light.type != "directional") {
      const dvec3 to = light.position - p;
      double d = glm::length(to);
      if (!(d > 0.0)) continue;
      l = to / d;
      if (bug("attenuation-after-normalise")) d = glm::length(l);
      if (bug("no-attenuation")) {
      } else if (bug("attenuation-linear-for-quadratic")) {
        f = 1.0 / (light.kc + light.kl * d + light.kq * d);
      } else if (bug("attenuation-reversed")) {
        f = 1.0 / (light.kq + light.kl * d + light.kc * d * d);
      } else {
        f = 1.0 / (light.kc + light.kl * d + light.kq * d * d);
      }
    }
    if (light.type == "spot" && !bug("no-spot") && !bug("spot-cone-ignored")) {
      const double cos_theta = -glm::dot(l, glm::normalize(light.direction));
      double cos_cutoff = light.cutoff_deg == 90.0 ? 0.0 : std::cos(light.cutoff_deg * M_PI / 180.0);
      if (bug("spot-cutoff-radians")) cos_cutoff = std::cos(light.cutoff_deg);
      if (bug("spot-cutoff-as-cosine")) cos_cutoff = light.cutoff_deg;
      if (cos_theta < cos_cutoff) continue;
      f *= power(cos_theta, light.exponent);
    }
    const double n_dot_l = glm::dot(n, l);
    if (s.diffuse) {
      const dvec3 kd = m.diffuse * (bug("diffuse-gain") ? 1.03 : 1.0);
      if (n_dot_l > 0.0 || bug("diffuse-not-clamped")) t.diffuse += f * n_dot_l * light.diffuse * kd;
    }
    if (s.specular && (n_dot_l > 0.0 || bug("specular-not-gated"))) {
      dvec3 e = v;  // the direction to the eye, for the highlight
      if (bug("viewer-at-infinity")) e = backward(s);
      if (bug("view-sign")) e = -v;
      const bool blinn = bug("phong-for-blinn") ? false : s.blinn || bug("blinn-for-phong");
      double highlight;
      if (blinn && bug("halfway-not-normalised")) {
        highlight = std::pow(std::max(glm::dot(n, l + e), 0.0), m.shininess);
      } else if (blinn) {
        const dvec3 h = l + e;
        const double n_blinn = m.shininess * (bug("blinn-exponent-times-3") ? 3.0 : 1.0);
        highlight = power(glm::length(h) > 0.0 ? glm::dot(n, glm::normalize(h)) : 0.0, n_blinn);
      } else {
        const dvec3 r = bug("reflect-sign") ? reflect(l, n) : reflect(-l, n);
        highlight = power(glm::dot(r, e), m.shininess);
      }
      dvec3 ks = m.specular;
      if (bug("specular-tinted")) ks *= m.diffuse;
      if (bug("specular-times-ndotl")) highlight *= std::max(n_dot_l, 0.0);
      t.specular += f * highlight * light.specular * ks * (bug("half-specular") ? 0.5 : 1.0);
    }
  }
  return t;
}

// ---- the camera, as the scene format defines it ------------------------------------------

struct Camera {
  dvec3 eye, forward, right, up;
  double half_width = 0.0, half_height = 0.0;
  int width = 0, height = 0;
  explicit Camera(const Scene& s) : eye(s.eye), width(s.width), height(s.height) {
    forward = glm::normalize(s.target - s.eye);
    right = glm::normalize(glm::cross(forward, s.up));
    up = glm::cross(right, forward);
    half_height = std::tan(s.fov_y_deg * M_PI / 360.0);
    half_width = half_height * width / height;
  }
  dvec3 direction(double px, double py) const {
    const double x = px / width * 2.0 - 1.0, y = 1.0 - py / height * 2.0;
    return glm::normalize(forward + x * half_width * right + y * half_height * up);
  }
};

// Sub-pixel offsets: the n×n grid, the centre first for grid+centre.
std::vector<std::array<double, 2>> offsets(const Scene& s) {
  const int n = static_cast<int>(std::lround(std::sqrt(s.samples)));
  std::vector<std::array<double, 2>> out;
  if (s.grid_centre || n == 1) out.push_back({0.0, 0.0});
  if (n == 1) return out;
  for (int ky = 0; ky < n; ++ky)
    for (int kx = 0; kx < n; ++kx)
      out.push_back({(2.0 * kx + 1 - n) / (2.0 * n), (2.0 * ky + 1 - n) / (2.0 * n)});
  return out;
}

double srgb(double linear) {
  linear = std::clamp(linear, 0.0, 1.0);
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

void write_png(const std::string& path, int w, int h, const std::vector<unsigned char>& rgba) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + path);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    std::fclose(f);
    throw std::runtime_error("libpng failed writing " + path);
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, w, h, 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < h; ++y) png_write_row(png, const_cast<unsigned char*>(&rgba[static_cast<std::size_t>(y) * w * 4]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

// Portable float map: linear RGB, rows bottom first, little-endian (the -1 scale says so).
void write_pfm(const std::string& path, int w, int h, const std::vector<float>& rgb) {
  std::ofstream out(path, std::ios::binary);
  out << "PF\n" << w << " " << h << "\n-1.0\n";
  for (int y = h - 1; y >= 0; --y)
    out.write(reinterpret_cast<const char*>(&rgb[static_cast<std::size_t>(y) * w * 3]),
              static_cast<std::streamsize>(sizeof(float) * 3 * w));
  if (!out) throw std::runtime_error("cannot write " + path);
}

// "a,b,c": every name must be one the tracer knows.
Bugs parse_bugs(const std::string& list) {
  static const std::set<std::string> known = {
      "no-ambient", "half-specular", "diffuse-gain", "no-spot", "gamma-twice", "gamma-never",
      "alpha-premultiplied", "specular-not-gated", "specular-times-ndotl", "reflect-sign",
      "diffuse-not-clamped", "viewer-at-infinity", "view-sign", "blinn-for-phong", "phong-for-blinn",
      "halfway-not-normalised", "blinn-exponent-times-3", "no-attenuation", "attenuation-after-normalise",
      "attenuation-linear-for-quadratic", "attenuation-reversed", "ambient-attenuated",
      "spot-cutoff-radians", "spot-cutoff-as-cosine", "spot-cone-ignored", "specular-tinted", "one-sided",
      "directional-sign", "light-in-eye-space", "lighting-in-object-space"};
  Bugs b;
  std::stringstream names(list);
  for (std::string name; std::getline(names, name, ',');) {
    if (!known.count(name)) throw std::runtime_error("unknown --bug " + name);
    b.names.insert(name);
  }
  return b;
}

// The light-in-eye-space mistake: the scene's light positions and directions read as
// OpenGL eye-space values (x right, y up, z backward, the eye at the origin) and moved
// into the world with the camera's frame.
void lights_from_eye_space(Scene& s) {
  const dvec3 back = glm::normalize(s.eye - s.target);
  const dvec3 right = glm::normalize(glm::cross(s.up, back));
  const dvec3 up = glm::cross(back, right);
  for (Light& l : s.lights) {
    l.position = s.eye + l.position.x * right + l.position.y * up + l.position.z * back;
    l.direction = l.direction.x * right + l.direction.y * up + l.direction.z * back;
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc != 4 && !(argc == 6 && std::string(argv[4]) == "--bug")) {
      std::cerr << "usage: adsx-tracer SCENE.json MESH.obj OUT.png|OUT.pfm [--bug NAME[,NAME...]]\n";
      return 2;
    }
    Bugs bugs = argc == 6 ? parse_bugs(argv[5]) : Bugs{};
    Scene scene = read_scene(argv[1]);
    // The scene's conventions are its model: drawn as the mistakes of the same names.
    for (const std::string& c : scene.conventions) bugs.names.insert(c);
    if (scene.shadows)
      for (const Light& l : scene.lights)
        if (l.diffuse != dvec3(0.0) || l.specular != dvec3(0.0)) {
          std::cout << "adsx: not expressible: adsx-tracer casts no shadow rays (the scene asks for shadows)\n";
          return 1;
        }
    if (bugs("light-in-eye-space")) lights_from_eye_space(scene);
    // The lighting-in-object-space mistake: each object lit by the lights as written, but
    // in its own space, i.e. moved into the world with the object's transform.
    std::vector<std::vector<Light>> object_lights;
    for (const glm::dmat4& m : scene.world_from_object) {
      object_lights.push_back(scene.lights);
      for (Light& l : object_lights.back()) {
        l.position = dvec3(m * glm::dvec4(l.position, 1.0));
        l.direction = glm::normalize(dvec3(m * glm::dvec4(l.direction, 0.0)));
      }
    }
    std::vector<Triangle> triangles = read_obj(argv[2]);
    if (triangles.empty()) throw std::runtime_error(std::string(argv[2]) + ": no triangles");
    const std::unique_ptr<Node> bvh = build(triangles, 0, static_cast<int>(triangles.size()));
    const Camera camera(scene);
    const auto samples = offsets(scene);
    std::vector<unsigned char> rgba(static_cast<std::size_t>(scene.width) * scene.height * 4, 0);
    std::vector<float> linear(static_cast<std::size_t>(scene.width) * scene.height * 3, 0.0f);
    for (int y = 0; y < scene.height; ++y)
      for (int x = 0; x < scene.width; ++x) {
        dvec3 colour(0.0);
        int hits = 0;
        for (const auto& o : samples) {
          const dvec3 d = camera.direction(x + 0.5 + o[0], y + 0.5 + o[1]);
          Hit hit;
          intersect(triangles, *bvh, camera.eye, d, 1.0 / d, hit);
          if (hit.triangle < 0) continue;
          ++hits;
          const Triangle& t = triangles[hit.triangle];
          const dvec3 n = glm::normalize((1.0 - hit.u - hit.v) * t.n[0] + hit.u * t.n[1] + hit.v * t.n[2]);
          const std::vector<Light>& lights = bugs("lighting-in-object-space") ? object_lights.at(t.object) : scene.lights;
          const Terms terms = shade(scene, lights, scene.object_materials.at(t.object), camera.eye + hit.t * d, n, -d, bugs);
          colour += terms.ambient + terms.diffuse + terms.specular;
        }
        const double count = static_cast<double>(samples.size());
        const double alpha = hits / count;
        // The colour of the covered samples (PNG alpha is unassociated: not premultiplied).
        dvec3 mean = hits ? colour / static_cast<double>(hits) : dvec3(0.0);
        if (bugs("alpha-premultiplied")) mean = colour / count;  // the mean over all samples, background 0
        if (bugs("gamma-twice"))  // "gamma correction" for the screen, before the writer's own
          for (int c = 0; c < 3; ++c) mean[c] = srgb(mean[c]);
        // The PFM has no alpha: the mean over all samples, background 0.
        const dvec3 premultiplied = bugs("gamma-twice") ? mean * alpha : colour / count;
        for (int c = 0; c < 3; ++c)
          linear[(static_cast<std::size_t>(y) * scene.width + x) * 3 + c] = static_cast<float>(premultiplied[c]);
        unsigned char* px = &rgba[(static_cast<std::size_t>(y) * scene.width + x) * 4];
        for (int c = 0; c < 3; ++c) {
          const double code = bugs("gamma-never") ? std::clamp(mean[c], 0.0, 1.0) : srgb(mean[c]);
          px[c] = static_cast<unsigned char>(std::lround(255.0 * code));
        }
        px[3] = static_cast<unsigned char>(std::lround(255.0 * alpha));
      }
    const std::string out = argv[3];
    if (out.size() > 4 && out.compare(out.size() - 4, 4, ".pfm") == 0) write_pfm(out, scene.width, scene.height, linear);
    else write_png(out, scene.width, scene.height, rgba);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "adsx-tracer: " << e.what() << "\n";
    return 1;
  }
}
