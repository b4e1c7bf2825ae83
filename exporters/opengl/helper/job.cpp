#include "job.h"

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace adsx_gl {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw JobError(path + ": cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

json read_json(const std::string& path) {
  try {
    return json::parse(read_text(path));
  } catch (const json::exception& e) {
    throw JobError(path + ": not valid JSON (" + std::string(e.what()) + ")");
  }
}

// A reader that names the file and the key of every problem.
struct Reader {
  const std::string& file;
  const json& at(const json& object, const std::string& key, const std::string& where) const {
    if (!object.is_object() || !object.contains(key)) throw JobError(file + ": " + where + ": missing \"" + key + "\"");
    return object[key];
  }
  std::string text(const json& object, const std::string& key, const std::string& where) const {
    const json& v = at(object, key, where);
    if (!v.is_string()) throw JobError(file + ": " + where + "/" + key + ": expected a string");
    return v.get<std::string>();
  }
  int integer(const json& object, const std::string& key, const std::string& where) const {
    const json& v = at(object, key, where);
    if (!v.is_number_integer()) throw JobError(file + ": " + where + "/" + key + ": expected an integer");
    return v.get<int>();
  }
  float number(const json& object, const std::string& key, const std::string& where) const {
    const json& v = at(object, key, where);
    if (!v.is_number()) throw JobError(file + ": " + where + "/" + key + ": expected a number");
    return v.get<float>();
  }
  std::vector<float> floats(const json& v, std::size_t n, const std::string& where) const {
    if (!v.is_array() || (n > 0 && v.size() != n))
      throw JobError(file + ": " + where + ": expected " + (n > 0 ? std::to_string(n) + " numbers" : "numbers"));
    std::vector<float> out;
    for (const json& x : v) {
      if (!x.is_number()) throw JobError(file + ": " + where + ": expected numbers");
      out.push_back(x.get<float>());
    }
    return out;
  }
  template <std::size_t N>
  std::array<float, N> array(const json& object, const std::string& key, const std::string& where) const {
    const std::vector<float> v = floats(at(object, key, where), N, where + "/" + key);
    std::array<float, N> out{};
    std::copy(v.begin(), v.end(), out.begin());
    return out;
  }
};

std::vector<Uniform> read_uniforms(const Reader& r, const json& list, const std::string& where) {
  static const std::pair<const char*, std::size_t> sizes[] = {
      {"int", 1}, {"float", 1}, {"vec3", 3}, {"vec4", 4}, {"mat4", 16}};
  std::vector<Uniform> out;
  if (!list.is_array()) throw JobError(r.file + ": " + where + ": expected a list of uniforms");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string at = where + "/" + std::to_string(i);
    Uniform u;
    u.name = r.text(list[i], "name", at);
    u.type = r.text(list[i], "type", at);
    std::size_t n = 0;
    for (const auto& [type, size] : sizes)
      if (u.type == type) n = size;
    if (n == 0) throw JobError(r.file + ": " + at + "/type: expected int, float, vec3, vec4 or mat4");
    u.value = r.floats(r.at(list[i], "value", at), n, at + "/value");
    out.push_back(std::move(u));
  }
  return out;
}

FixedTerm read_fixed_term(const Reader& r, const json& t, const std::string& where) {
  FixedTerm term;
  term.light_model_ambient = r.array<4>(t, "light_model_ambient", where);
  const json& lights = r.at(t, "lights", where);
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const std::string at = where + "/lights/" + std::to_string(i);
    FixedLight l;
    l.position = r.array<4>(lights[i], "position", at);
    l.ambient = r.array<4>(lights[i], "ambient", at);
    l.diffuse = r.array<4>(lights[i], "diffuse", at);
    l.specular = r.array<4>(lights[i], "specular", at);
    l.spot_direction = r.array<3>(lights[i], "spot_direction", at);
    l.spot_cutoff = r.number(lights[i], "spot_cutoff", at);
    l.spot_exponent = r.number(lights[i], "spot_exponent", at);
    l.attenuation = r.array<3>(lights[i], "attenuation", at);
    term.lights.push_back(l);
  }
  const json& materials = r.at(t, "materials", where);
  for (std::size_t i = 0; i < materials.size(); ++i) {
    const std::string at = where + "/materials/" + std::to_string(i);
    FixedMaterial m;
    m.ambient = r.array<4>(materials[i], "ambient", at);
    m.diffuse = r.array<4>(materials[i], "diffuse", at);
    m.specular = r.array<4>(materials[i], "specular", at);
    m.emission = r.array<4>(materials[i], "emission", at);
    m.shininess = r.number(materials[i], "shininess", at);
    term.materials.push_back(m);
  }
  return term;
}

std::string beside(const std::string& file, const std::string& relative) {
  const fs::path p(relative);
  return p.is_absolute() ? relative : (fs::path(file).parent_path() / p).string();
}

}  // namespace

