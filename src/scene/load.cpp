// The scene reader (load.h): an explicit walk over the JSON, in the style of pbrt's
// ReportUnused and Mitsuba's "unreferenced properties". Each reader carries the JSON
// pointer of the value it looks at, marks every key it asks for, and adds a problem
// instead of throwing; keys nobody asked for are reported as unknown at the end. Only
// when the whole file has been walked is one SceneError thrown with every problem.

#include "scene/load.h"

// g++ 12 reports a false -Warray-bounds inside nlohmann's callback parser (json_sax.hpp,
// key()) when JSON_DIAGNOSTICS is on; the warning is about library code we do not call.
// It is reported at the location of <bits/stl_tree.h>, which nlohmann includes first, so
// this include must come before any other standard header that pulls in <map> or <set>.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
#include <nlohmann/json.hpp>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace adsx {

// --- SceneError -------------------------------------------------------------------

namespace {

std::string problem_line(const std::string& file, const SceneProblem& p) {
  return p.pointer.empty() ? file + ": " + p.message : file + ": " + p.pointer + ": " + p.message;
}

std::string summary(const std::string& file, const std::vector<SceneProblem>& problems) {
  if (problems.empty()) return file + ": invalid scene";
  if (problems.size() == 1) return problem_line(file, problems.front());
  const SceneProblem& first = problems.front();
  return file + ": " + std::to_string(problems.size()) + " problems, the first: " +
         (first.pointer.empty() ? first.message : first.pointer + ": " + first.message);
}

}  // namespace

SceneError::SceneError(std::string file, std::vector<SceneProblem> problems)
    : InputError(summary(file, problems)), file_(std::move(file)), problems_(std::move(problems)) {}

std::vector<std::string> SceneError::lines() const {
  std::vector<std::string> out;
  for (const SceneProblem& p : problems_) out.push_back(problem_line(file_, p));
  return out;
}

namespace {

using nlohmann::json;

// Scene files are a few kilobytes; anything this large is a mistake (a wrong path, an
// image), and reading it whole would only waste memory.
constexpr std::uintmax_t max_scene_bytes = std::uintmax_t{64} << 20;
constexpr double infinity = HUGE_VAL;

// --- small text helpers -------------------------------------------------------------

// RFC 6901: '~' becomes "~0" and '/' becomes "~1" inside one reference token. Control
// characters are shown as \u00XX so that every problem stays on one line.
std::string pointer_token(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(c));
      out += escaped;
    } else {
      out += c;
    }
  }
  return out;
}

// A user's string as a JSON literal: quoted, with control characters escaped.
std::string quoted(const std::string& s) {
  return json(s).dump(-1, ' ', false, json::error_handler_t::replace);
}

// At most `n` bytes of `s`, not cutting a UTF-8 sequence.
std::string clipped(const std::string& s, std::size_t n) {
  if (s.size() <= n) return s;
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  return s.substr(0, n) + "...";
}

std::string child(const std::string& pointer, const std::string& key) {
  return pointer + "/" + pointer_token(key);
}

std::string child(const std::string& pointer, std::size_t index) {
  return pointer + "/" + std::to_string(index);
}

// A value as the user wrote it, short enough for a one-line message. Containers are
// only named: dumping them could be long (and recursive on deep input).
std::string describe(const json& v) {
  switch (v.type()) {
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array";
    case json::value_t::null: return "null";
    case json::value_t::boolean: return std::string("a boolean (") + (v.get<bool>() ? "true" : "false") + ")";
    case json::value_t::string: return "a string (" + quoted(clipped(v.get<std::string>(), 40)) + ")";
    default: return v.dump();  // numbers: nlohmann prints the shortest round-trip form
  }
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// " (did you mean "x"?)" for the closest candidate, when it is close enough to be a
// typo (at most 2 edits, or a third of the word for long words) or the word is the
// start of it ("blinn" for "blinn-phong").
std::string suggestion(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string* best = nullptr;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string& c : candidates) {
    std::size_t d = edit_distance(word, c);
    if (word.size() >= 3 && c.size() > word.size() && edit_distance(word, c.substr(0, word.size())) == 0)
      d = std::min<std::size_t>(d, 1);
    if (d < best_distance) best = &c, best_distance = d;
  }
  return best ? " (did you mean " + quoted(*best) + "?)" : "";
}

