// surfnav's replay page (src/report/replay/): draws the frames Rust computed. No kinematics here: each
// link frame's pose per frame is in the data, and the page only places fixed shapes at those poses.
import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";

const data = JSON.parse(document.getElementById("surfnav-data").textContent);
const F = data.frames;
const N = F.t.length;
const J = data.robot.joints;
const T0 = F.t[0];
const T1 = F.t[N - 1];
// The world frame has z up, as the paper's figures.
THREE.Object3D.DEFAULT_UP.set(0, 0, 1);

// ---------------------------------------------------------------------------------------------------------
// Reading the data.

const vec3 = (a, i = 0) => new THREE.Vector3(a[i], a[i + 1], a[i + 2]);
const quat = (a, i = 0) => new THREE.Quaternion(a[i], a[i + 1], a[i + 2], a[i + 3]);
/** The last frame at or before t. */
function frameAt(t) {
  let lo = 0;
  let hi = N - 1;
  if (t >= F.t[hi]) return hi;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (F.t[mid] <= t + 1e-9) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}
const modeName = (code) => data.modes[code].name;
const modeColor = (code) => data.modes[code].color;
const MODE_LABEL = { approach: "approach (Φ)", surface: "surface (B)", tracking: "tracking", fault: "fault" };
const MODE_SHORT = { approach: "Φ", surface: "B", tracking: "tracking", fault: "fault" };

// ---------------------------------------------------------------------------------------------------------
// The renderer and the camera.

const canvas = document.getElementById("view");
let renderer;
try {
  renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
} catch (error) {
  const box = document.getElementById("error");
  box.hidden = false;
  box.textContent = "This page needs WebGL, which this browser did not give: " + error.message;
  throw error;
}
renderer.setPixelRatio(window.devicePixelRatio);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xf4f5f7);
const camera = new THREE.PerspectiveCamera(38, 1, 0.01, 200);
scene.add(camera);
scene.add(new THREE.HemisphereLight(0xffffff, 0x7d8490, 1.6));
const headlight = new THREE.DirectionalLight(0xffffff, 1.6);
headlight.position.set(0.3, 0.6, 1);
camera.add(headlight);
const controls = new OrbitControls(camera, canvas);
controls.enableDamping = false;

// ---------------------------------------------------------------------------------------------------------
// Shapes.

const lambert = (color, extra = {}) => new THREE.MeshLambertMaterial({ color, ...extra });
const Y = new THREE.Vector3(0, 1, 0);
/** A mesh of `geometry` whose local y axis runs from a to b (a cylinder, a capsule). */
function between(geometry, material, a, b) {
  const mesh = new THREE.Mesh(geometry, material);
  const d = new THREE.Vector3().subVectors(b, a);
  mesh.position.copy(a).addScaledVector(d, 0.5);
  mesh.quaternion.setFromUnitVectors(Y, d.clone().normalize());
  return mesh;
}
/** An ellipsoid: the unit sphere scaled by its semi-axes, turned and placed. */
function ellipsoid(shape, material, segments = [64, 48]) {
  const mesh = new THREE.Mesh(new THREE.SphereGeometry(1, ...segments), material);
  mesh.scale.fromArray(shape.semi_axes);
  mesh.quaternion.copy(quat(shape.quaternion));
  mesh.position.fromArray(shape.center);
  return mesh;
}
/** Parallels and meridians of the unit sphere, as lines (scaled with the ellipsoid they belong to). */
function grid(parallels, meridians, color) {
  const points = [];
  const steps = 96;
  const at = (lat, lon) => new THREE.Vector3(Math.cos(lat) * Math.cos(lon), Math.cos(lat) * Math.sin(lon), Math.sin(lat));
  for (let i = 1; i <= parallels; i++) {
    const lat = -Math.PI / 2 + (Math.PI * i) / (parallels + 1);
    for (let j = 0; j < steps; j++) points.push(at(lat, (2 * Math.PI * j) / steps), at(lat, (2 * Math.PI * (j + 1)) / steps));
  }
  for (let i = 0; i < meridians; i++) {
    const lon = (2 * Math.PI * i) / meridians;
    for (let j = 0; j < steps; j++) points.push(at(-Math.PI / 2 + (Math.PI * j) / steps, lon), at(-Math.PI / 2 + (Math.PI * (j + 1)) / steps, lon));
  }
  const lines = new THREE.LineSegments(
    new THREE.BufferGeometry().setFromPoints(points.map((p) => p.multiplyScalar(1.002))),
    new THREE.LineBasicMaterial({ color, transparent: true, opacity: 0.45 }),
  );
  return lines;
}

