#include "draw.h"

#include "gl_api.h"

#include <chrono>
#include <memory>
#include <cstdio>
#include <string>

namespace adsx_gl {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void check_gl(const std::string& after) {
  const GLenum error = gl.GetError();
  if (error != GL_NO_ERROR) {
    char hex[16];
    std::snprintf(hex, sizeof hex, "0x%04x", error);
    throw DrawError("GL error " + std::string(hex) + " after " + after);
  }
}

// The first line of a shader or program log.
std::string first_line(const std::string& log) {
  const std::size_t end = log.find('\n');
  return end == std::string::npos ? log : log.substr(0, end);
}

// Mesa's "0:12(3): error: ..." as "<path>:12:3: error: ..."; other logs as "<path>: <log>".
std::string located(const std::string& path, const std::string& log) {
  const std::string line = first_line(log);
  unsigned source = 0, row = 0, column = 0;
  int used = 0;
  if (std::sscanf(line.c_str(), "%u:%u(%u): %n", &source, &row, &column, &used) == 3 && used > 0)
    return path + ":" + std::to_string(row) + ":" + std::to_string(column) + ": " + line.substr(static_cast<std::size_t>(used));
  return path + ": " + line;
}

GLuint compile(GLenum kind, const std::string& source, const char* name, const std::string& path) {
  const GLuint shader = gl.CreateShader(kind);
  const char* text = source.c_str();
  gl.ShaderSource(shader, 1, &text, nullptr);
  gl.CompileShader(shader);
  GLint ok = GL_FALSE;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {0};
    gl.GetShaderInfoLog(shader, sizeof log, nullptr, log);
    gl.DeleteShader(shader);
    throw ShaderError(std::string(name) + " shader does not compile: " + located(path, log));
  }
  return shader;
}

class Program {
 public:
  Program(const std::string& vertex, const std::string& fragment, const std::string& vertex_path = "adsx",
          const std::string& fragment_path = "adsx") {
    const GLuint vs = compile(GL_VERTEX_SHADER, vertex, "vertex", vertex_path);
    GLuint fs = 0;
    try {
      fs = compile(GL_FRAGMENT_SHADER, fragment, "fragment", fragment_path);
    } catch (...) {
      gl.DeleteShader(vs);
      throw;
    }
    id_ = gl.CreateProgram();
    gl.AttachShader(id_, vs);
    gl.AttachShader(id_, fs);
    gl.LinkProgram(id_);
    gl.DeleteShader(vs);
    gl.DeleteShader(fs);
    GLint ok = GL_FALSE;
    gl.GetProgramiv(id_, GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
      char log[2048] = {0};
      gl.GetProgramInfoLog(id_, sizeof log, nullptr, log);
      gl.DeleteProgram(id_);
      throw ShaderError("shaders do not link: " + located(vertex_path + " + " + fragment_path, log));
    }
  }
  ~Program() { gl.DeleteProgram(id_); }
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;
  GLuint id() const { return id_; }

  // Sets the uniform when the program has it (an unused one is optimised away).
  void set(const Uniform& u) const {
    const GLint at = gl.GetUniformLocation(id_, u.name.c_str());
    if (at < 0) return;
    if (u.type == "int") gl.Uniform1i(at, static_cast<GLint>(u.value[0]));
    else if (u.type == "float") gl.Uniform1f(at, u.value[0]);
    else if (u.type == "vec3") gl.Uniform3fv(at, 1, u.value.data());
    else if (u.type == "vec4") gl.Uniform4fv(at, 1, u.value.data());
    else gl.UniformMatrix4fv(at, 1, GL_FALSE, u.value.data());
  }

 private:
  GLuint id_ = 0;
};

