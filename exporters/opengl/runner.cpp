// The helper's runner and read-back (runner.h).

#include "exporters/opengl/runner.h"

#include "core/error.h"
#include "core/files.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace adsx {

namespace {

namespace fs = std::filesystem;

// The loader's complaint ("error while loading shared libraries: libEGL.so.1: ..."), or
// the last non-empty line of a log.
std::string log_cause(const std::string& log_path) {
  std::istringstream in(read_text_file(log_path));
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find("error while loading shared libraries") != std::string::npos) {
      const std::size_t at = line.find("libraries: ");
      return at == std::string::npos ? line : line.substr(at + 11);
    }
    if (!line.empty() && line.find("XDG_RUNTIME_DIR") == std::string::npos) last = line;
  }
  return last;
}

struct Entry {
  std::size_t index;  // into the batch
  std::string job, output, status;
};

void write_manifest(const std::string& path, const std::vector<Entry>& entries, const GlRunOptions& o) {
  nlohmann::ordered_json m;
  m["adsx_gl_manifest"] = 1;
  m["profile"] = o.fixed_function ? "compatibility" : "core";
  m["gl_version"] = {o.gl_major, o.gl_minor};
  m["jobs"] = nlohmann::ordered_json::array();
  for (const Entry& e : entries) m["jobs"].push_back({{"job", e.job}, {"output", e.output}, {"status", e.status}});
  write_file_atomic(path, m.dump(1) + "\n");
}

RunOutcome outcome_from_name(const std::string& name) {
  for (RunOutcome o : {RunOutcome::ok, RunOutcome::renderer_missing, RunOutcome::timeout, RunOutcome::crash,
                       RunOutcome::no_output, RunOutcome::bad_output, RunOutcome::invalid_input, RunOutcome::limit})
    if (name == to_string(o)) return o;
  return RunOutcome::bad_output;
}

// One job's status file → its run (and the image when ok).
GlJobRun finished_job(const Entry& e, int width, int height) {
  GlJobRun run;
  nlohmann::json status;
  try {
    status = nlohmann::json::parse(read_text_file(e.status));
    run.outcome = outcome_from_name(status.at("outcome").get<std::string>());
    run.message = status.at("message").get<std::string>();
    const auto seconds = status.find("seconds");
    if (seconds != status.end() && seconds->is_object())
      for (auto it = seconds->begin(); it != seconds->end(); ++it) run.seconds.emplace_back(it.key(), it->get<double>());
  } catch (const nlohmann::json::exception&) {
    run.outcome = RunOutcome::bad_output;
    run.message = "adsx-gl wrote an unreadable status " + e.status;
    return run;
  }
  if (run.outcome != RunOutcome::ok) return run;
  try {
    run.image = read_gl_output(e.output, width, height);
  } catch (const ExternalError& x) {
    run.outcome = RunOutcome::bad_output;
    run.message = x.what();
  }
  return run;
}

// What happened to the job the child was on when it ended without its status.
GlJobRun lost_job(const ProcessResult& p, const std::string& log_path, double limit) {
  GlJobRun run;
  const std::string cause = log_cause(log_path);
  if (p.timed_out) {
    run.outcome = RunOutcome::timeout;
    run.message = "adsx-gl timed out after " + std::to_string(static_cast<int>(limit)) + " s";
  } else if (p.exit_status == 127) {
    run.outcome = RunOutcome::renderer_missing;
    run.message = "adsx-gl cannot start: " + cause;
  } else if (p.signal != 0) {
    run.outcome = RunOutcome::crash;
    run.message = "adsx-gl killed by signal " + std::to_string(p.signal) + (cause.empty() ? "" : ": " + cause);
  } else {
    run.outcome = p.exit_status == 0 ? RunOutcome::no_output : RunOutcome::crash;
    run.message = "adsx-gl exited with status " + std::to_string(p.exit_status) + " without finishing the job" +
                  (cause.empty() ? "" : ": " + cause);
  }
  run.message += " (log " + log_path + ")" + p.strays_note();
  return run;
}

}  // namespace

std::vector<GlJobRun> run_gl_jobs(const std::vector<std::string>& job_paths, const std::string& work_dir,
                                  const GlRunOptions& options) {
  std::vector<GlJobRun> runs(job_paths.size());
  std::vector<int> widths(job_paths.size()), heights(job_paths.size());
  std::vector<Entry> pending;
  for (std::size_t i = 0; i < job_paths.size(); ++i) {
    const nlohmann::json job = nlohmann::json::parse(read_text_file(job_paths[i]));
    widths[i] = job.at("width").get<int>();
    heights[i] = job.at("height").get<int>();
    const std::string base = (fs::path(job_paths[i]).parent_path() / fs::path(job_paths[i]).stem()).string();
    pending.push_back({i, job_paths[i], base + ".gl.bin", base + ".status.json"});
  }
  for (int round = 0; !pending.empty(); ++round) {
    for (const Entry& e : pending) fs::remove(e.status);
    const std::string manifest = work_dir + "/manifest-" + std::to_string(round) + ".json";
    write_manifest(manifest, pending, options);
    ProcessOptions process;
    process.working_directory = work_dir;
    process.log_path = work_dir + "/adsx-gl-" + std::to_string(round) + ".log";
    // Start-up (the context, the first JIT) gets one job's time.
    process.timeout_seconds = options.timeout_seconds * static_cast<double>(pending.size() + 1);
    process.set_env = options.set_env;
    if (options.threads > 0) process.set_env.emplace_back("LP_NUM_THREADS", std::to_string(options.threads));
    // Mesa's shader cache, never under $HOME: a program seen before, in this batch or an
    // earlier run, skips llvmpipe's JIT (docs/performance.md). Kept between runs only in
    // a folder of this user's alone: Mesa runs the code it finds there.
    const std::string cache = private_directory(options.shader_cache)
                                  ? fs::absolute(options.shader_cache).string()
                                  : fs::absolute(work_dir).string() + "/mesa-shader-cache";
    process.set_env.emplace_back("MESA_SHADER_CACHE_DIR", cache);
    const ProcessResult p = run_process({options.helper, manifest}, process);
    std::vector<Entry> left;
    bool lost = false;
    for (const Entry& e : pending) {
      if (fs::exists(e.status)) {
        runs[e.index] = finished_job(e, widths[e.index], heights[e.index]);
      } else if (!lost) {  // the job the child was on
        runs[e.index] = lost_job(p, process.log_path, process.timeout_seconds);
        lost = true;
        if (runs[e.index].outcome == RunOutcome::renderer_missing) {  // no child will get further
          for (const Entry& rest : pending)
            if (!fs::exists(rest.status)) runs[rest.index] = runs[e.index];
          return runs;
        }
      } else {
        left.push_back(e);
      }
      runs[e.index].log_path = process.log_path;
    }
    pending = left;
  }
  return runs;
}

