#include "compare/tolerances.h"

#include "core/error.h"
#include "json/strict.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace adsx {

using nlohmann::json;

const char* edge_policy_name(EdgePolicy policy) {
  switch (policy) {
    case EdgePolicy::strict: return "strict";
    case EdgePolicy::ignore: return "ignore";
    case EdgePolicy::position_tolerance: return "position_tolerance";
  }
  return "strict";
}

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
// Tolerance files are a few hundred bytes; anything near this is not one.
constexpr std::uintmax_t max_tolerance_file_bytes = 1 << 20;

// Numeric anchors of the presets (docs/comparing.md explains each).
constexpr double float_eps = 1.1920928955078125e-7;  // 2^-23, one float ULP at 1.0
constexpr double half_ulp_rel = 9.765625e-4;          // 2^-10, largest half ULP / value
constexpr double half_min_subnormal = 5.9604644775390625e-8;  // 2^-24

ToleranceSet uniform(const std::string& name, const Tolerance& t, const GeometryTolerance& g) {
  ToleranceSet set;
  set.name = name;
  for (Component c : all_components()) set[c] = t;
  set.geometry = g;
  return set;
}

ToleranceSet make_preset(const std::string& name) {
  Tolerance t;
  GeometryTolerance g;
  if (name == "exact") {
    t.hard_max = 0.0;  // any difference at all fails
    return uniform(name, t, g);
  }
  if (name == "float") {
    // Same renderer, same build: a few float ULPs of drift from reordered arithmetic.
    t.fail_relative = 4 * float_eps;  // ≥ 4 ULPs anywhere in a binade
    t.fail = half_min_subnormal;      // absolute floor: 2^-24, below one ULP of a value ~1
    return uniform(name, t, g);
  }
  if (name == "half") {
    // A half-float renderer (POV-Ray) against the float reference: one half ULP.
    t.fail_relative = half_ulp_rel;   // one half ULP at the bottom of a binade
    t.fail = half_min_subnormal;      // one step in the half subnormal range
    t.warn_relative = half_ulp_rel / 2;  // more than the rounding of a float to half
    t.ulp_max = 1;
    t.edge = EdgePolicy::position_tolerance;  // sample patterns differ at silhouettes
    g.coverage_threshold = 0.25;  // 4 of 16 samples: aliasing, not a geometry change
    g.position_tolerance = true;
    return uniform(name, t, g);
  }
  if (name == "mesh") {
    // The same triangles in another float32 shader (Blender AOVs agree to ~1e-5).
    t.fail = 1e-4;            // 10x the observed AOV agreement
    t.fail_relative = 1e-4;
    t.warn = 1e-5;
    t.edge = EdgePolicy::position_tolerance;
    g.coverage_threshold = 0.25;
    g.position_tolerance = true;
    return uniform(name, t, g);
  }
  if (name == "cross") {
    // Approximate cross-renderer agreement (Blender physical mode): Blender's own
    // render-test thresholds, 0.016 (about 4/255) on 1 % of the pixels.
    t.fail = 0.016;
    t.fail_percent = 1.0;
    t.warn = 0.004;       // 1/255
    t.warn_percent = 1.0;
    t.hard_max = 0.25;    // a quarter of nominal white is a wrong term, not noise
    t.edge = EdgePolicy::ignore;
    g.coverage_threshold = 0.5;
    g.position_tolerance = true;
    return uniform(name, t, g);
  }
  std::string list;
  for (const std::string& n : tolerance_preset_names()) list += (list.empty() ? "" : ", ") + n;
  throw InputError("unknown tolerance preset \"" + name + "\" (presets: " + list +
                   "; or give a .json file)");
}

// Reads one number (null = +inf where `null_is_inf`) with a pointer-named error.
double number_at(const json& j, const std::string& file, const std::string& pointer,
                 bool null_is_inf) {
  if (j.is_null() && null_is_inf) return inf;
  if (!j.is_number())
    throw InputError(file + ": " + pointer + ": expected a number" +
                     (null_is_inf ? " or null" : ""));
  const double v = j.get<double>();
  if (!(v >= 0.0)) throw InputError(file + ": " + pointer + ": must be >= 0");
  return v;
}

// The keys of a tolerance object and of /geometry, for "did you mean".
const std::vector<std::string> tolerance_keys = {
    "warn", "warn_relative", "warn_percent", "fail", "fail_relative", "fail_percent",
    "hard_max", "code_values", "ulp_max", "edge"};
const std::vector<std::string> geometry_keys = {"coverage_threshold", "max_pixels",
                                                "position_tolerance"};
const std::vector<std::string> top_level_keys = {"base", "name", "default", "components",
                                                 "geometry"};