/** Colours fragments of `material` inside any bad-region ball: the patches on the surface, exact circles. */
function paintBadRegions(material, regions, color) {
  if (regions.length === 0) return;
  const n = regions.length;
  material.onBeforeCompile = (shader) => {
    shader.uniforms.badCenters = { value: regions.map((r) => vec3(r.center)) };
    shader.uniforms.badRadii = { value: regions.map((r) => r.radius) };
    shader.uniforms.badColor = { value: new THREE.Color(color) };
    shader.vertexShader = "varying vec3 vSurfnavWorld;\n" + shader.vertexShader.replace(
      "#include <begin_vertex>",
      "#include <begin_vertex>\n  vSurfnavWorld = (modelMatrix * vec4(transformed, 1.0)).xyz;",
    );
    shader.fragmentShader =
      `varying vec3 vSurfnavWorld;\nuniform vec3 badCenters[${n}];\nuniform float badRadii[${n}];\nuniform vec3 badColor;\n` +
      shader.fragmentShader.replace(
        "#include <color_fragment>",
        `#include <color_fragment>\n  for (int i = 0; i < ${n}; i++) {\n    if (distance(vSurfnavWorld, badCenters[i]) < badRadii[i]) diffuseColor.rgb = badColor;\n  }`,
      );
  };
}

/** A tube through `points` (flat x, y, z), coloured per point, drawn up to a point by `upTo(i)`. */
function polylineTube(points, colors, radius) {
  const count = points.length / 3;
  const at = (i) => vec3(points, 3 * Math.min(Math.max(i, 0), count - 1));
  // The tangent at each point: the mean of its two segments' directions, or the last one's where the
  // point does not move (a resting end effector), so the tube's frames never see a zero tangent.
  const tangents = [];
  let last = new THREE.Vector3(1, 0, 0);
  for (let i = 0; i < count; i++) {
    const t = new THREE.Vector3();
    if (i > 0) t.add(at(i).sub(at(i - 1)).normalize());
    if (i + 1 < count) t.add(at(i + 1).sub(at(i)).normalize());
    if (t.lengthSq() > 1e-12) last = t.normalize();
    tangents.push(last.clone());
  }
  // Parameterised by point index, not by arc length (three.js's default), so that ring i of the tube is
  // point i: the draw range and the colours then follow the frames.
  class Polyline extends THREE.Curve {
    getPoint(u, target = new THREE.Vector3()) {
      const x = u * (count - 1);
      const i = Math.min(Math.max(Math.floor(x), 0), count - 2);
      return target.lerpVectors(at(i), at(i + 1), x - i);
    }
    getUtoTmapping(u) {
      return u;
    }
    getTangentAt(u, target = new THREE.Vector3()) {
      return target.copy(tangents[Math.min(Math.max(Math.round(u * (count - 1)), 0), count - 1)]);
    }
  }
  const radial = 6;
  const geometry = new THREE.TubeGeometry(new Polyline(), Math.max(count - 1, 1), radius, radial, false);
  if (colors) {
    const rgb = new Float32Array(geometry.attributes.position.count * 3);
    for (let ring = 0; ring < count; ring++) {
      const c = new THREE.Color(colors[ring]);
      for (let k = 0; k <= radial; k++) c.toArray(rgb, 3 * (ring * (radial + 1) + k));
    }
    geometry.setAttribute("color", new THREE.BufferAttribute(rgb, 3));
  }
  const mesh = new THREE.Mesh(geometry, lambert(0xffffff, { vertexColors: Boolean(colors) }));
  // Each segment between two points is `radial` quads, six indices each.
  let drawnTo = 0;
  mesh.upTo = (i) => {
    drawnTo = Math.min(Math.max(i, 0), count - 1);
    geometry.setDrawRange(0, drawnTo * radial * 6);
  };
  /** The centre of the last ring drawn (the mean of its `radial` distinct vertices), world frame. */
  mesh.drawnEnd = () => {
    const p = geometry.attributes.position;
    const centre = new THREE.Vector3();
    for (let k = 0; k < radial; k++) centre.add(new THREE.Vector3().fromBufferAttribute(p, drawnTo * (radial + 1) + k));
    return centre.divideScalar(radial).applyMatrix4(mesh.matrixWorld);
  };
  return mesh;
}

