// Writes the .pov and .ini of a scene (writer.h). The mapping of colours and finishes
// is in mapping.cpp; this file only turns it into text.

#include "exporters/povray/writer.h"

#include "core/error.h"
#include "exporters/common/format.h"
#include "exporters/povray/mapping.h"
#include "geometry/torus_mesh.h"
#include "image/image.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace adsx {

using povray_detail::Mapping;
using povray_detail::TermSetup;

const char* to_string(PovrayTerm term) {
  switch (term) {
    case PovrayTerm::combined: return "combined";
    case PovrayTerm::ambient: return "ambient";
    case PovrayTerm::diffuse: return "diffuse";
    case PovrayTerm::specular: return "specular";
  }
  return "?";
}

TermSupport povray_expressibility(const Scene& scene) {
  Mapping mapping;
  TermSupport support = povray_detail::build_mapping(scene, mapping);
  if (!support.any() && support.renders(Component::coverage))
    support[Component::coverage] =
        Expressibility::not_expressible("no term of the scene is expressible");
  return support;
}

namespace povray_detail {

Component term_component(PovrayTerm term) {
  switch (term) {
    case PovrayTerm::combined: return Component::combined;
    case PovrayTerm::ambient: return Component::ambient;
    case PovrayTerm::diffuse: return Component::diffuse;
    case PovrayTerm::specular: return Component::specular;
  }
  return Component::combined;
}

}  // namespace povray_detail

// The camera, derived (docs/exporters.md, "Camera"). POV-Ray's Parse_Camera with
// look_at rebuilds the basis as D̂ = normalize(look_at − location),
// R̂ = normalize(sky × D̂), Û = D̂ × R̂, and flips R when (up × direction)·right < 0.
// With sky = our up: sky × D̂ = −(forward × up), so R̂ = −right and Û = right × forward
// = true_up. Writing right = <−aspect, 0, 0> (with up = y, direction = z the handedness
// test gives −aspect < 0) flips R to +right: POV-Ray's image axes are then exactly ours,
// with no change of world coordinates. Its ray for pixel (i, j) is
// normalize(|D| D̂ + u R + v U), u = (i+½)/W − ½, v = ½ − (j+½)/H, |R| = aspect, |U| = 1,
// |D| = aspect / (2 tan(angle/2)). Ours is normalize(forward + 2u·tan(fov_y/2)·aspect·
// right + 2v·tan(fov_y/2)·true_up); the two are parallel exactly when
// tan(angle/2) = aspect·tan(fov_y/2): angle is the horizontal field of view.
PovrayCamera camera_for_povray(const Scene& scene, PovrayFault fault) {
  const double aspect =
      static_cast<double>(scene.image.width) / static_cast<double>(scene.image.height);
  PovrayCamera cam;
  cam.location = scene.camera.eye;
  cam.look_at = scene.camera.target;
  cam.sky = scene.camera.up;
  cam.up = Vec3(0.0, 1.0, 0.0);
  cam.direction = Vec3(0.0, 0.0, 1.0);
  cam.right = Vec3(fault == PovrayFault::handedness_not_flipped ? aspect : -aspect, 0.0, 0.0);
  const double half_fov_y = radians(scene.camera.fov_y_deg) / 2.0;
  cam.angle_deg = fault == PovrayFault::fov_not_converted
                      ? scene.camera.fov_y_deg
                      : 2.0 * std::atan(std::tan(half_fov_y) * aspect) * (180.0 / pi);
  return cam;
}

