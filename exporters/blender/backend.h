#pragma once
// The Blender backend (exporters/common/backend.h): Cycles on the tessellated scene, a
// whole batch in one Blender process (docs/exporters.md, "Blender").
// Modes: "" (shader nodes: the model in Cycles node math, exact to ~1e-5), "physical"
// (lamps and BSDFs: approximate, no ambient).
// Faults (negative controls): the BlenderFault names of blender.h, e.g. wrong_axes,
// horizontal_fov, default_sampling, plain_power.
// Settings: executable (default "blender"), timeout_seconds (per job, default 120),
// threads (Cycles threads, default 1: at 1 spp the image does not depend on them).
// Throws InputError for an unknown mode or fault.

#include "exporters/common/backend.h"

#include <memory>

namespace adsx {

std::unique_ptr<Backend> make_blender_backend(const BackendSettings& settings);

}  // namespace adsx