// --- problems and the object reader -------------------------------------------------

class Problems {
 public:
  void add(const std::string& pointer, const std::string& message) { list_.push_back({pointer, message}); }
  bool empty() const { return list_.empty(); }
  std::vector<SceneProblem> take() { return std::move(list_); }

 private:
  std::vector<SceneProblem> list_;
};

// One JSON object: every key asked for is remembered, so that the keys nobody asked
// for can be reported as unknown (with the nearest known key as a suggestion).
class ObjectReader {
 public:
  ObjectReader(const json& object, std::string pointer, Problems& problems)
      : object_(object), pointer_(std::move(pointer)), problems_(problems) {}

  const std::string& pointer() const { return pointer_; }
  std::string at(const std::string& key) const { return child(pointer_, key); }

  const json* optional(const std::string& key) {
    asked_.push_back(key);
    const auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
  }

  const json* required(const std::string& key) {
    const json* v = optional(key);
    if (!v) problems_.add(at(key), "required key is missing");
    return v;
  }

  // A key that exists in the format but not in this kind of object.
  void forbid(const std::string& key, const std::string& why) {
    asked_.push_back(key);
    if (object_.contains(key)) problems_.add(at(key), why);
  }

  void report_unknown_keys() const {
    for (const auto& item : object_.items()) {
      if (std::find(asked_.begin(), asked_.end(), item.key()) != asked_.end()) continue;
      problems_.add(at(item.key()), "unknown key" + suggestion(item.key(), asked_));
    }
  }

 private:
  const json& object_;
  std::string pointer_;
  Problems& problems_;
  std::vector<std::string> asked_;
};

bool expect_object(const json& v, const std::string& pointer, Problems& p) {
  if (v.is_object()) return true;
  p.add(pointer, "must be an object, got " + describe(v));
  return false;
}

bool expect_array(const json& v, const std::string& pointer, Problems& p) {
  if (v.is_array()) return true;
  p.add(pointer, "must be an array, got " + describe(v));
  return false;
}

// --- scalar readers: each returns nullopt after adding its problem ------------------

// A set of allowed numbers, (lo, hi) with either end open or closed; hi may be inf.
struct Range {
  double lo;
  double hi;
  bool lo_open;
  bool hi_open;

  bool contains(double x) const {
    return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  std::string text() const {
    std::ostringstream s;
    if (hi == infinity) {
      s << (lo_open ? "> " : ">= ") << lo;
    } else {
      s << "in " << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
    }
    return s.str();
  }
};

constexpr Range positive{0.0, infinity, true, true};
constexpr Range non_negative{0.0, infinity, false, true};
constexpr Range any_finite{-infinity, infinity, true, true};

std::optional<double> read_number(const json& v, const std::string& pointer, Problems& p,
                                  const Range& range = any_finite) {
  if (!v.is_number()) {
    p.add(pointer, "must be a number, got " + describe(v));
    return std::nullopt;
  }
  const double x = v.get<double>();
  if (!std::isfinite(x)) {
    // The parse already refuses literals like 1e400; this guards any other way in.
    p.add(pointer, "must be a finite number");
    return std::nullopt;
  }
  if (!range.contains(x)) {
    p.add(pointer, "must be " + range.text() + ", got " + v.dump());
    return std::nullopt;
  }
  return x;
}

// Integers may be written 256 or 256.0, never 256.5.
std::optional<int> read_int(const json& v, const std::string& pointer, Problems& p, int lo, int hi) {
  const std::optional<double> x = read_number(v, pointer, p);
  if (!x) return std::nullopt;
  if (*x != std::floor(*x)) {
    p.add(pointer, "must be an integer, got " + v.dump());
    return std::nullopt;
  }
  if (*x < lo || *x > hi) {
    p.add(pointer, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                       "], got " + v.dump());
    return std::nullopt;
  }
  return static_cast<int>(*x);
}

std::optional<std::string> read_string(const json& v, const std::string& pointer, Problems& p) {
  if (v.is_string()) return v.get<std::string>();
  p.add(pointer, "must be a string, got " + describe(v));
  return std::nullopt;
}

std::optional<std::string> read_choice(const json& v, const std::string& pointer, Problems& p,
                                       const std::vector<std::string>& choices) {
  const std::optional<std::string> s = read_string(v, pointer, p);
  if (!s) return std::nullopt;
  if (std::find(choices.begin(), choices.end(), *s) != choices.end()) return s;
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "" : ", ") + quoted(c);
  p.add(pointer, "must be one of " + list + ", got " + quoted(*s) + suggestion(*s, choices));
  return std::nullopt;
}

