#pragma once
// Whether a backend can render a scene as the model defines it (docs/architecture.md).
// A backend never approximates silently: it says exact, approximate (with the reason)
// or not expressible (with the reason), and the suite reports that instead of a diff.
// Shared by the POV-Ray and Blender exporters: extend, do not change.

#include <string>
#include <utility>

namespace adsx {

enum class Fidelity { exact, approximate, not_expressible };

struct Expressibility {
  Fidelity fidelity = Fidelity::exact;
  std::string reason;  // one line; empty when exact

  bool exact() const { return fidelity == Fidelity::exact; }
  static Expressibility exactly() { return {}; }
  static Expressibility not_expressible(std::string why) {
    return {Fidelity::not_expressible, std::move(why)};
  }
};

}  // namespace adsx
