// The model with catalogued mistakes (variant.h).

#include "diagnosis/variant.h"

#include "geometry/torus_mesh.h"
#include "scene/camera.h"
#include "shading/ads.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <optional>

namespace adsx {

// The reference's samples of the scene, in pixel order, each pixel's samples in the
// pattern's order; with what the switches need of each object.
struct VariantRenderer::Samples {
  std::vector<SampleProbe> probes;
  std::size_t per_pixel = 1;
  std::vector<std::optional<TriangleMesh>> meshes;  // object space, per object
  PinholeCamera camera;
};

namespace {

// Probes are taken this many at a time: probe_samples holds a few hundred bytes per
// sample while it works.
constexpr std::size_t probe_batch = 1u << 18;

// The object's linear part M (world_from_object without its translation).
glm::dmat3 linear_part(const TorusObject& o) { return glm::dmat3(o.world_from_object.matrix()); }
Vec3 origin_of(const TorusObject& o) { return o.world_from_object.apply_point(Vec3(0.0)); }

// A normal given in object space, moved to world space the way the plan's renderer does
// (unnormalised where it leaves it so).
Vec3 world_normal(const MistakePlan& plan, const TorusObject& o, const Vec3& n_object, const Vec3& eye) {
  const glm::dmat3 m = linear_part(o);
  if (plan.normal_as_point) return glm::normalize(m * n_object + (origin_of(o) - eye));
  if (plan.wrong_normal_matrix) return glm::normalize(m * n_object);
  return glm::normalize(o.world_from_object.apply_normal(n_object));
}

// Where a light is for the plan's renderer, seen from one object.
struct PlacedLight {
  Vec3 position{0.0};
  Vec3 axis{0.0};  // unit: the directional light's travel, or the spot's axis
};

PlacedLight place_light(const MistakePlan& plan, const Light& light, const TorusObject& o,
                        const PinholeCamera& camera) {
  PlacedLight out{light.position, light.direction};
  if (plan.light_space == MistakePlan::LightSpace::eye) {
    const glm::dmat3 world_from_camera(camera.right, camera.true_up, -camera.forward);
    out.position = camera.eye + world_from_camera * light.position;
    out.axis = world_from_camera * light.direction;
  } else if (plan.light_space == MistakePlan::LightSpace::object) {
    out.position = o.world_from_object.apply_point(light.position);
    out.axis = o.world_from_object.apply_vector(light.direction);
  }
  out.axis = glm::normalize(out.axis);
  return out;
}

double cos_cutoff(const MistakePlan& plan, double cutoff_deg) {
  switch (plan.spot_test) {
    case MistakePlan::SpotTest::cutoff: return spot_cos_cutoff(cutoff_deg);
    case MistakePlan::SpotTest::cutoff_as_radians: return std::cos(cutoff_deg);
    case MistakePlan::SpotTest::cutoff_as_cosine: return cutoff_deg;
  }
  return spot_cos_cutoff(cutoff_deg);
}

// c^n for the highlight; a cosine above 1 (halfway not normalised) by pow.
double power(double c, double n) { return c <= 1.0 ? highlight_power(c, n) : std::pow(c, n); }

// The light loop of docs/model.md at one point, with the plan's switches. n is the
// shading normal as the plan's renderer has it (facing the viewer unless one-sided;
// unit unless not renormalised), v the unit vector to the eye.
AdsTerms light_point(const MistakePlan& plan, const TorusObject& o, const PinholeCamera& camera, const Vec3& p,
                     const Vec3& n, const Vec3& v) {
  const Scene& s = plan.scene;
  const Material& mat = s.materials[o.material];
  const Effects& e = s.effects;
  // The scene's conventions and the plan's switches, composed (they are the same rules).
  const Conventions& k = s.conventions;
  const bool specular_not_gated = plan.specular_not_gated || k.specular_not_gated;
  const bool specular_times_ndotl = plan.specular_times_ndotl || k.specular_times_ndotl;
  const bool viewer_at_infinity = plan.viewer_at_infinity || k.viewer_at_infinity;
  const double shininess = model_shininess(s, mat);
  AdsTerms t;
  Rgb ambient_light = s.global_ambient;
  const Vec3 backward = -camera.forward;
  for (const Light& light : s.lights) {
    const PlacedLight placed = place_light(plan, light, o, camera);
    const bool local = light.type != LightType::directional;
    Vec3 l = -placed.axis;
    double distance = 0.0;
    if (local) {
      const Vec3 to_light = placed.position - p;
      distance = glm::length(to_light);
      if (!(distance > 0.0)) {  // a light at the point: no direction, no light
        ambient_light += light.ambient;
        continue;
      }
      l = to_light / distance;
    }
    double factor = 1.0;
    if (local && e.attenuation)
      factor = distance_attenuation(light.attenuation.constant, light.attenuation.linear,
                                    light.attenuation.quadratic, distance);
    ambient_light += plan.ambient_attenuated ? factor * light.ambient : light.ambient;
    if (light.type == LightType::spot && e.spot) {
      const double cos_theta = -glm::dot(l, placed.axis);
      // A cone wider than a half-space (a cutoff read as radians) takes in negative
      // cosines: the spot exponent then sees 0, as pow(max(cosθ, 0), e) would.
      factor *= cos_theta >= cos_cutoff(plan, light.cutoff_deg)
                    ? (light.exponent == 0.0 ? 1.0 : std::pow(std::max(cos_theta, 0.0), light.exponent))
                    : 0.0;
    }
    if (!(factor > 0.0)) continue;
    const double n_dot_l = glm::dot(n, l);
    const bool lit = n_dot_l > 0.0;
    if (e.diffuse && (lit || plan.diffuse_not_clamped))
      t.diffuse += (factor * n_dot_l) * (light.diffuse * mat.diffuse);
    if (e.specular && (lit || specular_not_gated)) {
      Vec3 view = viewer_at_infinity ? backward : v;
      if (plan.view_sign) view = -view;
      double c = 0.0;
      if (s.specular_model == SpecularModel::phong) {
        Vec3 r = 2.0 * n_dot_l * n - l;
        if (plan.reflect_sign) r = -r;
        c = std::max(glm::dot(r, view), 0.0);
      } else {
        const Vec3 h = l + view;
        const double length = glm::length(h);
        if (plan.halfway_not_normalised) c = std::max(glm::dot(n, h), 0.0);
        else if (length > 0.0) c = std::max(glm::dot(n, h / length), 0.0);
      }
      double weight = factor * power(c, shininess);
      if (specular_times_ndotl) weight *= std::max(n_dot_l, 0.0);
      t.specular += weight * (light.specular * mat.specular);
    }
  }
  if (e.ambient) t.ambient = ambient_light * mat.ambient;
  return t;
}

// Turned toward the viewer, unless the plan's renderer is one-sided (a mistake, or the
// scene's convention).
Vec3 facing(const MistakePlan& plan, const Vec3& n, const Vec3& v) {
  const bool one_sided = plan.one_sided || plan.scene.conventions.one_sided;
  return !one_sided && glm::dot(n, v) < 0.0 ? -n : n;
}

}  // namespace

VariantRenderer::VariantRenderer(const Scene& scene) : scene_(scene) {}
VariantRenderer::~VariantRenderer() = default;

const VariantRenderer::Samples& VariantRenderer::samples() {
  if (samples_) return *samples_;
  auto s = std::make_unique<Samples>();
  s->camera = PinholeCamera(scene_.camera, scene_.image.width, scene_.image.height);
  const std::vector<SampleOffset> offsets = sample_offsets(scene_.image.samples_per_pixel, scene_.image.sample_pattern);
  s->per_pixel = offsets.size();
  for (const TorusObject& o : scene_.objects)
    s->meshes.push_back(o.tessellation ? std::optional<TriangleMesh>(make_torus_mesh(o.major_radius, o.minor_radius,
                                                                                      o.tessellation->rings,
                                                                                      o.tessellation->sides))
                                       : std::nullopt);
  std::vector<double> px, py;
  for (int y = 0; y < scene_.image.height; ++y)
    for (int x = 0; x < scene_.image.width; ++x)
      for (const SampleOffset& o : offsets) {
        px.push_back(x + 0.5 + o.dx);
        py.push_back(y + 0.5 + o.dy);
      }
  s->probes.reserve(px.size());
  for (std::size_t start = 0; start < px.size(); start += probe_batch) {
    const std::size_t end = std::min(px.size(), start + probe_batch);
    const std::vector<SampleProbe> batch =
        probe_samples(scene_, std::vector<double>(px.begin() + start, px.begin() + end),
                      std::vector<double>(py.begin() + start, py.begin() + end));
    s->probes.insert(s->probes.end(), batch.begin(), batch.end());
  }
  samples_ = std::move(s);
  return *samples_;
}

Image VariantRenderer::render(const std::vector<const Mistake*>& mistakes) {
  return render(plan_mistakes(scene_, mistakes));
}

Image VariantRenderer::render(const MistakePlan& plan) {
  Image image = plan.any_switch() ? shade(plan) : adsx::render(plan.scene);
  for (MistakePlan::Transform t : plan.transforms) apply_image_transform(t, image);
  return image;
}

// One sample's terms under the plan (a miss: nothing).
AdsTerms VariantRenderer::shade_sample(const MistakePlan& plan, const SampleProbe& probe) const {
  const Samples& s = *samples_;
  const Vec3 eye = s.camera.eye;
  const TorusObject& o = scene_.objects[probe.object];
  const std::optional<TriangleMesh>& mesh = s.meshes[probe.object];
  AdsTerms terms;
  if (mesh && plan.scene.interpolation == Interpolation::gouraud) {
    // The light loop at the triangle's vertices, interpolated.
    const std::array<int, 3>& tri = mesh->triangles[probe.triangle];
    for (int c = 0; c < 3; ++c) {
      const Vec3 p = o.world_from_object.apply_point(mesh->positions[tri[c]]);
      const Vec3 v = glm::normalize(eye - p);
      const Vec3 n = facing(plan, world_normal(plan, o, mesh->normals[tri[c]], eye), v);
      const AdsTerms at = light_point(plan, o, s.camera, p, n, v);
      terms.ambient += probe.barycentric[c] * at.ambient;
      terms.diffuse += probe.barycentric[c] * at.diffuse;
      terms.specular += probe.barycentric[c] * at.specular;
    }
    return terms;
  }
  const Vec3 v = glm::normalize(eye - probe.point);
  Vec3 n = probe.outward_normal;
  if (mesh) {
    const std::array<int, 3>& tri = mesh->triangles[probe.triangle];
    Vec3 n_object(0.0);
    for (int c = 0; c < 3; ++c) n_object += probe.barycentric[c] * mesh->normals[tri[c]];
    if (plan.no_renormalise) {
      // Each vertex normal moved to world space and made unit (a vertex shader's
      // normalize), then interpolated and used as it comes.
      n = Vec3(0.0);
      for (int c = 0; c < 3; ++c) n += probe.barycentric[c] * world_normal(plan, o, mesh->normals[tri[c]], eye);
    } else if (plan.wrong_normal_matrix || plan.normal_as_point) {
      n = world_normal(plan, o, n_object, eye);
    }
  } else if (plan.wrong_normal_matrix || plan.normal_as_point) {
    // The object-space normal of the analytic torus: Mᵀ·N_world is parallel to it.
    n = world_normal(plan, o, glm::normalize(glm::transpose(linear_part(o)) * n), eye);
  }
  return light_point(plan, o, s.camera, probe.point, facing(plan, n, v), v);
}

// The pixel's terms: its covered samples' sum over every sample; *covered their count.
AdsTerms VariantRenderer::shade_pixel(const MistakePlan& plan, std::size_t pixel, int* covered) const {
  const Samples& s = *samples_;
  AdsTerms sum;
  int hits = 0;
  for (std::size_t k = pixel * s.per_pixel; k < (pixel + 1) * s.per_pixel; ++k) {
    if (!s.probes[k].hit) continue;
    ++hits;
    const AdsTerms t = shade_sample(plan, s.probes[k]);
    sum.ambient += t.ambient;
    sum.diffuse += t.diffuse;
    sum.specular += t.specular;
  }
  const double inv_spp = 1.0 / static_cast<double>(s.per_pixel);
  if (covered) *covered = hits;
  return {sum.ambient * inv_spp, sum.diffuse * inv_spp, sum.specular * inv_spp};
}

std::vector<AdsTerms> VariantRenderer::shade_pixels(const MistakePlan& plan, const std::vector<std::size_t>& pixels) {
  samples();
  std::vector<AdsTerms> out;
  out.reserve(pixels.size());
  for (std::size_t p : pixels) out.push_back(shade_pixel(plan, p, nullptr));
  return out;
}

Image VariantRenderer::shade(const MistakePlan& plan) {
  const Samples& s = samples();
  const int w = scene_.image.width, h = scene_.image.height;
  Image image(w, h, canonical_channels());
  const int r = image.channel_index("R"), a = image.channel_index("A"), amb = image.channel_index("ambient.R"),
            dif = image.channel_index("diffuse.R"), spe = image.channel_index("specular.R");
  // Rounded to float as the renderer's film does: a value beyond float's range (a
  // halfway vector not normalised raised to n = 5000) is held at ±FLT_MAX.
  const auto to_float = [](double v) { return static_cast<float>(std::clamp(v, -double(FLT_MAX), double(FLT_MAX))); };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int covered = 0;
      const AdsTerms t = shade_pixel(plan, static_cast<std::size_t>(y) * w + x, &covered);
      const Rgb combined = t.ambient + t.diffuse + t.specular;
      for (int c = 0; c < 3; ++c) {
        image.at(x, y, r + c) = to_float(combined[c]);
        image.at(x, y, amb + c) = to_float(t.ambient[c]);
        image.at(x, y, dif + c) = to_float(t.diffuse[c]);
        image.at(x, y, spe + c) = to_float(t.specular[c]);
      }
      image.at(x, y, a) = static_cast<float>(covered / static_cast<double>(s.per_pixel));
    }
  return image;
}

