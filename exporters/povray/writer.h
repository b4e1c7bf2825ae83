#pragma once
// The POV-Ray 3.7 writer: a Scene becomes one .pov file and one .ini file
// (docs/exporters.md, "POV-Ray"). Conventions:
// - World coordinates are written unchanged. POV-Ray's camera is made right-handed with
//   a negative `right` vector (the handedness test of Parse_Camera), so its image
//   equals ours; camera_for_povray documents the derivation.
// - The .pov renders the combined image by default (or, when the combined image is not
//   expressible, the first term that is); `Declare=ADSX_TERM=k` selects one term alone:
//   0 combined, 1 ambient, 2 diffuse, 3 specular (PovrayTerm).
// - Every number is written to read back as the same double (exporters/common/format.h);
//   scene names and paths appear only in comments, through comment_text.
// - Expressibility is per term (povray_expressibility): a term POV-Ray cannot render
//   exactly is left out of the .pov; a scene with no such term is refused (write_povray
//   throws InputError with the reason). "Exact" means: the same formula,
//   evaluated in POV-Ray's float colour arithmetic (a few float ULP from the reference's
//   double), which is far below the half-float precision of its output.

#include "exporters/common/backend.h"
#include "scene/scene.h"

#include <string>

namespace adsx {

enum class PovrayTerm { combined = 0, ambient = 1, diffuse = 2, specular = 3 };
const char* to_string(PovrayTerm term);  // "combined", "ambient", "diffuse", "specular"

// Deliberately wrong mappings, for the negative controls of the conformance tests only.
enum class PovrayFault {
  none,
  roughness_not_inverted,  // Blinn: `roughness n` instead of 1/n
  fov_not_converted,       // vertical fov written as POV-Ray's horizontal `angle`
  handedness_not_flipped,  // `right +x`: the image comes out mirrored
};

struct PovrayWriterOptions {
  PovrayFault fault = PovrayFault::none;
  // POV-Ray's Sturm root finder for analytic tori instead of its closed form: for the
  // accuracy/time study (docs/accuracy.md); numerics.md measures where each fails.
  bool sturm = false;
};

// Per component: exact, or not expressible with a one-line reason (the first problem
// found for that term). Coverage is exact when any term is.
TermSupport povray_expressibility(const Scene& scene);

// The POV-Ray camera vectors, as written (see writer.cpp for the derivation).
struct PovrayCamera {
  Vec3 location{0.0};
  Vec3 look_at{0.0};
  Vec3 sky{0.0, 1.0, 0.0};
  Vec3 right{-1.0, 0.0, 0.0};
  Vec3 up{0.0, 1.0, 0.0};
  Vec3 direction{0.0, 0.0, 1.0};
  double angle_deg = 90.0;  // horizontal field of view
};
PovrayCamera camera_for_povray(const Scene& scene, PovrayFault fault = PovrayFault::none);

struct PovrayFiles {
  std::string pov;  // the scene description
  std::string ini;  // the render options (size, sampling, EXR with alpha, no display)
  bool has_term[4] = {true, false, false, false};  // which PovrayTerm renders are meaningful
  TermSupport terms;  // povray_expressibility of the scene
};

// Throws InputError when no term of the scene is expressible.
PovrayFiles write_povray(const Scene& scene, const PovrayWriterOptions& options = {});

// Writes <directory>/<stem>.pov and <stem>.ini (the directory must exist). The .ini
// names the .pov by its file name, so `povray <stem>.ini` works from that directory.
void write_povray_files(const PovrayFiles& files, const std::string& directory,
                        const std::string& stem);

}  // namespace adsx
