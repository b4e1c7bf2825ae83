// The registry (registry.h): one line per backend.

#include "backends/registry.h"

#include "backends/reference_backend.h"
#include "core/error.h"
#include "exporters/blender/backend.h"
#include "exporters/command/backend.h"
#include "exporters/opengl/backend.h"
#include "exporters/povray/backend.h"
#include "exporters/webgl/backend.h"

#include <algorithm>
#include <sstream>

namespace adsx {

const std::vector<BackendEntry>& backend_registry() {
  static const std::vector<BackendEntry> entries = {
      {"reference", "adsx's own renderer (a second render, one thread: the determinism check)", make_reference_backend},
      {"povray", "POV-Ray 3.7 on the scene as written", make_povray_backend},
      {"blender", "Blender's Cycles on the tessellated scene", make_blender_backend},
      {"opengl", "OpenGL 4.5 through Mesa's llvmpipe (headless) on the tessellated scene", make_opengl_backend},
      {"webgl", "WebGL 2 in headless Chromium (SwiftShader) on the tessellated scene", make_webgl_backend},
  };
  return entries;
}

std::vector<std::string> backend_names() {
  std::vector<std::string> names;
  for (const BackendEntry& e : backend_registry()) names.push_back(e.name);
  return names;
}

std::string backend_name_list() {
  std::string list;
  for (const BackendEntry& e : backend_registry()) list += (list.empty() ? "" : ", ") + std::string(e.name);
  return list;
}

namespace {

const BackendEntry* find_entry(const std::string& name) {
  for (const BackendEntry& e : backend_registry())
    if (name == e.name) return &e;
  return nullptr;
}

}  // namespace

namespace {

bool is_registered_name(const std::string& name) {
  for (const BackendEntry& e : backend_registry())
    if (name == e.name) return true;
  return false;
}

// A backend file: an outside command, or a built-in backend with the file's settings
// (its user shaders), named by the file.
std::unique_ptr<Backend> create_from_file(const std::string& path, BackendSettings settings) {
  const CommandSpec spec = read_backend_file(path, is_registered_name);
  if (spec.backend.empty()) return make_command_backend(spec, settings);
  settings.vertex_shader = spec.vertex_shader;
  settings.fragment_shader = spec.fragment_shader;
  settings.shader_uniforms = spec.uniforms;
  settings.page = spec.page;
  settings.name = spec.name;
  settings.sandbox = settings.sandbox || spec.sandbox;  // the file's "sandbox": true holds for a built-in backend too
  if (settings.timeout_seconds <= 0.0) settings.timeout_seconds = spec.timeout_seconds;
  for (const BackendEntry& e : backend_registry())
    if (spec.backend == e.name) return e.create(settings);
  throw InputError(path + ": /backend: no backend " + spec.backend);
}

}  // namespace

std::unique_ptr<Backend> create_backend(const std::string& spec, BackendSettings settings,
                                        const std::string& context) {
  if (is_backend_file(spec) && !is_registered_name(spec)) return create_from_file(spec, settings);
  const auto [name, mode] = split_backend_spec(spec);
  const BackendEntry* entry = find_entry(name);
  if (!entry)
    throw InputError(context + ": unknown backend '" + spec + "' (expected one of " +
                     backend_name_list() + ")");
  if (spec.find(':') != std::string::npos) {
    if (mode.empty()) throw InputError(context + ": '" + spec + "': empty mode after ':'");
    settings.mode = mode;
  }
  try {
    return entry->create(settings);
  } catch (const InputError& e) {
    throw InputError(context + ": " + e.what());
  }
}

bool is_backend_file_spec(const std::string& spec) { return is_backend_file(spec) && !is_registered_name(spec); }

bool is_backend_spec(const std::string& spec) {
  return is_backend_file(spec) || find_entry(split_backend_spec(spec).first) != nullptr;
}

std::size_t backend_order(const std::string& spec) {
  const std::string name = split_backend_spec(spec).first;
  const auto& entries = backend_registry();
  for (std::size_t i = 0; i < entries.size(); ++i)
    if (name == entries[i].name) return i;
  return entries.size();
}

std::vector<std::string> parse_backend_list(const std::string& list, const std::string& context) {
  std::vector<std::string> specs;
  std::stringstream in(list);
  std::string spec;
  while (std::getline(in, spec, ',')) {
    if (spec.empty()) continue;
    create_backend(spec, {}, context);  // checks the name, mode and settings
    if (std::find(specs.begin(), specs.end(), spec) != specs.end())
      throw InputError(context + ": '" + spec + "' is listed twice");
    specs.push_back(spec);
  }
  if (specs.empty())
    throw InputError(context + ": expected a comma-separated list of backends (" + backend_name_list() + ")");
  return specs;
}

}  // namespace adsx
