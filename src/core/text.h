#pragma once
// Numbers as text for messages and reports: one value through a printf format, so that
// a line says "×0.50" or "3.8e-02" the same way wherever it is made.

#include <cstdio>
#include <string>

namespace adsx {

// `format` holds one double conversion, e.g. "%.2f", "%.1e".
inline std::string format_double(const char* format, double v) {
  char s[64];
  std::snprintf(s, sizeof s, format, v);
  return s;
}

// `digits` after the point.
inline std::string fixed_digits(double v, int digits) {
  char s[64];
  std::snprintf(s, sizeof s, "%.*f", digits, v);
  return s;
}

}  // namespace adsx