namespace {

std::string vec(const Vec3& v) { return "<" + format_vec3(v) + ">"; }
std::string rgb(const Rgb& v) { return "rgb <" + format_vec3(v) + ">"; }

void write_header(std::ostringstream& out, const Scene& scene, const Mapping& mapping) {
  int first = 0;
  while (first < 3 && !mapping.terms[first].rendered) ++first;
  out << "// adsx export for POV-Ray 3.7 (docs/exporters.md, \"POV-Ray\").\n"
      << "// scene: " << comment_text(scene.name) << "\n"
      << "// ADSX_TERM selects the render: 0 combined, 1 ambient, 2 diffuse, 3 specular\n"
      << "// (default " << first << "), e.g. povray scene.ini Declare=ADSX_TERM=2 +Oscene.diffuse.exr\n";
  // The runner renders every term as one frame of one POV-Ray run (+KFI1 +KFFn):
  // frame k is the k-th term this scene renders.
  std::string frame_terms;
  int frames = 0;
  for (int term = 0; term < 4; ++term)
    if (mapping.terms[term].rendered) {
      frame_terms += (frames++ ? ", " : "") + std::to_string(term);
    }
  out << "// ADSX_TERM_BY_FRAME: frame k (from 1) renders the k-th of the terms " << frame_terms
      << ",\n// e.g. povray scene.ini Declare=ADSX_TERM_BY_FRAME=1 +KFI1 +KFF" << frames << "\n";
  out << "#version 3.7;\n"
      << "#ifdef (ADSX_TERM_BY_FRAME)\n"
      << "  #declare ADSX_FRAME_TERMS = array[" << frames << "] {" << frame_terms << "};\n"
      << "  #declare ADSX_TERM = ADSX_FRAME_TERMS[max(frame_number, 1) - 1];\n"
      << "#end\n"
      << "#ifndef (ADSX_TERM) #declare ADSX_TERM = " << first << "; #end\n";
}

void write_term(std::ostringstream& out, const Scene& scene, const TermSetup& t, int index,
                PovrayFault fault) {
  const bool blinn = scene.specular_model == SpecularModel::blinn_phong;
  out << "#case (" << index << ")  // " << to_string(static_cast<PovrayTerm>(index)) << "\n"
      << "  #declare ADSX_AMBIENT_LIGHT = " << rgb(t.ambient_light) << ";\n";
  for (std::size_t i = 0; i < t.light_colour.size(); ++i)
    out << "  #declare ADSX_LIGHT_" << i << " = " << rgb(t.light_colour[i]) << ";\n";
  for (std::size_t m = 0; m < t.pigment.size(); ++m) {
    const double n = model_shininess(scene, scene.materials[m]);
    out << "  #declare ADSX_PIGMENT_" << m << " = pigment { " << rgb(t.pigment[m]) << " }\n"
        << "  #declare ADSX_FINISH_" << m << " = finish { ambient " << rgb(t.finish_ambient[m])
        << " emission 0 diffuse " << format_number(t.finish_diffuse[m]) << " brilliance 1";
    if (t.finish_highlight[m] > 0.0) {
      if (blinn) {  // POV-Ray's exponent is 1/roughness
        const double roughness = fault == PovrayFault::roughness_not_inverted ? n : 1.0 / n;
        out << " specular " << format_number(t.finish_highlight[m]) << " roughness "
            << format_number(roughness);
      } else {
        out << " phong " << format_number(t.finish_highlight[m]) << " phong_size "
            << format_number(n);
      }
    }
    out << " }\n";
  }
  out << "  #break\n";
}

void write_terms(std::ostringstream& out, const Scene& scene, const Mapping& mapping,
                 PovrayFault fault) {
  out << "#switch (ADSX_TERM)\n";
  for (int term = 0; term < 4; ++term)
    if (mapping.terms[term].rendered) write_term(out, scene, mapping.terms[term], term, fault);
  out << "#else\n  #error \"adsx: this scene has no such term (ADSX_TERM)\"\n#end\n\n";
}

void write_camera(std::ostringstream& out, const Scene& scene, PovrayFault fault) {
  const PovrayCamera c = camera_for_povray(scene, fault);
  out << "global_settings { assumed_gamma 1.0 ambient_light ADSX_AMBIENT_LIGHT }\n"
      << "background { rgbt <0, 0, 0, 1> }\n"
      << "camera {\n  perspective\n  right " << vec(c.right) << "\n  direction "
      << vec(c.direction) << "\n  angle " << format_number(c.angle_deg) << "\n  up "
      << vec(c.up) << "\n  sky " << vec(c.sky) << "\n  location " << vec(c.location)
      << "\n  look_at " << vec(c.look_at) << "\n}\n\n";
}

void write_lights(std::ostringstream& out, const Scene& scene, const Mapping& mapping) {
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& l = scene.lights[i];
    out << "light_source {\n";
    if (l.type == LightType::directional) {
      // Source far outside the scene on the reversed direction; the scale is a power
      // of two, so point_at − location is exactly that multiple of `direction`.
      const double k = mapping.parallel_distance /
                       std::ldexp(1.0, std::ilogb(glm::length(l.direction)));
      out << "  " << vec(-k * l.direction) << " ADSX_LIGHT_" << i << "\n  parallel point_at "
          << vec(Vec3(0.0)) << "\n";
    } else {
      out << "  " << vec(l.position) << " ADSX_LIGHT_" << i << "\n";
    }
    if (l.type == LightType::spot) {
      // radius = falloff = cutoff: full cos^tightness inside the cone, 0 outside.
      // A power-of-two multiple of the axis, as long as the position is large, so that
      // POV-Ray's point_at − location keeps the axis to double precision.
      const double grow = std::ldexp(
          1.0, std::max(0, std::ilogb(std::max(glm::length(l.position), 1.0)) -
                               std::ilogb(glm::length(l.direction)) + 1));
      out << "  spotlight point_at " << vec(l.position + grow * l.direction) << " radius "
          << format_number(l.cutoff_deg) << " falloff " << format_number(l.cutoff_deg)
          << " tightness " << format_number(l.exponent) << "\n";
    }
    const povray_detail::LightFade& f = mapping.fades[i];
    if (f.fade_power > 0.0)
      out << "  fade_distance " << format_number(f.fade_distance) << " fade_power "
          << format_number(f.fade_power) << "\n";
    out << "}\n";
  }
  out << "\n";
}

