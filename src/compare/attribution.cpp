// Attribution of B to the reference's terms (attribution.h).

#include "compare/attribution.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <type_traits>

namespace adsx {

namespace {

const char* const term_names[3] = {"ambient", "diffuse", "specular"};

// B's value as linear light: an 8-bit code is decoded, float data is as it is.
double linear_value(double v, const std::string& quantisation) {
  if (quantisation == "srgb8") return srgb_decode(v);
  return v;
}

using Matrix = std::array<std::array<double, 3>, 3>;

// Inverts the submatrix of m over the unknowns `use` (Gauss–Jordan with partial
// pivoting; at most 3×3, positive definite when the terms are independent); false when
// it is singular.
bool invert(const Matrix& m, const bool use[3], Matrix& inverse) {
  int index[3], n = 0;
  for (int k = 0; k < 3; ++k)
    if (use[k]) index[n++] = k;
  double a[3][6] = {};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) a[i][j] = m[index[i]][index[j]];
    a[i][n + i] = 1.0;
  }
  for (int col = 0; col < n; ++col) {
    int pivot = col;
    for (int row = col + 1; row < n; ++row)
      if (std::fabs(a[row][col]) > std::fabs(a[pivot][col])) pivot = row;
    if (!(std::fabs(a[pivot][col]) > 0.0)) return false;
    for (int j = 0; j < 2 * n; ++j) std::swap(a[col][j], a[pivot][j]);
    const double d = a[col][col];
    for (int j = 0; j < 2 * n; ++j) a[col][j] /= d;
    for (int row = 0; row < n; ++row) {
      if (row == col) continue;
      const double f = a[row][col];
      for (int j = 0; j < 2 * n; ++j) a[row][j] -= f * a[col][j];
    }
  }
  inverse = Matrix{};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) inverse[index[i]][index[j]] = a[i][n + j];
  return true;
}

// One least-squares fit of target ≈ Σ_k g_k·t_k over the unknowns `use`, from its sums.
struct Fit {
  Matrix tt{};                 // Σ t_i t_j
  std::array<double, 3> tb{};  // Σ t_i b
  double bb = 0.0;             // Σ b²
  long values = 0;
};

// Solves `fit` into out's gains and errors for the unknowns `use`; returns the RSS.
double solve(const Fit& fit, const bool use[3], Attribution& out) {
  Matrix inverse;
  int unknowns = 0;
  for (int k = 0; k < 3; ++k) unknowns += use[k] ? 1 : 0;
  if (unknowns == 0 || !invert(fit.tt, use, inverse)) return 0.0;
  double g[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (use[i] && use[j]) g[i] += inverse[i][j] * fit.tb[j];
  // |b − T·g|² = b·b − 2 g·(Tᵀb) + g·(TᵀT)·g
  double rss = fit.bb;
  for (int i = 0; i < 3; ++i) {
    if (!use[i]) continue;
    rss -= 2.0 * g[i] * fit.tb[i];
    for (int j = 0; j < 3; ++j)
      if (use[j]) rss += g[i] * fit.tt[i][j] * g[j];
  }
  rss = std::max(rss, 0.0);
  const double dof = static_cast<double>(std::max<long>(1, fit.values - unknowns));
  for (int k = 0; k < 3; ++k) {
    if (!use[k]) continue;
    out.gain[k] = g[k];
    out.error[k] = std::sqrt(rss / dof * std::max(inverse[k][k], 0.0));
    out.fitted[k] = true;
    out.determined[k] = std::isfinite(g[k]) && std::isfinite(out.error[k]) && g[k] >= attribution_gain_min &&
                        g[k] <= attribution_gain_max && out.error[k] <= attribution_max_gain_error;
  }
  return rss;
}

std::string fixed(const char* format, double v) {
  char s[48];
  std::snprintf(s, sizeof s, format, v);
  return s;
}

}  // namespace

