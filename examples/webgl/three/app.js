// An adsx scene drawn by three.js with MeshPhongMaterial, the lights set to match the
// textbook as closely as three.js allows (docs/exporters.md, "three.js, measured"):
// - no colour management, no tone mapping, a float render target: linear values back;
// - a point light (or a directional one) without decay, intensity pi: three's Lambert is
//   colour / pi, so N.L x light x diffuse comes out as the textbook's;
// - one colour per three.js light, where the textbook has a diffuse and a specular one:
//   the light's colour is its diffuse colour (its specular when the diffuse is zero), and
//   a zero light specular (or diffuse) zeroes the material's;
// - the ambient light, intensity pi, is global_ambient + the lights' ambient; three.js
//   multiplies it by the material's diffuse colour (it has no ambient colour);
// - DoubleSide: a back face is lit with its normal turned, as the model does.
// What three.js then computes is its own: a normalised Blinn-Phong with Schlick Fresnel,
// multiplied by N.L. adsx is not tuned to it.
import * as THREE from "./node_modules/three/build/three.module.js";

THREE.ColorManagement.enabled = false;

const colour = (c) => new THREE.Color(c[0], c[1], c[2]);
const isZero = (c) => c[0] === 0 && c[1] === 0 && c[2] === 0;

function sceneLights(scene, lights) {
  const ambient = scene.global_ambient.slice();
  for (const l of lights) l.ambient.forEach((x, k) => (ambient[k] += x));
  const out = [new THREE.AmbientLight(colour(ambient), Math.PI)];
  for (const l of lights) {
    const c = isZero(l.diffuse) ? l.specular : l.diffuse;
    if (l.type === "directional") {
      const d = new THREE.DirectionalLight(colour(c), Math.PI);
      d.position.set(-l.direction[0], -l.direction[1], -l.direction[2]);
      out.push(d, d.target);
    } else {
      const p = new THREE.PointLight(colour(c), Math.PI, 0, 0);  // no distance cut-off, no decay
      p.position.set(...l.position);
      out.push(p);
    }
  }
  return out;
}

window.adsxRender = async function (scene, mesh) {
  const w = scene.image.width, h = scene.image.height;
  const renderer = new THREE.WebGLRenderer({ antialias: false });
  renderer.outputColorSpace = THREE.LinearSRGBColorSpace;
  renderer.toneMapping = THREE.NoToneMapping;
  renderer.setClearColor(0x000000, 0);
  const target = new THREE.WebGLRenderTarget(w, h, { type: THREE.FloatType, format: THREE.RGBAFormat });
  const world = new THREE.Scene();
  for (const light of sceneLights(scene, scene.lights)) world.add(light);
  const lightDiffuseOff = scene.lights.every((l) => isZero(l.diffuse));
  const lightSpecularOff = scene.lights.every((l) => isZero(l.specular));
  scene.objects.forEach((o, k) => {
    const m = scene.materials[o.material];
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute("position", new THREE.BufferAttribute(mesh.objects[k].positions, 3));
    geometry.setAttribute("normal", new THREE.BufferAttribute(mesh.objects[k].normals, 3));
    const material = new THREE.MeshPhongMaterial({
      // Black only when the light stands for its specular colour (the specular alone).
      color: lightDiffuseOff && !lightSpecularOff ? new THREE.Color(0, 0, 0) : colour(m.diffuse),
      specular: lightSpecularOff ? new THREE.Color(0, 0, 0) : colour(m.specular),
      shininess: m.shininess,
      side: THREE.DoubleSide,
    });
    world.add(new THREE.Mesh(geometry, material));
  });
  const c = scene.camera;
  const camera = new THREE.PerspectiveCamera(c.fov_y_deg, w / h, 0.01, 1000);
  camera.position.set(...c.eye);
  camera.up.set(...c.up);
  camera.lookAt(...c.target);
  renderer.setRenderTarget(target);
  renderer.render(world, camera);
  const pixels = new Float32Array(w * h * 4);
  renderer.readRenderTargetPixels(target, 0, 0, w, h, pixels);
  renderer.dispose();
  renderer.forceContextLoss();
  return pixels;
};
