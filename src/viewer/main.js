// penumbra's web viewer: a solution's leaf mesh (solution.glb, tone-mapped vertex colours
// interpolated as render.png interpolates radiance), orbit and walk controls, the mesh by hierarchy
// level, and the report's figures. `penumbra view` writes this page with solution.js beside it,
// which holds the solution itself (window.PENUMBRA_SOLUTION), so the page works from file:// as
// well as served.
//
// URL parameters: `size=render` fixes the canvas to the size of render.png at one device pixel a
// pixel (what the headless test compares against render.png).

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';

// The state a test (or a curious user at the console) reads: `ready` once the first frame of the
// render camera is drawn, `errors` for every uncaught error and console.error.
const status = { ready: false, errors: [], frames: 0 };
window.penumbraViewer = status;

const consoleError = console.error.bind(console);
console.error = (...args) => {
  status.errors.push(args.map(String).join(' '));
  consoleError(...args);
};
window.addEventListener('error', (e) => showError(e.message || String(e)));
window.addEventListener('unhandledrejection', (e) => showError(String(e.reason)));

function showError(message) {
  status.errors.push(message);
  const box = document.getElementById('error');
  box.textContent = message;
  box.hidden = false;
}

// Colours of the hierarchy levels, as render_mesh.png draws them (render/renderer.cpp,
// wireframe_colour): level 0 white, then green, blue, red, yellow, cyan, magenta, cycling.
function levelColour(level) {
  const cycle = [0x00ff00, 0x0000ff, 0xff0000, 0xffff00, 0x00ffff, 0xff00ff];
  return level <= 0 ? 0xffffff : cycle[(level - 1) % cycle.length];
}

function decodeBase64(text) {
  const bytes = atob(text);
  const out = new Uint8Array(bytes.length);
  for (let i = 0; i < bytes.length; ++i) out[i] = bytes.charCodeAt(i);
  return out.buffer;
}

function parseGlb(buffer) {
  return new Promise((resolve, reject) => new GLTFLoader().parse(buffer, '', resolve, reject));
}

// The camera render.png was drawn from (report.json "render"), or one framing the box when the
// report predates that key.
function renderCamera(report, box) {
  const r = report.render;
  if (r && r.camera) {
    return {
      eye: new THREE.Vector3(...r.camera.eye),
      target: new THREE.Vector3(...r.camera.target),
      up: new THREE.Vector3(...r.camera.up),
      fovy: r.camera.fovy_degrees,
      width: r.width,
      height: r.height,
    };
  }
  const centre = box.getCenter(new THREE.Vector3());
  const size = box.getSize(new THREE.Vector3()).length();
  return {
    eye: centre.clone().add(new THREE.Vector3(0, 0, -1.5 * size)),
    target: centre,
    up: new THREE.Vector3(0, 1, 0),
    fovy: 40,
    width: 512,
    height: 512,
  };
}

// Front faces show their vertex colours; back faces are black and still hide what lies behind
// them (as in render.png: backs neither emit nor reflect). Depth offsets settle coplanar ties as
// render.png does: a light in front of the surface it lies in (the Cornell box's light is in the
// ceiling's plane), front faces in front of back faces (a book's underside on a desk top), and
// the mesh lines in front of all surfaces but lights.
function surfaceMaterials() {
  const offset = (factor, units) => ({ polygonOffset: factor !== 0, polygonOffsetFactor: factor, polygonOffsetUnits: units });
  return {
    light: new THREE.MeshBasicMaterial({ vertexColors: true, side: THREE.FrontSide }),
    front: new THREE.MeshBasicMaterial({ vertexColors: true, side: THREE.FrontSide, ...offset(1, 2) }),
    back: new THREE.MeshBasicMaterial({ color: 0x000000, side: THREE.BackSide, ...offset(2, 6) }),
  };
}

