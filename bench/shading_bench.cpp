// The cost of the shading edge cases of docs/model.md against an ordinary pixel: each
// must stay within 2× (docs/performance-log.md, "Shading edge cases"). One "pixel" is the
// light loop's work for one light: N·L, the highlight cosine, c^n and the attenuation.

#include "shading/ads.h"

#include <benchmark/benchmark.h>

#include <cmath>

namespace {

using adsx::Vec3;

struct Case {
  Vec3 n, l, v;
  double shininess, distance, kc, kq;
};

// A fixed set of 256 slightly different directions so the work is not constant-folded.
void run(benchmark::State& state, Case base) {
  Vec3 ls[256];
  for (int i = 0; i < 256; ++i)
    ls[i] = glm::normalize(base.l + Vec3(1e-3 * std::sin(i), 1e-3 * std::cos(i), 0.0));
  int i = 0;
  for (auto _ : state) {
    const Vec3& l = ls[i++ & 255];
    const double n_dot_l = glm::dot(base.n, l);
    const double c = adsx::phong_cosine(base.n, l, base.v);
    const double f = adsx::distance_attenuation(base.kc, 0.0, base.kq, base.distance);
    benchmark::DoNotOptimize(f * n_dot_l + f * adsx::highlight_power(c, base.shininess));
  }
}

const Vec3 up(0, 0, 1);
const Vec3 light = glm::normalize(Vec3(0.3, 0.2, 1));
const Vec3 mirror = glm::normalize(Vec3(-0.3, -0.2, 1));  // the mirror direction: c ≈ 1
const Vec3 off = glm::normalize(Vec3(-0.1, 0.5, 1));      // c well below 1

void BM_Ordinary(benchmark::State& s) { run(s, {up, light, off, 40, 3, 1, 0}); }
void BM_Shininess0(benchmark::State& s) { run(s, {up, light, off, 0, 3, 1, 0}); }
void BM_Shininess1e_3(benchmark::State& s) { run(s, {up, light, off, 1e-3, 3, 1, 0}); }
void BM_Shininess1e6(benchmark::State& s) { run(s, {up, light, mirror, 1e6, 3, 1, 0}); }
// c^n lands in the subnormal range (~1e-310) and is flushed to 0 by highlight_power.
void BM_SubnormalHighlight(benchmark::State& s) { run(s, {up, light, off, 2200, 3, 1, 0}); }
void BM_GrazingNdotL(benchmark::State& s) {
  run(s, {up, glm::normalize(Vec3(1, 0, 1e-17)), off, 40, 3, 1, 0});
}
void BM_AttenuationOverflow(benchmark::State& s) { run(s, {up, light, off, 40, 1e-200, 0, 1}); }
void BM_LightOppositeView(benchmark::State& s) { run(s, {up, light, -light, 40, 3, 1, 0}); }

}  // namespace

BENCHMARK(BM_Ordinary);
BENCHMARK(BM_Shininess0);
BENCHMARK(BM_Shininess1e_3);
BENCHMARK(BM_Shininess1e6);
BENCHMARK(BM_SubnormalHighlight);
BENCHMARK(BM_GrazingNdotL);
BENCHMARK(BM_AttenuationOverflow);
BENCHMARK(BM_LightOppositeView);

BENCHMARK_MAIN();
