// ns/ray of the analytic torus and the mesh BVH, per ray class, with the fraction of
// rays that needed the certifying fallback (counter "fallback"). The camera set is the
// renderer's case: a 1024² view at 5·(R+r) in which the torus covers about a third of
// the frame. Rays are generated once, outside the timed loop.

#include "geometry/mesh_accel.h"
#include "geometry/torus.h"
#include "geometry/torus_mesh.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

namespace adsx {
namespace {

const Torus ring{1.0, 0.25};

// Pixel-centre rays of a width×width pinhole camera at `eye` looking at the centre.
std::vector<Ray> camera_rays(const Vec3& eye, double fov_y_deg, int width) {
  const Vec3 w = glm::normalize(-eye);
  const Vec3 u = glm::normalize(glm::cross(w, Vec3(0, 1, 0)));
  const Vec3 v = glm::cross(u, w);
  const double h = std::tan(radians(fov_y_deg) / 2);
  std::vector<Ray> rays;
  rays.reserve(std::size_t(width) * width);
  for (int j = 0; j < width; ++j)
    for (int i = 0; i < width; ++i) {
      const double x = ((i + 0.5) / width * 2 - 1) * h, y = (1 - (j + 0.5) / width * 2) * h;
      rays.push_back(Ray{eye, glm::normalize(w + x * u + y * v)});
    }
  return rays;
}

// The renderer's view: eye at 5·S, 30° from the ring plane; the fov makes the torus
// cover about a third of the pixels.
const std::vector<Ray>& view_rays() {
  static const std::vector<Ray> rays = camera_rays(Vec3(0.0, 2.5, 4.33) * 1.25, 26.0, 1024);
  return rays;
}

std::vector<Ray> select(const std::vector<Ray>& all, bool hits) {
  std::vector<Ray> out;
  for (const Ray& r : all)
    if (intersect_torus(ring, r, 0.0, infinity).has_value() == hits) out.push_back(r);
  return out;
}

std::vector<Ray> grazing_rays(const Torus& t, int n) {
  std::mt19937_64 gen(7);
  auto uni = [&] { return double(gen() >> 11) * 0x1.0p-53; };
  std::vector<Ray> rays;
  for (int k = 0; k < n; ++k) {
    const double th = 2 * pi * uni(), ph = 2 * pi * uni();
    const double wr = t.major_radius + t.minor_radius * std::cos(ph);
    const Vec3 p(wr * std::cos(th), t.minor_radius * std::sin(ph), -wr * std::sin(th));
    const Vec3 nrm(std::cos(ph) * std::cos(th), std::sin(ph), -std::cos(ph) * std::sin(th));
    const Vec3 a = glm::normalize(glm::cross(nrm, std::abs(nrm.x) < 0.6 ? Vec3(1, 0, 0) : Vec3(0, 1, 0)));
    const double off = (uni() < 0.5 ? -1 : 1) * std::pow(10.0, -9 + 6 * uni()) * t.minor_radius;
    rays.push_back(Ray{p + off * nrm - 3.0 * a, a});
  }
  return rays;
}

void run(benchmark::State& state, const Torus& t, const std::vector<Ray>& rays) {
  std::size_t i = 0;
  for (auto _ : state) {
    double roots[4];
    benchmark::DoNotOptimize(torus_roots(t, rays[i], 0.0, infinity, roots));
    if (++i == rays.size()) i = 0;
  }
  long fallbacks = 0;
  for (const Ray& r : rays) {
    double roots[4];
    TorusSolveInfo info;
    torus_roots(t, r, 0.0, infinity, roots, TorusSolver::robust, &info);
    fallbacks += info.used_fallback;
  }
  state.counters["fallback"] = double(fallbacks) / double(rays.size());
  state.counters["rays"] = double(rays.size());
}

void BM_TorusViewAll(benchmark::State& s) { run(s, ring, view_rays()); }
void BM_TorusViewHits(benchmark::State& s) {
  static const auto rays = select(view_rays(), true);
  run(s, ring, rays);
  s.counters["hit_fraction"] = double(rays.size()) / double(view_rays().size());
}
void BM_TorusViewMisses(benchmark::State& s) {
  static const auto rays = select(view_rays(), false);
  run(s, ring, rays);
}
void BM_TorusGrazing(benchmark::State& s) {
  static const auto rays = grazing_rays(ring, 1 << 16);
  run(s, ring, rays);
}
void BM_TorusThinGrazing(benchmark::State& s) {
  static const Torus thin{1.0, 1e-3};
  static const auto rays = grazing_rays(thin, 1 << 16);
  run(s, thin, rays);
}

// Solver variants on the view's hits: what the robustness costs.
void BM_TorusViewHitsSolver(benchmark::State& state) {
  static const auto rays = select(view_rays(), true);
  const auto solver = TorusSolver(state.range(0));
  std::size_t i = 0;
  for (auto _ : state) {
    double roots[4];
    benchmark::DoNotOptimize(torus_roots(ring, rays[i], 0.0, infinity, roots, solver));
    if (++i == rays.size()) i = 0;
  }
}

void BM_TorusFirstHitView(benchmark::State& state) {
  const auto& rays = view_rays();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(intersect_torus(ring, rays[i], 0.0, infinity));
    if (++i == rays.size()) i = 0;
  }
}

void BM_MeshView(benchmark::State& state) {
  static const MeshAccel accel(make_torus_mesh(1.0, 0.25, int(state.range(0)), int(state.range(0)) / 2));
  const auto& rays = view_rays();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(accel.intersect(rays[i], 0.0, infinity));
    i = (i + 7919) % rays.size();  // stride: a mix of hits and misses
  }
}

void BM_MeshBuild(benchmark::State& state) {
  const TriangleMesh mesh = make_torus_mesh(1.0, 0.25, 512, 256);
  for (auto _ : state) benchmark::DoNotOptimize(MeshAccel(mesh));
}

BENCHMARK(BM_TorusViewAll);
BENCHMARK(BM_TorusViewHits);
BENCHMARK(BM_TorusViewMisses);
BENCHMARK(BM_TorusGrazing);
BENCHMARK(BM_TorusThinGrazing);
BENCHMARK(BM_TorusViewHitsSolver)->Arg(int(TorusSolver::closed_form))->Arg(int(TorusSolver::closed_form_newton))->Arg(int(TorusSolver::robust));
BENCHMARK(BM_TorusFirstHitView);
BENCHMARK(BM_MeshView)->Arg(96)->Arg(512);
BENCHMARK(BM_MeshBuild)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace adsx

BENCHMARK_MAIN();