// The surface, its grid and the bad regions on it.
const surfaceMaterial = lambert(0x9db7d3);
paintBadRegions(surfaceMaterial, data.bad_regions, data.bad_region_color);
const surface = ellipsoid(data.surface, surfaceMaterial, [160, 120]);
surface.add(grid(7, 12, 0x4f6c8c));
scene.add(surface);

const obstacles = data.obstacles.map((o) => {
  const mesh = ellipsoid(o, lambert(0x8a8d94));
  mesh.add(grid(5, 8, 0x55585e));
  scene.add(mesh);
  return mesh;
});

const target = new THREE.Mesh(new THREE.SphereGeometry(0.01, 20, 14), new THREE.MeshBasicMaterial({ color: 0x1a9e45 }));
target.position.fromArray(data.surface_target);
scene.add(target);

// The arm: one group per link frame (0 is the base), placed at the frame's pose of the shown frame.
const ARM = 0xe0892b;
const CHAIN = 0x3c424b;
const radii = data.robot.spheres.map((s) => s.radius);
const chainRadius = radii.length ? 0.35 * Math.min(...radii) : 0.02;
const linkFrames = [];
const armMeshes = [];
for (let k = 0; k <= J; k++) {
  const group = new THREE.Group();
  scene.add(group);
  linkFrames.push(group);
}
linkFrames[0].position.fromArray(data.base, 0);
linkFrames[0].quaternion.copy(quat(data.base, 3));
{
  const pedestal = new THREE.Mesh(new THREE.CylinderGeometry(0.11, 0.13, 0.04, 40), lambert(0x50565f));
  pedestal.rotation.x = Math.PI / 2;
  linkFrames[0].add(pedestal);
  armMeshes.push(pedestal);
}
const chainMaterial = lambert(CHAIN);
for (const s of data.robot.chain) {
  const a = vec3(s.from);
  const b = vec3(s.to);
  const length = a.distanceTo(b);
  const segment = between(new THREE.CapsuleGeometry(chainRadius, length, 6, 16), chainMaterial, a, b);
  linkFrames[s.frame].add(segment);
  armMeshes.push(segment);
}
const armMaterial = lambert(ARM);
for (let k = 1; k <= J; k++) {
  const spheres = data.robot.spheres.filter((s) => s.frame === k);
  spheres.forEach((s, i) => {
    const ball = new THREE.Mesh(new THREE.SphereGeometry(s.radius, 32, 24), armMaterial);
    ball.position.fromArray(s.center);
    linkFrames[k].add(ball);
    armMeshes.push(ball);
    if (i > 0) {
      // The body between two spheres of one link, a little thinner than the smaller.
      const prev = spheres[i - 1];
      const r = 0.8 * Math.min(prev.radius, s.radius);
      const body = between(new THREE.CylinderGeometry(r, r, vec3(prev.center).distanceTo(vec3(s.center)), 32), armMaterial, vec3(prev.center), vec3(s.center));
      linkFrames[k].add(body);
      armMeshes.push(body);
    }
  });
}
// The end effector: the robot file's tool in the last link frame, drawn over everything.
const tool = new THREE.Group();
tool.position.fromArray(data.robot.tool, 0);
tool.quaternion.copy(quat(data.robot.tool, 3));
linkFrames[J].add(tool);
const EE = 0xff1fa8;
const endEffector = new THREE.Mesh(
  new THREE.SphereGeometry(0.012, 24, 16),
  // Transparent (at full opacity) so that it is drawn after the transparent grid and reference too.
  new THREE.MeshBasicMaterial({ color: EE, depthTest: false, depthWrite: false, transparent: true }),
);
endEffector.renderOrder = 10;
tool.add(endEffector);