// Three numbers; each component is checked against `range` at its own pointer.
std::optional<Vec3> read_vec3(const json& v, const std::string& pointer, Problems& p,
                              const Range& range = any_finite) {
  if (!v.is_array() || v.size() != 3) {
    const std::string got = v.is_array() ? "an array of " + std::to_string(v.size()) : describe(v);
    p.add(pointer, "must be an array of 3 numbers, got " + got);
    return std::nullopt;
  }
  Vec3 out(0.0);
  bool ok = true;
  for (std::size_t i = 0; i < 3; ++i) {
    const std::optional<double> x = read_number(v[i], child(pointer, i), p, range);
    if (x) out[static_cast<int>(i)] = *x;
    ok = ok && x.has_value();
  }
  return ok ? std::optional<Vec3>(out) : std::nullopt;
}

std::optional<Rgb> read_colour(const json& v, const std::string& pointer, Problems& p) {
  return read_vec3(v, pointer, p, non_negative);
}

// A direction the renderer will normalise: its length must be a positive finite
// double, so neither [0,0,0] nor [1e-320,0,0] (length underflows) nor [1e308,1e308,0]
// (length overflows) gets through.
std::optional<Vec3> read_direction(const json& v, const std::string& pointer, Problems& p) {
  const std::optional<Vec3> d = read_vec3(v, pointer, p);
  if (!d) return std::nullopt;
  const double length = glm::length(*d);
  if (length > 0.0 && std::isfinite(length)) return d;
  p.add(pointer, is_zero(*d) ? "must not be the zero vector"
                             : "its length must be a positive finite number (it under- or overflows)");
  return std::nullopt;
}

template <typename T, typename Reader>
void read_optional(ObjectReader& obj, const std::string& key, T& out, Problems& p, Reader reader) {
  if (const json* v = obj.optional(key))
    if (auto x = reader(*v, obj.at(key), p)) out = *x;
}

template <typename T, typename Reader>
void read_required(ObjectReader& obj, const std::string& key, T& out, Problems& p, Reader reader) {
  if (const json* v = obj.required(key))
    if (auto x = reader(*v, obj.at(key), p)) out = *x;
}

auto number_in(const Range& range) {
  return [range](const json& v, const std::string& pointer, Problems& p) {
    return read_number(v, pointer, p, range);
  };
}

auto int_in(int lo, int hi) {
  return [lo, hi](const json& v, const std::string& pointer, Problems& p) {
    return read_int(v, pointer, p, lo, hi);
  };
}

auto choice_of(std::vector<std::string> choices) {
  return [choices](const json& v, const std::string& pointer, Problems& p) {
    return read_choice(v, pointer, p, choices);
  };
}

const auto vec3_reader = [](const json& v, const std::string& pointer, Problems& p) {
  return read_vec3(v, pointer, p);
};
const auto colour_reader = read_colour;
const auto string_reader = read_string;


// --- sections of the file -----------------------------------------------------------

// Opens the object at `v`, or reports that it is not one.
template <typename Body>
void with_object(const json& v, const std::string& pointer, Problems& p, Body body) {
  if (!expect_object(v, pointer, p)) return;
  ObjectReader obj(v, pointer, p);
  body(obj);
  obj.report_unknown_keys();
}

bool is_perfect_square_up_to_16(int n) {
  for (int k = 1; k <= 16; ++k)
    if (k * k == n) return true;
  return false;
}

