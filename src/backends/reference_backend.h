#pragma once
// The reference renderer as a backend (exporters/common/backend.h): render/renderer.h on
// the scene as written. In the suite it is a second render with one thread, compared
// bit for bit with the first (the determinism check).
// Settings: threads (0: one per hardware thread). No modes, no faults, no executable.

#include "exporters/common/backend.h"

#include <memory>

namespace adsx {

std::unique_ptr<Backend> make_reference_backend(const BackendSettings& settings);

}  // namespace adsx
