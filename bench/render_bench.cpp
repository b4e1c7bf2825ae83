// Render throughput of the reference renderer per effect set on the 1024² default
// scene (docs/performance.md). Run: build/adsx_render_bench --benchmark_repetitions=5
// --benchmark_report_aggregates_only=true

#include "render/renderer.h"
#include "render/tuning.h"
#include "scene/load.h"

#include <benchmark/benchmark.h>

#include <atomic>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace {

adsx::Scene scene_at_1024(const char* name) {
  adsx::Scene scene = adsx::load_scene(std::string(ADSX_SOURCE_DIR "/golden/scenes/") + name);
  scene.image.width = 1024;
  scene.image.height = 1024;
  return scene;
}

adsx::Scene default_scene() { return scene_at_1024("phong-positional.json"); }

void run(benchmark::State& state, const adsx::Effects& effects, bool coherent = true,
         const char* packet_variant = "", bool reuse_pixels = true,
         const adsx::Scene& scene = default_scene()) {
  adsx::TunedRenderOptions options;
  options.threads = static_cast<int>(state.range(0));
  options.force_effects = effects;
  options.coherent_primary_rays = coherent;
  options.packet_variant = packet_variant;
  options.reuse_released_pixels = reuse_pixels;
  std::int64_t rays = 0;
  double intersect = 0.0, shade = 0.0, output = 0.0;
  for (auto _ : state) {
    adsx::RenderStats stats;
    benchmark::DoNotOptimize(adsx::render(scene, options, &stats));
    rays += stats.primary_rays;
    intersect += stats.seconds_intersect;
    shade += stats.seconds_shade;
    output += stats.seconds_output;
  }
  state.counters["rays/s"] = benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
  // Per-iteration wall time of each phase (ms), so a change can be placed.
  const double per_ms = 1e3 / static_cast<double>(state.iterations());
  state.counters["intersect_ms"] = intersect * per_ms;
  state.counters["shade_ms"] = shade * per_ms;
  state.counters["output_ms"] = output * per_ms;
}

adsx::Effects effects(bool ambient, bool diffuse, bool specular, bool attenuation, bool shadows) {
  adsx::Effects e;
  e.ambient = ambient;
  e.diffuse = diffuse;
  e.specular = specular;
  e.attenuation = attenuation;
  e.shadows = shadows;
  return e;
}

void BM_AmbientOnly(benchmark::State& s) { run(s, effects(true, false, false, false, false)); }
void BM_AmbientDiffuse(benchmark::State& s) { run(s, effects(true, true, false, false, false)); }
// Each render after the first takes the pixels of the image the one before released
// (PixelBuffer::for_overwrite), as repeated renders in one process do.
void BM_FullAds(benchmark::State& s) { run(s, effects(true, true, true, false, false)); }
// Fresh zeros for every render, as the one render of a new process gets: the kernel
// zeroes each page the render touches.
void BM_FullAdsFreshImage(benchmark::State& s) {
  run(s, effects(true, true, true, false, false), true, "", false);
}
// Every primary ray through the robust solver, without the neighbouring hit's start.
void BM_FullAdsRobustOnly(benchmark::State& s) { run(s, effects(true, true, true, false, false), false); }
// The coherent path in each packet variant (geometry/torus_packet.h); the default
// above is the widest this CPU runs.
void BM_FullAdsPacketAvx2(benchmark::State& s) { run(s, effects(true, true, true, false, false), true, "avx2"); }
void BM_FullAdsPacketSse2(benchmark::State& s) { run(s, effects(true, true, true, false, false), true, "sse2"); }
void BM_FullAdsPacketScalar(benchmark::State& s) { run(s, effects(true, true, true, false, false), true, "scalar"); }
void BM_FullAdsAttenuation(benchmark::State& s) { run(s, effects(true, true, true, true, false)); }
void BM_FullAdsShadows(benchmark::State& s) { run(s, effects(true, true, true, false, true)); }
// Two interlocked tori shadowing each other (golden/scenes/interlocked-shadows.json at
// 1024², its own effects): every shadow ray is tested against both tori.
void BM_InterlockedShadows(benchmark::State& s) {
  run(s, effects(true, true, true, false, true), true, "", true,
      scene_at_1024("interlocked-shadows.json"));
}

// The memory floor under BM_FullAdsFreshImage: a fresh canonical image (what the first
// render() of a process allocates) and only the stores of the output loop. The pixels are copied from a
// finished render, one 16-pixel tile row at a time wherever the row covers anything,
// with the render's tiles shared out between the threads the same way.
void BM_ImageStoresOnly(benchmark::State& state) {
  const adsx::Scene scene = default_scene();
  const adsx::Image done = adsx::render(scene);
  const int threads = static_cast<int>(state.range(0));
  const int tiles_x = done.width / 16, tile_count = tiles_x * (done.height / 16);
  const std::size_t row_floats = 16 * done.channels.size();
  const int a = done.channel_index("A");
  for (auto _ : state) {
    adsx::Image image(done.width, done.height, done.channels);
    std::atomic<int> next{0};
    const auto work = [&] {
      for (int tile = next++; tile < tile_count; tile = next++) {
        const int x0 = (tile % tiles_x) * 16, y0 = (tile / tiles_x) * 16;
        for (int y = y0; y < y0 + 16; ++y) {
          bool covered = false;
          for (int x = x0; x < x0 + 16; ++x) covered = covered || done.at(x, y, a) > 0.0f;
          const std::size_t first = (static_cast<std::size_t>(y) * done.width + x0) * done.channels.size();
          if (covered) std::memcpy(&image.pixels[first], &done.pixels[first], row_floats * sizeof(float));
        }
      }
    };
    std::vector<std::thread> pool;
    for (int i = 1; i < threads; ++i) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
    benchmark::DoNotOptimize(image.pixels.data());
  }
}

}  // namespace

BENCHMARK(BM_ImageStoresOnly)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_AmbientOnly)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_AmbientDiffuse)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FullAds)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FullAdsFreshImage)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FullAdsRobustOnly)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FullAdsPacketAvx2)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FullAdsPacketSse2)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FullAdsPacketScalar)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FullAdsAttenuation)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FullAdsShadows)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_InterlockedShadows)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