// The scene's meshes in world coordinates, each with its emitting faces (scene extras
// emitter_polygons, face extras polygon) drawn as lights.
function surfaceMeshes(gltf) {
  const materials = surfaceMaterials();
  const emitters = new Set(gltf.scene.userData.emitter_polygons || []);
  const group = new THREE.Group();
  const geometries = [];
  gltf.scene.updateMatrixWorld(true);
  gltf.scene.traverse((object) => {
    if (!object.isMesh) return;
    const geometry = object.geometry.clone().applyMatrix4(object.matrixWorld);
    geometries.push(geometry);
    const polygons = geometry.userData.polygon || [];
    const index = geometry.index.array;
    const lights = [];
    const others = [];
    for (let t = 0; 3 * t + 2 < index.length; ++t)
      (emitters.has(polygons[t]) ? lights : others).push(index[3 * t], index[3 * t + 1], index[3 * t + 2]);
    const surfaces = geometry.clone();
    surfaces.setIndex([...lights, ...others]);
    surfaces.addGroup(0, lights.length, 0);
    surfaces.addGroup(lights.length, others.length, 1);
    group.add(new THREE.Mesh(surfaces, [materials.light, materials.front]));
    group.add(new THREE.Mesh(geometry, materials.back));
  });
  return { group, geometries };
}

// The leaf triangles' edges, one line set per hierarchy level (the primitive's extras.level,
// a level per face), coloured as in render_mesh.png.
function levelLines(geometries) {
  const byLevel = new Map();
  for (const geometry of geometries) {
    const levels = geometry.userData.level || [];
    const index = geometry.index;
    const position = geometry.attributes.position;
    for (let t = 0; 3 * t + 2 < index.count; ++t) {
      const level = levels[t] ?? 0;
      if (!byLevel.has(level)) byLevel.set(level, []);
      const out = byLevel.get(level);
      const v = [index.getX(3 * t), index.getX(3 * t + 1), index.getX(3 * t + 2)];
      for (let k = 0; k < 3; ++k) {
        for (const w of [v[k], v[(k + 1) % 3]])
          out.push(position.getX(w), position.getY(w), position.getZ(w));
      }
    }
  }
  const lines = new Map();
  for (const [level, points] of [...byLevel.entries()].sort((a, b) => a[0] - b[0])) {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(points, 3));
    const material = new THREE.LineBasicMaterial({ color: levelColour(level) });
    const segments = new THREE.LineSegments(geometry, material);
    segments.visible = false;
    lines.set(level, segments);
  }
  return lines;
}

// Walking: the eye moves with W A S D (along the floor, the plane normal to the render camera's
// up), R and F (up and down), Shift for four times the speed; dragging the mouse turns the head.
// Written here rather than three's PointerLockControls, which assumes +y is up.
class WalkControls {
  constructor(camera, element, up, speed) {
    this.camera = camera;
    this.up = up.clone().normalize();
    this.speed = speed;
    this.keys = new Set();
    this.enabled = false;
    this.yaw = 0;
    this.pitch = 0;
    this.forward0 = new THREE.Vector3();
    this.right0 = new THREE.Vector3();
    element.addEventListener('pointerdown', (e) => {
      if (!this.enabled) return;
      this.drag = { x: e.clientX, y: e.clientY };
      element.setPointerCapture(e.pointerId);
    });
    element.addEventListener('pointermove', (e) => {
      if (!this.enabled || !this.drag) return;
      this.yaw -= (e.clientX - this.drag.x) * 0.004;
      this.pitch -= (e.clientY - this.drag.y) * 0.004;
      this.pitch = Math.max(-1.5, Math.min(1.5, this.pitch));
      this.drag = { x: e.clientX, y: e.clientY };
      this.apply();
    });
    element.addEventListener('pointerup', () => (this.drag = null));
    window.addEventListener('keydown', (e) => this.enabled && this.keys.add(e.code));
    window.addEventListener('keyup', (e) => this.keys.delete(e.code));
    window.addEventListener('blur', () => this.keys.clear());
  }

  // Start from where the camera is and what it looks at.
  begin() {
    const direction = this.camera.getWorldDirection(new THREE.Vector3());
    this.pitch = Math.asin(Math.max(-1, Math.min(1, direction.dot(this.up))));
    this.forward0.copy(direction).addScaledVector(this.up, -direction.dot(this.up));
    if (this.forward0.lengthSq() < 1e-12) this.forward0.set(1, 0, 0).addScaledVector(this.up, -this.up.x);
    this.forward0.normalize();
    this.right0.crossVectors(this.forward0, this.up).normalize();
    this.yaw = 0;
    this.enabled = true;
    this.apply();
  }

  direction() {
    const level = this.forward0.clone().multiplyScalar(Math.cos(this.yaw)).addScaledVector(this.right0, -Math.sin(this.yaw));
    return level.multiplyScalar(Math.cos(this.pitch)).addScaledVector(this.up, Math.sin(this.pitch));
  }