namespace {

// The sRGB transfer function on any value (the same formula past 1, odd below 0), as a
// mistaken writer computes it before its file clamps.
double encode(double v) {
  if (v < 0.0) return -encode(-v);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}
double decode(double v) {
  if (v < 0.0) return -decode(-v);
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

}  // namespace

Image as_srgb8_picture(const Image& image, bool terms) {
  std::vector<std::string> names = {"R", "G", "B"};
  if (image.has_channel("A")) names.emplace_back("A");
  if (terms)
    for (const std::string& c : image.channels)
      if (c.rfind("ambient.", 0) == 0 || c.rfind("diffuse.", 0) == 0 || c.rfind("specular.", 0) == 0)
        names.push_back(c);
  Image out(image.width, image.height, names);
  out.quantisation = "srgb8";
  for (std::size_t k = 0; k < names.size(); ++k) {
    const int from = image.channel_index(names[k]);
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        const double v = std::clamp(double(image.at(x, y, from)), 0.0, 1.0);
        // Alpha is stored linearly, colour through the transfer function.
        out.at(x, y, static_cast<int>(k)) =
            static_cast<float>((names[k] == "A" ? std::lround(255.0 * v) : srgb_code(v)) / 255.0);
      }
  }
  return out;
}

double mean_abs_difference(const Image& a, const Image& b) {
  double sum = 0.0;
  const int ra = a.channel_index("R"), rb = b.channel_index("R");
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 3; ++c) sum += std::fabs(double(a.at(x, y, ra + c)) - b.at(x, y, rb + c));
  return sum / (3.0 * a.width * a.height);
}

void apply_image_transform(MistakePlan::Transform transform, Image& image) {
  const int a = image.channel_index("A");
  std::vector<bool> colour(image.channels.size());  // the channels a writer's transfer function touches
  for (std::size_t c = 0; c < colour.size(); ++c) {
    const std::string& name = image.channels[c];
    colour[c] = static_cast<int>(c) != a && name.rfind("N.", 0) != 0 && name != "Z" && name != "id";
  }
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      for (int c = 0; c < image.channel_count(); ++c) {
        if (!colour[c]) continue;
        float& v = image.at(x, y, c);
        switch (transform) {
          case MistakePlan::Transform::gamma_twice: v = static_cast<float>(encode(v)); break;
          case MistakePlan::Transform::gamma_never: v = static_cast<float>(decode(v)); break;
          case MistakePlan::Transform::alpha_premultiplied:
            if (a >= 0) v *= image.at(x, y, a);
            break;
        }
      }
}

}  // namespace adsx
