#pragma once
// The strict JSON reader every adsx input file goes through (scenes, backend files,
// tolerance files, golden/suite.json, provenance, suite results for merge):
// an explicit walk over the document in the style of pbrt's ReportUnused and Mitsuba's
// "unreferenced properties". Conventions:
// - Every problem is collected with the JSON pointer (RFC 6901) of the value at fault and
//   a one-line message; nothing throws while reading. At the end one JsonError (an
//   InputError) lists them all: "<file>: <pointer>: <message>" per problem.
// - An ObjectReader remembers every key asked for; report_unknown_keys() reports the
//   others, each with the nearest known key when it looks like a typo.
// - parse_strict finds duplicate keys (nlohmann keeps the last one silently), numbers
//   too large for a double and syntax errors, each with its place, before the document
//   is built.
// - Readers (read_number, read_int, ...) return nullopt after adding their problem.

#include "core/error.h"
#include "core/vec.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace adsx {

struct JsonProblem {
  std::string pointer;  // JSON pointer, e.g. "/objects/0/minor_radius"; "" for the file
  std::string message;  // e.g. "must be > 0, got -1"
};

class JsonError : public InputError {
 public:
  JsonError(std::string file, std::vector<JsonProblem> problems);
  const std::string& file() const { return file_; }
  const std::vector<JsonProblem>& problems() const { return problems_; }
  // One line per problem: "<file>: <pointer>: <message>".
  std::vector<std::string> lines() const;

 private:
  std::string file_;
  std::vector<JsonProblem> problems_;
};

namespace strict {

using Json = nlohmann::json;

class Problems {
 public:
  void add(const std::string& pointer, const std::string& message) { list_.push_back({pointer, message}); }
  bool empty() const { return list_.empty(); }
  std::vector<JsonProblem> take() { return std::move(list_); }

 private:
  std::vector<JsonProblem> list_;
};

// "/a/b" + "c" → "/a/b/c" (the key escaped as RFC 6901 asks); + 3 → "/a/b/3".
std::string child(const std::string& pointer, const std::string& key);
std::string child(const std::string& pointer, std::size_t index);
// A user's string as a JSON literal: quoted, control characters escaped.
std::string quoted(const std::string& s);
// A value as the user wrote it, short enough for a one-line message.
std::string describe(const Json& v);
// " (did you mean "x"?)" for the closest candidate when it looks like a typo, else "".
std::string suggestion(const std::string& word, const std::vector<std::string>& candidates);

// One JSON object: every key asked for is remembered, so that the keys nobody asked
// for can be reported as unknown (with the nearest known key as a suggestion).
class ObjectReader {
 public:
  ObjectReader(const Json& object, std::string pointer, Problems& problems)
      : object_(object), pointer_(std::move(pointer)), problems_(problems) {}

  const std::string& pointer() const { return pointer_; }
  std::string at(const std::string& key) const { return child(pointer_, key); }
  const Json* optional(const std::string& key);
  const Json* required(const std::string& key);
  // A key that exists in the format but not in this kind of object.
  void forbid(const std::string& key, const std::string& why);
  void report_unknown_keys() const;

 private:
  const Json& object_;
  std::string pointer_;
  Problems& problems_;
  std::vector<std::string> asked_;
};

bool expect_object(const Json& v, const std::string& pointer, Problems& p);
bool expect_array(const Json& v, const std::string& pointer, Problems& p);

// A set of allowed numbers, (lo, hi) with either end open or closed; hi may be inf.
struct Range {
  double lo;
  double hi;
  bool lo_open;
  bool hi_open;
  bool contains(double x) const { return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi); }
  std::string text() const;
};
inline constexpr double unbounded = HUGE_VAL;
inline constexpr Range positive{0.0, unbounded, true, true};
inline constexpr Range non_negative{0.0, unbounded, false, true};
inline constexpr Range any_finite{-unbounded, unbounded, true, true};