std::string Attribution::line() const {
  if (!present) return "attribution: not available";
  if (!unavailable.empty()) return "attribution: " + unavailable;
  std::string out = "attribution:";
  std::string own, combined;  // the terms of each kind of fit, for the tail
  for (int k = 0; k < 3; ++k) {
    out += std::string(k ? ", " : " ") + term_names[k];
    if (!fitted[k]) {
      out += in_b[k] ? " ×— (none in the reference)" : " not in B";
      continue;
    }
    std::string& kind = own_channel[k] ? own : combined;
    kind += std::string(kind.empty() ? "" : ", ") + term_names[k];
    if (determined[k]) {
      out += " ×" + fixed("%.2f", gain[k]) + "±" + fixed("%.2f", error[k]);
      if (own_channel[k] && shape_residual[k] > attribution_shape_residual)
        out += " (its shape differs: the fit leaves " + fixed("%.0f", 100.0 * shape_residual[k]) + " % of it)";
    } else if (!(gain[k] >= attribution_gain_min && gain[k] <= attribution_gain_max)) {
      out += " not determined (outside " + fixed("%g", attribution_gain_min) + ".." +
             fixed("%g", attribution_gain_max) + ")";
    } else {
      out += " not determined (±" + fixed("%.2g", error[k]) + ")";
    }
  }
  std::string tail;
  if (!own.empty() && combined.empty()) tail = "each term on its own channel";
  else if (own.empty() && !combined.empty()) tail = "fitted to the combined image, residual " + fixed("%.1e", residual_rms);
  else if (!own.empty())
    tail = own + " on " + (own.find(',') == std::string::npos ? "its" : "their") + " own channel; " + combined +
           " from the combined image, residual " + fixed("%.1e", residual_rms);
  if (!combined.empty()) {
    double leaves = 0.0;
    for (int k = 0; k < 3; ++k)
      if (fitted[k] && !own_channel[k]) leaves = shape_residual[k];
    if (leaves > attribution_shape_residual)
      tail += " (" + fixed("%.0f", 100.0 * leaves) + " % of it: a term's shape differs)";
  }
  if (!tail.empty()) tail += ", ";
  return out + " (" + tail + std::to_string(pixels) + " pixels)";
}

namespace {

// Half the linear step between the 8-bit codes next to `v` (code/255): the most its
// rounding moved it. 0 for float data.
double rounding(double v, const std::string& quantisation) {
  if (quantisation.empty()) return 0.0;
  if (quantisation != "srgb8") return 0.5 / 255.0;
  const double code = std::round(v * 255.0);
  const double lo = srgb_decode(std::max(0.0, code - 0.5) / 255.0), hi = srgb_decode(std::min(255.0, code + 0.5) / 255.0);
  return 0.5 * (hi - lo);
}

}  // namespace

