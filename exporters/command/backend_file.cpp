// Reading backend files (backend_file.h) with the strict reader.

#include "exporters/command/backend_file.h"

#include "json/strict.h"

#include <algorithm>
#include <filesystem>

namespace adsx {

namespace {

namespace fs = std::filesystem;
using namespace strict;

constexpr std::uintmax_t max_backend_file_bytes = std::uintmax_t{1} << 20;

bool is_valid_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
  });
}

// A path in the file, resolved against the file's folder.
std::string beside(const fs::path& folder, const std::string& path) {
  const fs::path p(path);
  return p.is_absolute() ? path : (folder / p).lexically_normal().string();
}

// Every {word} of an argument must be a known placeholder.
void check_placeholders(const std::string& arg, const std::string& pointer, Problems& p) {
  for (std::size_t open = arg.find('{'); open != std::string::npos; open = arg.find('{', open + 1)) {
    const std::size_t close = arg.find('}', open);
    if (close == std::string::npos) {
      p.add(pointer, "an unclosed '{' (placeholders are " + strict::quoted("{scene}") + ", " + strict::quoted("{out}") + ", ...)");
      return;
    }
    const std::string word = arg.substr(open, close - open + 1);
    const auto& known = command_placeholders();
    if (std::find(known.begin(), known.end(), word) == known.end())
      p.add(pointer, "unknown placeholder " + strict::quoted(word) + suggestion(word, known));
  }
}

// An argument after the program that names a file next to the backend file, as
// "my_renderer.py" in ["python3", "my_renderer.py", "{scene}"]: the run's working
// directory is a scratch folder, where the bare name would not be found. Options
// ("-x"), placeholders and absolute paths are left alone.
bool names_file_beside(const fs::path& folder, const std::string& arg, std::size_t index) {
  if (index == 0 || arg.empty() || arg[0] == '-' || arg[0] == '/' || arg.find('{') != std::string::npos) return false;
  std::error_code ec;
  return fs::is_regular_file(folder / arg, ec);
}

void read_command(ObjectReader& top, const fs::path& folder, CommandSpec& spec, Problems& p) {
  const Json* v = top.required("command");
  if (!v) return;
  const std::string at = top.at("command");
  if (!expect_array(*v, at, p)) return;
  if (v->empty()) p.add(at, "must name the program to run");
  for (std::size_t i = 0; i < v->size(); ++i) {
    const std::optional<std::string> arg = read_string((*v)[i], child(at, i), p);
    if (!arg) continue;
    check_placeholders(*arg, child(at, i), p);
    const bool path_like = (i == 0 && arg->find('/') != std::string::npos) || arg->rfind("./", 0) == 0 ||
                           arg->rfind("../", 0) == 0;
    spec.command.push_back(path_like || names_file_beside(folder, *arg, i) ? beside(folder, *arg) : *arg);
  }
}

// "limits": each key optional, in MiB, seconds or counts.
void read_limits(ObjectReader& top, ProcessLimits& limits, Problems& p) {
  const Json* v = top.optional("limits");
  if (!v) return;
  with_object(*v, top.at("limits"), p, [&](ObjectReader& obj) {
    int memory_mib = static_cast<int>(limits.memory_bytes >> 20), file_mib = static_cast<int>(limits.file_bytes >> 20);
    read_optional(obj, "memory_mib", memory_mib, p, int_in(16, 1 << 20));
    read_optional(obj, "cpu_s", limits.cpu_seconds, p, number_in(positive));
    read_optional(obj, "file_mib", file_mib, p, int_in(1, 1 << 20));
    read_optional(obj, "processes", limits.processes, p, int_in(1, 65536));
    read_optional(obj, "open_files", limits.open_files, p, int_in(16, 1 << 20));
    limits.memory_bytes = static_cast<std::uint64_t>(memory_mib) << 20;
    limits.file_bytes = static_cast<std::uint64_t>(file_mib) << 20;
  });
}

void read_outside_command(ObjectReader& top, const fs::path& folder, CommandSpec& spec, Problems& p) {
  read_command(top, folder, spec, p);
  std::string input = "adsx-json";
  read_optional(top, "input", input, p, choice_of({"adsx-json", "obj"}));
  spec.obj_input = input == "obj";
  read_optional(top, "output", spec.output, p, choice_of({"exr", "png", "tiff", "pfm", "hdr"}));
  std::string encoding = "srgb";
  read_optional(top, "encoding", encoding, p, choice_of({"srgb", "linear"}));
  if (top.optional("encoding") && spec.output != "png")
    p.add(top.at("encoding"), "only an 8-bit output (\"png\") has an encoding");
  spec.srgb = encoding == "srgb";
  std::string terms = "combined";
  read_optional(top, "terms", terms, p, choice_of({"combined", "canonical"}));
  spec.canonical_terms = terms == "canonical";
  read_optional(top, "isolate_terms", spec.isolate_terms, p, bool_reader);
  if (spec.isolate_terms && spec.canonical_terms)
    p.add(top.at("isolate_terms"), "a renderer that writes the term channels itself needs no isolated runs");
  if (spec.canonical_terms && spec.output != "exr")
    p.add(top.at("terms"), "adsx's term channels need an EXR (\"output\": \"exr\")");
  if (const Json* t = top.optional("tessellation"))
    with_object(*t, top.at("tessellation"), p, [&](ObjectReader& obj) {
      read_required(obj, "rings", spec.tessellation.rings, p, int_in(3, 4096));
      read_required(obj, "sides", spec.tessellation.sides, p, int_in(3, 4096));
    });
  read_optional(top, "timeout_s", spec.timeout_seconds, p, number_in(positive));
  read_limits(top, spec.limits, p);
  read_optional(top, "sandbox", spec.sandbox, p, bool_reader);
}

