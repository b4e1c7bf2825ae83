// Dispatch of the torus packet to the widest variant this build and CPU can run (the
// instruction sets of core/isa.h), and
// the scalar answer for the lanes a variant leaves undecided.

#include "geometry/torus_packet.h"

#include "core/isa.h"
#include "geometry/torus_detail.h"

#include <cmath>
#include <vector>

namespace adsx {

// Each variant's entry point (torus_packet_<isa>.cpp).
#ifdef ADSX_BUILD_AVX_VARIANTS
namespace packet_avx512 {
void certify_packet(const Torus&, const TorusRayPacket&, double, torus_detail::PacketCertificate&);
void certify_any_hit(const Torus&, const TorusRayPacket&, double, torus_detail::PacketCertificate&);
}
namespace packet_avx2 {
void certify_packet(const Torus&, const TorusRayPacket&, double, torus_detail::PacketCertificate&);
void certify_any_hit(const Torus&, const TorusRayPacket&, double, torus_detail::PacketCertificate&);
}
#endif
namespace packet_sse2 {
void certify_packet(const Torus&, const TorusRayPacket&, double, torus_detail::PacketCertificate&);
void certify_any_hit(const Torus&, const TorusRayPacket&, double, torus_detail::PacketCertificate&);
}

namespace {

using torus_detail::CertifyFunction;
using torus_detail::PacketCertificate;

Ray lane_ray(const TorusRayPacket& packet, int lane) {
  return Ray{Vec3(packet.origin[0][lane], packet.origin[1][lane], packet.origin[2][lane]),
             Vec3(packet.dir[0][lane], packet.dir[1][lane], packet.dir[2][lane])};
}

// The scalar query for one lane, into result.
void answer_lane(const Torus& torus, const TorusRayPacket& packet, double t_min, int lane,
                 TorusPacketResult& result) {
  const Ray ray = lane_ray(packet, lane);
  TorusSolveInfo info;
  if (const auto t = intersect_torus_near(torus, ray, t_min, packet.t_max[lane],
                                          packet.t_hint[lane], &info)) {
    result.t[lane] = *t;
    result.hit |= 1u << lane;
    if (info.used_hint) result.coherent |= 1u << lane;
  }
}

// Lanes the variant left undecided are asked again of the scalar query, which repeats
// the same frame and hint and then runs the robust solver.
template <CertifyFunction certify>
void packet_with_fallback(const Torus& torus, const TorusRayPacket& packet, double t_min,
                          TorusPacketResult& result) {
  PacketCertificate cert;
  certify(torus, packet, t_min, cert);
  result.hit = cert.certified;
  result.coherent = cert.certified;
  for (int lane = 0; lane < torus_packet_lanes; ++lane) {
    const unsigned bit = 1u << lane;
    if (cert.certified & bit) {
      result.t[lane] = cert.t[lane];
    } else if (cert.undecided & bit) {
      answer_lane(torus, packet, t_min, lane, result);
    }
  }
}

// Every lane through the scalar query: the reference the variants are tested against.
void packet_scalar(const Torus& torus, const TorusRayPacket& packet, double t_min,
                   TorusPacketResult& result) {
  result.hit = 0;
  result.coherent = 0;
  for (int lane = 0; lane < torus_packet_lanes; ++lane)
    if (packet.active & (1u << lane)) answer_lane(torus, packet, t_min, lane, result);
}

// The any-hit query: the variant's miss and hit certificates, then torus_occludes for
// the lanes they leave undecided.
template <CertifyFunction certify_any_hit>
unsigned occludes_with_fallback(const Torus& torus, const TorusRayPacket& packet, double t_min) {
  PacketCertificate cert;
  certify_any_hit(torus, packet, t_min, cert);
  unsigned blocked = cert.blocked;
  for (unsigned bits = cert.undecided; bits != 0; bits &= bits - 1) {
    const int lane = __builtin_ctz(bits);
    if (torus_occludes(torus, lane_ray(packet, lane), t_min, packet.t_max[lane]))
      blocked |= 1u << lane;
  }
  return blocked;
}

unsigned occludes_scalar(const Torus& torus, const TorusRayPacket& packet, double t_min) {
  unsigned blocked = 0;
  for (int lane = 0; lane < torus_packet_lanes; ++lane)
    if ((packet.active & (1u << lane)) &&
        torus_occludes(torus, lane_ray(packet, lane), t_min, packet.t_max[lane]))
      blocked |= 1u << lane;
  return blocked;
}

// One entry per instruction set of core/isa.h built here, widest first; then the
// scalar reference, which runs everywhere.
struct Variant {
  const char* name;
  TorusPacketFunction function;
  TorusOccludesPacketFunction occludes;
  bool runs_here;
};

std::vector<Variant> make_variants() {
  std::vector<Variant> variants;
  for (const Isa isa : all_isas) {
    Variant v{isa_name(isa), nullptr, nullptr, isa_runs_here(isa)};
    switch (isa) {
#ifdef ADSX_BUILD_AVX_VARIANTS
      case Isa::avx512:
        v.function = &packet_with_fallback<packet_avx512::certify_packet>;
        v.occludes = &occludes_with_fallback<packet_avx512::certify_any_hit>;
        break;
      case Isa::avx2:
        v.function = &packet_with_fallback<packet_avx2::certify_packet>;
        v.occludes = &occludes_with_fallback<packet_avx2::certify_any_hit>;
        break;
#endif
      case Isa::baseline:
        v.function = &packet_with_fallback<packet_sse2::certify_packet>;
        v.occludes = &occludes_with_fallback<packet_sse2::certify_any_hit>;
        break;
      default:
        continue;  // not built into this binary
    }
    variants.push_back(v);
  }
  variants.push_back({"scalar", &packet_scalar, &occludes_scalar, true});
  return variants;
}

const std::vector<Variant>& variants() {
  static const std::vector<Variant> list = make_variants();
  return list;
}

const Variant& widest() {
  for (const Variant& v : variants())
    if (v.runs_here) return v;
  return variants().back();  // scalar runs everywhere
}

}  // namespace

std::vector<std::string> torus_packet_variants() {
  std::vector<std::string> names;
  for (const Variant& v : variants())
    if (v.runs_here) names.emplace_back(v.name);
  return names;
}

TorusPacketFunction torus_packet_function(const std::string& variant) {
  for (const Variant& v : variants())
    if (variant == v.name && v.runs_here) return v.function;
  return nullptr;
}

TorusOccludesPacketFunction torus_occludes_packet_function(const std::string& variant) {
  for (const Variant& v : variants())
    if (variant == v.name && v.runs_here) return v.occludes;
  return nullptr;
}

void intersect_torus_near_packet(const Torus& torus, const TorusRayPacket& packet, double t_min,
                                 TorusPacketResult& result) {
  static const TorusPacketFunction function = widest().function;
  function(torus, packet, t_min, result);
}

unsigned torus_occludes_packet(const Torus& torus, const TorusRayPacket& packet, double t_min) {
  static const TorusOccludesPacketFunction function = widest().occludes;
  return function(torus, packet, t_min);
}

}  // namespace adsx
