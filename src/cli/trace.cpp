// adsx trace [FILE|-]: ray queries against one analytic torus per ray, the way POV-Ray's
// trace() answers them (docs/numerics.md, "adsx trace"). Input, one ray a line:
//   R r ox oy oz dx dy dz [tmin]      ('#' starts a comment; blank lines are skipped)
// Output, one line per ray, numbers with 17 significant digits:
//   hit t nx ny nz    first root t > tmin, outward unit normal there
//   miss
//   roots k t1 .. tk  with --all: every root in (tmin, inf), ascending
// --backend povray answers the first-hit query with POV-Ray itself (one SDL file, a
// trace() loop per torus); a malformed line is an InputError (exit 3) naming the line.

#include "cli/verbs.h"
#include "core/error.h"
#include "exporters/common/format.h"
#include "exporters/common/process.h"
#include "geometry/torus.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace adsx::cli {

namespace {

namespace fs = std::filesystem;

struct TraceArgs {
  std::string input = "-";
  bool all = false;
  std::string solver = "robust";
  std::string backend = "adsx";
  bool povray_sturm = false;
  double timeout_seconds = 120.0;
  std::string scratch;  // "" = a fresh temporary directory, removed afterwards
};

struct TraceQuery {
  Torus torus;
  Ray ray;
  double t_min = 0.0;
  int line = 0;  // 1-based line number in the input
};

// A first-hit answer; hit == false is a miss.
struct TraceHit {
  bool hit = false;
  double t = 0.0;
  Vec3 normal{0.0};
};

const char* const ray_syntax = "'R r ox oy oz dx dy dz [tmin]'";

std::string g17(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

bool parse_finite(const std::string& token, double& value) {
  char* end = nullptr;
  value = std::strtod(token.c_str(), &end);
  return end != token.c_str() && *end == '\0' && std::isfinite(value);
}

// One non-blank line after the comment is cut off. Throws InputError naming the line.
TraceQuery parse_query(const std::string& text, const std::string& where, int line) {
  std::istringstream in(text);
  std::vector<double> numbers;
  std::string token;
  const std::string at = where + ":" + std::to_string(line) + ": ";
  while (in >> token) {
    double value = 0.0;
    if (!parse_finite(token, value))
      throw InputError(at + "expected a finite number in " + ray_syntax + ", got '" + token + "'");
    numbers.push_back(value);
  }
  if (numbers.size() != 8 && numbers.size() != 9)
    throw InputError(at + "expected 8 or 9 numbers " + ray_syntax + ", got " +
                     std::to_string(numbers.size()));
  TraceQuery q;
  q.line = line;
  q.torus = {numbers[0], numbers[1]};
  q.ray = {Vec3(numbers[2], numbers[3], numbers[4]), Vec3(numbers[5], numbers[6], numbers[7])};
  q.t_min = numbers.size() == 9 ? numbers[8] : 0.0;
  if (!(q.torus.major_radius > 0.0) || !(q.torus.minor_radius > 0.0))
    throw InputError(at + "expected radii R > 0 and r > 0, got " + g17(numbers[0]) + " " +
                     g17(numbers[1]));
  if (is_zero(q.ray.dir)) throw InputError(at + "expected a non-zero direction dx dy dz");
  return q;
}

std::vector<TraceQuery> read_queries(std::istream& in, const std::string& where) {
  std::vector<TraceQuery> queries;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    const std::size_t hash = text.find('#');
    if (hash != std::string::npos) text.erase(hash);
    if (text.find_first_not_of(" \t\r\v\f") == std::string::npos) continue;
    queries.push_back(parse_query(text, where, line));
  }
  if (in.bad()) throw InputError(where + ": read error");
  return queries;
}

std::vector<TraceQuery> read_input(const std::string& input) {
  if (input == "-") return read_queries(std::cin, "<stdin>");
  std::error_code ec;
  if (fs::is_directory(input, ec)) throw InputError(input + ": is a directory, expected a ray file");
  std::ifstream file(input);
  if (!file) throw InputError(input + ": cannot open the ray file");
  return read_queries(file, input);
}

TorusSolver solver_from_name(const std::string& name) {
  if (name == "closed_form") return TorusSolver::closed_form;
  if (name == "closed_form_newton") return TorusSolver::closed_form_newton;
  return TorusSolver::robust;  // CLI11 has already restricted the name
}

std::string hit_line(const TraceHit& h) {
  if (!h.hit) return "miss";
  return "hit " + g17(h.t) + " " + g17(h.normal.x) + " " + g17(h.normal.y) + " " + g17(h.normal.z);
}

TraceHit adsx_first_hit(const TraceQuery& q, TorusSolver solver) {
  const std::optional<double> t = intersect_torus(q.torus, q.ray, q.t_min, infinity, solver);
  if (!t) return {};
  return {true, *t, torus_normal(q.torus, q.ray.at(*t))};
}

std::string adsx_roots_line(const TraceQuery& q, TorusSolver solver) {
  double roots[4];
  const int count = torus_roots(q.torus, q.ray, q.t_min, infinity, roots, solver);
  std::string line = "roots " + std::to_string(count);
  for (int i = 0; i < count; ++i) line += " " + g17(roots[i]);
  return line;
}

// --- POV-Ray backend --------------------------------------------------------------

// The SDL: per torus (R, r) two arrays (origins, directions) and a trace() loop that
// writes "hit px py pz nx ny nz" or "miss" per ray, in the order given by `groups`.
// tmin is honoured by starting the ray at origin + tmin·dir.
std::string povray_sdl(const std::vector<TraceQuery>& queries,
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
        const TraceQuery& q = queries[members[i]];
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
TraceHit hit_from_point(const TraceQuery& q, const Vec3& point, const Vec3& normal) {
  const Vec3 start = q.ray.at(q.t_min);
  const double t = q.t_min + glm::dot(point - start, q.ray.dir) / glm::dot(q.ray.dir, q.ray.dir);
  return {true, t, glm::normalize(normal)};
}

TraceHit parse_povray_line(const std::string& text, const TraceQuery& q, const std::string& file) {
  std::istringstream in(text);
  std::string word;
  in >> word;
  if (word == "miss") return {};
  double v[6];
  for (double& x : v) {
    std::string token;
    if (!(in >> token) || !parse_finite(token, x))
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

std::vector<TraceHit> povray_first_hits(const std::vector<TraceQuery>& queries, const TraceArgs& args) {
  const std::string exe = find_executable("povray");
  if (exe.empty())
    throw ExternalError(std::string(to_string(RunOutcome::renderer_missing)) + ": povray is not on PATH");
  std::map<std::pair<double, double>, std::vector<int>> groups;
  for (std::size_t i = 0; i < queries.size(); ++i)
    groups[{queries[i].torus.major_radius, queries[i].torus.minor_radius}].push_back(static_cast<int>(i));
  std::vector<TraceHit> hits(queries.size());
  if (groups.empty()) return hits;
  const bool temporary = args.scratch.empty();
  const std::string dir = make_scratch(args.scratch);
  std::ofstream(dir + "/trace.pov") << povray_sdl(queries, groups, args.povray_sturm);
  run_povray(exe, dir, args.timeout_seconds);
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

int run_trace(const TraceArgs& args) {
  const std::vector<TraceQuery> queries = read_input(args.input);
  const TorusSolver solver = solver_from_name(args.solver);
  std::string output;
  if (args.backend == "povray") {
    if (args.all) throw InputError("--all: POV-Ray's trace() gives only the first hit; use --backend adsx");
    for (const TraceHit& h : povray_first_hits(queries, args)) output += hit_line(h) + "\n";
  } else {
    for (const TraceQuery& q : queries)
      output += (args.all ? adsx_roots_line(q, solver) : hit_line(adsx_first_hit(q, solver))) + "\n";
  }
  std::cout << output;
  return exit_ok;
}

}  // namespace

void setup_trace(CLI::App& app, int& result) {
  auto args = std::make_shared<TraceArgs>();
  auto* sub = app.add_subcommand("trace", "Ray queries against a torus, like POV-Ray's trace()");
  sub->add_option("rays", args->input, "Ray file, one 'R r ox oy oz dx dy dz [tmin]' a line; - for stdin");
  sub->add_flag("--all", args->all, "List every root in (tmin, inf) instead of the first hit");
  sub->add_option("--solver", args->solver, "Torus solver (adsx backend)")
      ->check(CLI::IsMember({"robust", "closed_form", "closed_form_newton"}));
  sub->add_option("--backend", args->backend, "Who answers: adsx or povray")
      ->check(CLI::IsMember({"adsx", "povray"}));
  sub->add_flag("--povray-sturm", args->povray_sturm, "Give the POV-Ray torus the sturm keyword");
  sub->add_option("--timeout", args->timeout_seconds, "POV-Ray time limit in seconds")
      ->check(CLI::PositiveNumber);
  sub->add_option("--scratch", args->scratch, "Keep POV-Ray's files in this directory");
  sub->callback([args, &result] { result = run_trace(*args); });
}

}  // namespace adsx::cli