  apply() {
    this.camera.up.copy(this.up);
    this.camera.lookAt(this.camera.position.clone().add(this.direction()));
  }

  update(seconds) {
    if (!this.enabled || this.keys.size === 0) return false;
    const ahead = this.forward0.clone().multiplyScalar(Math.cos(this.yaw)).addScaledVector(this.right0, -Math.sin(this.yaw));
    const right = new THREE.Vector3().crossVectors(ahead, this.up);
    const step = this.speed * seconds * (this.keys.has('ShiftLeft') || this.keys.has('ShiftRight') ? 4 : 1);
    const move = new THREE.Vector3();
    if (this.keys.has('KeyW') || this.keys.has('ArrowUp')) move.add(ahead);
    if (this.keys.has('KeyS') || this.keys.has('ArrowDown')) move.sub(ahead);
    if (this.keys.has('KeyD') || this.keys.has('ArrowRight')) move.add(right);
    if (this.keys.has('KeyA') || this.keys.has('ArrowLeft')) move.sub(right);
    if (this.keys.has('KeyR')) move.add(this.up);
    if (this.keys.has('KeyF')) move.sub(this.up);
    if (move.lengthSq() === 0) return false;
    this.camera.position.addScaledVector(move.normalize(), step);
    this.apply();
    return true;
  }
}

function formatNumber(x, digits = 3) {
  if (typeof x !== 'number') return String(x);
  if (Number.isInteger(x)) return x.toLocaleString('en-US');
  return x.toPrecision(digits);
}

function addRow(table, name, value) {
  const row = table.insertRow();
  row.insertCell().textContent = name;
  row.insertCell().textContent = value;
}

// The report's figures: what ran, how big the solution is, how long it took, where the energy went.
function showReport(report) {
  const table = document.getElementById('figures');
  const counts = report.counts || {};
  const timings = report.timings || {};
  const total = Object.values(timings).reduce((s, t) => s + (typeof t === 'number' ? t : 0), 0);
  addRow(table, 'scene', (report.scene || '').split('/').pop());
  addRow(table, 'method', report.method);
  for (const key of ['polygons', 'vertices', 'leaf_triangles', 'iterations', 'point_polygon_links', 'polygon_polygon_links'])
    if (key in counts) addRow(table, key.replaceAll('_', ' '), formatNumber(counts[key]));
  addRow(table, 'time', `${formatNumber(total)} s`);
  if (report.memory_peak_bytes) addRow(table, 'peak memory', `${formatNumber(report.memory_peak_bytes / 2 ** 20)} MiB`);
  const e = report.energy;
  if (e) {
    addRow(table, 'emitted', `${formatNumber(e.emitted_w)} W`);
    addRow(table, 'absorbed', `${formatNumber(e.absorbed_w)} W`);
    addRow(table, 'escaped', `${formatNumber(e.escaped_w)} W`);
    addRow(table, 'balance', `${formatNumber((100 * e.balance_w) / e.emitted_w)} % of emitted`);
  }
  if (report.tone_map) addRow(table, 'world adaptation', `${formatNumber(report.tone_map.world_adaptation_cd_m2)} cd/m²`);
  const degenerate = Object.entries(report.degeneracies || {}).filter(([, n]) => n > 0);
  for (const [tag, n] of degenerate) addRow(table, tag.replaceAll('_', ' '), formatNumber(n));
  if ((report.warnings || []).length) addRow(table, 'warnings', formatNumber(report.warnings.length));
  const effects = document.getElementById('effects');
  for (const effect of report.effects || []) {
    const item = document.createElement('li');
    item.textContent = `${effect.simulated ? 'simulated' : 'skipped'}: ${effect.name} (${effect.count}): ${effect.reason}`;
    effects.appendChild(item);
  }
  document.getElementById('report-json').textContent = JSON.stringify(report, null, 2);
  document.title = `penumbra: ${(report.scene || '').split('/').pop()} (${report.method})`;
}