Attribution attribute(const Image& a, const Image& b, const std::vector<std::uint8_t>& interior) {
  Attribution out;
  const char* rgb[3] = {"R", "G", "B"};
  int ca[3][3], cb_term[3][3], cb[3];
  for (int t = 0; t < 3; ++t)
    for (int c = 0; c < 3; ++c) {
      ca[t][c] = a.channel_index(std::string(term_names[t]) + "." + rgb[c]);
      if (ca[t][c] < 0) return out;
    }
  bool own[3], has_combined = true, any_own = false;
  for (int t = 0; t < 3; ++t) {
    own[t] = true;
    for (int c = 0; c < 3; ++c) {
      cb_term[t][c] = b.channel_index(std::string(term_names[t]) + "." + rgb[c]);
      own[t] = own[t] && cb_term[t][c] >= 0;
    }
    any_own = any_own || own[t];
  }
  for (int c = 0; c < 3; ++c) {
    cb[c] = b.channel_index(rgb[c]);
    has_combined = has_combined && cb[c] >= 0;
  }
  if (!any_own && !has_combined) return out;
  out.present = true;
  bool rest = false;  // some term needs the combined image
  for (int t = 0; t < 3; ++t) rest = rest || !own[t];
  const bool use_combined = rest && has_combined;
  for (int t = 0; t < 3; ++t) out.in_b[t] = own[t] || use_combined;
  // The channels of B each pixel's values come from; a pixel is used only when they
  // are all finite and (8-bit) none is at code 255.
  std::vector<int> used;
  for (int t = 0; t < 3; ++t)
    if (own[t])
      for (int c = 0; c < 3; ++c) used.push_back(cb_term[t][c]);
  if (use_combined)
    for (int c = 0; c < 3; ++c) used.push_back(cb[c]);
  const std::string& q = b.quantisation;
  const bool eight_bit = !q.empty();
  // Every usable value: A's terms t, B's own terms bt (0 where it has none), the
  // combined target v (B's combined less its own terms) and the rounding of each.
  struct Value {
    double t[3], bt[3], v, bt_rounding[3], v_rounding;
  };
  const auto for_each_value = [&](auto&& fn) {
    for (int y = 0; y < a.height; ++y)
      for (int x = 0; x < a.width; ++x) {
        if (!interior[static_cast<std::size_t>(y) * a.width + x]) continue;
        bool usable = true;
        for (int ch : used) {
          const float v = b.at(x, y, ch);
          // An 8-bit value at full code was clamped: what it had above 1 is lost.
          usable = usable && std::isfinite(v) && !(eight_bit && v >= 254.5f / 255);
        }
        fn(usable);
        if (!usable) continue;
        for (int c = 0; c < 3; ++c) {
          Value e{};
          for (int k = 0; k < 3; ++k) {
            e.t[k] = a.at(x, y, ca[k][c]);
            if (!own[k]) continue;
            const double stored = b.at(x, y, cb_term[k][c]);
            e.bt[k] = linear_value(stored, q);
            e.bt_rounding[k] = rounding(stored, q);
          }
          if (use_combined) {
            const double stored = b.at(x, y, cb[c]);
            e.v = linear_value(stored, q) - e.bt[0] - e.bt[1] - e.bt[2];
            e.v_rounding = rounding(stored, q) + e.bt_rounding[0] + e.bt_rounding[1] + e.bt_rounding[2];
          }
          fn(e);
        }
      }
  };
  Fit own_fit[3], combined_fit;
  for_each_value([&](const auto& e) {
    if constexpr (std::is_same_v<std::decay_t<decltype(e)>, bool>) {
      ++out.interior_pixels;
      out.pixels += e ? 1 : 0;
    } else {
      for (int k = 0; k < 3; ++k) {
        if (!own[k]) continue;
        Fit& f = own_fit[k];
        f.tt[k][k] += e.t[k] * e.t[k];
        f.tb[k] += e.t[k] * e.bt[k];
        f.bb += e.bt[k] * e.bt[k];
        ++f.values;
      }
      if (!use_combined) return;
      for (int i = 0; i < 3; ++i) {
        if (own[i]) continue;
        for (int j = 0; j < 3; ++j)
          if (!own[j]) combined_fit.tt[i][j] += e.t[i] * e.t[j];
        combined_fit.tb[i] += e.t[i] * e.v;
      }
      combined_fit.bb += e.v * e.v;
      ++combined_fit.values;
    }
  });
  if (out.pixels < attribution_min_pixels) {
    out.unavailable = out.interior_pixels == 0
                          ? "no interior pixels"
                          : std::string("not enough ") + (eight_bit ? "unclamped " : "") + "interior pixels (" +
                                std::to_string(out.pixels) + " of " + std::to_string(out.interior_pixels) + ")";
    return out;
  }
  Matrix inverse{};
  bool use_rest[3] = {false, false, false};
  for (int k = 0; k < 3; ++k) {
    if (!own[k]) continue;
    const bool use[3] = {k == 0 && own_fit[k].tt[k][k] > 0.0, k == 1 && own_fit[k].tt[k][k] > 0.0,
                         k == 2 && own_fit[k].tt[k][k] > 0.0};
    const double rss = solve(own_fit[k], use, out);
    out.own_channel[k] = out.fitted[k];
    if (out.fitted[k]) out.shape_residual[k] = own_fit[k].bb > 0.0 ? std::sqrt(rss / own_fit[k].bb) : 0.0;
  }
  if (use_combined) {
    for (int k = 0; k < 3; ++k) use_rest[k] = !own[k] && combined_fit.tt[k][k] > 0.0;
    const double rss = solve(combined_fit, use_rest, out);
    out.from_combined = use_rest[0] || use_rest[1] || use_rest[2];
    out.residual_rms = std::sqrt(rss / static_cast<double>(std::max<long>(1, combined_fit.values)));
    for (int k = 0; k < 3; ++k)
      if (use_rest[k]) out.shape_residual[k] = combined_fit.bb > 0.0 ? std::sqrt(rss / combined_fit.bb) : 0.0;
    if (out.from_combined) invert(combined_fit.tt, use_rest, inverse);
  }
  // 8-bit: the most B's rounding can move each gain, Σ |∂g/∂b|·δ, added to its error
  // (the rounding is no random noise: on a flat term it is one bias).
  if (eight_bit) {
    double bound[3] = {0.0, 0.0, 0.0};
    for_each_value([&](const auto& e) {
      if constexpr (!std::is_same_v<std::decay_t<decltype(e)>, bool>) {
        for (int k = 0; k < 3; ++k)
          if (out.own_channel[k]) bound[k] += std::fabs(e.t[k]) * e.bt_rounding[k] / own_fit[k].tt[k][k];
        if (!out.from_combined) return;
        for (int k = 0; k < 3; ++k) {
          if (!use_rest[k]) continue;
          double w = 0.0;
          for (int j = 0; j < 3; ++j)
            if (use_rest[j]) w += inverse[k][j] * e.t[j];
          bound[k] += std::fabs(w) * e.v_rounding;
        }
      }
    });
    for (int k = 0; k < 3; ++k) {
      if (!out.fitted[k]) continue;
      out.error[k] += bound[k];
      out.determined[k] = out.determined[k] && out.error[k] <= attribution_max_gain_error;
    }
  }
  return out;
}

}  // namespace adsx