std::optional<double> read_number(const Json& v, const std::string& pointer, Problems& p,
                                  const Range& range = any_finite);
// Integers may be written 256 or 256.0, never 256.5.
std::optional<int> read_int(const Json& v, const std::string& pointer, Problems& p, int lo, int hi);
std::optional<bool> read_bool(const Json& v, const std::string& pointer, Problems& p);
std::optional<std::string> read_string(const Json& v, const std::string& pointer, Problems& p);
std::optional<std::string> read_choice(const Json& v, const std::string& pointer, Problems& p,
                                       const std::vector<std::string>& choices);
// Three numbers; each component is checked against `range` at its own pointer.
std::optional<Vec3> read_vec3(const Json& v, const std::string& pointer, Problems& p,
                              const Range& range = any_finite);
std::optional<Rgb> read_colour(const Json& v, const std::string& pointer, Problems& p);
// A direction to be normalised: its length must be a positive finite double.
std::optional<Vec3> read_direction(const Json& v, const std::string& pointer, Problems& p);

template <typename T, typename Reader>
void read_optional(ObjectReader& obj, const std::string& key, T& out, Problems& p, Reader reader) {
  if (const Json* v = obj.optional(key))
    if (auto x = reader(*v, obj.at(key), p)) out = *x;
}

template <typename T, typename Reader>
void read_required(ObjectReader& obj, const std::string& key, T& out, Problems& p, Reader reader) {
  if (const Json* v = obj.required(key))
    if (auto x = reader(*v, obj.at(key), p)) out = *x;
}

inline auto number_in(const Range& range) {
  return [range](const Json& v, const std::string& pointer, Problems& p) { return read_number(v, pointer, p, range); };
}
inline auto int_in(int lo, int hi) {
  return [lo, hi](const Json& v, const std::string& pointer, Problems& p) { return read_int(v, pointer, p, lo, hi); };
}
inline auto choice_of(std::vector<std::string> choices) {
  return [choices](const Json& v, const std::string& pointer, Problems& p) {
    return read_choice(v, pointer, p, choices);
  };
}
inline const auto vec3_reader = [](const Json& v, const std::string& pointer, Problems& p) {
  return read_vec3(v, pointer, p);
};
inline const auto colour_reader = read_colour;
inline const auto string_reader = read_string;
inline const auto bool_reader = read_bool;

// Opens the object at `v` (or reports that it is not one), runs body on its reader,
// then reports its unknown keys.
template <typename Body>
void with_object(const Json& v, const std::string& pointer, Problems& p, Body body) {
  if (!expect_object(v, pointer, p)) return;
  ObjectReader obj(v, pointer, p);
  body(obj);
  obj.report_unknown_keys();
}

// The document of `text`, after a first pass that reports duplicate keys, numbers too
// large for a double and syntax errors into `p`; nullopt after a syntax error, the
// document (last value wins) after a duplicate key, so that a reader can go on and report
// the rest. `kind` names
// the format in messages ("scene file"): an empty text or one over max_bytes is a
// problem of the file.
std::optional<Json> parse_strict(const std::string& text, std::uintmax_t max_bytes, const std::string& kind,
                                 Problems& p);
// parse_strict for a whole file's text: the document, or a JsonError that lists every
// problem of `file` (a duplicate key with its pointer among them).
Json parse_document(const std::string& text, const std::string& file, std::uintmax_t max_bytes,
                    const std::string& kind);
// read_file_limited, then parse_document.
Json load_document(const std::string& path, std::uintmax_t max_bytes, const std::string& kind);

// The bytes of a file of at most max_bytes; a missing file, a directory, an unreadable or
// oversized one throws JsonError naming it.
std::string read_file_limited(const std::string& path, std::uintmax_t max_bytes, const std::string& kind);

// FNV-1a 64 of bytes, 16 hex digits: tiny, and stable across platforms and versions.
std::string fnv1a_hex(const std::string& bytes);

}  // namespace strict
}  // namespace adsx
