#pragma once
// Private to src/render: the per-ray set-up of 16 rays at once (primary rays, and the
// shadow rays' transforms), lane by lane in structure-of-arrays form, for the packet
// path of renderer.cpp. Each function repeats
// the scalar code it names operation for operation (no FMA contraction), so the lanes
// hold exactly the values the scalar code computes; the render tests compare images
// bit for bit. Built for AVX-512, AVX2 and the baseline; the widest the CPU runs is used
// (lane_variants.h).

#include "geometry/torus_packet.h"
#include "scene/camera.h"

#include <glm/mat4x4.hpp>

namespace adsx {

constexpr int ray_lanes = torus_packet_lanes;  // the rays of one torus packet

// PinholeCamera::ray_through's unit directions for raster positions (px[i], py[i]).
void camera_directions(const PinholeCamera& camera, const double px[ray_lanes],
                       const double py[ray_lanes], double dir[3][ray_lanes]);

// The renderer's sphere cull (renderer.cpp, `culled`) for rays from one origin: bit i
// set when ray i can reach the sphere before nearest[i]. oc = origin − centre and
// c = oc·oc − radius², as the scalar code computes them.
unsigned reaching_lanes(const double oc[3], double c, const double dir[3][ray_lanes],
                        const double nearest[ray_lanes]);

// Transform::apply_vector and apply_point with matrix m, lane by lane.
void apply_vector_lanes(const glm::dmat4& m, const double in[3][ray_lanes],
                        double out[3][ray_lanes]);
void apply_point_lanes(const glm::dmat4& m, const double in[3][ray_lanes],
                       double out[3][ray_lanes]);

}  // namespace adsx
