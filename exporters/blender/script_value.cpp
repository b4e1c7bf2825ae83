// Python-literal and JSON spellings of ScriptValue (script_value.h).

#include "exporters/blender/script_value.h"

#include "core/error.h"
#include "exporters/common/format.h"

#include <cmath>
#include <cstdio>

namespace adsx {

ScriptValue ScriptValue::boolean(bool b) {
  ScriptValue v;
  v.kind_ = Kind::boolean;
  v.bool_ = b;
  return v;
}

ScriptValue ScriptValue::integer(std::int64_t i) {
  ScriptValue v;
  v.kind_ = Kind::integer;
  v.int_ = i;
  return v;
}

ScriptValue ScriptValue::number(double d) {
  ScriptValue v;
  v.kind_ = Kind::number;
  v.number_ = d;
  return v;
}

ScriptValue ScriptValue::string(std::string s) {
  ScriptValue v;
  v.kind_ = Kind::string;
  v.string_ = std::move(s);
  return v;
}

ScriptValue ScriptValue::list(std::vector<ScriptValue> items) {
  ScriptValue v;
  v.kind_ = Kind::list;
  v.items_ = std::move(items);
  return v;
}

ScriptValue ScriptValue::dict() {
  ScriptValue v;
  v.kind_ = Kind::dict;
  return v;
}

ScriptValue ScriptValue::numbers(const std::vector<double>& values) {
  ScriptValue v;
  v.kind_ = Kind::numbers;
  v.numbers_ = values;
  return v;
}

ScriptValue ScriptValue::integers(const std::vector<std::int64_t>& values) {
  ScriptValue v;
  v.kind_ = Kind::integers;
  v.integers_ = values;
  return v;
}

ScriptValue& ScriptValue::set(const std::string& key, ScriptValue value) {
  for (auto& entry : entries_)
    if (entry.first == key) {
      entry.second = std::move(value);
      return *this;
    }
  entries_.emplace_back(key, std::move(value));
  return *this;
}

ScriptValue& ScriptValue::push(ScriptValue value) {
  items_.push_back(std::move(value));
  return *this;
}

const ScriptValue& ScriptValue::at(const std::string& key) const {
  for (const auto& entry : entries_)
    if (entry.first == key) return entry.second;
  throw InputError("blender script data: no key " + key);
}

bool ScriptValue::has(const std::string& key) const {
  for (const auto& entry : entries_)
    if (entry.first == key) return true;
  return false;
}

double ScriptValue::as_number() const {
  if (kind_ == Kind::integer) return static_cast<double>(int_);
  if (kind_ != Kind::number) throw InputError("blender script data: expected a number");
  return number_;
}

const std::vector<double>& ScriptValue::as_numbers() const {
  if (kind_ != Kind::numbers) throw InputError("blender script data: expected a list of numbers");
  return numbers_;
}

const std::vector<std::int64_t>& ScriptValue::as_integers() const {
  if (kind_ != Kind::integers) throw InputError("blender script data: expected a list of integers");
  return integers_;
}

std::int64_t ScriptValue::as_integer() const {
  if (kind_ != Kind::integer) throw InputError("blender script data: expected an integer");
  return int_;
}

const std::string& ScriptValue::as_string() const {
  if (kind_ != Kind::string) throw InputError("blender script data: expected a string");
  return string_;
}

bool ScriptValue::as_boolean() const {
  if (kind_ != Kind::boolean) throw InputError("blender script data: expected a boolean");
  return bool_;
}

std::string ScriptValue::to_python() const {
  std::string out;
  write(out, true, "");
  return out;
}

std::string ScriptValue::to_json() const {
  std::string out;
  write(out, false, "");
  return out;
}

void ScriptValue::write(std::string& out, bool python, const std::string& key) const {
  switch (kind_) {
    case Kind::null: out += python ? "None" : "null"; return;
    case Kind::boolean: out += bool_ ? (python ? "True" : "true") : (python ? "False" : "false"); return;
    case Kind::integer: out += std::to_string(int_); return;
    case Kind::number: out += format_script_number(number_, key); return;
    case Kind::string: out += quote_script_string(string_, python, key); return;
    case Kind::list:
      out += '[';
      for (std::size_t i = 0; i < items_.size(); ++i) {
        if (i) out += ',';
        items_[i].write(out, python, key + "/" + std::to_string(i));
      }
      out += ']';
      return;
    case Kind::numbers:
      out += '[';
      for (std::size_t i = 0; i < numbers_.size(); ++i) {
        if (i) out += ',';
        // The element's key only when it is needed: for the error of a non-finite value.
        out += std::isfinite(numbers_[i]) ? format_script_number(numbers_[i], key)
                                          : format_script_number(numbers_[i], key + "/" + std::to_string(i));
      }
      out += ']';
      return;
    case Kind::integers:
      out += '[';
      for (std::size_t i = 0; i < integers_.size(); ++i) {
        if (i) out += ',';
        out += std::to_string(integers_[i]);
      }
      out += ']';
      return;
    case Kind::dict:
      out += '{';
      for (std::size_t i = 0; i < entries_.size(); ++i) {
        if (i) out += ',';
        out += quote_script_string(entries_[i].first, python, key + " (a key)");
        out += ':';
        entries_[i].second.write(out, python, key + "/" + entries_[i].first);
      }
      out += '}';
      return;
  }
}

std::string format_script_number(double value, const std::string& key) {
  if (!std::isfinite(value))
    throw InputError("blender script data " + key + ": expected a finite number");
  std::string text = format_number(value);  // shortest round-trip decimal
  // Python must read a float even for integral values ("3" would be an int).
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return text;
}

namespace {

// Decodes one UTF-8 code point at text[i], advancing i; -1 for an invalid sequence
// (overlong forms, surrogates and values above U+10FFFF are invalid too).
long decode_utf8(const std::string& text, std::size_t& i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned lead = byte(i);
  int length = 0;
  long cp = 0;
  if (lead < 0x80) { ++i; return lead; }
  if ((lead & 0xE0) == 0xC0) { length = 2; cp = lead & 0x1F; }
  else if ((lead & 0xF0) == 0xE0) { length = 3; cp = lead & 0x0F; }
  else if ((lead & 0xF8) == 0xF0) { length = 4; cp = lead & 0x07; }
  else return -1;
  if (i + length > text.size()) return -1;
  for (int k = 1; k < length; ++k) {
    const unsigned b = byte(i + k);
    if ((b & 0xC0) != 0x80) return -1;
    cp = (cp << 6) | (b & 0x3F);
  }
  static const long smallest[] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < smallest[length] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return -1;
  i += length;
  return cp;
}

void append_escape(std::string& out, const char* format, long value) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, format, static_cast<unsigned>(value));
  out += buffer;
}

}  // namespace

std::string quote_script_string(const std::string& text, bool python, const std::string& key) {
  std::string out = "\"";
  for (std::size_t i = 0; i < text.size();) {
    const long cp = decode_utf8(text, i);
    if (cp < 0) throw InputError("blender script data " + key + ": string is not valid UTF-8");
    const bool plain = cp >= 0x20 && cp < 0x7F && cp != '"' && cp != '\\';
    if (plain) {
      out += static_cast<char>(cp);
    } else if (cp <= 0xFFFF) {
      append_escape(out, "\\u%04x", cp);
    } else if (python) {
      append_escape(out, "\\U%08x", cp);
    } else {  // JSON spells code points above the BMP as a UTF-16 surrogate pair
      const long v = cp - 0x10000;
      append_escape(out, "\\u%04x", 0xD800 + (v >> 10));
      append_escape(out, "\\u%04x", 0xDC00 + (v & 0x3FF));
    }
  }
  out += '"';
  return out;
}

}  // namespace adsx