// POV-Ray's `matrix` lists the rows of the 4×3 row-vector matrix, which are the columns
// of our column-vector world_from_object.
std::string matrix_text(const glm::dmat4& m) {
  std::string s = "matrix <";
  for (int col = 0; col < 4; ++col)
    for (int row = 0; row < 3; ++row)
      s += format_number(m[col][row]) + (col == 3 && row == 2 ? ">" : ", ");
  return s;
}

void write_mesh(std::ostringstream& out, const TorusObject& o) {
  const TriangleMesh mesh = make_torus_mesh(o.major_radius, o.minor_radius, o.tessellation->rings,
                                            o.tessellation->sides);
  out << "mesh2 {\n  vertex_vectors { " << mesh.positions.size();
  for (const Vec3& p : mesh.positions) out << ",\n    " << vec(p);
  out << "\n  }\n  normal_vectors { " << mesh.normals.size();
  for (const Vec3& n : mesh.normals) out << ",\n    " << vec(n);
  out << "\n  }\n  face_indices { " << mesh.triangles.size();
  for (const auto& t : mesh.triangles) out << ",\n    <" << t[0] << ", " << t[1] << ", " << t[2] << ">";
  out << "\n  }\n  " << matrix_text(o.world_from_object.matrix()) << "\n";
}

void write_objects(std::ostringstream& out, const Scene& scene, bool sturm) {
  for (const TorusObject& o : scene.objects) {
    if (o.tessellation) {
      write_mesh(out, o);
    } else {
      // Unit major radius, scaled by R: POV-Ray's root tolerances are absolute, so
      // a normalised torus keeps small scenes as accurate as large ones.
      const glm::dmat4 m =
          glm::scale(o.world_from_object.matrix(), Vec3(o.major_radius));
      out << "torus {\n  1, " << format_number(o.minor_radius / o.major_radius) << "\n  "
          << matrix_text(m) << "\n";
      if (sturm) out << "  sturm\n";
    }
    out << "  texture { pigment { ADSX_PIGMENT_" << o.material << " } finish { ADSX_FINISH_"
        << o.material << " } }\n";
    if (!scene.effects.shadows) out << "  no_shadow\n";
    out << "}\n";
  }
}

std::string ini_text(const Scene& scene) {
  std::ostringstream ini;
  const int n = static_cast<int>(std::lround(std::sqrt(scene.image.samples_per_pixel)));
  ini << "; adsx render options (docs/exporters.md, \"POV-Ray\")\n"
      << "Width=" << scene.image.width << "\nHeight=" << scene.image.height << "\n";
  if (n <= 1) {
    ini << "Antialias=Off\n";
  } else {
    // Method 1 with threshold 0 supersamples every pixel: the centre plus an n×n grid,
    // no jitter, averaged over n²+1 samples ("grid+centre").
    ini << "Antialias=On\nSampling_Method=1\nAntialias_Threshold=0.0\nAntialias_Depth=" << n
        << "\nJitter=Off\n";
  }
  ini << "Quality=9\nOutput_File_Type=E\nOutput_Alpha=On\nDisplay=Off\nPause_When_Done=Off\n"
      << "Verbose=On\n";
  return ini.str();
}

}  // namespace

PovrayFiles write_povray(const Scene& scene, const PovrayWriterOptions& options) {
  Mapping mapping;
  const TermSupport support = povray_detail::build_mapping(scene, mapping);
  if (!support.any())
    throw InputError("povray: scene '" + comment_text(scene.name) + "' is not expressible: " +
                     support.first_problem().reason);
  std::ostringstream pov;
  write_header(pov, scene, mapping);
  for (Component c : support.absent())
    pov << "// not expressible, left out: " << component_name(c) << ": "
        << comment_text(support[c].reason) << "\n";
  write_terms(pov, scene, mapping, options.fault);
  write_camera(pov, scene, options.fault);
  write_lights(pov, scene, mapping);
  write_objects(pov, scene, options.sturm);
  PovrayFiles files;
  files.pov = pov.str();
  files.ini = ini_text(scene);
  for (int term = 0; term < 4; ++term) files.has_term[term] = mapping.terms[term].rendered;
  files.terms = support;
  return files;
}

void write_povray_files(const PovrayFiles& files, const std::string& directory,
                        const std::string& stem) {
  // The stem goes into the .ini as a value: only file-name characters are allowed.
  for (char ch : stem)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '_' || ch == '-'))
      throw InputError("povray: file stem '" + comment_text(stem) +
                       "' must match [A-Za-z0-9._-]+");
  if (stem.empty()) throw InputError("povray: empty file stem");
  write_file_atomic(directory + "/" + stem + ".pov", files.pov);
  write_file_atomic(directory + "/" + stem + ".ini",
                    files.ini + "Input_File_Name=" + stem + ".pov\nOutput_File_Name=" + stem +
                        ".exr\n");
}

}  // namespace adsx