void read_image(ObjectReader& obj, ImageSettings& image, Problems& p) {
  read_required(obj, "width", image.width, p, int_in(1, 16384));
  read_required(obj, "height", image.height, p, int_in(1, 16384));
  if (const json* v = obj.optional("samples_per_pixel")) {
    const std::string pointer = obj.at("samples_per_pixel");
    if (const std::optional<int> n = read_int(*v, pointer, p, 1, 256)) {
      if (is_perfect_square_up_to_16(*n)) image.samples_per_pixel = *n;
      else p.add(pointer, "must be a perfect square n*n (1, 4, 9, ..., 256), got " + v->dump());
    }
  }
  std::string pattern = "grid";
  read_optional(obj, "sample_pattern", pattern, p, choice_of({"grid", "grid+centre"}));
  image.sample_pattern = pattern == "grid" ? SamplePattern::grid : SamplePattern::grid_centre;
}

// Below this sine of the angle between up and the view direction the camera basis
// (a cross product of the two) keeps fewer than ~7 significant digits of 16.
constexpr double parallel_sine = 1e-9;

void read_camera(ObjectReader& obj, Camera& camera, Problems& p) {
  std::optional<Vec3> eye, target, up;
  if (const json* v = obj.required("eye")) eye = read_vec3(*v, obj.at("eye"), p);
  if (const json* v = obj.required("target")) target = read_vec3(*v, obj.at("target"), p);
  if (const json* v = obj.required("up")) up = read_direction(*v, obj.at("up"), p);
  read_required(obj, "fov_y_deg", camera.fov_y_deg, p, number_in({0.0, 180.0, true, true}));
  if (eye) camera.eye = *eye;
  if (target) camera.target = *target;
  if (up) camera.up = *up;
  if (!eye || !target) return;
  // The renderer normalises target - eye, so its length must be a positive finite double.
  const Vec3 view = *target - *eye;
  const double view_length = glm::length(view);
  if (is_zero(view)) {
    p.add(obj.at("target"), "must differ from the eye");
  } else if (!(view_length > 0.0 && std::isfinite(view_length))) {
    p.add(obj.at("target"), "the length of target - eye under- or overflows a double");
  } else if (up && glm::length(glm::cross(glm::normalize(*up), view / view_length)) < parallel_sine) {
    p.add(obj.at("up"), "must not be parallel to target - eye");
  }
}

void read_attenuation(const json& v, const std::string& pointer, Attenuation& a, Problems& p) {
  with_object(v, pointer, p, [&](ObjectReader& obj) {
    read_optional(obj, "constant", a.constant, p, number_in(non_negative));
    read_optional(obj, "linear", a.linear, p, number_in(non_negative));
    read_optional(obj, "quadratic", a.quadratic, p, number_in(non_negative));
    if (a.constant == 0.0 && a.linear == 0.0 && a.quadratic == 0.0)
      p.add(pointer, "constant, linear and quadratic must not all be 0 (infinite light)");
  });
}

// Which light types each type-specific key belongs to.
struct LightKey {
  const char* key;
  bool directional, positional, spot;
  const char* owners;
};
constexpr LightKey light_keys[] = {
    {"direction", true, false, true, "directional and spot lights"},
    {"position", false, true, true, "positional and spot lights"},
    {"attenuation", false, true, true, "positional and spot lights"},
    {"cutoff_deg", false, false, true, "spot lights"},
    {"exponent", false, false, true, "spot lights"},
};

bool key_belongs(const LightKey& k, LightType type) {
  return type == LightType::directional ? k.directional
         : type == LightType::positional ? k.positional : k.spot;
}

