#pragma once
// Running the helper (adsx-gl) on a batch of jobs and reading its outputs back
// (docs/exporters.md, "OpenGL"). Conventions:
// - One child process renders every job of a manifest; each job ends with a status file
//   the helper writes after its output. A job without a status when the child ended was
//   the one it died on (crash, timeout): it gets that outcome, and the jobs after it run
//   in a new child. So a driver crash costs one scene, never the batch, never adsx.
// - The child's time limit is timeout_seconds per job it has left, plus one more for its
//   start-up (the context, llvmpipe's first JIT).
// - A helper that cannot start (a missing library: the loader exits 127) or cannot get a
//   context (exit 3) ends every job as `renderer missing`, with the cause in one line.
// - Outputs are read, validated (magic, sizes, finite values) and turned into the
//   canonical image: rows flipped (GL's first row is the bottom one), combined from
//   target "combined" with A its alpha (coverage), the terms from theirs.

#include "exporters/common/backend.h"
#include "exporters/common/process.h"

#include <string>
#include <utility>
#include <vector>

namespace adsx {

struct GlRunOptions {
  std::string helper;             // the adsx-gl executable (absolute)
  double timeout_seconds = 60.0;  // per job
  int threads = 0;                // LP_NUM_THREADS; 0: llvmpipe's default
  bool fixed_function = false;    // the manifest's profile: compatibility instead of core
  std::vector<std::pair<std::string, std::string>> set_env;  // more environment (tests)
  int gl_major = 4, gl_minor = 5;  // the context asked for (a test asks for one that is refused)
  // Mesa's shader cache, llvmpipe's compiled programs: a folder kept between runs, used
  // when it is this user's alone (private_directory), else the work directory's.
  std::string shader_cache = user_cache_directory("mesa-shader-cache");
};

struct GlJobRun {
  RunOutcome outcome = RunOutcome::ok;
  std::string message;
  Image image;  // canonical, every channel (the caller drops the absent terms)
  std::vector<std::pair<std::string, double>> seconds;  // the helper's phases
  std::string log_path;
};

// Runs the jobs (each a job JSON path, written by gl_job.h) in `work_dir`; results in order.
std::vector<GlJobRun> run_gl_jobs(const std::vector<std::string>& job_paths, const std::string& work_dir,
                                  const GlRunOptions& options);

// The canonical image of one helper output file; throws ExternalError ("bad output: ...").
Image read_gl_output(const std::string& path, int width, int height);

// The canonical image of the four float targets (combined, ambient, diffuse, specular;
// each height rows, bottom row first, of width RGBA pixels), as adsx-gl and the webgl
// page read them back. Values are not checked.
Image gl_targets_image(const float* targets, int width, int height);

// The helper's `--version` lines joined: "llvmpipe (LLVM 15.0.6, 256 bits); OpenGL 4.5
// (Core Profile) Mesa 22.3.6"; "" when it cannot run or get a context.
std::string gl_renderer_version(const std::string& helper);

// The instruction-set features of this CPU that llvmpipe's code depends on, e.g.
// "AMD EPYC (family 26 model 2); sse4_2 avx avx2 fma f16c avx512f avx512bw avx512dq avx512vl".
std::string gl_cpu_features();

}  // namespace adsx
