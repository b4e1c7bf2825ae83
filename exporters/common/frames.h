#pragma once
// Frame conversions between adsx world space (right-handed, +y up, docs/conventions.md)
// and other programs' frames. Every function here is exact: it only permutes
// coordinates and flips signs, so no rounding is introduced.
// - POV-Ray needs no conversion of coordinates: its camera is made right-handed with
//   `right -x` (docs/exporters.md), so points and vectors are written as they are.
// - Blender is right-handed with +z up: blender_from_world is the rotation by +90°
//   about +x, (x, y, z) → (x, −z, y). It is a proper rotation (determinant +1), so
//   winding and handedness are kept.

#include "core/vec.h"

#include <glm/mat4x4.hpp>

namespace adsx {

Vec3 blender_from_world(const Vec3& p);
Vec3 world_from_blender(const Vec3& p);
// The same rotation as a matrix (column-major glm), to compose with world_from_object.
glm::dmat4 blender_from_world_matrix();

}  // namespace adsx