void read_light_key(ObjectReader& obj, const std::string& key, Light& light, bool required,
                    Problems& p) {
  const json* v = required ? obj.required(key) : obj.optional(key);
  if (!v) return;
  const std::string pointer = obj.at(key);
  if (key == "direction") {
    if (auto d = read_direction(*v, pointer, p)) light.direction = *d;
  } else if (key == "position") {
    if (auto x = read_vec3(*v, pointer, p)) light.position = *x;
  } else if (key == "attenuation") {
    read_attenuation(*v, pointer, light.attenuation, p);
  } else if (key == "cutoff_deg") {
    if (auto x = read_number(*v, pointer, p, {0.0, 90.0, true, false})) light.cutoff_deg = *x;
  } else if (key == "exponent") {
    if (auto x = read_number(*v, pointer, p, non_negative)) light.exponent = *x;
  }
}

Light read_light(ObjectReader& obj, Problems& p) {
  Light light;
  std::optional<std::string> type;
  if (const json* v = obj.required("type"))
    type = read_choice(*v, obj.at("type"), p, {"directional", "positional", "spot"});
  if (type) {
    light.type = *type == "directional" ? LightType::directional
                 : *type == "positional" ? LightType::positional : LightType::spot;
  }
  read_optional(obj, "ambient", light.ambient, p, colour_reader);
  read_optional(obj, "diffuse", light.diffuse, p, colour_reader);
  read_optional(obj, "specular", light.specular, p, colour_reader);
  for (const LightKey& k : light_keys) {
    const std::string key = k.key;
    if (!type) {
      read_light_key(obj, key, light, false, p);  // unknown type: still check the values
    } else if (key_belongs(k, light.type)) {
      const bool required = key == "direction" || key == "position" || key == "cutoff_deg";
      read_light_key(obj, key, light, required, p);
    } else {
      obj.forbid(key, "not allowed on a " + *type + " light (only " + k.owners + " have it)");
    }
  }
  return light;
}

void read_material(ObjectReader& obj, Material& m, Problems& p) {
  read_required(obj, "ambient", m.ambient, p, colour_reader);
  read_required(obj, "diffuse", m.diffuse, p, colour_reader);
  read_required(obj, "specular", m.specular, p, colour_reader);
  read_required(obj, "shininess", m.shininess, p, number_in(non_negative));
}

std::map<std::string, Material> read_materials(const json& v, const std::string& pointer, Problems& p) {
  std::map<std::string, Material> out;
  if (!expect_object(v, pointer, p)) return out;
  for (const auto& item : v.items()) {
    Material m;
    m.name = item.key();
    with_object(item.value(), child(pointer, item.key()), p,
                [&](ObjectReader& obj) { read_material(obj, m, p); });
    out[item.key()] = m;
  }
  return out;
}

// A scale component must be non-zero and have a finite reciprocal: the inverse
// transform divides by it.
std::optional<Vec3> read_scale(const json& v, const std::string& pointer, Problems& p) {
  const std::optional<Vec3> s = read_vec3(v, pointer, p);
  if (!s) return std::nullopt;
  bool ok = true;
  for (int i = 0; i < 3; ++i) {
    if (std::isfinite(1.0 / (*s)[i])) continue;
    p.add(child(pointer, static_cast<std::size_t>(i)),
          (*s)[i] == 0.0 ? "must not be 0" : "is too close to 0 (its reciprocal overflows)");
    ok = false;
  }
  return ok ? s : std::nullopt;
}

void read_transform(ObjectReader& obj, ObjectTransform& t, Problems& p) {
  read_optional(obj, "scale", t.scale, p, read_scale);
  read_optional(obj, "rotate_deg", t.rotate_deg, p, vec3_reader);
  read_optional(obj, "translate", t.translate, p, vec3_reader);
}

// Tessellations finer than this are never needed for a smooth torus and would cost
// 2*4096*4096 triangles of memory.
constexpr int max_tessellation = 4096;

void read_tessellation(ObjectReader& obj, Tessellation& t, Problems& p) {
  read_required(obj, "rings", t.rings, p, int_in(3, max_tessellation));
  read_required(obj, "sides", t.sides, p, int_in(3, max_tessellation));
}

// An object's material is resolved after all materials are read.
struct MaterialReference {
  std::string name;
  std::string pointer;
};