// The end-effector trace (the log's positions), coloured by mode, drawn up to the shown frame.
// Its points are the logged positions, lifted onto the surface where the contact spring has them inside.
const trace = polylineTube(F.trace, F.mode.map(modeColor), 0.0025);
scene.add(trace);

// The tracking reference: its whole path, and where it is at the shown frame.
const referencePath = [];
F.mode.forEach((m, i) => {
  if (modeName(m) === "tracking") referencePath.push(F.reference[3 * i], F.reference[3 * i + 1], F.reference[3 * i + 2]);
});
let referenceTube = null;
if (referencePath.length >= 6) {
  referenceTube = polylineTube(referencePath, null, 0.0015);
  referenceTube.material = new THREE.MeshBasicMaterial({ color: data.reference_color, transparent: true, opacity: 0.75 });
  scene.add(referenceTube);
}
const reference = new THREE.Mesh(new THREE.SphereGeometry(0.007, 20, 14), new THREE.MeshBasicMaterial({ color: data.reference_color }));
scene.add(reference);

// The contact force: an arrow from the end effector along the surface's outward normal, length F·scale.
const FORCE = 0xd62828;
const arrow = new THREE.Group();
// Drawn over everything, as the end effector: pressing along the tool, the arrow runs into the wrist.
const forceMaterial = new THREE.MeshBasicMaterial({ color: FORCE, depthTest: false, depthWrite: false, transparent: true });
const shaft = new THREE.Mesh(new THREE.CylinderGeometry(0.004, 0.004, 1, 16), forceMaterial);
const head = new THREE.Mesh(new THREE.ConeGeometry(0.011, 1, 20), forceMaterial);
shaft.renderOrder = 9;
head.renderOrder = 9;
arrow.add(shaft, head);
scene.add(arrow);
function placeArrow(origin, direction, length) {
  arrow.visible = length > 1e-4;
  if (!arrow.visible) return;
  const headLength = Math.min(0.03, 0.35 * length);
  arrow.position.copy(origin);
  arrow.quaternion.setFromUnitVectors(Y, direction);
  shaft.scale.y = length - headLength;
  shaft.position.y = (length - headLength) / 2;
  head.scale.y = headLength;
  head.position.y = length - headLength / 2;
}

// ---------------------------------------------------------------------------------------------------------
// Showing one frame.

let current = 0;
let time = T0;
const readout = {
  t: document.getElementById("r-t"),
  mode: document.getElementById("r-mode"),
  force: document.getElementById("r-force"),
  error: document.getElementById("r-error"),
  v: document.getElementById("r-v"),
  clearance: document.getElementById("r-clearance"),
};
const dash = "—";
const fixed = (x, digits, unit) => (x === null || x === undefined ? dash : `${x.toFixed(digits)} ${unit}`);
const exponent = (x) => (x === null || x === undefined ? dash : Math.abs(x) >= 1e-2 && Math.abs(x) < 1e3 ? x.toPrecision(4) : x.toExponential(3));

