// The lane variants of this build (the instruction sets of core/isa.h), and the entry
// points of ray_lanes.h and shade_lanes.h, which use the widest variant the CPU runs.

#include "render/lane_variants.h"

#include "core/isa.h"

namespace adsx {

// Each variant's functions (lanes_<isa>.cpp).
#define ADSX_DECLARE_LANES(ns)                                                                \
  namespace ns {                                                                              \
  void camera_directions(const PinholeCamera&, const double[ray_lanes], const double[ray_lanes], \
                         double[3][ray_lanes]);                                               \
  unsigned reaching_lanes(const double[3], double, const double[3][ray_lanes],                \
                          const double[ray_lanes]);                                           \
  void apply_vector_lanes(const double*, const double[3][ray_lanes], double[3][ray_lanes]);   \
  void apply_point_lanes(const double*, const double[3][ray_lanes], double[3][ray_lanes]);    \
  void shade_lanes(const LaneShading&, const LaneHits&, LaneShaded&);                         \
  }
#ifdef ADSX_BUILD_AVX_VARIANTS
ADSX_DECLARE_LANES(lanes_avx512)
ADSX_DECLARE_LANES(lanes_avx2)
#endif
ADSX_DECLARE_LANES(lanes_baseline)
#undef ADSX_DECLARE_LANES

namespace {

#define ADSX_LANE_VARIANT(name, ns)                                                       \
  LaneVariant {                                                                           \
    name, &ns::camera_directions, &ns::reaching_lanes, &ns::apply_vector_lanes,           \
        &ns::apply_point_lanes, &ns::shade_lanes                                          \
  }

const LaneVariant& widest() {
  static const LaneVariant chosen = lane_variants().front();
  return chosen;
}

}  // namespace

std::vector<LaneVariant> lane_variants() {
  std::vector<LaneVariant> variants;
  for (const Isa isa : all_isas) {
    if (!isa_runs_here(isa)) continue;
    switch (isa) {
#ifdef ADSX_BUILD_AVX_VARIANTS
      case Isa::avx512: variants.push_back(ADSX_LANE_VARIANT(isa_name(isa), lanes_avx512)); break;
      case Isa::avx2: variants.push_back(ADSX_LANE_VARIANT(isa_name(isa), lanes_avx2)); break;
#endif
      case Isa::baseline: variants.push_back(ADSX_LANE_VARIANT(isa_name(isa), lanes_baseline)); break;
      default: break;  // not built into this binary
    }
  }
  return variants;
}

void camera_directions(const PinholeCamera& camera, const double px[ray_lanes],
                       const double py[ray_lanes], double dir[3][ray_lanes]) {
  widest().camera_directions(camera, px, py, dir);
}

unsigned reaching_lanes(const double oc[3], double c, const double dir[3][ray_lanes],
                        const double nearest[ray_lanes]) {
  return widest().reaching_lanes(oc, c, dir, nearest);
}

void apply_vector_lanes(const glm::dmat4& m, const double in[3][ray_lanes],
                        double out[3][ray_lanes]) {
  widest().apply_vector_lanes(&m[0][0], in, out);
}

void apply_point_lanes(const glm::dmat4& m, const double in[3][ray_lanes],
                       double out[3][ray_lanes]) {
  widest().apply_point_lanes(&m[0][0], in, out);
}

void shade_lanes(const LaneShading& shading, const LaneHits& hits, LaneShaded& out) {
  widest().shade_lanes(shading, hits, out);
}

}  // namespace adsx