TorusObject read_object(ObjectReader& obj, std::optional<MaterialReference>& material, Problems& p) {
  TorusObject torus;
  std::string type;
  read_required(obj, "type", type, p, choice_of({"torus"}));
  read_required(obj, "major_radius", torus.major_radius, p, number_in(positive));
  read_required(obj, "minor_radius", torus.minor_radius, p, number_in(positive));
  if (const json* v = obj.required("material"))
    if (auto s = read_string(*v, obj.at("material"), p)) material = MaterialReference{*s, obj.at("material")};
  if (const json* v = obj.optional("transform"))
    with_object(*v, obj.at("transform"), p, [&](ObjectReader& t) { read_transform(t, torus.transform, p); });
  if (const json* v = obj.optional("tessellation")) {
    Tessellation tess;
    with_object(*v, obj.at("tessellation"), p, [&](ObjectReader& t) { read_tessellation(t, tess, p); });
    torus.tessellation = tess;
  }
  return torus;
}

std::vector<std::string> read_effects(const json& v, const std::string& pointer, Problems& p) {
  std::vector<std::string> out;
  if (!expect_array(v, pointer, p)) return out;
  const std::vector<std::string> names{"ambient", "diffuse", "specular", "shadows"};
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string at = child(pointer, i);
    const std::optional<std::string> name = read_choice(v[i], at, p, names);
    if (!name) continue;
    const auto first = std::find(out.begin(), out.end(), *name);
    if (first != out.end()) {
      p.add(at, quoted(*name) + " is listed twice");
      continue;
    }
    out.push_back(*name);
  }
  return out;
}

bool is_valid_name(const std::string& name) {
  if (name.empty()) return false;
  // Spelled out rather than std::isalnum, which depends on the locale.
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           c == '.' || c == '_' || c == '-';
  });
}

// --- the whole file -----------------------------------------------------------------

void read_header(ObjectReader& top, Scene& scene, Problems& p) {
  if (const json* v = top.required("adsx")) {
    if (auto version = read_int(*v, top.at("adsx"), p, 0, 1 << 30)) {
      if (*version == 1) scene.format_version = 1;
      else p.add(top.at("adsx"), "unsupported format version " + v->dump() + " (this adsx reads version 1)");
    }
  }
  if (const json* v = top.required("name")) {
    if (auto name = read_string(*v, top.at("name"), p)) {
      if (is_valid_name(*name)) scene.name = *name;
      else p.add(top.at("name"), "must match [A-Za-z0-9._-]+ (it is used in file names), got " + describe(*v));
    }
  }
  read_optional(top, "description", scene.description, p, string_reader);
}

void read_lights(const json& v, const std::string& pointer, Scene& scene, Problems& p) {
  if (!expect_array(v, pointer, p)) return;
  for (std::size_t i = 0; i < v.size(); ++i)
    with_object(v[i], child(pointer, i), p,
                [&](ObjectReader& obj) { scene.lights.push_back(read_light(obj, p)); });
}

// The classic materials and the user's, as candidates for "did you mean".
std::vector<std::string> material_names(const std::map<std::string, Material>& defined) {
  std::vector<std::string> names = classic_material_names();
  for (const auto& item : defined) names.push_back(item.first);
  return names;
}

// Scene::materials: the materials the objects use, in the order of first use, then the
// defined but unused ones (in name order). A name defined in the file wins over a
// classic material of the same name.
int material_index(const MaterialReference& ref, const std::map<std::string, Material>& defined,
                   Scene& scene, Problems& p) {
  for (std::size_t i = 0; i < scene.materials.size(); ++i)
    if (scene.materials[i].name == ref.name) return static_cast<int>(i);
  std::optional<Material> m;
  if (const auto it = defined.find(ref.name); it != defined.end()) m = it->second;
  else m = classic_material(ref.name);
  if (!m) {
    p.add(ref.pointer, "unknown material " + quoted(ref.name) +
                           ": not in /materials and not a classic material" +
                           suggestion(ref.name, material_names(defined)));
    return 0;
  }
  scene.materials.push_back(*m);
  return static_cast<int>(scene.materials.size()) - 1;
}

