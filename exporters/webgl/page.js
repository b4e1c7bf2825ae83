// adsx webgl page (docs/exporters.md, "WebGL"): draws each job of the JSON in
// <script id="adsx-jobs"> with WebGL 2, then hands every result back at once as one
// download, "adsx-results.bin" (adsx's browser runs with downloads allowed into its work
// folder, exporters/webgl/runner.h): the bytes of `results` below. Everything is drawn
// synchronously while the page loads; a user's page is called once it has loaded.
"use strict";
(function () {
  // "ADSX", the number of results (u32, little-endian), the renderer line, then per
  // result its status JSON ({"outcome", "message", "seconds"}) and, when ok, the float32
  // average of its passes (4 targets × rows, bottom row first, × width × RGBA), packed
  // (pack, below); each string and block led by its length in bytes (u32).
  const results = [];
  const write = (i, status, data) => {
    results[i] = { status: new TextEncoder().encode(JSON.stringify(status)), data: data || new Uint8Array(0) };
  };
  const deliver = (renderer) => {
    const u32 = (n) => {
      const b = new Uint8Array(4);
      new DataView(b.buffer).setUint32(0, n, true);
      return b;
    };
    const line = new TextEncoder().encode(renderer);
    const parts = [new TextEncoder().encode("ADSX"), u32(results.length), u32(line.length), line];
    for (const r of results) parts.push(u32(r.status.length), r.status, u32(r.data.length), r.data);
    const a = document.createElement("a");
    a.href = URL.createObjectURL(new Blob(parts, { type: "application/octet-stream" }));
    a.download = "adsx-results.bin";
    document.body.appendChild(a);
    a.click();
  };
  class Failure extends Error {
    constructor(outcome, message) {
      super(message);
      this.outcome = outcome;
    }
  }

  // The mesh (page.h, mesh_json): per group, its triangles' corners in order, each
  // corner's position and normal (x, y, z).
  // A plain loop: Uint8Array.from(text, callback) calls back once per byte, ~10x slower.
  const bytesOf = (b64) => {
    const text = atob(b64), bytes = new Uint8Array(text.length);
    for (let i = 0; i < text.length; ++i) bytes[i] = text.charCodeAt(i);
    return bytes.buffer;
  };
  const readMesh = (mesh) => {
    const v = new Float32Array(bytesOf(mesh.positions)), vn = new Float32Array(bytesOf(mesh.normals));
    const groups = {};
    for (const [name, b64] of Object.entries(mesh.groups)) {
      const corners = new Uint32Array(bytesOf(b64));
      const positions = new Float32Array(3 * corners.length), normals = new Float32Array(3 * corners.length);
      for (let k = 0; k < corners.length; ++k) {
        const at = corners[k];
        for (let c = 0; c < 3; ++c) {
          positions[3 * k + c] = v[3 * at + c];
          normals[3 * k + c] = vn[3 * at + c];
        }
      }
      groups[name] = { positions, normals };
    }
    return groups;
  };

  // The four targets of `pixels` pixels, packed without loss: a mask of one bit per pixel
  // (row by row, bit k of byte k/8 for pixel k), set where any of its 16 values is not
  // 0, then for each set pixel its 16 floats (combined, ambient, diffuse, specular RGBA).
  // The background is most of an image.
  const pack = (targets, pixels) => {
    const plane = pixels * 4, mask = new Uint8Array(Math.ceil(pixels / 8));
    let count = 0;
    for (let p = 0; p < pixels; ++p) {
      let any = false;
      for (let k = 0; k < 4 && !any; ++k)
        for (let c = 0; c < 4; ++c) any = any || targets[k * plane + 4 * p + c] !== 0 || Object.is(targets[k * plane + 4 * p + c], -0);
      if (any) {
        mask[p >> 3] |= 1 << (p & 7);
        ++count;
      }
    }
    const bytes = new Uint8Array(mask.length + 64 * count);
    bytes.set(mask);
    const out = new DataView(bytes.buffer);
    let at = mask.length;
    for (let p = 0; p < pixels; ++p) {
      if (!(mask[p >> 3] & (1 << (p & 7)))) continue;
      for (let k = 0; k < 4; ++k)
        for (let c = 0; c < 4; ++c, at += 4) out.setFloat32(at, targets[k * plane + 4 * p + c], true);
    }
    return bytes;
  };

  const compile = (gl, type, source, what) => {
    const s = gl.createShader(type);
    gl.shaderSource(s, source);
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS))
      throw new Failure("invalid input", what + " shader does not compile: " + (gl.getShaderInfoLog(s) || "").trim());
    return s;
  };
  const link = (gl, vertex, fragment) => {
    const p = gl.createProgram();
    gl.attachShader(p, compile(gl, gl.VERTEX_SHADER, vertex, "the vertex"));
    gl.attachShader(p, compile(gl, gl.FRAGMENT_SHADER, fragment, "the fragment"));
    // The desktop textbook's names and the WebGL textbook's (textbook.h), both editions.
    for (const name of ["vertPos", "aPosition", "vPosition"]) gl.bindAttribLocation(p, 0, name);
    for (const name of ["vertNormal", "aNormal", "vNormal"]) gl.bindAttribLocation(p, 1, name);
    gl.linkProgram(p);
    if (!gl.getProgramParameter(p, gl.LINK_STATUS))
      throw new Failure("invalid input", "the program does not link: " + (gl.getProgramInfoLog(p) || "").trim());
    return p;
  };
  // One program per pair of sources for the whole page: SwiftShader's JIT compiles a
  // program at its first draw (~0.1 s), and scenes of one effect set share their
  // shaders. A program used before has every uniform set back to 0 first, the value a
  // new one starts with, so no job sees another's.
  const cache = new Map();
  const zeroUniforms = (gl, p) => {
    // Per type: the setter and the values per element. Samplers and ints take uniform1iv.
    const setters = {
      [gl.FLOAT]: ["uniform1fv", 1], [gl.FLOAT_VEC2]: ["uniform2fv", 2], [gl.FLOAT_VEC3]: ["uniform3fv", 3],
      [gl.FLOAT_VEC4]: ["uniform4fv", 4], [gl.INT_VEC2]: ["uniform2iv", 2], [gl.BOOL_VEC2]: ["uniform2iv", 2],
      [gl.INT_VEC3]: ["uniform3iv", 3], [gl.BOOL_VEC3]: ["uniform3iv", 3], [gl.INT_VEC4]: ["uniform4iv", 4],
      [gl.BOOL_VEC4]: ["uniform4iv", 4], [gl.UNSIGNED_INT]: ["uniform1uiv", 1], [gl.UNSIGNED_INT_VEC2]: ["uniform2uiv", 2],
      [gl.UNSIGNED_INT_VEC3]: ["uniform3uiv", 3], [gl.UNSIGNED_INT_VEC4]: ["uniform4uiv", 4],
      [gl.FLOAT_MAT2]: ["uniformMatrix2fv", 4], [gl.FLOAT_MAT3]: ["uniformMatrix3fv", 9], [gl.FLOAT_MAT4]: ["uniformMatrix4fv", 16],
      [gl.FLOAT_MAT2x3]: ["uniformMatrix2x3fv", 6], [gl.FLOAT_MAT2x4]: ["uniformMatrix2x4fv", 8],
      [gl.FLOAT_MAT3x2]: ["uniformMatrix3x2fv", 6], [gl.FLOAT_MAT3x4]: ["uniformMatrix3x4fv", 12],
      [gl.FLOAT_MAT4x2]: ["uniformMatrix4x2fv", 8], [gl.FLOAT_MAT4x3]: ["uniformMatrix4x3fv", 12],
    };
    for (let i = 0; i < gl.getProgramParameter(p, gl.ACTIVE_UNIFORMS); ++i) {
      const u = gl.getActiveUniform(p, i);
      const at = gl.getUniformLocation(p, u.name);
      if (at === null) continue;  // in a uniform block: adsx sets none
      const [setter, n] = setters[u.type] || ["uniform1iv", 1];
      const values = setter.includes("uiv") ? new Uint32Array(n * u.size)
                   : setter.endsWith("iv") ? new Int32Array(n * u.size) : new Float32Array(n * u.size);
      if (setter.startsWith("uniformMatrix")) gl[setter](at, false, values);
      else gl[setter](at, values);
    }
  };
  const linked = (gl, vertex, fragment) => {
    const key = vertex + "\u0000" + fragment;
    let p = cache.get(key);
    if (p) {
      gl.useProgram(p);
      zeroUniforms(gl, p);
    } else {
      p = link(gl, vertex, fragment);
      cache.set(key, p);
    }
    return p;
  };
  // A uniform the program does not use is skipped, as glUniform* on location -1 does.
  const setUniform = (gl, program, u) => {
    const at = gl.getUniformLocation(program, u.name);
    if (at === null) return;
    const v = u.value;
    switch (u.type) {
      case "int": gl.uniform1i(at, v[0]); break;
      case "float": gl.uniform1f(at, v[0]); break;
      case "vec2": gl.uniform2fv(at, v); break;
      case "vec3": gl.uniform3fv(at, v); break;
      case "vec4": gl.uniform4fv(at, v); break;
      case "mat3": gl.uniformMatrix3fv(at, false, v); break;
      case "mat4": gl.uniformMatrix4fv(at, false, v); break;
      default: throw new Failure("bad output", "uniform " + u.name + ": unknown type " + u.type);
    }
  };

  const coverageVertex = `#version 300 es
layout(location = 0) in vec3 vertPos;
uniform mat4 mv_matrix;
uniform mat4 proj_matrix;
void main() { gl_Position = proj_matrix * mv_matrix * vec4(vertPos, 1.0); }
`;
  const coverageFragment = `#version 300 es
precision highp float;
layout(location = 0) out vec4 coverage;
void main() { coverage = vec4(0.0, 0.0, 0.0, 1.0); }
`;

  const context = () => {
    const canvas = document.createElement("canvas");
    const gl = canvas.getContext("webgl2", { antialias: false, depth: false, preserveDrawingBuffer: false });
    if (!gl) throw new Failure("renderer missing", "the browser refused a WebGL 2 context");
    for (const name of ["EXT_color_buffer_float", "EXT_clip_control"])
      if (!gl.getExtension(name)) throw new Failure("renderer missing", "WebGL 2 without " + name);
    return gl;
  };

  // 4 RGBA32F targets and a float depth buffer, reversed (cleared to 0, GREATER, [0, 1]
  // clip): one framebuffer with all four, and one per target holding it alone at
  // attachment 0, where a user's single output (location 0) can reach it (WebGL's
  // drawBuffers maps location i to attachment i only).
  // Kept per size for the whole page: every pass clears what it draws into, and new
  // float targets per job cost the GPU process their memory's page faults again.
  const framebuffers = new Map();
  const framebuffer = (gl, job) => {
    const key = job.width + "x" + job.height;
    if (!framebuffers.has(key)) framebuffers.set(key, makeFramebuffers(gl, job));
    const clip = gl.getExtension("EXT_clip_control");
    clip.clipControlEXT(clip.LOWER_LEFT_EXT, clip.ZERO_TO_ONE_EXT);
    gl.viewport(0, 0, job.width, job.height);
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.GREATER);
    gl.disable(gl.CULL_FACE);
    gl.disable(gl.DITHER);
    return framebuffers.get(key);
  };
  const makeFramebuffers = (gl, job) => {
    const storage = (format) => {
      const r = gl.createRenderbuffer();
      gl.bindRenderbuffer(gl.RENDERBUFFER, r);
      gl.renderbufferStorage(gl.RENDERBUFFER, format, job.width, job.height);
      return r;
    };
    const colours = [0, 1, 2, 3].map(() => storage(gl.RGBA32F)), depth = storage(gl.DEPTH_COMPONENT32F);
    const make = (targets) => {
      const fb = gl.createFramebuffer();
      gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
      targets.forEach((r, k) => gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0 + k, gl.RENDERBUFFER, r));
      gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.RENDERBUFFER, depth);
      if (gl.checkFramebufferStatus(gl.FRAMEBUFFER) !== gl.FRAMEBUFFER_COMPLETE)
        throw new Failure("renderer missing", "the float framebuffer (RGBA32F targets) is incomplete");
      return fb;
    };
    const single = colours.map((r) => make([r]));
    const all = make(colours);
    const buffers = [0, 1, 2, 3].map((k) => gl.COLOR_ATTACHMENT0 + k);
    return { all, single, buffers };
  };

  // Attributes: 0 position, 1 normal (the textbook's), and for adsx's own programs
  // (shaders.h) 2–4 the positions and 5–7 the normals of the vertex's whole triangle.
  // A job's vertex data is uploaded once for every job that draws the same groups of the
  // same mesh (vertexKey), and deleted after the last of them (vertexUses, counted
  // before the first job).
  const vertexKey = (job) => job.mesh + "|" + job.objects.map((o) => o.group).join(",") + "|" + !!job.triangle_attributes;
  const vertexData = new Map(), vertexUses = new Map();
  const upload = (gl, job, meshes) => {
    const key = vertexKey(job);
    let vertices = vertexData.get(key);
    if (!vertices) vertexData.set(key, (vertices = uploadVertices(gl, job, meshes)));
    gl.bindVertexArray(vertices.vao);
    const release = () => {
      vertexUses.set(key, (vertexUses.get(key) || 1) - 1);
      if (vertexUses.get(key) > 0) return;
      gl.bindVertexArray(null);
      gl.deleteVertexArray(vertices.vao);
      vertices.buffers.forEach((b) => gl.deleteBuffer(b));
      vertexData.delete(key);
    };
    return { ranges: vertices.ranges, release };
  };
  const uploadVertices = (gl, job, meshes) => {
    const groups = meshes(job.mesh);
    const chosen = job.objects.map((o) => {
      if (!groups[o.group]) throw new Failure("bad output", "the mesh has no group " + o.group);
      return groups[o.group];
    });
    const total = chosen.reduce((n, g) => n + g.positions.length, 0);
    const positions = new Float32Array(total), normals = new Float32Array(total), ranges = [];
    let at = 0;
    for (const g of chosen) {
      ranges.push([at / 3, g.positions.length / 3]);
      positions.set(g.positions, at);
      normals.set(g.normals, at);
      at += g.positions.length;
    }
    const count = positions.length / 3;
    const triangle = (data, corner) => {
      const out = new Float32Array(data.length);
      for (let v = 0; v < count; ++v) {
        const first = v - (v % 3) + corner;
        for (let c = 0; c < 3; ++c) out[3 * v + c] = data[3 * first + c];
      }
      return out;
    };
    // Normals as (x, y, z, 0): a vec4 aNormal gets w = 0, a vec3 ignores it.
    const normals4 = new Float32Array(4 * count);
    for (let v = 0; v < count; ++v) for (let c = 0; c < 3; ++c) normals4[4 * v + c] = normals[3 * v + c];
    const attributes = [positions, normals4];
    if (job.triangle_attributes) {
      for (let corner = 0; corner < 3; ++corner) attributes.push(triangle(positions, corner));
      for (let corner = 0; corner < 3; ++corner) attributes.push(triangle(normals, corner));
    }
    const vao = gl.createVertexArray(), buffers = [];
    gl.bindVertexArray(vao);
    attributes.forEach((data, k) => {
      buffers.push(gl.createBuffer());
      gl.bindBuffer(gl.ARRAY_BUFFER, buffers[k]);
      gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
      gl.vertexAttribPointer(k, k === 1 ? 4 : 3, gl.FLOAT, false, 0, 0);
      gl.enableVertexAttribArray(k);
    });
    return { vao, buffers, ranges };
  };

  // Each object's uniforms, then `extra` (an output's zeroed terms) over them.
  const drawObjects = (gl, job, program, ranges, extra = []) => {
    job.objects.forEach((o, i) => {
      for (const u of (o.uniforms || []).concat(extra)) setUniform(gl, program, u);
      gl.drawArrays(gl.TRIANGLES, ranges[i][0], ranges[i][1]);
    });
  };

  // One pass: every output into its target (one draw, or one per output with its
  // uniforms), then adsx's coverage into target 0's A when the job asks for it.
  const drawPass = (gl, job, programs, ranges, fbs, projection) => {
    const zero = new Float32Array(4);
    const { program, coverage } = programs;
    gl.useProgram(program);
    if (!job.output_uniforms) {
      gl.bindFramebuffer(gl.FRAMEBUFFER, fbs.all);
      gl.drawBuffers(fbs.buffers);
      setUniform(gl, program, projection);
      for (let k = 0; k < 4; ++k) gl.clearBufferfv(gl.COLOR, k, zero);
      gl.clearBufferfv(gl.DEPTH, 0, zero);
      drawObjects(gl, job, program, ranges);
    } else {
      job.output_uniforms.forEach((extra, k) => {
        gl.bindFramebuffer(gl.FRAMEBUFFER, fbs.single[k]);
        gl.drawBuffers([gl.COLOR_ATTACHMENT0]);
        gl.clearBufferfv(gl.COLOR, 0, zero);
        gl.clearBufferfv(gl.DEPTH, 0, zero);
        for (const u of job.uniforms.concat(extra)) setUniform(gl, program, u);
        setUniform(gl, program, projection);
        drawObjects(gl, job, program, ranges, extra);
      });
    }
    if (coverage) {
      gl.bindFramebuffer(gl.FRAMEBUFFER, fbs.single[0]);
      gl.drawBuffers([gl.COLOR_ATTACHMENT0]);
      gl.colorMask(false, false, false, true);
      gl.clearBufferfv(gl.COLOR, 0, zero);
      gl.disable(gl.DEPTH_TEST);
      gl.useProgram(coverage);
      setUniform(gl, coverage, { name: "proj_matrix", type: "mat4", value: projection.value });
      drawObjects(gl, job, coverage, ranges);
      gl.enable(gl.DEPTH_TEST);
      gl.colorMask(true, true, true, true);
    }
    gl.bindFramebuffer(gl.FRAMEBUFFER, fbs.all);
  };

  // The read-back arrays, kept per name and length (pack copies what it keeps): fresh
  // ones per job cost their pages' faults again. `zeroed` ones are cleared for reuse;
  // the others are overwritten whole (readPixels, the average).
  const scratchArrays = new Map();
  const scratchArray = (Type, name, length, zeroed = false) => {
    const key = name + length;
    let a = scratchArrays.get(key);
    if (!a) scratchArrays.set(key, (a = new Type(length)));
    else if (zeroed) a.fill(0);
    return a;
  };

  const render = (gl, job, meshes) => {
    // Negative controls (tests only): a script error, a page that never finishes.
    if (job.fault === "page_exception") adsxNoSuchFunction();
    if (job.fault === "hang") for (;;);
    const seconds = {};
    let t = performance.now();
    const fbs = framebuffer(gl, job);
    const { ranges, release } = upload(gl, job, meshes);
    const programs = { program: linked(gl, job.vertex, job.fragment) };
    if (job.coverage_pass) programs.coverage = linked(gl, coverageVertex, coverageFragment);
    gl.useProgram(programs.program);
    job.uniforms.push({ name: "viewport", type: "vec2", value: [job.width, job.height] });
    for (const u of job.uniforms) setUniform(gl, programs.program, u);
    seconds.compile = (performance.now() - t) / 1000;
    // One pass is read straight into the result; more are summed in double, the
    // average rounded to float once (the same bits either way for one pass).
    const plane = job.width * job.height * 4, passes = job.passes.length;
    const average = scratchArray(Float32Array, "average", 4 * plane);
    const sum = passes > 1 ? scratchArray(Float64Array, "sum", 4 * plane, true) : null;
    const scratch = sum ? scratchArray(Float32Array, "scratch", plane) : null;
    let draw = 0, readback = 0;
    for (const pass of job.passes) {
      t = performance.now();
      const projection = { name: job.projection_uniform || "proj_matrix", type: "mat4", value: pass.proj_matrix };
      drawPass(gl, job, programs, ranges, fbs, projection);
      gl.finish();
      draw += performance.now() - t;
      t = performance.now();
      for (let k = 0; k < 4; ++k) {
        gl.readBuffer(gl.COLOR_ATTACHMENT0 + k);
        if (!sum) {
          gl.readPixels(0, 0, job.width, job.height, gl.RGBA, gl.FLOAT, average, k * plane);
          continue;
        }
        gl.readPixels(0, 0, job.width, job.height, gl.RGBA, gl.FLOAT, scratch);
        for (let i = 0; i < plane; ++i) sum[k * plane + i] += scratch[i];
      }
      readback += performance.now() - t;
    }
    release();
    const error = gl.getError();
    if (error !== gl.NO_ERROR) throw new Failure("crash", "WebGL error 0x" + error.toString(16));
    seconds.draw = draw / 1000;
    seconds.readback = readback / 1000;
    if (sum) for (let i = 0; i < sum.length; ++i) average[i] = sum[i] / passes;
    t = performance.now();
    const packed = pack(average, job.width * job.height);
    seconds.pack = (performance.now() - t) / 1000;
    return { packed, seconds };
  };

  // A user's page (docs/own-renderer.md, "Your own page"): window.adsxRender(scene, mesh)
  // gives a promise of width × height × RGBA floats, rows bottom first (readPixels'
  // order); adsx calls it once per scene and term, after the page has loaded.
  const failed = (e) =>
    e instanceof Failure ? { outcome: e.outcome, message: e.message }
                         : { outcome: "crash", message: "page exception: " + (e && e.message ? e.message : String(e)) };
  const runUserPage = async (calls) => {
    for (let i = 0; i < calls.length; ++i) {
      const { scene, mesh } = calls[i];
      try {
        if (typeof window.adsxRender !== "function")
          throw new Failure("invalid input", "the page defines no window.adsxRender(scene, mesh)");
        const groups = readMesh(mesh);
        const objects = scene.objects.map((o, k) => ({
          positions: groups["object" + k].positions,
          normals: groups["object" + k].normals,
        }));
        const t = performance.now();
        const pixels = await window.adsxRender(scene, { objects });
        const w = scene.image.width, h = scene.image.height;
        if (!(pixels instanceof Float32Array) || pixels.length !== w * h * 4)
          throw new Failure("bad output", "adsxRender gave " + (pixels ? pixels.length : pixels) + " values, expected a Float32Array of " + w * h * 4);
        const targets = new Float32Array(16 * w * h);
        targets.set(pixels);
        write(i, { outcome: "ok", message: "", seconds: { render: (performance.now() - t) / 1000 } }, pack(targets, w * h));
      } catch (e) {
        write(i, failed(e));
      }
    }
  };

  const data = JSON.parse(document.getElementById("adsx-jobs").textContent);
  document.getElementById("adsx-jobs").remove();
  let gl = null, refused = null, renderer = "";
  if (data.user_page) {
    window.addEventListener("load", () => runUserPage(data.calls).then(() => deliver(navigator.userAgent)));
    return;
  }
  try {
    gl = context();
    const info = gl.getExtension("WEBGL_debug_renderer_info");
    renderer = (info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER)) + "; " +
               gl.getParameter(gl.VERSION) + "; " + navigator.userAgent;
  } catch (e) {
    refused = e;
  }
  // Each mesh decoded once, when a job first needs it (page.h: jobs share meshes).
  const decoded = [];
  const meshes = (k) => {
    if (!data.meshes[k]) throw new Failure("bad output", "the page has no mesh " + k);
    return decoded[k] || (decoded[k] = readMesh(data.meshes[k]));
  };
  for (const job of data.jobs) vertexUses.set(vertexKey(job), (vertexUses.get(vertexKey(job)) || 0) + 1);
  data.jobs.forEach((job, i) => {
    if (refused) return write(i, { outcome: refused.outcome, message: refused.message });
    try {
      const { packed, seconds } = render(gl, job, meshes);
      write(i, { outcome: "ok", message: "", seconds }, packed);
    } catch (e) {
      write(i, failed(e));
    }
  });
  deliver(renderer);
})();
