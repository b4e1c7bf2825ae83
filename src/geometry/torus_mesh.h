#pragma once
// The mesh torus of docs/scene-format.md ("tessellation"), the one source of triangles
// for the reference renderer, the POV-Ray mesh2 and the Blender mesh.
// Ring index i = 0..rings−1 at angle 2πi/rings around +y, side index j = 0..sides−1 at
// angle 2πj/sides around the tube, j = 0 on the outer equator, j increasing towards +y
// first. Vertex index = i·sides + j. Vertex normals are the analytic normals. Each
// quad (i,j),(i+1,j),(i+1,j+1),(i,j+1) splits into two triangles wound
// counter-clockwise seen from outside (from the normal's side).
// Exact formula (θ_i = 2πi/rings, φ_j = 2πj/sides, evaluated in double, then rounded):
//   position = ((R + r cos φ) cos θ,  r sin φ,  −(R + r cos φ) sin θ)
//   normal   = (cos φ cos θ,          sin φ,    −cos φ sin θ)
// so increasing θ turns counter-clockwise seen from +y (right-hand rule about +y: +x
// rotates towards −z). With a = (i,j), b = (i+1,j), c = (i+1,j+1), d = (i,j+1), indices
// taken modulo rings and sides, quad (i,j) becomes triangles (a,b,c) then (a,c,d), at
// triangle index 2(i·sides + j) and 2(i·sides + j) + 1.
// Positions and normals are rounded to float32 (stored as doubles holding float
// values) so that a float consumer such as Blender sees exactly the same numbers.

#include "core/vec.h"

#include <array>
#include <vector>

namespace adsx {

struct TriangleMesh {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;  // unit (to float rounding), one per vertex
  std::vector<std::array<int, 3>> triangles;
};

// rings, sides >= 3 (throws InputError otherwise); radii finite, R >= 0, r > 0.
TriangleMesh make_torus_mesh(double major_radius, double minor_radius, int rings, int sides);

}  // namespace adsx