void read_objects(const json& v, const std::string& pointer, const std::map<std::string, Material>& defined,
                  Scene& scene, Problems& p) {
  if (!expect_array(v, pointer, p)) return;
  if (v.empty()) p.add(pointer, "must hold at least one object");
  for (std::size_t i = 0; i < v.size(); ++i) {
    with_object(v[i], child(pointer, i), p, [&](ObjectReader& obj) {
      std::optional<MaterialReference> ref;
      TorusObject torus = read_object(obj, ref, p);
      if (ref) torus.material = material_index(*ref, defined, scene, p);
      scene.objects.push_back(torus);
    });
  }
  for (const auto& item : defined) {
    const bool used = std::any_of(scene.materials.begin(), scene.materials.end(),
                                  [&](const Material& m) { return m.name == item.first; });
    if (!used) scene.materials.push_back(item.second);
  }
}

void read_scene(const json& root, Scene& scene, Problems& p) {
  if (!root.is_object()) {
    p.add("", "the file must hold one JSON object, got " + describe(root));
    return;
  }
  ObjectReader top(root, "", p);
  read_header(top, scene, p);
  if (const json* v = top.required("image"))
    with_object(*v, top.at("image"), p, [&](ObjectReader& obj) { read_image(obj, scene.image, p); });
  if (const json* v = top.required("camera"))
    with_object(*v, top.at("camera"), p, [&](ObjectReader& obj) { read_camera(obj, scene.camera, p); });
  read_optional(top, "global_ambient", scene.global_ambient, p, colour_reader);
  if (const json* v = top.optional("lights")) read_lights(*v, top.at("lights"), scene, p);
  std::map<std::string, Material> defined;
  if (const json* v = top.optional("materials")) defined = read_materials(*v, top.at("materials"), p);
  if (const json* v = top.required("objects")) read_objects(*v, top.at("objects"), defined, scene, p);
  if (const json* v = top.optional("shading")) {
    with_object(*v, top.at("shading"), p, [&](ObjectReader& obj) {
      std::string model = "phong";
      read_optional(obj, "specular", model, p, choice_of({"phong", "blinn-phong"}));
      scene.specular_model = model == "phong" ? SpecularModel::phong : SpecularModel::blinn_phong;
      std::string interpolation = "per-pixel";
      read_optional(obj, "interpolation", interpolation, p, choice_of({"per-pixel", "gouraud"}));
      if (interpolation == "gouraud") {
        scene.interpolation = Interpolation::gouraud;
        // Lighting at the vertices needs vertices: every object must be a mesh torus.
        for (std::size_t i = 0; i < scene.objects.size(); ++i)
          if (!scene.objects[i].tessellation) {
            p.add(obj.at("interpolation"), "\"gouraud\" needs tessellated tori, but /objects/" + std::to_string(i) +
                                               " is analytic (give it a \"tessellation\")");
            break;
          }
      }
    });
  }
  if (const json* v = top.optional("effects")) scene.effects_requested = read_effects(*v, top.at("effects"), p);
  top.report_unknown_keys();
}

// "[json.exception.parse_error.101] parse error at line 4, column 2: ..." without the id.
std::string without_id(const std::string& what) {
  const std::size_t close = what.find("] ");
  return close == std::string::npos ? what : what.substr(close + 2);
}

// --- parsing, with duplicate keys found on the way ----------------------------------

// nlohmann keeps the last of two equal keys without a word. This SAX pass, run before
// the DOM parse, keeps the path to the value being parsed and reports the second
// occurrence of a key, and any syntax error with the place it happened. (A separate pass rather than a parser callback: the callback
// parser trips a false -Warray-bounds in g++ 12 with JSON_DIAGNOSTICS.)
class SyntaxPass : public nlohmann::json_sax<json> {
 public:
  explicit SyntaxPass(Problems& p) : problems_(p) {}

