// Attribution of B's combined image to the reference's terms (attribution.h).

#include "compare/attribution.h"

#include <array>
#include <cmath>
#include <cstdio>

namespace adsx {

namespace {

// B's value as linear light: an 8-bit code is decoded, float data is as it is.
double linear_value(double v, const std::string& quantisation) {
  if (quantisation == "srgb8") return srgb_decode(v);
  return v;
}

// Solves the normal equations m·x = r for the fitted unknowns (Gaussian elimination with
// partial pivoting; the matrix is at most 3×3 and positive definite).
bool solve(std::array<std::array<double, 3>, 3> m, std::array<double, 3> r, const bool fitted[3], double x[3]) {
  int index[3], n = 0;
  for (int k = 0; k < 3; ++k)
    if (fitted[k]) index[n++] = k;
  double a[3][4];
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) a[i][j] = m[index[i]][index[j]];
    a[i][n] = r[index[i]];
  }
  for (int col = 0; col < n; ++col) {
    int pivot = col;
    for (int row = col + 1; row < n; ++row)
      if (std::fabs(a[row][col]) > std::fabs(a[pivot][col])) pivot = row;
    if (!(std::fabs(a[pivot][col]) > 0.0)) return false;
    for (int j = 0; j <= n; ++j) std::swap(a[col][j], a[pivot][j]);
    for (int row = 0; row < n; ++row) {
      if (row == col) continue;
      const double f = a[row][col] / a[col][col];
      for (int j = col; j <= n; ++j) a[row][j] -= f * a[col][j];
    }
  }
  for (int i = 0; i < n; ++i) x[index[i]] = a[i][n] / a[i][i];
  return true;
}

}  // namespace

std::string Attribution::line() const {
  if (!present) return "attribution: not available";
  const char* names[3] = {"ambient", "diffuse", "specular"};
  std::string out = "attribution:";
  for (int k = 0; k < 3; ++k) {
    char g[32];
    if (fitted[k]) std::snprintf(g, sizeof g, "%.2f", gain[k]);
    else std::snprintf(g, sizeof g, "—");
    out += std::string(k ? ", " : " ") + names[k] + " ×" + g;
  }
  char tail[96];
  std::snprintf(tail, sizeof tail, " (residual %.1e, %ld pixels)", residual_rms, pixels);
  return out + tail;
}

Attribution attribute(const Image& a, const Image& b, const std::vector<std::uint8_t>& interior) {
  Attribution out;
  const char* prefixes[3] = {"ambient.", "diffuse.", "specular."};
  const char* rgb[3] = {"R", "G", "B"};
  int ca[3][3], cb[3];
  for (int t = 0; t < 3; ++t)
    for (int c = 0; c < 3; ++c) {
      ca[t][c] = a.channel_index(std::string(prefixes[t]) + rgb[c]);
      if (ca[t][c] < 0) return out;
    }
  for (int c = 0; c < 3; ++c) {
    cb[c] = b.channel_index(rgb[c]);
    if (cb[c] < 0) return out;
  }
  std::array<std::array<double, 3>, 3> m{};
  std::array<double, 3> r{};
  double bb = 0.0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      if (!interior[static_cast<std::size_t>(y) * a.width + x]) continue;
      // An 8-bit pixel at full code was clamped: what it had above 1 is lost.
      if (!b.quantisation.empty() &&
          (b.at(x, y, cb[0]) >= 254.5f / 255 || b.at(x, y, cb[1]) >= 254.5f / 255 || b.at(x, y, cb[2]) >= 254.5f / 255))
        continue;
      ++out.pixels;
      for (int c = 0; c < 3; ++c) {
        const double v = linear_value(b.at(x, y, cb[c]), b.quantisation);
        double t[3];
        for (int k = 0; k < 3; ++k) t[k] = a.at(x, y, ca[k][c]);
        for (int i = 0; i < 3; ++i) {
          for (int j = 0; j < 3; ++j) m[i][j] += t[i] * t[j];
          r[i] += t[i] * v;
        }
        bb += v * v;
      }
    }
  if (out.pixels == 0) return out;
  for (int k = 0; k < 3; ++k) out.fitted[k] = m[k][k] > 0.0;
  if (!solve(m, r, out.fitted, out.gain)) return out;
  // |B − T·g|² = B·B − 2 g·(T·B) + g·(TᵀT)·g
  double e = bb;
  for (int i = 0; i < 3; ++i) {
    if (!out.fitted[i]) continue;
    e -= 2.0 * out.gain[i] * r[i];
    for (int j = 0; j < 3; ++j)
      if (out.fitted[j]) e += out.gain[i] * m[i][j] * out.gain[j];
  }
  out.residual_rms = std::sqrt(std::max(e, 0.0) / (3.0 * static_cast<double>(out.pixels)));
  out.present = true;
  return out;
}

}  // namespace adsx
