// Batch runs of Blender with per-job status files and crash recovery (runner.h).

#include "exporters/blender/runner.h"

#include "core/error.h"
#include "core/files.h"
#include "exporters/blender/normalise.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

namespace adsx {

namespace fs = std::filesystem;

namespace {

struct Job {
  std::size_t scene = 0;  // index into the scenes
  int light = -1;         // physical mode: the one lamp of this render
  BlenderJobPaths paths;
  ScriptValue data;
  std::optional<std::pair<RunOutcome, std::string>> failure;
  int process_index = -1;
};

// The command line and environment of a Blender batch process (runner.h, "Bytecode").
std::vector<std::string> blender_command(const std::string& exe, const std::string& driver,
                                         const std::string& manifest, const std::string& bytecode_cache,
                                         ProcessOptions& po) {
  std::vector<std::string> argv = {exe, "-b", "--factory-startup", "-noaudio", "--python-exit-code", "1"};
  if (private_directory(bytecode_cache)) {
    argv.push_back("--python-use-system-env");
    for (char** e = environ; *e; ++e) {
      const std::string entry = *e;
      if (entry.rfind("PYTHON", 0) == 0) po.unset_env.push_back(entry.substr(0, entry.find('=')));
    }
    po.set_env.emplace_back("PYTHONPYCACHEPREFIX", fs::absolute(bytecode_cache).string());
    po.set_env.emplace_back("PYTHONNOUSERSITE", "1");
  }
  for (const std::string& a : {std::string("-P"), driver, std::string("--"), std::string("--manifest"), manifest})
    argv.push_back(a);
  return argv;
}

// The last non-empty line of a Python traceback: "RuntimeError: ...".
std::string last_line(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  return last;
}

std::string describe_failure(const ProcessResult& r, const std::string& log) {
  if (r.signal != 0)
    return "Blender was killed by signal " + std::to_string(r.signal) + " during this job (log: " + log + ")" +
           r.strays_note();
  return "Blender exited with status " + std::to_string(r.exit_status) + " during this job (log: " + log + ")" +
         r.strays_note();
}

// Runs the pending jobs in as many Blender processes as crashes require.
void run_batches(std::vector<Job>& jobs, const std::string& exe, const std::string& driver,
                 const BlenderRunOptions& run) {
  std::vector<std::size_t> remaining;
  for (std::size_t j = 0; j < jobs.size(); ++j)
    if (!jobs[j].failure) remaining.push_back(j);
  for (int process = 0; !remaining.empty(); ++process) {
    std::vector<ScriptValue> data;
    for (std::size_t j : remaining) data.push_back(jobs[j].data);
    const std::string manifest = (fs::path(run.work_dir) / ("batch" + std::to_string(process) + ".json")).string();
    const std::string log = (fs::path(run.work_dir) / ("batch" + std::to_string(process) + ".log")).string();
    write_file_atomic(manifest, blender_manifest(data));
    // Blender makes a session directory (blender_XXXXXX) in its temporary directory and
    // removes it only when it exits normally: give it one of its own, removed after
    // the process whatever its end, so a killed Blender leaves nothing in /tmp.
    const fs::path temp = fs::path(run.work_dir) / ("batch" + std::to_string(process) + ".tmp");
    std::error_code temp_ec;
    fs::create_directories(temp, temp_ec);
    ProcessOptions po;
    po.log_path = log;
    po.timeout_seconds = run.timeout_seconds * static_cast<double>(remaining.size());
    if (!temp_ec)
      for (const char* name : {"TMPDIR", "TMP", "TEMP"}) po.set_env.emplace_back(name, temp.string());
    const ProcessResult r = run_process(blender_command(exe, driver, manifest, run.bytecode_cache, po), po);
    fs::remove_all(temp, temp_ec);
    std::vector<std::size_t> next;
    bool interrupted = false;
    for (std::size_t j : remaining) {
      Job& job = jobs[j];
      if (interrupted) {
        next.push_back(j);
        continue;
      }
      job.process_index = process;
      std::error_code ec;
      if (fs::exists(job.paths.status, ec)) {
        const std::string status = read_text_file(job.paths.status);
        if (status.rfind("ok\n", 0) != 0)
          job.failure = {{RunOutcome::crash, "Python exception in the Blender script: " + last_line(status)}};
        continue;
      }
      // No status: this job was running when the process ended; the rest go again.
      interrupted = true;
      if (r.timed_out)
        job.failure = {{RunOutcome::timeout, "Blender did not finish within " +
                                                 std::to_string(run.timeout_seconds) + " s per job"}};
      else if (r.exit_status == 127 && r.signal == 0)
        job.failure = {{RunOutcome::renderer_missing, "cannot execute " + exe}};
      else if (!r.succeeded())
        job.failure = {{RunOutcome::crash, describe_failure(r, log)}};
      else
        job.failure = {{RunOutcome::no_output, "Blender exited without finishing this job (log: " + log + ")"}};
    }
    remaining = next;
  }
}

// Reads a job's Blender EXR, or records why it cannot.
std::optional<Image> read_job_image(Job& job) {
  std::error_code ec;
  if (!fs::exists(job.paths.output_exr, ec)) {
    job.failure = {{RunOutcome::no_output, "Blender wrote no image " + job.paths.output_exr}};
    return std::nullopt;
  }
  try {
    return read_image(job.paths.output_exr);
  } catch (const InputError& e) {
    job.failure = {{RunOutcome::bad_output, e.what()}};
    return std::nullopt;
  }
}

void finish_scene(BlenderResult& result, std::vector<Job*> jobs, const BlenderOptions& options) {
  std::vector<Image> images;
  for (Job* job : jobs) {
    result.process_index = job->process_index;
    if (!job->failure) {
      if (auto image = read_job_image(*job)) images.push_back(std::move(*image));
    }
    if (job->failure) {
      result.outcome = job->failure->first;
      result.message = job->failure->second;
      return;
    }
  }
  const ImageSettings& s = result.rendered_scene.image;
  const int n = static_cast<int>(std::lround(std::sqrt(static_cast<double>(s.samples_per_pixel))));
  try {
    result.image = options.mode == BlenderMode::shader_nodes
                       ? canonical_from_blender_shader(images.front(), s.width, s.height, n)
                       : canonical_from_blender_physical(images, s.width, s.height, n);
    result.outcome = RunOutcome::ok;
    result.message = std::to_string(jobs.size()) + " render(s) in blender process " +
                     std::to_string(result.process_index);
  } catch (const ExternalError& e) {
    result.outcome = RunOutcome::bad_output;
    result.message = e.what();
  }
}

std::string absolute(const std::string& path) { return fs::absolute(fs::path(path)).lexically_normal().string(); }

}  // namespace

std::string default_blender_bytecode_cache() { return user_cache_directory("blender-bytecode"); }

std::string blender_version(const std::string& executable) {
  const std::string exe = executable.find('/') == std::string::npos ? find_executable(executable) : executable;
  if (exe.empty()) return "";
  const fs::path log = fs::temp_directory_path() / ("adsx-blender-version-" + std::to_string(::getpid()) + ".txt");
  ProcessOptions po;
  po.log_path = log.string();
  po.timeout_seconds = 60.0;  // `blender --version` takes ~0.3 s; this only guards a hang
  const ProcessResult r = run_process({exe, "--version"}, po);
  std::string first;
  if (r.succeeded()) {
    std::ifstream in(log);
    std::getline(in, first);
  }
  std::error_code ec;
  fs::remove(log, ec);
  return first;
}

std::vector<BlenderResult> render_with_blender(const std::vector<Scene>& scenes,
                                               const BlenderOptions& options,
                                               const BlenderRunOptions& run) {
  std::vector<BlenderRequest> requests;
  for (const Scene& scene : scenes) requests.push_back({scene, options});
  return render_with_blender(requests, run);
}

std::vector<BlenderResult> render_with_blender(const std::vector<BlenderRequest>& requests,
                                               const BlenderRunOptions& run_in) {
  if (run_in.work_dir.empty()) throw InputError("blender run: work_dir is required");
  BlenderRunOptions run = run_in;
  run.work_dir = absolute(run.work_dir);
  std::error_code ec;
  fs::create_directories(run.work_dir, ec);
  if (!fs::is_directory(run.work_dir, ec)) throw InputError(run.work_dir + ": cannot create the Blender work directory");

  std::vector<BlenderResult> results(requests.size());
  std::vector<Job> jobs;
  for (std::size_t i = 0; i < requests.size(); ++i) {
    const Scene& scene = requests[i].scene;
    const BlenderOptions& options = requests[i].options;
    BlenderResult& result = results[i];
    result.expressibility = blender_expressibility(scene, options);
    result.rendered_scene = tessellated_scene(scene, options);
    if (result.expressibility.fidelity == Fidelity::not_expressible) {
      result.outcome = RunOutcome::not_expressible;
      result.message = result.expressibility.reason;
      continue;
    }
    const fs::path dir = fs::path(run.work_dir) / ("scene" + std::to_string(i));
    fs::create_directories(dir, ec);
    const int renders = options.mode == BlenderMode::physical
                            ? std::max<int>(1, static_cast<int>(scene.lights.size())) : 1;
    for (int k = 0; k < renders; ++k) {
      Job job;
      job.scene = i;
      job.light = options.mode == BlenderMode::physical && !scene.lights.empty() ? k : -1;
      job.paths.output_exr = (dir / ("render" + std::to_string(k) + ".exr")).string();
      job.paths.status = (dir / ("render" + std::to_string(k) + ".status")).string();
      fs::remove(job.paths.output_exr, ec);  // stale files would pass as this run's
      fs::remove(job.paths.status, ec);
      try {
        job.data = blender_job(result.rendered_scene, options, job.paths, job.light);
      } catch (const InputError& e) {
        job.failure = {{RunOutcome::not_expressible, e.what()}};
      }
      jobs.push_back(std::move(job));
    }
  }

  const std::string exe = run.executable.find('/') == std::string::npos ? find_executable(run.executable)
                                                                         : run.executable;
  const bool present = !exe.empty() && ::access(exe.c_str(), X_OK) == 0;
  const std::string version = present ? blender_version(exe) : "";
  if (!present) {
    for (Job& job : jobs)
      if (!job.failure) job.failure = {{RunOutcome::renderer_missing, run.executable + " not found on PATH"}};
  } else {
    const std::string driver = (fs::path(run.work_dir) / "adsx_blender_driver.py").string();
    write_file_atomic(driver, blender_driver_source() + "\n\nif __name__ == \"__main__\":\n    main()\n");
    run_batches(jobs, exe, driver, run);
  }

  for (std::size_t i = 0; i < requests.size(); ++i) {
    if (results[i].outcome == RunOutcome::not_expressible) continue;
    results[i].blender_version = version;
    std::vector<Job*> mine;
    for (Job& job : jobs)
      if (job.scene == i) mine.push_back(&job);
    finish_scene(results[i], mine, requests[i].options);
  }
  return results;
}

}  // namespace adsx