Job read_job(const std::string& path) {
  const json j = read_json(path);
  const Reader r{path};
  Job job;
  job.path = path;
  if (r.integer(j, "adsx_gl_job", "") != 1) throw JobError(path + ": /adsx_gl_job: must be 1");
  job.name = r.text(j, "name", "");
  job.width = r.integer(j, "width", "");
  job.height = r.integer(j, "height", "");
  if (job.width < 1 || job.height < 1 || job.width > 16384 || job.height > 16384)
    throw JobError(path + ": /width, /height: must be 1 ... 16384");
  const std::string mode = r.text(j, "mode", "");
  if (mode != "glsl" && mode != "fixed-function")
    throw JobError(path + ": /mode: expected \"glsl\" or \"fixed-function\"");
  job.fixed_function = mode == "fixed-function";
  job.mesh_path = beside(path, r.text(j, "mesh", ""));
  for (const json& o : r.at(j, "outputs", "")) job.outputs.push_back(o.get<std::string>());
  if (job.outputs.empty() || job.outputs.size() > 8) throw JobError(path + ": /outputs: 1 to 8 names");
  const json& passes = r.at(j, "passes", "");
  for (std::size_t i = 0; i < passes.size(); ++i) {
    const std::string at = "/passes/" + std::to_string(i);
    Pass p;
    p.offset = r.array<2>(passes[i], "offset", at);
    p.proj_matrix = r.array<16>(passes[i], "proj_matrix", at);
    job.passes.push_back(p);
  }
  if (job.passes.empty()) throw JobError(path + ": /passes: at least one");
  const json& objects = r.at(j, "objects", "");
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const std::string at = "/objects/" + std::to_string(i);
    DrawObject o;
    o.group = r.text(objects[i], "group", at);
    if (objects[i].contains("uniforms")) o.uniforms = read_uniforms(r, objects[i]["uniforms"], at + "/uniforms");
    job.objects.push_back(std::move(o));
  }
  if (job.fixed_function) {
    const json& terms = r.at(j, "fixed_function", "");
    for (std::size_t i = 0; i < terms.size(); ++i)
      job.fixed_terms.push_back(read_fixed_term(r, terms[i], "/fixed_function/" + std::to_string(i)));
    if (job.fixed_terms.size() != job.outputs.size())
      throw JobError(path + ": /fixed_function: one entry per output");
    for (const FixedTerm& t : job.fixed_terms)
      if (t.materials.size() != job.objects.size()) throw JobError(path + ": /fixed_function: one material per object");
    job.local_viewer = j.value("local_viewer", true);
  } else {
    job.vertex_path = beside(path, r.text(j, "vertex_shader", ""));
    job.fragment_path = beside(path, r.text(j, "fragment_shader", ""));
    job.vertex_source = read_text(job.vertex_path);
    job.fragment_source = read_text(job.fragment_path);
    job.uniforms = read_uniforms(r, r.at(j, "uniforms", ""), "/uniforms");
    if (j.contains("output_uniforms")) {
      const json& per = j["output_uniforms"];
      if (!per.is_array() || per.size() != job.outputs.size())
        throw JobError(path + ": /output_uniforms: one list per output");
      for (std::size_t k = 0; k < per.size(); ++k)
        job.output_uniforms.push_back(read_uniforms(r, per[k], "/output_uniforms/" + std::to_string(k)));
    }
    job.coverage_pass = j.value("coverage_pass", false);
    job.user_shaders = j.value("user_shaders", false);
  }
  return job;
}

std::vector<MeshGroup> read_obj(const std::string& path) {
  std::istringstream in(read_text(path));
  std::vector<float> v, vn;
  std::vector<MeshGroup> groups;
  std::string line;
  int number = 0;
  const auto bad = [&](const std::string& what) {
    return JobError(path + ":" + std::to_string(number) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++number;
    std::istringstream words(line);
    std::string tag;
    words >> tag;
    if (tag.empty() || tag[0] == '#') continue;
    if (tag == "v" || tag == "vn") {
      std::vector<float>& out = tag == "v" ? v : vn;
      for (int k = 0; k < 3; ++k) {
        std::string word;
        words >> word;
        char* end = nullptr;
        const float x = std::strtof(word.c_str(), &end);  // exact for the float text adsx writes
        if (word.empty() || *end != '\0') throw bad("expected three numbers after " + tag);
        out.push_back(x);
      }
    } else if (tag == "g" || tag == "o") {
      MeshGroup g;
      words >> g.name;
      groups.push_back(std::move(g));
    } else if (tag == "f") {
      if (groups.empty()) groups.push_back(MeshGroup{});
      for (int k = 0; k < 3; ++k) {
        std::string word;
        words >> word;
        const std::size_t slashes = word.find("//");
        if (slashes == std::string::npos) throw bad("faces must be written a//n b//n c//n (positions and normals)");
        const long iv = std::strtol(word.substr(0, slashes).c_str(), nullptr, 10);
        const long in_ = std::strtol(word.substr(slashes + 2).c_str(), nullptr, 10);
        if (iv < 1 || static_cast<std::size_t>(iv) * 3 > v.size() || in_ < 1 ||
            static_cast<std::size_t>(in_) * 3 > vn.size())
          throw bad("face index out of range");
        for (int c = 0; c < 3; ++c) {
          groups.back().positions.push_back(v[(iv - 1) * 3 + c]);
          groups.back().normals.push_back(vn[(in_ - 1) * 3 + c]);
        }
      }
    }
  }
  return groups;
}

Manifest read_manifest(const std::string& path) {
  const json j = read_json(path);
  const Reader r{path};
  Manifest m;
  if (r.integer(j, "adsx_gl_manifest", "") != 1) throw JobError(path + ": /adsx_gl_manifest: must be 1");
  const std::string profile = r.text(j, "profile", "");
  if (profile != "core" && profile != "compatibility")
    throw JobError(path + ": /profile: expected \"core\" or \"compatibility\"");
  m.fixed_function = profile == "compatibility";
  if (j.contains("gl_version")) {
    const std::vector<float> v = r.floats(j["gl_version"], 2, "/gl_version");
    m.gl_major = static_cast<int>(v[0]);
    m.gl_minor = static_cast<int>(v[1]);
  }
  const json& jobs = r.at(j, "jobs", "");
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const std::string at = "/jobs/" + std::to_string(i);
    m.jobs.push_back({beside(path, r.text(jobs[i], "job", at)), beside(path, r.text(jobs[i], "output", at)),
                      beside(path, r.text(jobs[i], "status", at))});
  }
  return m;
}

}  // namespace adsx_gl
