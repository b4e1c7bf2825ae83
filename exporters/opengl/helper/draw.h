#pragma once
// Drawing one job into float targets and averaging its passes (job.h). Conventions:
// - One framebuffer of RGBA32F colour targets (one per output) and a DEPTH_COMPONENT32F
//   depth buffer; no multisampling: each pass is one sample per pixel at the pixel
//   centre, the projection shifted by the sample's offset.
// - Depth is reversed (1 at the near plane, 0 at infinity, GL_GREATER) with
//   glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE): float depth keeps ~2^-24 relative
//   precision at every distance.
// - Colour clamping is off everywhere (read-back; vertex and fragment colours in the
//   compatibility profile): values above 1 survive.
// - Read-back rows come bottom first (GL's order); the caller flips them.
// - Shader compile or link errors and GL errors throw DrawError with one line.

#include "job.h"

#include <stdexcept>
#include <vector>

namespace adsx_gl {

struct DrawError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A shader that does not compile or link: "<file>:<line>:<column>: <the log's message>".
struct ShaderError : DrawError {
  using DrawError::DrawError;
};

struct DrawTimes {
  double compile = 0.0, upload = 0.0, draw = 0.0, readback = 0.0;  // seconds
};

// The average over the job's passes of every target: outputs × height × width × RGBA.
std::vector<float> draw_job(const Job& job, const std::vector<MeshGroup>& mesh, DrawTimes& times);

}  // namespace adsx_gl
