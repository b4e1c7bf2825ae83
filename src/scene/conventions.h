#pragma once
// The conventions a scene adopts as its model (docs/model.md, "Conventions"; the
// "conventions" key of docs/scene-format.md). Each is an entry of the mistake catalogue
// (diagnosis/catalogue.h: the same id, the same definition) that a course may teach as
// the model, because its book or its API does; a profile names a set of them after its
// source (the textbook's chapter 7, the GL 2.1 fixed-function lighting equation). A
// scene's conventions are its model: the reference renders them (render/renderer.h),
// every backend says whether it can draw them (exporters/common/backend.h), and the
// diagnosis does not call them mistakes. All flags false is docs/model.md's model.
// Only entries that describe a lighting model are conventions; the others (transform
// and unit errors, what the scene's own keys already say, what a writer does to the
// file) are refused with their reason (refused_conventions). Static data and the
// "conventions" reader; nothing here renders.

#include "json/strict.h"

#include <string>
#include <vector>

namespace adsx {

struct Conventions {
  bool specular_not_gated = false;      // the highlight added whatever N·L (diffuse still gated)
  bool specular_times_ndotl = false;    // the highlight × max(N·L, 0)
  bool viewer_at_infinity = false;      // V in the highlight = the camera's backward axis
  bool one_sided = false;               // N = the outward normal, never turned to the viewer
  bool blinn_exponent_times_3 = false;  // Blinn–Phong highlights raised to 3n

  bool any() const;
  bool operator==(const Conventions& o) const;
  bool operator!=(const Conventions& o) const { return !(*this == o); }
  // Whether the catalogue entry `id` is adopted.
  bool has(const std::string& id) const;
  // The adopted ids, in convention_entries() order.
  std::vector<std::string> ids() const;
  // "default", a profile's name when they are exactly its entries, else the ids
  // joined by "+".
  std::string to_string() const;
};

struct ConventionEntry {
  const char* id;           // the catalogue's id
  bool Conventions::*flag;
  const char* what;         // in words, for backends' reasons: "the highlight not gated on N·L > 0"
  bool specular_only;       // changes only the specular term (and so combined)
};
// Every convention, in the catalogue's order.
const std::vector<ConventionEntry>& convention_entries();
// nullptr for an id that is not a convention.
const ConventionEntry* find_convention(const std::string& id);

struct ConventionProfile {
  const char* name;              // "textbook"
  std::vector<const char*> ids;  // its entries
  const char* source;            // one line; docs/model.md cites it in full
};
const std::vector<ConventionProfile>& convention_profiles();
// The profiles an id belongs to, in convention_profiles() order.
std::vector<const ConventionProfile*> profiles_of(const std::string& id);

// The catalogue entries that are not conventions, each with why (docs/scene-format.md).
struct RefusedConvention {
  const char* id;
  const char* why;
};
const std::vector<RefusedConvention>& refused_conventions();

// "textbook, gl-fixed-function" and "specular-not-gated, …": for messages and --help.
std::string convention_profile_names();
std::string convention_ids();

// Reads a "conventions" value (a profile name or an id, or an array of them) into `out`,
// adding every problem at its pointer: an unknown name (with the valid ones), a
// catalogue entry that is not a convention (with why), an entry given twice (directly or
// through a profile), and entries that cannot be adopted together.
void read_conventions(const nlohmann::json& value, const std::string& pointer, strict::Problems& problems,
                      Conventions& out);

// What `adsx init --conventions` takes: "textbook", or names separated by commas
// ("gl-fixed-function,specular-times-ndotl"). The JSON value a scene file then holds (a
// string for one name, else an array), checked as read_conventions checks it; InputError
// naming `what` otherwise.
nlohmann::json conventions_value(const std::string& text, const std::string& what);

}  // namespace adsx