class Framebuffer {
 public:
  Framebuffer(int width, int height, int targets) : count_(targets) {
    gl.GenFramebuffers(1, &fbo_);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl.GenRenderbuffers(count_, colour_);
    for (int k = 0; k < count_; ++k) {
      gl.BindRenderbuffer(GL_RENDERBUFFER, colour_[k]);
      gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA32F, width, height);
      gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + k, GL_RENDERBUFFER, colour_[k]);
    }
    gl.GenRenderbuffers(1, &depth_);
    gl.BindRenderbuffer(GL_RENDERBUFFER, depth_);
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, width, height);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw DrawError("the float framebuffer (" + std::to_string(count_) + " RGBA32F targets) is incomplete");
    draw_all();
  }
  ~Framebuffer() {
    gl.DeleteRenderbuffers(count_, colour_);
    gl.DeleteRenderbuffers(1, &depth_);
    gl.DeleteFramebuffers(1, &fbo_);
  }
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;

  void draw_all() const {
    GLenum buffers[8];
    for (int k = 0; k < count_; ++k) buffers[k] = GL_COLOR_ATTACHMENT0 + k;
    gl.DrawBuffers(count_, buffers);
  }
  void draw_only(int k) const {
    const GLenum buffer = GL_COLOR_ATTACHMENT0 + k;
    gl.DrawBuffers(1, &buffer);
  }
  // Zero colour in the first `count` draw buffers, and the far depth (0: depth is reversed).
  static void clear(int count) {
    const float zero[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    for (int k = 0; k < count; ++k) gl.ClearBufferfv(GL_COLOR, k, zero);
    gl.ClearBufferfv(GL_DEPTH, 0, zero);
  }

 private:
  int count_ = 0;
  GLuint fbo_ = 0, colour_[8] = {0}, depth_ = 0;
};

// The mesh as two vertex buffers, each object's triangles a range of them.
struct UploadedMesh {
  GLuint vao = 0, buffers[2] = {0, 0};
  std::vector<std::pair<GLint, GLsizei>> ranges;  // per job object
  ~UploadedMesh() {
    gl.DeleteBuffers(2, buffers);
    gl.DeleteVertexArrays(1, &vao);
  }
};

void upload(const Job& job, const std::vector<MeshGroup>& mesh, UploadedMesh& out) {
  std::vector<float> positions, normals;
  for (const DrawObject& o : job.objects) {
    const MeshGroup* group = nullptr;
    for (const MeshGroup& g : mesh)
      if (g.name == o.group) group = &g;
    if (!group) throw DrawError(job.mesh_path + ": no group \"" + o.group + "\" (named by the job's objects)");
    out.ranges.emplace_back(static_cast<GLint>(positions.size() / 3), static_cast<GLsizei>(group->positions.size() / 3));
    positions.insert(positions.end(), group->positions.begin(), group->positions.end());
    normals.insert(normals.end(), group->normals.begin(), group->normals.end());
  }
  gl.GenVertexArrays(1, &out.vao);
  gl.BindVertexArray(out.vao);
  gl.GenBuffers(2, out.buffers);
  const std::vector<float>* data[2] = {&positions, &normals};
  for (int k = 0; k < 2; ++k) {
    gl.BindBuffer(GL_ARRAY_BUFFER, out.buffers[k]);
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data[k]->size() * sizeof(float)), data[k]->data(),
                  GL_STATIC_DRAW);
    if (!job.fixed_function) {
      // The textbook's attribute locations: 0 position, 1 normal.
      gl.VertexAttribPointer(k, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
      gl.EnableVertexAttribArray(k);
    }
  }
  if (job.fixed_function) {
    gl.BindBuffer(GL_ARRAY_BUFFER, out.buffers[0]);
    gl.VertexPointer(3, GL_FLOAT, 0, nullptr);
    gl.EnableClientState(GL_VERTEX_ARRAY);
    gl.BindBuffer(GL_ARRAY_BUFFER, out.buffers[1]);
    gl.NormalPointer(GL_FLOAT, 0, nullptr);
    gl.EnableClientState(GL_NORMAL_ARRAY);
  }
  check_gl("uploading the mesh");
}

// Adds every target's pixels into `sum` (outputs × rows × width × RGBA, in double).
void accumulate(const Job& job, std::vector<double>& sum, std::vector<float>& scratch) {
  const std::size_t plane = static_cast<std::size_t>(job.width) * job.height * 4;
  for (std::size_t k = 0; k < job.outputs.size(); ++k) {
    gl.ReadBuffer(GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(k));
    gl.ReadPixels(0, 0, job.width, job.height, GL_RGBA, GL_FLOAT, scratch.data());
    for (std::size_t i = 0; i < plane; ++i) sum[k * plane + i] += scratch[i];
  }
  check_gl("reading the targets back");
}

// Every pass: `draw` it, then add its targets into `sum`; the two timed apart.
template <class Draw>
void run_passes(const Job& job, std::vector<double>& sum, DrawTimes& times, Draw draw) {
  std::vector<float> scratch(static_cast<std::size_t>(job.width) * job.height * 4);
  for (const Pass& pass : job.passes) {
    Clock::time_point t = Clock::now();
    draw(pass);
    gl.Finish();
    check_gl("drawing");
    times.draw += since(t);
    t = Clock::now();
    accumulate(job, sum, scratch);
    times.readback += since(t);
  }
}

