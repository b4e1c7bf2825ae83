// adsx trace [FILE|-]: ray queries against one analytic torus per ray, the way POV-Ray's
// trace() answers them (docs/numerics.md, "adsx trace"). Input, one ray a line:
//   R r ox oy oz dx dy dz [tmin]      ('#' starts a comment; blank lines are skipped)
// Output, one line per ray, numbers with 17 significant digits:
//   hit t nx ny nz    first root t > tmin, outward unit normal there
//   miss
//   roots k t1 .. tk  with --all: every root in (tmin, inf), ascending
// --backend povray answers the first-hit query with POV-Ray itself (exporters/povray/
// trace.h); a malformed line is an InputError (exit 3) naming the line.

#include "cli/verbs.h"
#include "core/error.h"
#include "exporters/common/format.h"
#include "exporters/povray/trace.h"
#include "geometry/torus.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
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

struct TraceQuery : TorusRayQuery {
  int line = 0;  // 1-based line number in the input
};

const char* const ray_syntax = "'R r ox oy oz dx dy dz [tmin]'";

std::string g17(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

// One non-blank line after the comment is cut off. Throws InputError naming the line.
TraceQuery parse_query(const std::string& text, const std::string& where, int line) {
  std::istringstream in(text);
  std::vector<double> numbers;
  std::string token;
  const std::string at = where + ":" + std::to_string(line) + ": ";
  while (in >> token) {
    double value = 0.0;
    if (!parse_finite_number(token, value))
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

std::string hit_line(const TorusRayHit& h) {
  if (!h.hit) return "miss";
  return "hit " + g17(h.t) + " " + g17(h.normal.x) + " " + g17(h.normal.y) + " " + g17(h.normal.z);
}

TorusRayHit adsx_first_hit(const TraceQuery& q, TorusSolver solver) {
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


int run_trace(const TraceArgs& args) {
  const std::vector<TraceQuery> queries = read_input(args.input);
  const TorusSolver solver = solver_from_name(args.solver);
  std::string output;
  if (args.backend == "povray") {
    if (args.all) throw InputError("--all: POV-Ray's trace() gives only the first hit; use --backend adsx");
    const std::vector<TorusRayQuery> rays(queries.begin(), queries.end());
    const PovrayTraceOptions options{args.povray_sturm, args.timeout_seconds, args.scratch};
    for (const TorusRayHit& h : povray_first_hits(rays, options)) output += hit_line(h) + "\n";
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
  add_choice_option<std::string>(sub, "--solver", args->solver,
                                 {{"robust", "robust"}, {"closed_form", "closed_form"},
                                  {"closed_form_newton", "closed_form_newton"}},
                                 "Torus solver (adsx backend)");
  add_choice_option<std::string>(sub, "--backend", args->backend, {{"adsx", "adsx"}, {"povray", "povray"}},
                                 "Who answers: adsx or povray");
  sub->add_flag("--povray-sturm", args->povray_sturm, "Give the POV-Ray torus the sturm keyword");
  sub->add_option("--timeout", args->timeout_seconds, "POV-Ray time limit in seconds")
      ->check(CLI::PositiveNumber);
  sub->add_option("--scratch", args->scratch, "Keep POV-Ray's files in this directory");
  sub->callback([args, &result] { result = run_trace(*args); });
}

}  // namespace adsx::cli
