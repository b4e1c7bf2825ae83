#pragma once
// Text that exporters write into another program's source (POV-Ray SDL, Blender
// Python). Conventions:
// - Numbers are written so that the reader gets back the same double: the shortest
//   decimal that round-trips (std::to_chars), e.g. 0.1 → "0.1", 1e20 → "1e+20",
//   -0.0 → "-0". Both POV-Ray (strtod) and Python (float()) read these exactly.
// - A non-finite number is never written: format_number throws InputError, because no
//   exporter may silently emit "inf" or "nan".
// - User text (scene names, descriptions, paths) is never written as code; at most as
//   a one-line comment produced by comment_text.
// Stable API shared by the POV-Ray and Blender exporters: extend, do not change.

#include "core/vec.h"

#include <string>

namespace adsx {

// Shortest round-trip decimal of a finite double. Throws InputError if not finite.
std::string format_number(double value);

// Whether `token` is one whole finite number (strtod's syntax); it is stored in value.
bool parse_finite_number(const std::string& token, double& value);

// "x<sep>y<sep>z" with format_number; e.g. format_vec3(v, ", ") → "1, 0.5, -2".
std::string format_vec3(const Vec3& v, const std::string& separator = ", ");

// User text made safe for a single-line comment: every byte outside printable ASCII
// (newlines, tabs, control and non-ASCII bytes) becomes '?', so the comment cannot end
// early or hide anything; the result is at most max_length bytes ("..." when cut).
std::string comment_text(const std::string& text, std::size_t max_length = 200);

}  // namespace adsx