function levelControls(lines, redraw) {
  const box = document.getElementById('levels');
  const all = document.getElementById('mesh');
  const checks = [];
  for (const [level, segments] of lines) {
    const label = document.createElement('label');
    const check = document.createElement('input');
    check.type = 'checkbox';
    check.checked = true;
    check.dataset.level = level;
    const swatch = document.createElement('span');
    swatch.className = 'swatch';
    swatch.style.background = `#${levelColour(level).toString(16).padStart(6, '0')}`;
    label.append(check, swatch, ` level ${level}`);
    box.appendChild(label);
    checks.push([check, segments]);
  }
  const update = () => {
    for (const [check, segments] of checks) segments.visible = all.checked && check.checked;
    redraw();
  };
  all.addEventListener('change', update);
  for (const [check] of checks) check.addEventListener('change', update);
}

async function main() {
  const data = window.PENUMBRA_SOLUTION;
  if (!data || !data.glb_base64 || !data.report)
    throw new Error('solution.js is missing or incomplete: write this page with `penumbra view SOLUTION_DIR --out DIR`');
  const report = data.report;
  showReport(report);

  const gltf = await parseGlb(decodeBase64(data.glb_base64));
  const { group, geometries } = surfaceMeshes(gltf);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x000000);
  scene.add(group);
  const lines = levelLines(geometries);
  for (const segments of lines.values()) scene.add(segments);

  const box = new THREE.Box3().setFromObject(group);
  const diameter = Math.max(box.getSize(new THREE.Vector3()).length(), 1e-9);
  const view = renderCamera(report, box);

  const params = new URLSearchParams(window.location.search);
  const fixedSize = params.get('size') === 'render';
  const canvas = document.getElementById('canvas');
  const renderer = new THREE.WebGLRenderer({
    canvas,
    antialias: true,
    preserveDrawingBuffer: true,
  });
  renderer.setPixelRatio(fixedSize ? 1 : window.devicePixelRatio);
  const camera = new THREE.PerspectiveCamera(view.fovy, view.width / view.height, diameter / 2000, diameter * 20);
  status.eye = () => camera.position.toArray();

  const draw = () => {
    renderer.render(scene, camera);
    status.frames += 1;
  };
  let pending = false;
  const redraw = () => {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => {
      pending = false;
      draw();
    });
  };

  const resize = () => {
    const area = document.getElementById('view');
    const width = fixedSize ? view.width : area.clientWidth;
    const height = fixedSize ? view.height : area.clientHeight;
    renderer.setSize(width, height, true);
    camera.aspect = width / height;
    camera.updateProjectionMatrix();
    const overlay = document.getElementById('overlay');
    overlay.style.width = `${width}px`;
    overlay.style.height = `${height}px`;
    redraw();
  };
  if (fixedSize) document.getElementById('view').classList.add('fixed');

  const orbit = new OrbitControls(camera, canvas);
  orbit.addEventListener('change', redraw);
  const walk = new WalkControls(camera, canvas, view.up, diameter / 4);

  const toRenderCamera = () => {
    walk.enabled = false;
    orbit.enabled = true;
    document.getElementById('mode').textContent = 'walk';
    camera.position.copy(view.eye);
    camera.up.copy(view.up);
    camera.lookAt(view.target);
    orbit.target.copy(view.target);
    orbit.update();
    redraw();
  };
  document.getElementById('reset').addEventListener('click', toRenderCamera);
  document.getElementById('mode').addEventListener('click', (e) => {
    if (walk.enabled) {
      walk.enabled = false;
      const distance = Math.max(camera.position.distanceTo(orbit.target), diameter / 20);
      orbit.target.copy(camera.position).addScaledVector(camera.getWorldDirection(new THREE.Vector3()), distance);
      orbit.enabled = true;
      orbit.update();
      e.target.textContent = 'walk';
    } else {
      orbit.enabled = false;
      walk.begin();
      e.target.textContent = 'orbit';
      canvas.focus();
    }
    redraw();
  });

  // render.png over the canvas, to compare at the render camera
  const overlay = document.getElementById('overlay');
  document.getElementById('show-render').addEventListener('change', (e) => {
    overlay.hidden = !e.target.checked;
  });

  levelControls(lines, redraw);
  window.addEventListener('resize', resize);
  resize();
  toRenderCamera();

  let last = performance.now();
  const tick = (now) => {
    if (walk.update(Math.min((now - last) / 1000, 0.1))) draw();
    last = now;
    requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);

  draw();
  status.ready = true;
  document.body.dataset.status = 'ready';
}

main().catch((e) => showError(e && e.message ? e.message : String(e)));
