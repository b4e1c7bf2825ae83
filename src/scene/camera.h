#pragma once
// The pinhole camera and the pixel convention every backend must reproduce
// (docs/conventions.md). World space is right-handed, +y up. Pixel (i, j), j = 0 the top
// row, covers the continuous raster square [i, i+1) × [j, j+1); a sample at raster
// position (px, py) maps to NDC x = px/W·2 − 1, y = 1 − py/H·2 and to the direction
//   normalize(forward + x·half_width·right + y·half_height·true_up).
// One sample per pixel is the centre (i + 0.5, j + 0.5). Rays start at the eye and have
// unit direction, so t is distance in world units.

#include "core/ray.h"
#include "core/vec.h"
#include "scene/scene.h"

#include <vector>

namespace adsx {

class PinholeCamera {
 public:
  // Parameters.
  Vec3 eye{0.0, 0.0, 4.0};     // centre of projection
  Vec3 target{0.0};            // a point the view direction passes through
  Vec3 up{0.0, 1.0, 0.0};      // approximate up; need not be unit or orthogonal
  double fov_y_deg = 45.0;     // vertical field of view, full angle
  int width = 256;             // image width in pixels
  int height = 256;            // image height in pixels

  PinholeCamera() = default;
  PinholeCamera(const Camera& camera, int image_width, int image_height);

  // Derives the state below from the parameters; call after changing a parameter.
  void initialize();

  // The primary ray through raster position (px, py); (i + 0.5, j + 0.5) is the centre
  // of pixel (i, j).
  // The renderer traces rows with camera_directions (ray_lanes.h), which must give
  // these bits; this is the reference, and the ray of probes and single samples.
  Ray ray_through(double px, double py) const {
    const double ndc_x = px / width * 2.0 - 1.0;
    const double ndc_y = 1.0 - py / height * 2.0;
    const Vec3 dir = forward + (ndc_x * half_width) * right + (ndc_y * half_height) * true_up;
    return Ray{eye, glm::normalize(dir)};
  }

  // Camera-space depth of a world point: its distance along the view direction.
  double depth_of(const Vec3& p) const { return glm::dot(p - eye, forward); }

  // Derived state.
  Vec3 forward{0.0, 0.0, -1.0};  // unit, eye → target
  Vec3 right{1.0, 0.0, 0.0};     // unit, forward × up, normalised
  Vec3 true_up{0.0, 1.0, 0.0};   // unit, right × forward
  double half_height = 0.0;      // tan(fov_y / 2)
  double half_width = 0.0;       // half_height · width / height
};

// Sub-pixel sample offsets relative to the pixel centre, in pixels, in the order the
// renderer takes them (docs/conventions.md, "Sampling"):
//   grid, n×n:     offsets o_k = −(1/2 − 1/(2n)) + k/n, rows (y) outer, columns (x) inner;
//   grid_centre:   (0, 0) first, then the n×n grid; n² + 1 samples averaged equally.
struct SampleOffset {
  double dx = 0.0;
  double dy = 0.0;
};
std::vector<SampleOffset> sample_offsets(int samples_per_pixel, SamplePattern pattern);

}  // namespace adsx
