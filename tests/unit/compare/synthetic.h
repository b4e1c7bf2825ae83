#pragma once
// Synthetic canonical images for the compare tests: constant images, boxes, discs and a
// torus seen along its axis (orthographic), shaded with the ADS model of docs/model.md.
// Pixel units: x right, y down, pixel (i, j) covers [i, i+1) x [j, j+1). World for
// shading: x right, y up, z towards the viewer; V = (0, 0, 1). A pixel's value is the
// mean over a 4x4 grid of samples (background samples contribute 0); A is the hit fraction.

#include "image/image.h"

#include <array>
#include <cmath>
#include <functional>
#include <string>

namespace adsx::test {

inline Image constant_image(int w, int h, float value, float coverage = 1.0f) {
  Image img(w, h, canonical_channels());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < img.channel_count(); ++c)
        img.at(x, y, c) = img.channels[c] == "A" ? coverage : value;
  return img;
}

using Vec3 = std::array<double, 3>;

inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 normalized(const Vec3& v) {
  const double l = std::sqrt(dot(v, v));
  return {v[0] / l, v[1] / l, v[2] / l};
}

struct TorusScene {
  int width = 64, height = 64;
  double centre_x = 32.0, centre_y = 32.0;  // pixel units
  double major_radius = 18.0, minor_radius = 8.0;
  Vec3 light_to = normalized({0.4, 0.5, 0.77});  // L, towards the light
  Vec3 ka{0.2, 0.2, 0.25}, kd{0.6, 0.35, 0.2}, ks{0.5, 0.5, 0.5};
  Vec3 la{0.3, 0.3, 0.3}, ld{1.0, 1.0, 1.0}, ls{1.0, 1.0, 1.0};
  double shininess = 20.0;
  bool with_ambient = true;
  bool flip_normals = false;
};

struct Terms {
  Vec3 ambient{}, diffuse{}, specular{};
};

// The ADS terms at one surface point (Phong), docs/model.md.
inline Terms shade(const TorusScene& s, Vec3 n) {
  Terms t;
  if (s.flip_normals) n = {-n[0], -n[1], -n[2]};
  for (int c = 0; c < 3; ++c) t.ambient[c] = s.with_ambient ? s.la[c] * s.ka[c] : 0.0;
  const Vec3& l = s.light_to;
  const double ndotl = dot(n, l);
  if (ndotl <= 0.0) return t;
  const Vec3 r{2 * ndotl * n[0] - l[0], 2 * ndotl * n[1] - l[1], 2 * ndotl * n[2] - l[2]};
  const double spec = std::pow(std::max(r[2], 0.0), s.shininess);  // R·V with V = +z
  for (int c = 0; c < 3; ++c) {
    t.diffuse[c] = s.ld[c] * s.kd[c] * ndotl;
    t.specular[c] = s.ls[c] * s.ks[c] * spec;
  }
  return t;
}

inline Image render_torus(const TorusScene& s) {
  Image img(s.width, s.height, canonical_channels());
  const int iA = img.channel_index("A");
  const int base[3] = {img.channel_index("ambient.R"), img.channel_index("diffuse.R"),
                       img.channel_index("specular.R")};
  const int rgb[3] = {img.channel_index("R"), img.channel_index("G"), img.channel_index("B")};
  constexpr int grid = 4;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      Terms sum;
      int hits = 0;
      for (int sy = 0; sy < grid; ++sy)
        for (int sx = 0; sx < grid; ++sx) {
          const double dx = x + (sx + 0.5) / grid - s.centre_x;
          const double dy = -(y + (sy + 0.5) / grid - s.centre_y);  // world y up
          const double rho = std::sqrt(dx * dx + dy * dy);
          const double t = rho - s.major_radius;
          if (std::fabs(t) >= s.minor_radius || rho == 0.0) continue;
          const double z = std::sqrt(s.minor_radius * s.minor_radius - t * t);
          const Vec3 n{t / s.minor_radius * dx / rho, t / s.minor_radius * dy / rho,
                       z / s.minor_radius};
          const Terms tm = shade(s, n);
          for (int c = 0; c < 3; ++c) {
            sum.ambient[c] += tm.ambient[c];
            sum.diffuse[c] += tm.diffuse[c];
            sum.specular[c] += tm.specular[c];
          }
          ++hits;
        }
      constexpr double inv = 1.0 / (grid * grid);
      img.at(x, y, iA) = static_cast<float>(hits * inv);
      for (int c = 0; c < 3; ++c) {
        const float am = static_cast<float>(sum.ambient[c] * inv);
        const float di = static_cast<float>(sum.diffuse[c] * inv);
        const float sp = static_cast<float>(sum.specular[c] * inv);
        img.at(x, y, base[0] + c) = am;
        img.at(x, y, base[1] + c) = di;
        img.at(x, y, base[2] + c) = sp;
        img.at(x, y, rgb[c]) = am + di + sp;
      }
    }
  return img;
}

// A flat-coloured disc with binary coverage (pixel centre inside), every term = value.
inline Image flat_disc(int w, int h, double cx, double cy, double radius, float value) {
  Image img(w, h, canonical_channels());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
      const bool in = dx * dx + dy * dy < radius * radius;
      for (int c = 0; c < img.channel_count(); ++c)
        img.at(x, y, c) = in ? (img.channels[c] == "A" ? 1.0f : value) : 0.0f;
    }
  return img;
}

// Replaces every value of `channel` by f(x, y, old).
inline void edit(Image& img, const std::string& channel,
                 const std::function<float(int, int, float)>& f) {
  const int c = img.channel_index(channel);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) img.at(x, y, c) = f(x, y, img.at(x, y, c));
}

}  // namespace adsx::test
