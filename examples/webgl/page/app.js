// A raw WebGL 2 app: per-pixel Phong or Blinn-Phong, positional and directional lights,
// in world space. adsx calls window.adsxRender(scene, mesh) with an adsx scene (its
// JSON) and the mesh it compares with (mesh.objects[k].positions and .normals: world-
// space triangles, 3 floats per vertex) and takes back a promise of width x height x
// RGBA floats, rows bottom first, as readPixels gives them.
"use strict";

const vertexSource = `#version 300 es
in vec3 aPosition;
in vec3 aNormal;
uniform mat4 viewProjection;
out vec3 worldPos, worldNormal;
void main() {
  worldPos = aPosition;
  worldNormal = aNormal;
  gl_Position = viewProjection * vec4(aPosition, 1.0);
}`;

// ungated.html plants a mistake: window.plantedMistake = "specular-not-gated" lets the
// highlight through where N.L <= 0.
const fragmentSource = (lights) => `#version 300 es
precision highp float;
${window.plantedMistake === "specular-not-gated" ? "" : "#define GATED"}
in vec3 worldPos, worldNormal;
uniform vec3 eye, ambientLight, lightPos[${lights}], lightDiffuse[${lights}], lightSpecular[${lights}];
uniform int lightDirectional[${lights}];
uniform vec3 matAmbient, matDiffuse, matSpecular;
uniform float shininess;
uniform bool blinn;
out vec4 colour;
void main() {
  vec3 N = normalize(worldNormal), V = normalize(eye - worldPos);
  if (dot(N, V) < 0.0) N = -N;  // both faces lit
  vec3 c = ambientLight * matAmbient;
  for (int i = 0; i < ${lights}; ++i) {
    vec3 L = lightDirectional[i] == 1 ? normalize(-lightPos[i]) : normalize(lightPos[i] - worldPos);
    float nl = dot(N, L);
#ifdef GATED
    if (nl <= 0.0) continue;
#endif
    float s = blinn ? max(dot(N, normalize(L + V)), 0.0) : max(dot(reflect(-L, N), V), 0.0);
    c += max(nl, 0.0) * lightDiffuse[i] * matDiffuse + pow(s, shininess) * lightSpecular[i] * matSpecular;
  }
  colour = vec4(c, 1.0);
}`;

function lookAtPerspective(camera, aspect) {
  const sub = (a, b) => a.map((x, i) => x - b[i]);
  const norm = (a) => { const l = Math.hypot(...a); return a.map((x) => x / l); };
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const f = norm(sub(camera.target, camera.eye)), r = norm(cross(f, camera.up)), u = cross(r, f);
  const t = 1 / Math.tan((camera.fov_y_deg * Math.PI) / 360), near = 0.01, far = 1000;
  const view = [r, u, f.map((x) => -x)];
  const m = new Float32Array(16);  // column-major projection x view
  const p = [[t / aspect, 0, 0, 0], [0, t, 0, 0], [0, 0, -(far + near) / (far - near), -2 * far * near / (far - near)], [0, 0, -1, 0]];
  const v = [[...view[0], -dot(view[0], camera.eye)], [...view[1], -dot(view[1], camera.eye)], [...view[2], -dot(view[2], camera.eye)], [0, 0, 0, 1]];
  for (let row = 0; row < 4; ++row)
    for (let col = 0; col < 4; ++col) {
      let s = 0;
      for (let k = 0; k < 4; ++k) s += p[row][k] * v[k][col];
      m[col * 4 + row] = s;
    }
  return m;
}

function compile(gl, type, source) {
  const s = gl.createShader(type);
  gl.shaderSource(s, source);
  gl.compileShader(s);
  if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s));
  return s;
}

window.adsxRender = async function (scene, mesh) {
  const w = scene.image.width, h = scene.image.height, lights = Math.max(scene.lights.length, 1);
  const gl = document.createElement("canvas").getContext("webgl2");
  if (!gl || !gl.getExtension("EXT_color_buffer_float")) throw new Error("no WebGL 2 with float targets");
  const program = gl.createProgram();
  gl.attachShader(program, compile(gl, gl.VERTEX_SHADER, vertexSource));
  gl.attachShader(program, compile(gl, gl.FRAGMENT_SHADER, fragmentSource(lights)));
  gl.bindAttribLocation(program, 0, "aPosition");
  gl.bindAttribLocation(program, 1, "aNormal");
  gl.linkProgram(program);
  gl.useProgram(program);
  const at = (name) => gl.getUniformLocation(program, name);
  const fb = gl.createFramebuffer();
  gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
  for (const [format, attachment] of [[gl.RGBA32F, gl.COLOR_ATTACHMENT0], [gl.DEPTH_COMPONENT32F, gl.DEPTH_ATTACHMENT]]) {
    const rb = gl.createRenderbuffer();
    gl.bindRenderbuffer(gl.RENDERBUFFER, rb);
    gl.renderbufferStorage(gl.RENDERBUFFER, format, w, h);
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, attachment, gl.RENDERBUFFER, rb);
  }
  gl.viewport(0, 0, w, h);
  gl.enable(gl.DEPTH_TEST);
  gl.clearColor(0, 0, 0, 0);
  gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
  gl.uniformMatrix4fv(at("viewProjection"), false, lookAtPerspective(scene.camera, w / h));
  gl.uniform3fv(at("eye"), scene.camera.eye);
  const ambient = scene.global_ambient.slice();
  scene.lights.forEach((l, i) => {
    l.ambient.forEach((x, k) => (ambient[k] += x));
    const directional = l.type === "directional";
    gl.uniform3fv(at(`lightPos[${i}]`), directional ? l.direction : l.position);
    gl.uniform1i(at(`lightDirectional[${i}]`), directional ? 1 : 0);
    gl.uniform3fv(at(`lightDiffuse[${i}]`), l.diffuse);
    gl.uniform3fv(at(`lightSpecular[${i}]`), l.specular);
  });
  gl.uniform3fv(at("ambientLight"), ambient);
  gl.uniform1i(at("blinn"), scene.shading.specular === "blinn-phong" ? 1 : 0);
  scene.objects.forEach((o, k) => {
    const m = scene.materials[o.material];
    gl.uniform3fv(at("matAmbient"), m.ambient);
    gl.uniform3fv(at("matDiffuse"), m.diffuse);
    gl.uniform3fv(at("matSpecular"), m.specular);
    gl.uniform1f(at("shininess"), m.shininess);
    [mesh.objects[k].positions, mesh.objects[k].normals].forEach((data, a) => {
      gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
      gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
      gl.vertexAttribPointer(a, 3, gl.FLOAT, false, 0, 0);
      gl.enableVertexAttribArray(a);
    });
    gl.drawArrays(gl.TRIANGLES, 0, mesh.objects[k].positions.length / 3);
  });
  const pixels = new Float32Array(w * h * 4);
  gl.readPixels(0, 0, w, h, gl.RGBA, gl.FLOAT, pixels);
  gl.getExtension("WEBGL_lose_context").loseContext();  // one context per call: free it
  return pixels;
};
