// adsx-tracer: an example of a renderer a user brings to adsx (docs/own-renderer.md).
//   adsx-tracer SCENE.json MESH.obj OUT.png|OUT.pfm [--bug NAME]
// It ray-traces the triangles of the OBJ (world space, one group per scene object, the
// way adsx writes {mesh}), shades them with the ambient/diffuse/specular model of the
// scene file, one ray per sample of the scene's pattern, and writes an 8-bit sRGB PNG
// with the coverage in alpha, or (OUT.pfm) linear float RGB without alpha. It is deliberately plain: a median-split BVH, doubles,
// no SIMD. --bug plants one mistake, so that adsx can be seen to catch it:
//   no-ambient        the ambient term left out
//   half-specular     the highlight at half strength
//   blinn-for-phong   Blinn–Phong's half vector where the scene asks for Phong
//   diffuse-gain      diffuse 3% too bright
//   no-attenuation    lights never fade with distance
//   no-spot           spot lights shine everywhere, like point lights
// It casts no shadow rays: a scene that asks for shadows and has light that could cast
// one (a light with a diffuse or specular colour) is refused the way docs/own-renderer.md
// says, with the line "adsx: not expressible: <reason>" and exit status 1, so adsx
// reports the term not expressible instead of a wrong picture or a crash. (Run by
// adsx with "isolate_terms", the ambient term alone is still drawn and judged.)

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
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
  bool blinn = false;
  bool ambient = true, diffuse = true, specular = true;  // the "effects" list
  bool shadows = false;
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

struct Bugs {
  bool no_ambient = false, half_specular = false, blinn_for_phong = false, diffuse_gain = false,
       no_attenuation = false, no_spot = false;
};

struct Terms {
  dvec3 ambient{0.0}, diffuse{0.0}, specular{0.0};
};

double power(double c, double n) { return n == 0.0 ? 1.0 : (c <= 0.0 ? 0.0 : std::pow(std::min(c, 1.0), n)); }

Terms shade(const Scene& s, const Material& m, const dvec3& p, dvec3 n, const dvec3& v, const Bugs& bugs) {
  Terms t;
  if (glm::dot(n, v) < 0.0) n = -n;  // normals face the viewer
  dvec3 ambient_light = s.global_ambient;
  for (const Light& l : s.lights) ambient_light += l.ambient;
  if (s.ambient && !bugs.no_ambient) t.ambient = ambient_light * m.ambient;
  for (const Light& light : s.lights) {
    dvec3 l = -glm::normalize(light.direction);
    double f = 1.0;
    if (light.type != "directional") {
      const dvec3 to = light.position - p;
      const double d = glm::length(to);
      if (!(d > 0.0)) continue;
      l = to / d;
      if (!bugs.no_attenuation) f = 1.0 / (light.kc + light.kl * d + light.kq * d * d);
    }
    const double n_dot_l = glm::dot(n, l);
    if (!(n_dot_l > 0.0)) continue;
    if (light.type == "spot" && !bugs.no_spot) {
      const double cos_theta = -glm::dot(l, glm::normalize(light.direction));
      const double cos_cutoff = light.cutoff_deg == 90.0 ? 0.0 : std::cos(light.cutoff_deg * M_PI / 180.0);
      if (cos_theta < cos_cutoff) continue;
      f *= power(cos_theta, light.exponent);
    }
    if (s.diffuse) t.diffuse += f * n_dot_l * light.diffuse * m.diffuse * (bugs.diffuse_gain ? 1.03 : 1.0);
    if (s.specular) {
      double c;
      if (s.blinn || bugs.blinn_for_phong) {
        const dvec3 h = l + v;
        c = glm::length(h) > 0.0 ? glm::dot(n, glm::normalize(h)) : 0.0;
      } else {
        c = glm::dot(2.0 * n_dot_l * n - l, v);
      }
      t.specular += f * power(c, m.shininess) * light.specular * m.specular * (bugs.half_specular ? 0.5 : 1.0);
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

Bugs parse_bug(const std::string& name) {
  Bugs b;
  if (name == "no-ambient") b.no_ambient = true;
  else if (name == "half-specular") b.half_specular = true;
  else if (name == "blinn-for-phong") b.blinn_for_phong = true;
  else if (name == "diffuse-gain") b.diffuse_gain = true;
  else if (name == "no-attenuation") b.no_attenuation = true;
  else if (name == "no-spot") b.no_spot = true;
  else throw std::runtime_error("unknown --bug " + name);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc != 4 && !(argc == 6 && std::string(argv[4]) == "--bug")) {
      std::cerr << "usage: adsx-tracer SCENE.json MESH.obj OUT.png|OUT.pfm [--bug NAME]\n";
      return 2;
    }
    const Bugs bugs = argc == 6 ? parse_bug(argv[5]) : Bugs{};
    const Scene scene = read_scene(argv[1]);
    if (scene.shadows)
      for (const Light& l : scene.lights)
        if (l.diffuse != dvec3(0.0) || l.specular != dvec3(0.0)) {
          std::cout << "adsx: not expressible: adsx-tracer casts no shadow rays (the scene asks for shadows)\n";
          return 1;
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
          const Terms terms = shade(scene, scene.object_materials.at(t.object), camera.eye + hit.t * d, n, -d, bugs);
          colour += terms.ambient + terms.diffuse + terms.specular;
        }
        const double count = static_cast<double>(samples.size());
        for (int c = 0; c < 3; ++c)  // the mean over all samples, background 0
          linear[(static_cast<std::size_t>(y) * scene.width + x) * 3 + c] = static_cast<float>(colour[c] / count);
        unsigned char* px = &rgba[(static_cast<std::size_t>(y) * scene.width + x) * 4];
        const double alpha = hits / count;
        // PNG alpha is unassociated: the colour of the covered samples, not premultiplied.
        for (int c = 0; c < 3; ++c)
          px[c] = static_cast<unsigned char>(std::lround(255.0 * srgb(hits ? colour[c] / hits : 0.0)));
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
