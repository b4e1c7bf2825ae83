// The reference renderer's tile loop (renderer.h): the scene prepared (prepared.h), the
// image cut into tiles that threads take in turn; per tile, intersect every sample, shade
// the hits (sample_path.h, lane_path.h), write the pixels (film.h). Each phase is timed.

#include "render/renderer.h"

#include "core/error.h"
#include "core/stopwatch.h"
#include "render/film.h"
#include "render/lane_path.h"
#include "render/prepared.h"
#include "render/sample_path.h"
#include "render/tuning.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <thread>
#include <utility>
#include <vector>

namespace adsx {

using namespace render_detail;

namespace {

// In a tile's first row the samples have no row above; a group of this many takes its
// hints from the answer just before it (render_tile).
constexpr std::size_t first_row_group = 8;

struct ThreadTotals {
  std::int64_t primary_rays = 0, hits = 0, shadow_rays = 0, coherent = 0, in_empty_tiles = 0;
  double intersect = 0.0, shade = 0.0, output = 0.0;
};

// Angle between two vectors, accurate near 0 (acos of a dot product is not).
double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// True when no camera ray through the raster rectangle [x0, x1] × [y0, y1] comes near
// any object's cull sphere, so that every sample would be culled: the tile keeps the
// zeros the image starts with. The rays form a pyramid, bounded by the cone around
// its centre ray through the farthest corner; a ray meets a sphere seen from outside
// only within the sphere's angular radius of its centre. 1e-6 rad covers the rounding
// of atan2 and of the directions (~1e-15) many times over.
bool tile_misses_everything(const Prepared& prep, int x0, int y0, int x1, int y1) {
  constexpr double angle_margin = 1e-6;
  const PinholeCamera& cam = prep.camera;
  const auto direction = [&](double px, double py) {
    const double ndc_x = px / cam.width * 2.0 - 1.0, ndc_y = 1.0 - py / cam.height * 2.0;
    return cam.forward + (ndc_x * cam.half_width) * cam.right + (ndc_y * cam.half_height) * cam.true_up;
  };
  const Vec3 axis = direction(0.5 * (x0 + x1), 0.5 * (y0 + y1));
  double cone = 0.0;
  for (const double px : {double(x0), double(x1)})
    for (const double py : {double(y0), double(y1)})
      cone = std::max(cone, angle_between(axis, direction(px, py)));
  for (const PreparedObject& obj : prep.objects) {
    if (obj.eye_near_cull) return false;
    if (!(angle_between(axis, obj.eye_to_centre) > cone + obj.cull_angle + angle_margin))
      return false;
  }
  return true;
}

// The first roots of one tile row's samples [row_start, row_end): every one through the
// robust solver without the coherent path (another solver, or switched off); else its
// packets, each sample hinted from the ones above it in the tile, up to `rows_above`
// rows of row_length samples. In the tile's first row the first sample has no hint and
// the others share the sample just before their group (first_row_group).
void intersect_row(const Prepared& prep, std::size_t row_start, std::size_t row_end,
                   std::size_t row_length, bool first_row, int rows_above,
                   std::vector<SampleHit>& hits, const std::vector<Ray>& rays,
                   ThreadTotals& totals) {
  if (!prep.coherent) {
    for (std::size_t j = row_start; j < row_end; ++j) intersect_sample(prep, rays[j], nullptr, hits[j]);
    return;
  }
  std::size_t j = row_start;
  if (first_row) {
    totals.coherent += intersect_sample(prep, rays[j], nullptr, hits[j]);
    ++j;
  }
  const std::size_t group = first_row ? first_row_group : torus_packet_lanes;
  for (; j < row_end; j += group) {
    const int n = static_cast<int>(std::min(group, row_end - j));
    const Neighbours from = first_row ? Neighbours{&hits[j - 1], 0, 0, 1}
                                      : Neighbours{&hits[j - row_length], 1, row_length, rows_above};
    totals.coherent += intersect_samples(prep, &rays[j], from, n, &hits[j]);
  }
}

// A render thread's buffers, reused from tile to tile.
struct TileScratch {
  std::vector<SampleHit> hits;
  std::vector<ShadedSample> shaded;
  std::vector<Ray> rays;
  std::vector<std::uint8_t> covered;  // the coverage-only path's answers, 1 per sample
};

// True when the tile [x0, x1) × [y0, y1) has nothing to trace (no object can reach it):
// it keeps or gets zeros, its rays counted.
bool empty_tile(const Prepared& prep, int x0, int y0, int x1, int y1, const Target& target,
                ThreadTotals& totals) {
  if (!prep.skip_empty_tiles || !tile_misses_everything(prep, x0, y0, x1, y1)) return false;
  const auto count = static_cast<std::int64_t>(x1 - x0) * (y1 - y0) *
                     static_cast<std::int64_t>(prep.offsets.size());
  totals.primary_rays += count;
  totals.in_empty_tiles += count;
  if (!target.zeroed) store_zero_rows(x0, y0, x1, y1, target.image);
  return true;
}

// A tile of a coverage-only image (Prepared::coverage_only): each sample asked whether
// it meets anything, each pixel looked up from its count of covered samples.
void render_coverage_tile(const Prepared& prep, int x0, int y0, const Target& target,
                          TileScratch& scratch, ThreadTotals& totals) {
  const int x1 = std::min(x0 + tile_size, target.image.width);
  const int y1 = std::min(y0 + tile_size, target.image.height);
  if (empty_tile(prep, x0, y0, x1, y1, target, totals)) return;
  const std::size_t row = static_cast<std::size_t>(x1 - x0) * prep.offsets.size();
  scratch.covered.resize(row * (y1 - y0));
  auto start = Clock::now();
  std::uint8_t* covered = scratch.covered.data();
  for (int y = y0; y < y1; ++y, covered += row)
    for (std::size_t j = 0; j < row; j += torus_packet_lanes) {
      const int n = static_cast<int>(std::min<std::size_t>(torus_packet_lanes, row - j));
      double dir[3][torus_packet_lanes];
      camera_lanes(prep, x0, y, j, row, dir);
      const unsigned bits = cover_samples(prep, dir, n);
      for (int i = 0; i < n; ++i) covered[j + i] = (bits >> i) & 1u;
      totals.hits += count_lanes(bits);
    }
  totals.primary_rays += static_cast<std::int64_t>(scratch.covered.size());
  totals.intersect += seconds_since(start);

  start = Clock::now();
  write_coverage_rows(prep, scratch.covered.data(), x0, y0, x1, y1, target);
  totals.output += seconds_since(start);
}

template <unsigned F>
void render_tile(const Prepared& prep, int x0, int y0, const Target& target,
                 TileScratch& scratch, ThreadTotals& totals) {
  const int x1 = std::min(x0 + tile_size, target.image.width);
  const int y1 = std::min(y0 + tile_size, target.image.height);
  if (empty_tile(prep, x0, y0, x1, y1, target, totals)) return;
  const std::size_t spp = prep.offsets.size();
  const std::size_t count = static_cast<std::size_t>(x1 - x0) * (y1 - y0) * spp;
  std::vector<SampleHit>& hits = scratch.hits;
  hits.resize(count);
  scratch.shaded.resize(count);
  scratch.rays.resize(count);

  auto start = Clock::now();
  // A sample's neighbours (intersect_row's hints) lie inside the tile, so the answers do
  // not depend on the thread count.
  const std::size_t row = static_cast<std::size_t>(x1 - x0) * spp;
  for (int y = y0; y < y1; ++y) {
    const std::size_t row_start = static_cast<std::size_t>(y - y0) * row;
    camera_row(prep, x0, x1, y, &scratch.rays[row_start]);
    intersect_row(prep, row_start, row_start + row, row, y == y0, std::min(y - y0, 3), hits,
                  scratch.rays, totals);
  }
  for (const SampleHit& hit : hits) totals.hits += hit.object >= 0;
  totals.primary_rays += static_cast<std::int64_t>(count);
  totals.intersect += seconds_since(start);

  start = Clock::now();
  shade_tile<F>(prep, scratch.rays.data(), hits.data(), count, scratch.shaded.data(),
                totals.shadow_rays);
  totals.shade += seconds_since(start);

  start = Clock::now();
  if (spp == 1)
    write_tile_rows<true>(prep, hits.data(), scratch.shaded.data(), x0, y0, x1, y1, target);
  else
    write_tile_rows<false>(prep, hits.data(), scratch.shaded.data(), x0, y0, x1, y1, target);
  totals.output += seconds_since(start);
}

using TileFunction = void (*)(const Prepared&, int, int, const Target&, TileScratch&,
                              ThreadTotals&);

template <std::size_t... I>
constexpr auto make_kernel_table(std::index_sequence<I...>) {
  return std::array<TileFunction, sizeof...(I)>{&render_tile<static_cast<unsigned>(I)>...};
}

TileFunction select_kernel(unsigned flags) {
  static constexpr auto table = make_kernel_table(std::make_index_sequence<1u << k_flag_count>{});
  return table[flags];
}

using ShadeFunction = void (*)(const Prepared&, const Ray&, const SampleHit&, ShadedSample&,
                              std::int64_t&);

template <std::size_t... I>
constexpr auto make_shade_table(std::index_sequence<I...>) {
  return std::array<ShadeFunction, sizeof...(I)>{&shade_sample<static_cast<unsigned>(I)>...};
}

using ShadeTileFunction = void (*)(const Prepared&, const Ray*, const SampleHit*, std::size_t,
                                   ShadedSample*, std::int64_t&);

template <std::size_t... I>
constexpr auto make_shade_tile_table(std::index_sequence<I...>) {
  return std::array<ShadeTileFunction, sizeof...(I)>{&shade_tile<static_cast<unsigned>(I)>...};
}

}  // namespace

namespace {

// A probe from one traced and shaded sample: what render() computed, and the geometry
// the diagnosis re-shades (diagnosis/variant.h): the normal before its face flip, and a
// mesh hit's triangle and barycentrics.
void fill_probe(const Prepared& prep, const Ray& ray, const SampleHit& hit, const ShadedSample& shaded,
                SampleProbe& probe) {
  const PreparedObject& obj = prep.objects[hit.object];
  const Vec3 n_object = obj.mesh ? obj.mesh->shading_normal(hit.mesh_hit) : torus_normal(obj.torus, hit.p_object);
  probe.hit = true;
  probe.object = hit.object;
  probe.t = hit.t;
  probe.point = ray.at(hit.t);
  probe.normal = shaded.normal;
  probe.outward_normal = glm::normalize(obj.world_from_object.apply_normal(n_object));
  if (obj.mesh) {
    probe.triangle = hit.mesh_hit.triangle;
    probe.barycentric[0] = hit.mesh_hit.b0;
    probe.barycentric[1] = hit.mesh_hit.b1;
    probe.barycentric[2] = hit.mesh_hit.b2;
  }
  probe.ambient = shaded.terms.ambient;
  probe.diffuse = shaded.terms.diffuse;
  probe.specular = shaded.terms.specular;
}

}  // namespace

SampleProbe probe_sample(const Scene& scene, double px, double py) {
  static constexpr auto table = make_shade_table(std::make_index_sequence<1u << k_flag_count>{});
  TunedRenderOptions options;
  options.extra_channels = true;
  const Prepared prep = prepare(scene, options);
  const Ray ray = prep.camera.ray_through(px, py);
  SampleHit hit;
  intersect_sample(prep, ray, nullptr, hit);
  SampleProbe probe;
  if (hit.object < 0) return probe;
  ShadedSample shaded;
  std::int64_t shadow_rays = 0;
  table[kernel_flags(scene.effects, prep.highlight)](prep, ray, hit, shaded, shadow_rays);
  fill_probe(prep, ray, hit, shaded, probe);
  return probe;
}

std::vector<SampleProbe> probe_samples(const Scene& scene, const std::vector<double>& px,
                                       const std::vector<double>& py) {
  static constexpr auto table = make_shade_tile_table(std::make_index_sequence<1u << k_flag_count>{});
  TunedRenderOptions options;
  options.extra_channels = true;
  const Prepared prep = prepare(scene, options);
  const std::size_t n = std::min(px.size(), py.size());
  std::vector<Ray> rays(n);
  std::vector<SampleHit> hits(n);
  std::vector<ShadedSample> shaded(n);
  for (std::size_t i = 0; i < n; ++i) {
    rays[i] = prep.camera.ray_through(px[i], py[i]);
    intersect_sample(prep, rays[i], nullptr, hits[i]);
  }
  std::int64_t shadow_rays = 0;
  table[kernel_flags(scene.effects, prep.highlight)](prep, rays.data(), hits.data(), n,
                                                      shaded.data(), shadow_rays);
  std::vector<SampleProbe> probes(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (hits[i].object < 0) continue;
    fill_probe(prep, rays[i], hits[i], shaded[i], probes[i]);
  }
  return probes;
}

Image render(const Scene& scene, const RenderOptions& options, RenderStats* stats) {
  TunedRenderOptions defaults;
  static_cast<RenderOptions&>(defaults) = options;
  return render(scene, defaults, stats);
}

Image render(const Scene& scene, const TunedRenderOptions& options, RenderStats* stats) {
  const auto start = Clock::now();
  if (scene.objects.empty() || scene.image.width <= 0 || scene.image.height <= 0)
    throw InputError(scene.name + ": nothing to render");
  const Prepared prep = prepare(scene, options);
  const Effects effects = options.force_effects.value_or(scene.effects);
  const TileFunction kernel = prep.coverage_only
                                  ? &render_coverage_tile
                                  : select_kernel(kernel_flags(effects, prep.highlight));
  const double setup_seconds = seconds_since(start);

  // Pixels from the last image released, when it had this size: every tile then stores
  // every row, and the kernel zeroes no fresh pages (docs/performance-log.md).
  std::vector<std::string> channels = output_channels(options.extra_channels);
  const std::size_t floats =
      static_cast<std::size_t>(scene.image.width) * scene.image.height * channels.size();
  bool zeroed = true;
  Image image(scene.image.width, scene.image.height, std::move(channels),
              options.reuse_released_pixels ? PixelBuffer::for_overwrite(floats, &zeroed)
                                            : PixelBuffer(floats));
  const Target target{image, zeroed};
  check_channel_layout(image, options.extra_channels);

  const int tiles_x = (image.width + tile_size - 1) / tile_size;
  const int tiles_y = (image.height + tile_size - 1) / tile_size;
  const int tile_count = tiles_x * tiles_y;
  int threads = options.threads > 0 ? options.threads
                                    : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, std::max(1, tile_count));

