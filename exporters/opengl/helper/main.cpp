// adsx-gl: the OpenGL backend's child process (docs/exporters.md, "OpenGL"). adsx runs
// it so that a driver crash, a hang or a missing library ends as a named outcome of the
// backend and never takes adsx down.
//   adsx-gl --version          prints "renderer: ...", "version: ...", "glsl: ..." (core profile)
//   adsx-gl MANIFEST.json      renders every job of the manifest (job.h), in order
// For each job it writes the output (below) and then a status file
//   {"outcome": "ok" | "crash" | "bad output" | "invalid input", "message": "...", "seconds": {...}}
// ("invalid input": a user's shader that does not compile or link, with file and line).
// through a temporary file and a rename, so a status on disk means the job finished.
// Output: "ADSXGL01", then width, height and the number of targets as little-endian
// uint32, then per target height rows (bottom first) × width × RGBA float32.
// Exit status: 0 when every job has its status (some may have failed), 2 for a bad
// command line or manifest, 3 when the GL environment cannot be set up (EGL platform,
// display, context, entry points): every job then gets status "renderer missing".

#include "draw.h"
#include "egl.h"
#include "gl_api.h"
#include "job.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

namespace {

using namespace adsx_gl;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// One line: no newline may reach the status file's message.
std::string one_line(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

void write_atomic(const std::string& path, const std::string& bytes) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw JobError(path + ": cannot write");
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) throw JobError(path + ": cannot rename into place");
}

void write_status(const std::string& path, const std::string& outcome, const std::string& message,
                  const nlohmann::json& seconds = nlohmann::json::object()) {
  nlohmann::json status;
  status["outcome"] = outcome;
  status["message"] = one_line(message);
  status["seconds"] = seconds;
  write_atomic(path, status.dump(2) + "\n");
}

void write_output(const std::string& path, const Job& job, const std::vector<float>& targets) {
  std::string bytes = "ADSXGL01";
  const std::uint32_t header[3] = {static_cast<std::uint32_t>(job.width), static_cast<std::uint32_t>(job.height),
                                   static_cast<std::uint32_t>(job.outputs.size())};
  bytes.append(reinterpret_cast<const char*>(header), sizeof header);
  bytes.append(reinterpret_cast<const char*>(targets.data()), targets.size() * sizeof(float));
  write_atomic(path, bytes);
}

// Whether the job runs a user's shaders (read again: the failed job is gone by now).
bool user_shaders(const std::string& job_path) {
  try {
    return read_job(job_path).user_shaders;
  } catch (const JobError&) {
    return false;
  }
}

void run_job(const ManifestEntry& entry, double context_seconds) {
  try {
    Clock::time_point t = Clock::now();
    const Job job = read_job(entry.job);
    const std::vector<MeshGroup> mesh = read_obj(job.mesh_path);
    const double read = since(t);
    DrawTimes times;
    const std::vector<float> targets = draw_job(job, mesh, times);
    t = Clock::now();
    write_output(entry.output, job, targets);
    const nlohmann::json seconds = {{"context", context_seconds}, {"read", read},
                                    {"compile", times.compile}, {"upload", times.upload},
                                    {"draw", times.draw}, {"readback", times.readback},
                                    {"write", since(t)}};
    write_status(entry.status, "ok", std::to_string(job.passes.size()) + " pass(es) of " +
                                         std::to_string(job.outputs.size()) + " target(s)", seconds);
  } catch (const JobError& e) {
    write_status(entry.status, "bad output", std::string("job: ") + e.what());
  } catch (const ShaderError& e) {
    // A user's shaders are the user's input; adsx's own not compiling is a crash.
    write_status(entry.status, user_shaders(entry.job) ? "invalid input" : "crash", e.what());
  } catch (const DrawError& e) {
    write_status(entry.status, "crash", e.what());
  }
}

int print_version() {
  try {
    const Context context(Profile::core, 4, 5);
    const auto text = [](GLenum name) {
      const GLubyte* s = gl.GetString(name);
      return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
    };
    std::cout << "renderer: " << text(GL_RENDERER) << "\nversion: " << text(GL_VERSION)
              << "\nglsl: " << text(GL_SHADING_LANGUAGE_VERSION) << "\n";
    return 0;
  } catch (const SetupError& e) {
    std::cerr << "adsx-gl: " << e.what() << "\n";
    return 3;
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: adsx-gl --version | adsx-gl MANIFEST.json\n";
    return 2;
  }
  const std::string arg = argv[1];
  if (arg == "--version") return print_version();
  Manifest manifest;
  try {
    manifest = read_manifest(arg);
  } catch (const JobError& e) {
    std::cerr << "adsx-gl: " << e.what() << "\n";
    return 2;
  }
  const Clock::time_point t = Clock::now();
  try {
    // Every job of a manifest needs the same profile (the backend writes one per mode).
    const Context context(manifest.fixed_function ? Profile::compatibility : Profile::core, manifest.gl_major,
                          manifest.gl_minor);
    const double context_seconds = since(t);
    for (const ManifestEntry& entry : manifest.jobs) run_job(entry, context_seconds);
  } catch (const SetupError& e) {
    std::cerr << "adsx-gl: " << e.what() << "\n";
    for (const ManifestEntry& entry : manifest.jobs) write_status(entry.status, "renderer missing", e.what());
    return 3;
  }
  return 0;
}
