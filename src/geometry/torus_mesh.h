#pragma once
// The mesh torus of SCENE-FORMAT.md, the one source of triangles for the reference
// renderer, the POV-Ray mesh2 and the Blender mesh.
// Ring index i = 0..rings−1 at angle 2πi/rings around +y, side index j = 0..sides−1 at
// angle 2πj/sides around the tube, j = 0 on the outer equator, j increasing towards +y
// first. Vertex index = i·sides + j. Vertex normals are the analytic normals. Each
// quad (i,j),(i+1,j),(i+1,j+1),(i,j+1) splits into two triangles wound
// counter-clockwise seen from outside (from the normal's side).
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

// rings, sides >= 3.
TriangleMesh make_torus_mesh(double major_radius, double minor_radius, int rings, int sides);

}  // namespace adsx