  std::atomic<int> next_tile{0};
  std::vector<ThreadTotals> totals(threads);
  auto worker = [&](int index) {
    TileScratch scratch;
    for (int tile = next_tile++; tile < tile_count; tile = next_tile++)
      kernel(prep, (tile % tiles_x) * tile_size, (tile / tiles_x) * tile_size, target, scratch,
             totals[index]);
    store_fence();  // this thread's streaming stores into the image, before the join
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker, i);
  worker(0);
  for (std::thread& t : pool) t.join();

  if (stats) {
    *stats = RenderStats{};
    stats->effects = effects;
    stats->threads = threads;
    stats->reused_pixels = !zeroed;
    stats->coverage_only = prep.coverage_only;
    for (const ThreadTotals& t : totals) {
      stats->primary_rays += t.primary_rays;
      stats->hits += t.hits;
      stats->shadow_rays += t.shadow_rays;
      stats->coherent_solves += t.coherent;
      stats->rays_in_empty_tiles += t.in_empty_tiles;
      stats->seconds_intersect += t.intersect / threads;
      stats->seconds_shade += t.shade / threads;
      stats->seconds_output += t.output / threads;
    }
    stats->seconds_setup = setup_seconds;
    stats->seconds_total = seconds_since(start);
  }
  return image;
}

}  // namespace adsx
