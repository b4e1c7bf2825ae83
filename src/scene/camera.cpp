#include "scene/camera.h"

#include <cmath>

namespace adsx {

PinholeCamera::PinholeCamera(const Camera& camera, int image_width, int image_height)
    : eye(camera.eye), target(camera.target), up(camera.up), fov_y_deg(camera.fov_y_deg),
      width(image_width), height(image_height) {
  initialize();
}

void PinholeCamera::initialize() {
  // View basis: forward points at the target, right = forward × up, and true_up
  // completes a right-handed orthonormal frame (up is only a hint).
  forward = glm::normalize(target - eye);
  right = glm::normalize(glm::cross(forward, up));
  true_up = glm::cross(right, forward);
  // Extent of the image plane at unit distance.
  half_height = std::tan(radians(fov_y_deg) / 2.0);
  half_width = half_height * static_cast<double>(width) / static_cast<double>(height);
}

std::vector<SampleOffset> sample_offsets(int samples_per_pixel, SamplePattern pattern) {
  std::vector<SampleOffset> offsets;
  int n = static_cast<int>(std::lround(std::sqrt(static_cast<double>(samples_per_pixel))));
  if (n < 1) n = 1;
  if (pattern == SamplePattern::grid_centre) offsets.push_back({0.0, 0.0});
  if (pattern == SamplePattern::grid && n == 1) {
    offsets.push_back({0.0, 0.0});
    return offsets;
  }
  for (int ky = 0; ky < n; ++ky)
    for (int kx = 0; kx < n; ++kx)
      // o_k = −(1/2 − 1/(2n)) + k/n, written as (2k + 1 − n)/(2n) so that the
      // middle sample of an odd grid is exactly 0.
      offsets.push_back({static_cast<double>(2 * kx + 1 - n) / (2 * n),
                         static_cast<double>(2 * ky + 1 - n) / (2 * n)});
  return offsets;
}

}  // namespace adsx