function show(t) {
  time = Math.min(Math.max(t, T0), T1);
  const i = frameAt(time);
  current = i;
  for (let k = 1; k <= J; k++) {
    const at = 7 * (J * i + k - 1);
    linkFrames[k].position.set(F.links[at], F.links[at + 1], F.links[at + 2]);
    linkFrames[k].quaternion.set(F.links[at + 3], F.links[at + 4], F.links[at + 5], F.links[at + 6]);
  }
  trace.upTo(i);
  reference.position.copy(vec3(F.reference, 3 * i));
  placeArrow(vec3(F.end_effector, 3 * i), vec3(F.force_direction, 3 * i), F.normal_force[i] * data.force_scale_m_per_n);
  const mode = modeName(F.mode[i]);
  readout.t.textContent = `${F.t[i].toFixed(3)} s`;
  readout.mode.innerHTML = `<span class="dot" style="background:${modeColor(F.mode[i])}"></span>${MODE_LABEL[mode]}`;
  readout.force.textContent = `${F.normal_force[i].toFixed(3)} N (Fᵈ ${F.desired_force[i].toFixed(2)} N)`;
  readout.error.textContent = F.tracking_error[i] === null ? dash : fixed(1000 * F.tracking_error[i], 2, "mm");
  readout.v.textContent = exponent(F.lyapunov[i]);
  readout.clearance.textContent = F.min_clearance[i] === null ? dash : fixed(1000 * F.min_clearance[i], 2, "mm");
  scrub.value = String(time);
  clock.textContent = `${time.toFixed(2)} / ${T1.toFixed(2)} s`;
  drawTimeline();
}

// ---------------------------------------------------------------------------------------------------------
// The timeline: the modes as bands, the switches as ticks, the shown time as a cursor.

const play = document.getElementById("play");
const speed = document.getElementById("speed");
const scrub = document.getElementById("scrub");
const clock = document.getElementById("clock");
const strip = document.getElementById("modes");
scrub.min = String(T0);
scrub.max = String(T1);
const span = Math.max(T1 - T0, 1e-9);

function drawTimeline() {
  const ratio = window.devicePixelRatio || 1;
  const w = strip.clientWidth;
  const h = strip.clientHeight;
  if (strip.width !== Math.round(w * ratio)) strip.width = Math.round(w * ratio);
  if (strip.height !== Math.round(h * ratio)) strip.height = Math.round(h * ratio);
  const g = strip.getContext("2d");
  g.setTransform(ratio, 0, 0, ratio, 0, 0);
  g.clearRect(0, 0, w, h);
  const x = (t) => ((t - T0) / span) * w;
  // One band per run of frames in one mode (a rectangle per frame would leave seams between them).
  for (let i = 0; i < N; ) {
    let j = i + 1;
    while (j < N && F.mode[j] === F.mode[i]) j++;
    const end = j < N ? F.t[j] : T1;
    g.fillStyle = modeColor(F.mode[i]);
    g.fillRect(x(F.t[i]), h - 8, Math.max(x(end) - x(F.t[i]), 1), 8);
    i = j;
  }
  g.font = "10px system-ui, sans-serif";
  g.textBaseline = "top";
  // Each switch: a tick, and the new mode's name where there is room before the next.
  data.switches.forEach((s, k) => {
    g.fillStyle = "#1d2025";
    g.fillRect(x(s.t) - 0.5, 0, 1.5, h);
    const label = `${MODE_SHORT[modeName(s.to)]} ${s.t.toFixed(2)} s`;
    const room = (k + 1 < data.switches.length ? x(data.switches[k + 1].t) : w) - x(s.t);
    if (g.measureText(label).width + 6 < room) g.fillText(label, x(s.t) + 3, 0);
  });
  g.fillStyle = "#000";
  g.fillRect(x(time) - 1, 0, 2, h);
}
strip.title = data.switches
  .map((s) => `${MODE_SHORT[modeName(s.from)]} → ${MODE_SHORT[modeName(s.to)]} at ${s.t.toFixed(3)} s`)
  .join("\n") || "no mode switch";

let playing = false;
let lastWall = null;
function setPlaying(on) {
  playing = on;
  play.innerHTML = on ? "&#10074;&#10074;" : "&#9654;";
  lastWall = null;
  if (on && time >= T1) show(T0);
  if (on) requestAnimationFrame(tick);
}
function tick(wall) {
  if (!playing) return;
  if (lastWall !== null) {
    show(time + ((wall - lastWall) / 1000) * Number(speed.value));
    render();
    if (time >= T1) {
      setPlaying(false);
      return;
    }
  }
  lastWall = wall;
  requestAnimationFrame(tick);
}
play.addEventListener("click", () => setPlaying(!playing));
scrub.addEventListener("input", () => {
  show(Number(scrub.value));
  render();
});
window.addEventListener("keydown", (e) => {
  if (e.target === speed) return;
  if (e.code === "Space") setPlaying(!playing);
  else if (e.code === "ArrowRight") show(F.t[Math.min(current + 1, N - 1)]);
  else if (e.code === "ArrowLeft") show(F.t[Math.max(current - 1, 0)]);
  else if (e.code === "Home") show(T0);
  else if (e.code === "End") show(T1);
  else return;
  e.preventDefault();
  render();
});

