#pragma once
// The reference renderer's knobs for tests and benchmarks only: each switches one
// optimisation off or pins one choice, and none may change a bit of the image
// (tests/unit/render holds each to that). render() of renderer.h runs with the
// defaults; nothing a user runs sets them.

#include "render/renderer.h"

#include <optional>
#include <string>

namespace adsx {

struct TunedRenderOptions : RenderOptions {
  // Run the kernel of this effect set instead of the scene's own: specialisation must
  // never change values.
  std::optional<Effects> force_effects;
  // false: every primary ray through the robust solver, instead of starting from the
  // neighbouring sample's hit (intersect_torus_near).
  bool coherent_primary_rays = true;
  // false: the primary rays of an image that needs only coverage (ambient alone, one
  // ambient colour) are solved for their first root too, instead of asked whether they
  // meet anything (the any-hit packets).
  bool coverage_primary_rays = true;
  // false: every hit shaded one by one, instead of 8 hits of an analytic torus at a
  // time in SIMD lanes.
  bool lane_shading = true;
  // false: tiles that no object can reach are traced too.
  bool skip_empty_tiles = true;
  // false: never take a released image's pixels (PixelBuffer::for_overwrite); fresh
  // zeros, as the one render of a new process gets.
  bool reuse_released_pixels = true;
  // The packet variant of geometry/torus_packet.h for the coherent path and the shadow
  // rays ("avx512", "avx2", "sse2", "scalar"); empty, or one this CPU cannot run, means
  // the widest it can.
  std::string packet_variant;
};

Image render(const Scene& scene, const TunedRenderOptions& options, RenderStats* stats = nullptr);

}  // namespace adsx