Image read_gl_output(const std::string& path, int width, int height) {
  const std::string bytes = read_text_file(path);
  const auto bad = [&](const std::string& why) { return ExternalError("bad output: " + path + ": " + why); };
  std::uint32_t header[3] = {0, 0, 0};
  if (bytes.size() < 8 + sizeof header || bytes.compare(0, 8, "ADSXGL01") != 0) throw bad("not an adsx-gl output");
  std::memcpy(header, bytes.data() + 8, sizeof header);
  if (header[0] != static_cast<std::uint32_t>(width) || header[1] != static_cast<std::uint32_t>(height))
    throw bad(std::to_string(header[0]) + "x" + std::to_string(header[1]) + ", expected " + std::to_string(width) +
              "x" + std::to_string(height));
  if (header[2] != 4) throw bad(std::to_string(header[2]) + " targets, expected 4");
  const std::size_t plane = static_cast<std::size_t>(width) * height * 4;
  if (bytes.size() != 8 + sizeof header + 4 * plane * sizeof(float)) throw bad("truncated");
  const float* targets = reinterpret_cast<const float*>(bytes.data() + 8 + sizeof header);
  Image image = gl_targets_image(targets, width, height);
  for (float v : image.pixels)
    if (!std::isfinite(v)) throw bad("a value is not finite");
  return image;
}

Image gl_targets_image(const float* targets, int width, int height) {
  const std::size_t plane = static_cast<std::size_t>(width) * height * 4;
  Image image(width, height, canonical_channels());
  const char* prefixes[4] = {"", "ambient.", "diffuse.", "specular."};  // the job's outputs, in order
  for (int k = 0; k < 4; ++k) {
    const int c[3] = {image.channel_index(std::string(prefixes[k]) + "R"),
                      image.channel_index(std::string(prefixes[k]) + "G"),
                      image.channel_index(std::string(prefixes[k]) + "B")};
    for (int y = 0; y < height; ++y) {
      const float* row = targets + k * plane + static_cast<std::size_t>(height - 1 - y) * width * 4;
      for (int x = 0; x < width; ++x) {
        for (int ch = 0; ch < 3; ++ch) image.at(x, y, c[ch]) = row[x * 4 + ch];
        if (k == 0) image.at(x, y, image.channel_index("A")) = row[x * 4 + 3];
      }
    }
  }
  return image;
}

std::string gl_renderer_version(const std::string& helper) {
  if (helper.empty()) return "";
  std::string dir = (fs::temp_directory_path() / "adsx-gl-version-XXXXXX").string();
  if (!mkdtemp(dir.data())) return "";
  ProcessOptions process;
  process.log_path = dir + "/version.txt";
  process.timeout_seconds = 60.0;  // a context takes ~0.1 s; only a hang hits this
  process.set_env.emplace_back("MESA_SHADER_CACHE_DISABLE", "true");
  const ProcessResult p = run_process({helper, "--version"}, process);
  std::string renderer, version;
  std::istringstream in(read_text_file(process.log_path));
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("renderer: ", 0) == 0) renderer = line.substr(10);
    if (line.rfind("version: ", 0) == 0) version = line.substr(9);
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
  if (!p.succeeded() || renderer.empty()) return "";
  return renderer + "; OpenGL " + version;
}

std::string gl_cpu_features() {
  std::istringstream in(read_text_file("/proc/cpuinfo"));
  std::string model, flags, family, number;
  for (std::string line; std::getline(in, line);) {
    if (model.empty() && line.rfind("model name", 0) == 0) model = line.substr(line.find(':') + 2);
    // "AMD EPYC" alone does not tell Zen 3 from Zen 5: its family and model do.
    if (family.empty() && line.rfind("cpu family", 0) == 0) family = line.substr(line.find(':') + 2);
    if (number.empty() && line.rfind("model\t", 0) == 0) number = line.substr(line.find(':') + 2);
    if (flags.empty() && line.rfind("flags", 0) == 0) flags = " " + line.substr(line.find(':') + 1) + " ";
  }
  std::string features;
  for (const char* f : {"sse2", "sse4_1", "sse4_2", "avx", "avx2", "fma", "f16c", "avx512f", "avx512bw", "avx512dq",
                        "avx512vl"})
    if (flags.find(std::string(" ") + f + " ") != std::string::npos) features += (features.empty() ? "" : " ") + std::string(f);
  if (!model.empty() && !family.empty() && !number.empty()) model += " (family " + family + " model " + number + ")";
  return (model.empty() ? "unknown CPU" : model) + "; " + features;
}

}  // namespace adsx