// ---------------------------------------------------------------------------------------------------------
// The panels.

document.getElementById("title").textContent = `${data.scenario}${data.start ? ` (sweep start ${data.start})` : ""}: ${data.robot.name}`;
document.getElementById("description").textContent = data.description;
{
  const rows = [];
  const swatch = (color, text) => rows.push(`<div><span class="swatch" style="background:${color}"></span>${text}</div>`);
  const hex = (c) => `#${c.toString(16).padStart(6, "0")}`;
  for (const m of data.modes) if (F.mode.some((code) => data.modes[code] === m)) swatch(m.color, `end effector, ${MODE_LABEL[m.name]}`);
  swatch(hex(EE), "end effector now");
  swatch(hex(ARM), `${data.robot.name}'s collision spheres`);
  swatch(hex(CHAIN), "its joints' chain");
  swatch("#9db7d3", "surface");
  if (data.bad_regions.length) swatch(data.bad_region_color, "bad regions");
  if (data.obstacles.length) swatch("#8a8d94", "obstacles");
  swatch(data.reference_color, "tracking reference");
  swatch("#1a9e45", "p_d2");
  const cmPerN = 100 * data.force_scale_m_per_n;
  swatch(hex(FORCE), `normal force, ${cmPerN >= 0.1 ? cmPerN.toPrecision(2) : cmPerN.toExponential(1)} cm per N`);
  rows.push(`<div class="note">drag: orbit · scroll: zoom · right-drag: pan · space: play · ←/→: frame · three.js r${THREE.REVISION}</div>`);
  document.getElementById("legend").innerHTML = rows.join("");
}

// ---------------------------------------------------------------------------------------------------------
// The first view: the whole run, from the side the end effector works on.

function frameView() {
  const box = new THREE.Box3();
  const s = data.surface;
  box.expandByPoint(vec3(s.center).addScalar(-Math.max(...s.semi_axes)));
  box.expandByPoint(vec3(s.center).addScalar(Math.max(...s.semi_axes)));
  box.expandByPoint(vec3(data.base));
  for (let i = 0; i < N; i += Math.max(1, Math.floor(N / 200))) {
    box.expandByPoint(vec3(F.end_effector, 3 * i));
    for (let k = 0; k < J; k++) box.expandByPoint(vec3(F.links, 7 * (J * i + k)));
  }
  const sphere = box.getBoundingSphere(new THREE.Sphere());
  // Look from where the work is: the mean of the trace seen from the surface's centre, turned a little
  // about the vertical so the arm does not hide behind its own end effector.
  const work = new THREE.Vector3();
  for (let i = 0; i < N; i++) work.add(vec3(F.end_effector, 3 * i));
  work.divideScalar(N).sub(vec3(s.center));
  const toBase = vec3(data.base).sub(vec3(s.center));
  const side = new THREE.Vector3().crossVectors(toBase, new THREE.Vector3(0, 0, 1));
  if (side.lengthSq() < 1e-12) side.set(1, 0, 0);
  const direction = work.normalize().add(side.normalize().multiplyScalar(0.8)).normalize();
  const distance = sphere.radius / Math.sin(THREE.MathUtils.degToRad(camera.fov / 2));
  controls.target.copy(sphere.center);
  camera.position.copy(sphere.center).addScaledVector(direction, distance);
  camera.near = distance / 100;
  camera.far = distance * 10;
  controls.update();
}

function resize() {
  const w = window.innerWidth;
  const h = window.innerHeight;
  renderer.setSize(w, h, false);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
  drawTimeline();
  render();
}
function render() {
  renderer.render(scene, camera);
}
controls.addEventListener("change", render);
window.addEventListener("resize", resize);

