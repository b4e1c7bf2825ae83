#pragma once
// Data that crosses from C++ into the Blender driver script, and its two spellings: a
// Python literal (for a self-contained script) and JSON (for a batch manifest).
// Conventions: this is the only way scene text reaches Python. Strings are never pasted
// into code; both emitters escape every character outside printable ASCII, plus quote
// and backslash, so a name or path full of quotes, backslashes, newlines or """ stays
// one string literal. Strings must be valid UTF-8 (InputError otherwise, naming the
// string's key). Numbers are written in the shortest form that reads back as the same
// double, so float32 values held in doubles round-trip exactly; non-finite numbers are
// an InputError. A ScriptValue owns its children.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace adsx {

class ScriptValue {
 public:
  // numbers and integers are lists held packed (mesh data: one double per entry, not
  // one ScriptValue); they are written as any list is.
  enum class Kind { null, boolean, integer, number, string, list, dict, numbers, integers };

  ScriptValue() = default;  // null
  static ScriptValue boolean(bool b);
  static ScriptValue integer(std::int64_t i);
  static ScriptValue number(double d);
  static ScriptValue string(std::string s);
  static ScriptValue list(std::vector<ScriptValue> items = {});
  static ScriptValue dict();
  static ScriptValue numbers(const std::vector<double>& values);
  static ScriptValue integers(const std::vector<std::int64_t>& values);

  // Dict: sets key (keys keep insertion order). Returns *this for chaining.
  ScriptValue& set(const std::string& key, ScriptValue value);
  // List: appends.
  ScriptValue& push(ScriptValue value);

  Kind kind() const { return kind_; }
  // Readers, for tests and the runner: each throws InputError on a kind mismatch.
  const ScriptValue& at(const std::string& key) const;  // dict lookup; throws when absent
  bool has(const std::string& key) const;
  double as_number() const;  // number or integer
  std::int64_t as_integer() const;
  const std::string& as_string() const;
  bool as_boolean() const;
  const std::vector<ScriptValue>& items() const { return items_; }  // a list's (not packed)
  const std::vector<double>& as_numbers() const;        // numbers(...)'s values
  const std::vector<std::int64_t>& as_integers() const;  // integers(...)'s values
  const std::vector<std::pair<std::string, ScriptValue>>& entries() const { return entries_; }

  std::string to_python() const;
  std::string to_json() const;

 private:
  void write(std::string& out, bool python, const std::string& key) const;

  Kind kind_ = Kind::null;
  bool bool_ = false;
  std::int64_t int_ = 0;
  double number_ = 0.0;
  std::string string_;
  std::vector<ScriptValue> items_;
  std::vector<double> numbers_;
  std::vector<std::int64_t> integers_;
  std::vector<std::pair<std::string, ScriptValue>> entries_;
};

// Shortest decimal that reads back as exactly `value` (always with a '.', an 'e' or
// both, so Python reads a float). Throws InputError for NaN or infinity.
std::string format_script_number(double value, const std::string& key);

// "..." with every byte outside printable ASCII, '"' and '\' escaped as \uXXXX /
// \UXXXXXXXX (Python) or \uXXXX with surrogate pairs (JSON). Throws InputError when
// `text` is not valid UTF-8.
std::string quote_script_string(const std::string& text, bool python, const std::string& key);

}  // namespace adsx
