#pragma once
// The POV-Ray backend (exporters/common/backend.h): povray 3.7 on the scene as written,
// one process per term render (docs/exporters.md, "POV-Ray").
// Modes: "" (POV-Ray's closed-form torus solver), "sturm" (its Sturm root finder).
// Faults (negative controls): roughness_not_inverted, fov_not_converted,
// handedness_not_flipped (writer.h, PovrayFault).
// Settings: executable (default "povray"), timeout_seconds (all renders of one scene
// together, default 300), threads (ignored: the bits do not depend on them).
// Throws InputError for an unknown mode or fault.

#include "exporters/common/backend.h"

#include <memory>

namespace adsx {

std::unique_ptr<Backend> make_povray_backend(const BackendSettings& settings);

}  // namespace adsx
