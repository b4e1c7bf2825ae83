// POV-Ray's answers to ray queries against tori (trace.h).

#include "exporters/povray/trace.h"

#include "core/error.h"
#include "exporters/common/format.h"
#include "exporters/common/process.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

namespace adsx {

namespace {

namespace fs = std::filesystem;

// The SDL: per torus (R, r) two arrays (origins, directions) and a trace() loop that
// writes "hit px py pz nx ny nz" or "miss" per ray, in the order given by `groups`.
// tmin is honoured by starting the ray at origin + tmin·dir.
std::string povray_sdl(const std::vector<TorusRayQuery>& queries,
                       const std::map<std::pair<double, double>, std::vector<int>>& groups,
                       bool sturm) {
  std::ostringstream sdl;
  sdl << "// adsx trace: generated, one trace() loop per torus\n#version 3.7;\n"
      << "global_settings { assumed_gamma 1.0 }\n"
      << "camera { location <0, 0, -10> look_at <0, 0, 0> }\n"
      << "#fopen ADSX_OUT \"trace.txt\" write\n";
  for (const auto& [radii, members] : groups) {
    sdl << "#declare ADSX_TORUS = torus { " << format_number(radii.first) << ", "
        << format_number(radii.second) << (sturm ? " sturm" : "") << " }\n";
    for (const char* name : {"ADSX_O", "ADSX_D"}) {
      sdl << "#declare " << name << " = array[" << members.size() << "] {\n";
      for (std::size_t i = 0; i < members.size(); ++i) {
        const TorusRayQuery& q = queries[members[i]];
        const Vec3 v = name[5] == 'O' ? q.ray.at(q.t_min) : q.ray.dir;
        sdl << "  <" << format_vec3(v) << ">" << (i + 1 < members.size() ? ",\n" : "\n");
      }
      sdl << "}\n";
    }
    sdl << "#for (ADSX_I, 0, " << members.size() - 1 << ")\n"
        << "  #declare ADSX_N = <0, 0, 0>;\n"
        << "  #declare ADSX_P = trace(ADSX_TORUS, ADSX_O[ADSX_I], ADSX_D[ADSX_I], ADSX_N);\n"
        << "  #if (vlength(ADSX_N) = 0)\n    #write (ADSX_OUT, \"miss\\n\")\n  #else\n"
        << "    #write (ADSX_OUT, \"hit \", vstr(3, ADSX_P, \" \", 0, 17), \" \", "
           "vstr(3, ADSX_N, \" \", 0, 17), \"\\n\")\n  #end\n#end\n";
  }
  sdl << "#fclose ADSX_OUT\n";
  return sdl.str();
}

// t along the ray from POV-Ray's hit point: the projection onto dir, from the shifted
// start origin + tmin·dir (POV-Ray returns a point, not a distance).
TorusRayHit hit_from_point(const TorusRayQuery& q, const Vec3& point, const Vec3& normal) {
  const Vec3 start = q.ray.at(q.t_min);
  const double t = q.t_min + glm::dot(point - start, q.ray.dir) / glm::dot(q.ray.dir, q.ray.dir);
  return {true, t, glm::normalize(normal)};
}

TorusRayHit parse_povray_line(const std::string& text, const TorusRayQuery& q, const std::string& file) {
  std::istringstream in(text);
  std::string word;
  in >> word;
  if (word == "miss") return {};
  double v[6];
  for (double& x : v) {
    std::string token;
    if (!(in >> token) || !parse_finite_number(token, x))
      throw ExternalError(file + ": unreadable povray result line '" + text + "'");
  }
  if (word != "hit") throw ExternalError(file + ": unreadable povray result line '" + text + "'");
  return hit_from_point(q, Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5]));
}

// The named directory (created if needed), or a fresh one under the temp directory.
std::string make_scratch(const std::string& requested) {
  if (!requested.empty()) {
    std::error_code ec;
    fs::create_directories(requested, ec);
    if (!fs::is_directory(requested, ec))
      throw InputError("--scratch: cannot create the directory " + requested);
    return requested;
  }
  std::string pattern = fs::temp_directory_path().string() + "/adsx-trace-XXXXXX";
  if (mkdtemp(pattern.data()) == nullptr)
    throw ExternalError("cannot create a scratch directory " + pattern);
  return pattern;
}

void run_povray(const std::string& exe, const std::string& scratch, double timeout_seconds) {
  ProcessOptions options;
  options.working_directory = scratch;
  options.log_path = scratch + "/povray.log";
  options.timeout_seconds = timeout_seconds;
  // 1×1 pixel, no display, no image file, quiet: only the #write output matters.
  const ProcessResult p = run_process(
      {exe, "+I" + scratch + "/trace.pov", "+W1", "+H1", "-D", "-V", "-F", "-P"}, options);
  const std::string where = " (log " + options.log_path + ")";
  if (p.timed_out)
    throw ExternalError(std::string(to_string(RunOutcome::timeout)) + ": povray after " +
                        format_number(p.seconds) + " s" + where);
  if (!p.succeeded())
    throw ExternalError(std::string(to_string(RunOutcome::crash)) + ": povray " +
                        (p.signal ? "killed by signal " + std::to_string(p.signal)
                                  : "exited with status " + std::to_string(p.exit_status)) +
                        where);
}

}  // namespace

std::vector<TorusRayHit> povray_first_hits(const std::vector<TorusRayQuery>& queries,
                                           const PovrayTraceOptions& options) {
  const std::string exe = find_executable("povray");
  if (exe.empty())
    throw ExternalError(std::string(to_string(RunOutcome::renderer_missing)) + ": povray is not on PATH");
  std::map<std::pair<double, double>, std::vector<int>> groups;
  for (std::size_t i = 0; i < queries.size(); ++i)
    groups[{queries[i].torus.major_radius, queries[i].torus.minor_radius}].push_back(static_cast<int>(i));
  std::vector<TorusRayHit> hits(queries.size());
  if (groups.empty()) return hits;
  const bool temporary = options.scratch.empty();
  const std::string dir = make_scratch(options.scratch);
  std::ofstream(dir + "/trace.pov") << povray_sdl(queries, groups, options.sturm);
  run_povray(exe, dir, options.timeout_seconds);
  const std::string out = dir + "/trace.txt";
  std::ifstream in(out);
  std::string text;
  for (const auto& entry : groups)
    for (int index : entry.second) {
      if (!std::getline(in, text))
        throw ExternalError(std::string(to_string(RunOutcome::no_output)) + ": " + out +
                            " has fewer results than rays");
      hits[index] = parse_povray_line(text, queries[index], out);
    }
  std::error_code ignored;
  if (temporary) fs::remove_all(dir, ignored);
  return hits;
}

}  // namespace adsx
