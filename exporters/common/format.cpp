#include "exporters/common/format.h"

#include "core/error.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <system_error>

namespace adsx {

std::string format_number(double value) {
  if (!std::isfinite(value))
    throw InputError("exporter: cannot write a non-finite number (" + std::to_string(value) + ")");
  char buffer[64];  // the longest shortest-round-trip double is 24 characters
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, value);
  if (r.ec != std::errc()) throw InputError("exporter: cannot format a number");
  return std::string(buffer, r.ptr);
}

std::string format_vec3(const Vec3& v, const std::string& separator) {
  return format_number(v.x) + separator + format_number(v.y) + separator + format_number(v.z);
}

bool parse_finite_number(const std::string& token, double& value) {
  char* end = nullptr;
  value = std::strtod(token.c_str(), &end);
  return end != token.c_str() && *end == '\0' && std::isfinite(value);
}

std::string comment_text(const std::string& text, std::size_t max_length) {
  std::string out;
  for (char ch : text) {
    const auto byte = static_cast<unsigned char>(ch);
    out += (byte >= 0x20 && byte < 0x7f) ? ch : '?';
  }
  if (out.size() > max_length) out = out.substr(0, max_length > 3 ? max_length - 3 : 0) + "...";
  return out;
}

}  // namespace adsx