void apply_tolerance(const json& j, Tolerance& t, const std::string& file,
                     const std::string& pointer) {
  if (!j.is_object()) throw InputError(file + ": " + pointer + ": expected an object");
  for (const auto& [key, value] : j.items()) {
    const std::string at = pointer + "/" + key;
    if (key == "warn") t.warn = number_at(value, file, at, false);
    else if (key == "warn_relative") t.warn_relative = number_at(value, file, at, false);
    else if (key == "warn_percent") t.warn_percent = number_at(value, file, at, false);
    else if (key == "fail") t.fail = number_at(value, file, at, false);
    else if (key == "fail_relative") t.fail_relative = number_at(value, file, at, false);
    else if (key == "fail_percent") t.fail_percent = number_at(value, file, at, false);
    else if (key == "hard_max") t.hard_max = number_at(value, file, at, true);
    else if (key == "code_values") t.code_values = number_at(value, file, at, false);
    else if (key == "ulp_max") {
      if (value.is_null()) t.ulp_max.reset();
      else if (value.is_number_unsigned()) t.ulp_max = value.get<long>();
      else throw InputError(file + ": " + at + ": expected a non-negative integer or null");
    } else if (key == "edge") {
      const std::string s = value.is_string() ? value.get<std::string>() : "";
      if (s == "strict") t.edge = EdgePolicy::strict;
      else if (s == "ignore") t.edge = EdgePolicy::ignore;
      else if (s == "position_tolerance") t.edge = EdgePolicy::position_tolerance;
      else throw InputError(file + ": " + at + ": expected \"strict\", \"ignore\" or \"position_tolerance\"");
    } else {
      throw InputError(file + ": " + at + ": unknown key" + strict::suggestion(key, tolerance_keys));
    }
  }
}

void apply_geometry(const json& j, GeometryTolerance& g, const std::string& file) {
  if (!j.is_object()) throw InputError(file + ": /geometry: expected an object");
  for (const auto& [key, value] : j.items()) {
    const std::string at = "/geometry/" + key;
    if (key == "coverage_threshold") {
      g.coverage_threshold = number_at(value, file, at, false);
    } else if (key == "max_pixels") {
      if (!value.is_number_unsigned())
        throw InputError(file + ": " + at + ": expected a non-negative integer");
      g.max_pixels = value.get<long>();
    } else if (key == "position_tolerance") {
      if (!value.is_boolean()) throw InputError(file + ": " + at + ": expected true or false");
      g.position_tolerance = value.get<bool>();
    } else {
      throw InputError(file + ": " + at + ": unknown key" + strict::suggestion(key, geometry_keys));
    }
  }
}

json number_or_null(double v) { return std::isinf(v) ? json(nullptr) : json(v); }

}  // namespace

const std::vector<std::string>& tolerance_preset_names() {
  static const std::vector<std::string> names = {"exact", "float", "half", "mesh", "cross"};
  return names;
}

ToleranceSet tolerance_preset(const std::string& name) { return make_preset(name); }

ToleranceSet parse_tolerances(const std::string& json_text, const std::string& file) {
  const json root = strict::parse_document(json_text, file, max_tolerance_file_bytes, "tolerance file");
  if (!root.is_object()) throw InputError(file + ": expected a JSON object");
  ToleranceSet set;
  if (root.contains("base")) {
    if (!root["base"].is_string()) throw InputError(file + ": /base: expected a preset name");
    set = make_preset(root["base"].get<std::string>());
  }
  set.name = file;
  for (const auto& [key, value] : root.items())
    if (std::find(top_level_keys.begin(), top_level_keys.end(), key) == top_level_keys.end())
      throw InputError(file + ": /" + key + ": unknown key" + strict::suggestion(key, top_level_keys));
  if (root.contains("name")) {
    if (!root["name"].is_string()) throw InputError(file + ": /name: expected a string");
    set.name = root["name"].get<std::string>();
  }
  // Fixed order, whatever the key order in the file: default first, then components.
  if (root.contains("default"))
    for (Component c : all_components()) apply_tolerance(root["default"], set[c], file, "/default");
  if (root.contains("components")) {
    const json& comps = root["components"];
    if (!comps.is_object()) throw InputError(file + ": /components: expected an object");
    for (const auto& [cname, cvalue] : comps.items())
      apply_tolerance(cvalue, set[component_from_name(cname, file + ": /components")], file,
                      "/components/" + cname);
  }
  if (root.contains("geometry")) apply_geometry(root["geometry"], set.geometry, file);
  return set;
}

ToleranceSet load_tolerances(const std::string& preset_or_path) {
  for (const std::string& n : tolerance_preset_names())
    if (n == preset_or_path) return make_preset(n);
  // A word that names no file and looks like no path was meant as a preset.
  if (!std::filesystem::exists(preset_or_path) && preset_or_path.find('.') == std::string::npos &&
      preset_or_path.find('/') == std::string::npos)
    make_preset(preset_or_path);  // throws the "unknown preset" message
  return parse_tolerances(strict::read_file_limited(preset_or_path, max_tolerance_file_bytes, "tolerance file"),
                          preset_or_path);
}

std::string tolerances_to_json(const ToleranceSet& set) {
  nlohmann::ordered_json root;
  root["name"] = set.name;
  nlohmann::ordered_json comps = nlohmann::ordered_json::object();
  for (Component c : all_components()) {
    const Tolerance& t = set[c];
    nlohmann::ordered_json j;
    j["warn"] = t.warn;
    j["warn_relative"] = t.warn_relative;
    j["warn_percent"] = t.warn_percent;
    j["fail"] = t.fail;
    j["fail_relative"] = t.fail_relative;
    j["fail_percent"] = t.fail_percent;
    j["hard_max"] = number_or_null(t.hard_max);
    j["ulp_max"] = t.ulp_max ? nlohmann::ordered_json(*t.ulp_max) : nlohmann::ordered_json(nullptr);
    j["edge"] = edge_policy_name(t.edge);
    j["code_values"] = t.code_values;
    comps[component_name(c)] = j;
  }
  root["components"] = comps;
  root["geometry"] = {{"coverage_threshold", set.geometry.coverage_threshold},
                      {"max_pixels", set.geometry.max_pixels},
                      {"position_tolerance", set.geometry.position_tolerance}};
  return root.dump(2);
}

}  // namespace adsx