void set_state(const Job& job) {
  gl.Viewport(0, 0, job.width, job.height);
  gl.ClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_GREATER);
  gl.Disable(GL_CULL_FACE);
  gl.Disable(GL_DITHER);
  gl.Disable(GL_MULTISAMPLE);
  gl.ClampColor(GL_CLAMP_READ_COLOR, GL_FALSE);
  if (job.fixed_function) {
    gl.ClampColor(GL_CLAMP_VERTEX_COLOR, GL_FALSE);
    gl.ClampColor(GL_CLAMP_FRAGMENT_COLOR, GL_FALSE);
  }
  check_gl("setting the render state");
}

// adsx's own program for a coverage pass: where the user's mesh covers, A = 1.
const char* coverage_vertex = R"(#version 450 core
layout(location = 0) in vec3 vertPos;
uniform mat4 mv_matrix;
uniform mat4 proj_matrix;
void main() { gl_Position = proj_matrix * mv_matrix * vec4(vertPos, 1.0); }
)";
const char* coverage_fragment = R"(#version 450 core
layout(location = 0) out vec4 coverage;
void main() { coverage = vec4(0.0, 0.0, 0.0, 1.0); }
)";

// Sets the uniforms the job's objects[i] gives, then draws its triangles.
void draw_objects(const Job& job, const UploadedMesh& mesh, const Program& program) {
  for (std::size_t i = 0; i < job.objects.size(); ++i) {
    for (const Uniform& u : job.objects[i].uniforms) program.set(u);
    gl.DrawArrays(GL_TRIANGLES, mesh.ranges[i].first, mesh.ranges[i].second);
  }
}

// Target 0's A: 0, then 1 wherever a triangle covers the pixel centre (hidden or not).
void coverage_pass(const Job& job, const UploadedMesh& mesh, const Framebuffer& fb, const Program& coverage,
                   const Uniform& projection) {
  fb.draw_only(0);
  gl.ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
  const float zero[4] = {0, 0, 0, 0};
  gl.ClearBufferfv(GL_COLOR, 0, zero);
  gl.Disable(GL_DEPTH_TEST);
  gl.UseProgram(coverage.id());
  coverage.set(projection);
  draw_objects(job, mesh, coverage);
  gl.Enable(GL_DEPTH_TEST);
  gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
}

void draw_programmable(const Job& job, const UploadedMesh& mesh, const Framebuffer& fb, std::vector<double>& sum,
                       DrawTimes& times) {
  Clock::time_point t = Clock::now();
  const Program program(job.vertex_source, job.fragment_source, job.vertex_path, job.fragment_path);
  std::unique_ptr<Program> coverage;
  if (job.coverage_pass) coverage = std::make_unique<Program>(coverage_vertex, coverage_fragment);
  gl.UseProgram(program.id());
  for (const Uniform& u : job.uniforms) program.set(u);
  check_gl("setting the uniforms");
  times.compile += since(t);
  run_passes(job, sum, times, [&](const Pass& pass) {
    const Uniform projection{"proj_matrix", "mat4", std::vector<float>(pass.proj_matrix.begin(), pass.proj_matrix.end())};
    if (job.output_uniforms.empty()) {  // every output of one draw, in its own target
      program.set(projection);
      Framebuffer::clear(static_cast<int>(job.outputs.size()));
      draw_objects(job, mesh, program);
    } else {  // one draw per output, the job's uniforms and then the output's
      for (std::size_t k = 0; k < job.outputs.size(); ++k) {
        fb.draw_only(static_cast<int>(k));
        Framebuffer::clear(1);
        gl.UseProgram(program.id());
        for (const Uniform& u : job.uniforms) program.set(u);
        for (const Uniform& u : job.output_uniforms[k]) program.set(u);
        program.set(projection);
        draw_objects(job, mesh, program);
      }
      fb.draw_all();
    }
    if (coverage) coverage_pass(job, mesh, fb, *coverage, projection);
    fb.draw_all();
  });
}

