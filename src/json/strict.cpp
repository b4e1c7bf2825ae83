// The strict JSON reader (strict.h).

#include "json/strict.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace adsx {

namespace {

std::string problem_line(const std::string& file, const JsonProblem& p) {
  return p.pointer.empty() ? file + ": " + p.message : file + ": " + p.pointer + ": " + p.message;
}

std::string summary(const std::string& file, const std::vector<JsonProblem>& problems) {
  if (problems.empty()) return file + ": invalid input";
  if (problems.size() == 1) return problem_line(file, problems.front());
  const JsonProblem& first = problems.front();
  return file + ": " + std::to_string(problems.size()) + " problems, the first: " +
         (first.pointer.empty() ? first.message : first.pointer + ": " + first.message);
}

}  // namespace

JsonError::JsonError(std::string file, std::vector<JsonProblem> problems)
    : InputError(summary(file, problems)), file_(std::move(file)), problems_(std::move(problems)) {}

std::vector<std::string> JsonError::lines() const {
  std::vector<std::string> out;
  for (const JsonProblem& p : problems_) out.push_back(problem_line(file_, p));
  return out;
}

namespace strict {

using json = nlohmann::json;

namespace {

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

// At most `n` bytes of `s`, not cutting a UTF-8 sequence.
std::string clipped(const std::string& s, std::size_t n) {
  if (s.size() <= n) return s;
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  return s.substr(0, n) + "...";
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

}  // namespace

// A user's string as a JSON literal: quoted, with control characters escaped.
std::string quoted(const std::string& s) {
  return json(s).dump(-1, ' ', false, json::error_handler_t::replace);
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


// --- the object reader --------------------------------------------------------------

const json* ObjectReader::optional(const std::string& key) {
  asked_.push_back(key);
  const auto it = object_.find(key);
  return it == object_.end() ? nullptr : &*it;
}

const json* ObjectReader::required(const std::string& key) {
  const json* v = optional(key);
  if (!v) problems_.add(at(key), "required key is missing");
  return v;
}

void ObjectReader::forbid(const std::string& key, const std::string& why) {
  asked_.push_back(key);
  if (object_.contains(key)) problems_.add(at(key), why);
}

void ObjectReader::report_unknown_keys() const {
  for (const auto& item : object_.items()) {
    if (std::find(asked_.begin(), asked_.end(), item.key()) != asked_.end()) continue;
    problems_.add(at(item.key()), "unknown key" + suggestion(item.key(), asked_));
  }
}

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

// --- scalar readers -----------------------------------------------------------------

std::string Range::text() const {
  std::ostringstream s;
  if (hi == unbounded) {
    s << (lo_open ? "> " : ">= ") << lo;
  } else {
    s << "in " << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
  }
  return s.str();
}

std::optional<double> read_number(const json& v, const std::string& pointer, Problems& p,
                                  const Range& range) {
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
                              const Range& range) {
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

std::optional<bool> read_bool(const json& v, const std::string& pointer, Problems& p) {
  if (v.is_boolean()) return v.get<bool>();
  p.add(pointer, "must be true or false, got " + describe(v));
  return std::nullopt;
}

// --- parsing, with duplicate keys found on the way ----------------------------------

namespace {

// "[json.exception.parse_error.101] parse error at line 4, column 2: ..." without the id.
std::string without_id(const std::string& what) {
  const std::size_t close = what.find("] ");
  return close == std::string::npos ? what : what.substr(close + 2);
}

// nlohmann keeps the last of two equal keys without a word. This SAX pass, run before
// the DOM parse, keeps the path to the value being parsed and reports the second
// occurrence of a key, and any syntax error with the place it happened. (A separate
// pass rather than a parser callback: the callback parser trips a false -Warray-bounds
// in g++ 12 with JSON_DIAGNOSTICS.)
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

std::string size_text(std::uintmax_t bytes) {
  std::ostringstream s;
  s.precision(1);
  s << std::fixed << static_cast<double>(bytes) / (1024.0 * 1024.0) << " MiB";
  return s.str();
}

// A limit in whole MiB: "64 MiB".
std::string limit_text(std::uintmax_t bytes) { return std::to_string(bytes >> 20) + " MiB"; }

}  // namespace

std::optional<json> parse_strict(const std::string& text, std::uintmax_t max_bytes, const std::string& kind,
                                 Problems& p) {
  if (text.size() > max_bytes) {
    p.add("", "is " + size_text(text.size()) + "; " + kind + "s over " + limit_text(max_bytes) + " are refused");
    return std::nullopt;
  }
  if (std::all_of(text.begin(), text.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)); })) {
    p.add("", "is empty; a " + kind + " holds one JSON object");
    return std::nullopt;
  }
  SyntaxPass first_pass(p);
  if (!json::sax_parse(text, &first_pass)) return std::nullopt;
  try {
    return json::parse(text);
  } catch (const json::exception& e) {  // not expected after a clean first pass
    p.add("", "not valid JSON: " + without_id(e.what()));
    return std::nullopt;
  }
}

json parse_document(const std::string& text, const std::string& file, std::uintmax_t max_bytes,
                    const std::string& kind) {
  Problems p;
  std::optional<json> parsed = parse_strict(text, max_bytes, kind, p);
  // A duplicate key leaves a document (with the last value) and a problem: refused too.
  if (!parsed || !p.empty()) throw JsonError(file, p.take());
  return std::move(*parsed);
}

json load_document(const std::string& path, std::uintmax_t max_bytes, const std::string& kind) {
  return parse_document(read_file_limited(path, max_bytes, kind), path, max_bytes, kind);
}

std::string read_file_limited(const std::string& path, std::uintmax_t max_bytes, const std::string& kind) {
  namespace fs = std::filesystem;
  const auto fail = [&](const std::string& message) { throw JsonError(path, {JsonProblem{"", message}}); };
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) fail("cannot read: no such file");
  if (fs::is_directory(status)) fail("cannot read: it is a directory, not a " + kind);
  if (fs::is_regular_file(status)) {
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > max_bytes) fail("is " + size_text(size) + "; " + kind + "s over " + limit_text(max_bytes) + " are refused");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(std::string("cannot read: ") + std::strerror(errno));
  // In chunks, stopping one chunk past the limit: a pipe or device has no size to check.
  std::string text;
  char chunk[1 << 16];
  while (in && text.size() <= max_bytes) {
    in.read(chunk, sizeof chunk);
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) fail("cannot read: input error");
  return text;
}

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

}  // namespace strict
}  // namespace adsx
