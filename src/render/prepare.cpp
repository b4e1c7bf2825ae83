// The scene, prepared once (prepared.h).

#include "render/prepared.h"

#include "render/film.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace adsx::render_detail {

namespace {

// An upper bound of |M v| / |v| for the linear part of m: the largest column length
// when the columns are orthogonal (every translate · rotate · scale), else the
// Frobenius norm. It sizes the world-space bounding sphere, so it must never be low.
double largest_stretch(const Transform& m) {
  const glm::dmat4& a = m.matrix();
  const Vec3 c0(a[0]), c1(a[1]), c2(a[2]);
  const double l0 = glm::length(c0), l1 = glm::length(c1), l2 = glm::length(c2);
  const double tolerance = 1e-12 * (l0 * l1 + l1 * l2 + l0 * l2);
  const bool orthogonal = std::fabs(glm::dot(c0, c1)) <= tolerance &&
                          std::fabs(glm::dot(c1, c2)) <= tolerance &&
                          std::fabs(glm::dot(c0, c2)) <= tolerance;
  return orthogonal ? std::max({l0, l1, l2}) * (1.0 + 1e-12)
                    : std::sqrt(l0 * l0 + l1 * l1 + l2 * l2);
}

// The light as the light loop reads it, its colours multiplied by the material's.
ShadingLight shading_light(const Light& light, const Material& m) {
  ShadingLight s;
  s.directional = light.type == LightType::directional;
  s.spot = light.type == LightType::spot;
  if (s.directional) s.to_light = -glm::normalize(light.direction);
  s.position = light.position;
  if (s.spot) {
    s.spot_axis = glm::normalize(light.direction);
    s.cos_cutoff = spot_cos_cutoff(light.cutoff_deg);
    s.exponent = light.exponent;
  }
  s.constant = light.attenuation.constant;
  s.linear = light.attenuation.linear;
  s.quadratic = light.attenuation.quadratic;
  s.diffuse = mul(light.diffuse, m.diffuse);
  s.specular = mul(light.specular, m.specular);
  return s;
}

// Prepared::coverage_only's conditions: when they hold, the one ambient term every
// covered sample has; else nothing.
std::optional<Rgb> coverage_ambient(const Scene& scene, const TunedRenderOptions& options,
                                    const Prepared& prep) {
  const Effects effects = options.force_effects.value_or(scene.effects);
  if (!options.coverage_primary_rays || options.extra_channels || prep.float32 || effects.diffuse ||
      effects.specular || options.solver != TorusSolver::robust || prep.objects.empty())
    return std::nullopt;
  if (!effects.ambient) return Rgb(0.0);  // every term is 0: which object is met cannot matter
  const Rgb& first = prep.materials[prep.objects.front().material].ambient;
  for (const PreparedObject& obj : prep.objects)
    if (prep.materials[obj.material].ambient != first) return std::nullopt;
  return first;
}

}  // namespace

Prepared prepare(const Scene& scene, const TunedRenderOptions& options) {
  Prepared prep;
  prep.camera = PinholeCamera(scene.camera, scene.image.width, scene.image.height);
  const int spp = options.samples_per_pixel > 0 ? options.samples_per_pixel
                                                : scene.image.samples_per_pixel;
  prep.offsets = sample_offsets(spp, scene.image.sample_pattern);
  prep.highlight = scene.specular_model == SpecularModel::phong ? HighlightModel::phong
                                                                : HighlightModel::blinn_phong;
  prep.extra_channels = options.extra_channels;
  prep.solver = options.solver;
  prep.gouraud = scene.interpolation == Interpolation::gouraud;
  prep.float32 = options.precision == Precision::float32;
  // The coherent path and the lanes are double's; in float every ray takes the scalar path.
  prep.coherent = options.coherent_primary_rays && options.solver == TorusSolver::robust && !prep.float32;
  prep.skip_empty_tiles = options.skip_empty_tiles;
  prep.lane_shading = options.lane_shading && !prep.float32;
  prep.packet = torus_packet_function(options.packet_variant);
  if (!prep.packet) prep.packet = &intersect_torus_near_packet;
  prep.occludes_packet = torus_occludes_packet_function(options.packet_variant);
  if (!prep.occludes_packet) prep.occludes_packet = &torus_occludes_packet;
  const Conventions& conventions = scene.conventions;
  prep.rules.gated = !conventions.specular_not_gated;
  prep.rules.times_n_dot_l = conventions.specular_times_ndotl;
  prep.rules.one_sided = conventions.one_sided;
  prep.rules.viewer_at_infinity = conventions.viewer_at_infinity;
  prep.rules.any = conventions.specular_not_gated || conventions.specular_times_ndotl || conventions.one_sided ||
                   conventions.viewer_at_infinity;
  prep.backward = -prep.camera.forward;

  for (const TorusObject& obj : scene.objects) {
    PreparedObject p;
    p.world_from_object = obj.world_from_object;
    p.object_from_world = obj.world_from_object.inverse();
    p.object_from_world_f = glm::mat4(p.object_from_world.matrix());
    p.torus = Torus{obj.major_radius, obj.minor_radius};
    if (obj.tessellation)
      p.mesh = std::make_shared<const MeshAccel>(make_torus_mesh(
          obj.major_radius, obj.minor_radius, obj.tessellation->rings, obj.tessellation->sides));
    p.material = obj.material;
    p.world_size = torus_bounding_radius(p.torus) * largest_stretch(p.world_from_object);
    p.world_centre = p.world_from_object.apply_point(Vec3(0.0));
    const double cull_radius = p.world_size * (1.0 + 1e-9);
    p.cull_radius_squared = cull_radius * cull_radius;
    p.eye_to_centre = p.world_centre - prep.camera.eye;
    const double distance = glm::length(p.eye_to_centre);
    const double radius = std::sqrt(p.cull_radius_squared);
    p.eye_near_cull = !(distance > radius * (1.0 + 1e-6));
    if (!p.eye_near_cull) p.cull_angle = std::asin(radius / distance);
    prep.objects.push_back(std::move(p));
  }

  Rgb ambient_light = scene.global_ambient;
  for (const Light& light : scene.lights) ambient_light += light.ambient;
  for (const Material& m : scene.materials) {
    PreparedMaterial p;
    p.ambient = mul(ambient_light, m.ambient);
    p.shininess = model_shininess(scene, m);
    for (const Light& light : scene.lights) p.lights.push_back(shading_light(light, m));
    prep.materials.push_back(std::move(p));
  }
  if (const std::optional<Rgb> ambient = coverage_ambient(scene, options, prep)) {
    prep.coverage_only = true;
    prep.coverage_pixels = coverage_pixels(prep, *ambient);
  }
  return prep;
}

}  // namespace adsx::render_detail