void read_shaders(ObjectReader& top, const fs::path& folder, CommandSpec& spec, Problems& p) {
  const Json* v = top.required("shaders");
  if (!v) return;
  with_object(*v, top.at("shaders"), p, [&](ObjectReader& obj) {
    std::string vertex, fragment;
    read_required(obj, "vertex", vertex, p, string_reader);
    read_required(obj, "fragment", fragment, p, string_reader);
    for (const auto& [key, path, out] : {std::tuple{"vertex", vertex, &spec.vertex_shader},
                                         std::tuple{"fragment", fragment, &spec.fragment_shader}}) {
      if (path.empty()) continue;
      *out = beside(folder, path);
      if (!fs::is_regular_file(*out)) p.add(obj.at(key), "no such file: " + *out);
    }
  });
  read_optional(top, "timeout_s", spec.timeout_seconds, p, number_in(positive));
}

// A user's page for the webgl backend: the file, and how long it may take.
void read_page(ObjectReader& top, const fs::path& folder, CommandSpec& spec, Problems& p) {
  std::string page;
  read_required(top, "page", page, p, string_reader);
  if (!page.empty()) {
    spec.page = beside(folder, page);
    if (!fs::is_regular_file(spec.page)) p.add(top.at("page"), "no such file: " + spec.page);
  }
  read_optional(top, "timeout_s", spec.timeout_seconds, p, number_in(positive));
}

}  // namespace

ProcessLimits default_command_limits() {
  ProcessLimits l;
  l.memory_bytes = std::uint64_t{2} << 30;  // a 4K float render with room to spare
  l.cpu_seconds = 600.0;
  l.file_bytes = std::uint64_t{1} << 30;
  l.processes = 256;
  l.open_files = 1024;
  return l;
}

const std::vector<std::string>& command_placeholders() {
  static const std::vector<std::string> names = {"{scene}", "{mesh}", "{out}", "{width}", "{height}", "{name}"};
  return names;
}

bool is_backend_file(const std::string& spec) {
  return spec.size() > 5 && spec.compare(spec.size() - 5, 5, ".json") == 0;
}

CommandSpec read_backend_file(const std::string& path, bool (*is_registered)(const std::string& name)) {
  const std::string text = read_file_limited(path, max_backend_file_bytes, "backend file");
  Problems p;
  const std::optional<Json> root = parse_strict(text, max_backend_file_bytes, "backend file", p);
  if (!root) throw JsonError(path, p.take());
  CommandSpec spec;
  spec.file = fs::absolute(path).lexically_normal().string();
  const fs::path folder = fs::path(spec.file).parent_path();
  with_object(*root, "", p, [&](ObjectReader& top) {
    int version = 0;
    read_required(top, "adsx_backend", version, p, int_in(1, 1));
    read_required(top, "name", spec.name, p, string_reader);
    if (top.optional("name") && !is_valid_name(spec.name))
      p.add(top.at("name"), "must match [A-Za-z0-9._-]+ (it names files), got " + strict::quoted(spec.name));
    else if (top.optional("name") && is_registered(spec.name))
      p.add(top.at("name"), strict::quoted(spec.name) + " is a built-in backend's name; choose another");
    std::string description;  // for the reader of the file only
    read_optional(top, "description", description, p, string_reader);
    read_optional(top, "backend", spec.backend, p, choice_of({"command", "opengl", "webgl"}));
    if (spec.backend == "command") spec.backend.clear();
    if (spec.backend == "webgl") read_optional(top, "uniforms", spec.uniforms, p, choice_of({"desktop", "webgl-textbook"}));
    if (spec.backend == "webgl" && top.optional("page")) read_page(top, folder, spec, p);
    else if (spec.backend == "opengl" || spec.backend == "webgl") read_shaders(top, folder, spec, p);
    else read_outside_command(top, folder, spec, p);
  });
  if (!p.empty()) throw JsonError(path, p.take());
  return spec;
}

}  // namespace adsx