  bool null() override { return element_done(); }
  bool boolean(bool) override { return element_done(); }
  bool number_integer(number_integer_t) override { return element_done(); }
  bool number_unsigned(number_unsigned_t) override { return element_done(); }
  bool number_float(number_float_t, const string_t&) override { return element_done(); }
  bool string(string_t&) override { return element_done(); }
  bool binary(binary_t&) override { return element_done(); }
  bool start_object(std::size_t) override { return push(false); }
  bool start_array(std::size_t) override { return push(true); }
  bool end_object() override { return pop(); }
  bool end_array() override { return pop(); }
  bool key(string_t& key) override {
    Frame& f = frames_.back();
    f.key = key;
    f.in_value = true;
    if (!f.keys.insert(key).second)
      problems_.add(pointer(), "duplicate key (only the last one would be used)");
    return true;
  }
  // Stops the parse. A number too large for a double (nlohmann's out_of_range.406)
  // has a place in the document, so it gets its pointer; a syntax error is about the
  // file, and names the place only as a hint.
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override {
    const std::string where = pointer();
    if (e.id == 406) {
      problems_.add(where, "must be a finite number; " + without_id(e.what()) + " (too large for a double)");
    } else {
      problems_.add("", "not valid JSON: " + without_id(e.what()) +
                            (where.empty() ? "" : " (inside " + where + ")"));
    }
    return false;
  }

 private:
  struct Frame {
    bool is_array;
    std::size_t index;
    std::string key;
    bool in_value;  // object: between a key and the end of its value
    std::set<std::string> keys;
  };

  bool push(bool is_array) {
    frames_.push_back({is_array, 0, "", false, {}});
    return true;
  }
  bool pop() {
    frames_.pop_back();
    return element_done();
  }
  bool element_done() {
    if (frames_.empty()) return true;
    if (frames_.back().is_array) ++frames_.back().index;
    else frames_.back().in_value = false;
    return true;
  }
  std::string pointer() const {
    std::string out;
    for (const Frame& f : frames_) {
      if (f.is_array) out += child("", f.index);
      else if (f.in_value) out += child("", f.key);
    }
    return out;
  }

  Problems& problems_;
  std::vector<Frame> frames_;
};

[[noreturn]] void fail(const std::string& file, const std::string& message) {
  throw SceneError(file, {SceneProblem{"", message}});
}

// FNV-1a, 64 bit: tiny, and stable across platforms and library versions.
std::string fnv1a_hex(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

std::string size_text(std::uintmax_t bytes) {
  std::ostringstream s;
  s.precision(1);
  s << std::fixed << static_cast<double>(bytes) / (1024.0 * 1024.0) << " MiB";
  return s.str();
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& file) {
  if (text.size() > max_scene_bytes)
    fail(file, "is " + size_text(text.size()) + "; scene files over 64 MiB are refused");
  if (std::all_of(text.begin(), text.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)); }))
    fail(file, "is empty; a scene file holds one JSON object");
  Problems problems;
  SyntaxPass first_pass(problems);
  if (!json::sax_parse(text, &first_pass)) throw SceneError(file, problems.take());
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {  // not expected after a clean first pass
    fail(file, "not valid JSON: " + without_id(e.what()));
  }
  Scene scene;
  scene.source_path = file;
  read_scene(root, scene, problems);
  if (!problems.empty()) throw SceneError(file, problems.take());
  // Only now: dump() recurses, and only a valid scene is known to be shallow.
  scene.content_hash = fnv1a_hex(root.dump());  // std::map keeps the keys sorted
  for (TorusObject& object : scene.objects) {
    const ObjectTransform& t = object.transform;
    object.world_from_object = make_world_from_object(t.scale, t.rotate_deg, t.translate);
  }
  scene.effects = derive_effects(scene);
  return scene;
}

Scene load_scene(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) fail(path, "cannot read: no such file");
  if (fs::is_directory(status)) fail(path, "cannot read: it is a directory, not a scene file");
  if (fs::is_regular_file(status)) {
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > max_scene_bytes)
      fail(path, "is " + size_text(size) + "; scene files over 64 MiB are refused");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot read: ") + std::strerror(errno));
  // In chunks, stopping one chunk past the limit: a pipe or device has no size to check.
  std::string text;
  char chunk[1 << 16];
  while (in && text.size() <= max_scene_bytes) {
    in.read(chunk, sizeof chunk);
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) fail(path, "cannot read: input error");
  return parse_scene(text, path);
}

}  // namespace adsx