// ---------------------------------------------------------------------------------------------------------
// The hook for tests (tests/replay_browser.rs): what is drawn where, without reading pixels of the screen.

/** Pixels each kind of object covers at time t, from the same camera: a render of flat ids. */
function coverage(t) {
  show(t);
  const kinds = {
    arm: armMeshes,
    surface: [surface],
    obstacles: obstacles,
    force: [shaft, head],
    endEffector: [endEffector],
    trace: [trace],
    reference: [reference].concat(referenceTube ? [referenceTube] : []),
    target: [target],
  };
  const saved = new Map();
  const flat = (id, depthTest) =>
    new THREE.ShaderMaterial({
      vertexShader: "void main() { gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0); }",
      fragmentShader: `void main() { gl_FragColor = vec4(${id}.0 / 255.0, 0.0, 0.0, 1.0); }`,
      depthTest,
      depthWrite: depthTest,
    });
  scene.traverse((o) => {
    if (o.isMesh || o.isLine) {
      saved.set(o, o.material);
      o.material = flat(0, o.material.depthTest);
    }
  });
  const ids = Object.keys(kinds);
  ids.forEach((name, k) => kinds[name].forEach((o) => (o.material = flat(k + 1, saved.get(o).depthTest))));
  const background = scene.background;
  scene.background = new THREE.Color(0, 0, 0);
  const size = renderer.getDrawingBufferSize(new THREE.Vector2());
  const buffer = new THREE.WebGLRenderTarget(size.x, size.y);
  renderer.setRenderTarget(buffer);
  renderer.render(scene, camera);
  const pixels = new Uint8Array(size.x * size.y * 4);
  renderer.readRenderTargetPixels(buffer, 0, 0, size.x, size.y, pixels);
  renderer.setRenderTarget(null);
  buffer.dispose();
  scene.background = background;
  saved.forEach((material, o) => {
    o.material.dispose();
    o.material = material;
  });
  const counts = Object.fromEntries(ids.map((name) => [name, 0]));
  for (let p = 0; p < pixels.length; p += 4) {
    const id = pixels[p];
    if (id > 0 && id <= ids.length) counts[ids[id - 1]] += 1;
  }
  render();
  return { t: F.t[current], pixels: size.x * size.y, counts };
}

window.surfnav = {
  ready: false,
  t0: T0,
  t1: T1,
  frames: N,
  robot: data.robot.name,
  /** Shows the frame at t (the last at or before it) and returns that frame's time. */
  setTime(t) {
    setPlaying(false);
    show(t);
    render();
    return F.t[current];
  },
  /** Where the end effector drawn at time t is on the page, CSS px from its top left, and in the world. */
  endEffectorScreen(t) {
    const shown = this.setTime(t);
    const p = endEffector.getWorldPosition(new THREE.Vector3());
    const ndc = p.clone().project(camera);
    const r = canvas.getBoundingClientRect();
    return { t: shown, x: r.left + ((ndc.x + 1) / 2) * r.width, y: r.top + ((1 - ndc.y) / 2) * r.height, world: p.toArray() };
  },
  /** Where the end-effector trace drawn at time t ends, in the world (the logged position of that frame). */
  traceEnd(t) {
    this.setTime(t);
    return trace.drawnEnd().toArray();
  },
  /** The camera's projection and view matrices (column-major, as three.js keeps them) and the canvas box. */
  camera() {
    camera.updateMatrixWorld();
    const r = canvas.getBoundingClientRect();
    return { projection: camera.projectionMatrix.toArray(), view: camera.matrixWorldInverse.toArray(), left: r.left, top: r.top, width: r.width, height: r.height };
  },
  coverage,
  /** Shows or hides the panels over the view. */
  panels(visible) {
    for (const id of ["info", "legend", "timeline"]) document.getElementById(id).classList.toggle("hidden", !visible);
  },
};

frameView();
resize();
show(T0);
render();
window.surfnav.ready = true;