void apply_fixed_term(const FixedTerm& term) {
  gl.LightModelfv(GL_LIGHT_MODEL_AMBIENT, term.light_model_ambient.data());
  for (int i = 0; i < 8; ++i) gl.Disable(GL_LIGHT0 + i);
  for (std::size_t i = 0; i < term.lights.size(); ++i) {
    const GLenum light = GL_LIGHT0 + static_cast<GLenum>(i);
    const FixedLight& l = term.lights[i];
    gl.Enable(light);
    // The modelview is the identity: positions and directions are taken as given (eye space).
    gl.Lightfv(light, GL_POSITION, l.position.data());
    gl.Lightfv(light, GL_AMBIENT, l.ambient.data());
    gl.Lightfv(light, GL_DIFFUSE, l.diffuse.data());
    gl.Lightfv(light, GL_SPECULAR, l.specular.data());
    gl.Lightfv(light, GL_SPOT_DIRECTION, l.spot_direction.data());
    gl.Lightf(light, GL_SPOT_CUTOFF, l.spot_cutoff);
    gl.Lightf(light, GL_SPOT_EXPONENT, l.spot_exponent);
    gl.Lightf(light, GL_CONSTANT_ATTENUATION, l.attenuation[0]);
    gl.Lightf(light, GL_LINEAR_ATTENUATION, l.attenuation[1]);
    gl.Lightf(light, GL_QUADRATIC_ATTENUATION, l.attenuation[2]);
  }
}

void apply_fixed_material(const FixedMaterial& m) {
  gl.Materialfv(GL_FRONT_AND_BACK, GL_AMBIENT, m.ambient.data());
  gl.Materialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, m.diffuse.data());
  gl.Materialfv(GL_FRONT_AND_BACK, GL_SPECULAR, m.specular.data());
  gl.Materialfv(GL_FRONT_AND_BACK, GL_EMISSION, m.emission.data());
  gl.Materialf(GL_FRONT_AND_BACK, GL_SHININESS, m.shininess);
}

// The GL 1.x lighting equation, per vertex: one render per output (each term alone,
// the others zeroed by the job), every pass.
void draw_fixed(const Job& job, const UploadedMesh& mesh, const Framebuffer& fb, std::vector<double>& sum,
                DrawTimes& times) {
  gl.ShadeModel(GL_SMOOTH);
  gl.Enable(GL_LIGHTING);
  gl.Enable(GL_NORMALIZE);
  // V towards the eye, not (0, 0, 1), unless the scene adopts the viewer at infinity.
  gl.LightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, job.local_viewer ? GL_TRUE : GL_FALSE);
  // adsx's normals already face the eye, or are the outward ones of a one-sided scene.
  gl.LightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_FALSE);
  gl.LightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SINGLE_COLOR);
  const float identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  gl.MatrixMode(GL_MODELVIEW);
  gl.LoadMatrixf(identity);
  check_gl("setting the fixed-function state");
  run_passes(job, sum, times, [&](const Pass& pass) {
    gl.MatrixMode(GL_PROJECTION);
    gl.LoadMatrixf(pass.proj_matrix.data());
    gl.MatrixMode(GL_MODELVIEW);
    for (std::size_t k = 0; k < job.outputs.size(); ++k) {
      fb.draw_only(static_cast<int>(k));
      Framebuffer::clear(1);
      apply_fixed_term(job.fixed_terms[k]);
      for (std::size_t i = 0; i < job.objects.size(); ++i) {
        apply_fixed_material(job.fixed_terms[k].materials[i]);
        gl.DrawArrays(GL_TRIANGLES, mesh.ranges[i].first, mesh.ranges[i].second);
      }
    }
  });
}

}  // namespace

std::vector<float> draw_job(const Job& job, const std::vector<MeshGroup>& mesh, DrawTimes& times) {
  Clock::time_point t = Clock::now();
  set_state(job);
  const Framebuffer fb(job.width, job.height, static_cast<int>(job.outputs.size()));
  UploadedMesh uploaded;
  upload(job, mesh, uploaded);
  times.upload += since(t);
  std::vector<double> sum(job.outputs.size() * static_cast<std::size_t>(job.width) * job.height * 4, 0.0);
  if (job.fixed_function) draw_fixed(job, uploaded, fb, sum, times);
  else draw_programmable(job, uploaded, fb, sum, times);
  // The average, rounded to float once.
  std::vector<float> average(sum.size());
  const double passes = static_cast<double>(job.passes.size());
  for (std::size_t i = 0; i < sum.size(); ++i) average[i] = static_cast<float>(sum[i] / passes);
  return average;
}

}  // namespace adsx_gl
