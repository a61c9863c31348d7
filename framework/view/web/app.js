// cgda-view: the browser page. Draws a replay (GET /api/replay) or a live run
// (WebSocket /api/live) of a cgda action: the robot's links as capsules, the
// world's objects, the tool's trail, the mind's chosen move as a ghost arm,
// and the action's features against its generalized goals.
// Three.js r111 (Debian's libjs-three), served by cgda-view at /three/.

import * as THREE from '/three/build/three.module.js';
import { OrbitControls } from '/three/examples/jsm/controls/OrbitControls.js';

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);
// ?bare=1: the 3D view alone at the page's top left, nothing over it (the
// screenshot test compares it with the world camera's own image).
if (params.get('bare') === '1') document.body.classList.add('bare');

// ---------------------------------------------------------------- state ----

const app = {
  mode: null,            // 'replay' | 'live'
  doc: null,             // the replay document (live: without frames)
  frames: [],            // replay: all frames
  index: -1,             // replay: current frame index
  frame: null,           // the frame drawn
  liveCount: 0,          // live: frames received
  pendingFrame: null,    // live: latest frame not yet drawn
  playing: false,
  lastTick: 0,
  dirty: false,          // the frame content must be redrawn
  cameraView: false,
  fitted: false,
  counts: { links: 0, objects: 0, shapes: 0, cells_on: 0, cells: 0, ghost: false, trail: 0 },
  error: null,
};

const PLAY_INTERVAL_MS = 100; // ~10 frames per second

function writeState(obj) {
  $('cgda-state').textContent = JSON.stringify(obj);
}

function showMessage(text, isError) {
  const m = $('message');
  m.textContent = text;
  m.classList.toggle('error', !!isError);
  m.hidden = !text;
}

function fail(message) {
  app.error = String(message);
  app.playing = false;
  writeState({ ready: false, error: app.error });
  showMessage(app.error, true);
}

function publishState() {
  if (app.error || !app.doc) return;
  const f = app.frame;
  const c = app.counts;
  const step = f ? (Number.isInteger(f.step) ? f.step : -1) : -1;
  writeState({
    ready: true,
    mode: app.mode,
    frame: app.mode === 'live' ? app.liveCount - 1 : app.index,
    frames: app.mode === 'live' ? app.liveCount : app.frames.length,
    step,
    goal: currentGoal(),
    n_goals: goals().length,
    links: c.links,
    visuals: c.visuals || 0,
    objects: c.objects,
    shapes: c.shapes,
    cells_on: c.cells_on,
    cells: c.cells,
    ghost: c.ghost,
    trail: c.trail,
    camera_view: app.cameraView,
    steps: steps().length,
    joints: f && Array.isArray(f.joints) ? f.joints : [],
  });
}

// ------------------------------------------------------------ the scene ----

const Y_AXIS = new THREE.Vector3(0, 1, 0);
const tmpA = new THREE.Vector3();
const tmpB = new THREE.Vector3();
const tmpDir = new THREE.Vector3();

let renderer, scene, orbitCamera, worldCamera, controls;
let robotGroup, ghostGroup, objectsGroup, helpersGroup;
let robotPool, ghostPool;
let toolMesh, trailLine, trailPositions = new Float32Array(0), trailCount = 0;
let grid = null;

// Shared unit geometries: the capsules are scaled copies.
const unitCylinder = new THREE.CylinderBufferGeometry(1, 1, 1, 20, 1, true);
const unitSphere = new THREE.SphereBufferGeometry(1, 20, 14);

const robotMaterials = [
  new THREE.MeshStandardMaterial({ color: 0xa9b8c9, metalness: 0.15, roughness: 0.55 }),
  new THREE.MeshStandardMaterial({ color: 0x8c9db1, metalness: 0.15, roughness: 0.55 }),
];
const ghostMaterial = new THREE.MeshLambertMaterial({
  color: 0x52c4f2, transparent: true, opacity: 0.32, depthWrite: false,
});

function initScene() {
  renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0x20252d, 1);
  $('viewport').appendChild(renderer.domElement);

  scene = new THREE.Scene();
  scene.add(new THREE.HemisphereLight(0xf2f5ff, 0x3a3630, 0.75));
  const key = new THREE.DirectionalLight(0xffffff, 0.7);
  key.position.set(-1.5, -2.0, 3.0);
  scene.add(key);
  const fill = new THREE.DirectionalLight(0xffffff, 0.25);
  fill.position.set(2.0, 1.5, 1.0);
  scene.add(fill);

  orbitCamera = new THREE.PerspectiveCamera(45, 1, 0.01, 100);
  orbitCamera.up.set(0, 0, 1);                // root frame: +z up
  orbitCamera.position.set(-1.5, -1.5, 1.2);
  controls = new OrbitControls(orbitCamera, renderer.domElement);
  controls.enableKeys = false;                // the arrows step frames
  controls.screenSpacePanning = true;
  controls.target.set(0, 0, 0);
  controls.update();

  robotGroup = new THREE.Group();
  ghostGroup = new THREE.Group();
  objectsGroup = new THREE.Group();
  helpersGroup = new THREE.Group();
  scene.add(robotGroup, ghostGroup, objectsGroup, helpersGroup);
  robotPool = new CapsulePool(robotGroup, (i) => robotMaterials[i % 2]);
  ghostPool = new CapsulePool(ghostGroup, () => ghostMaterial);
  ghostGroup.renderOrder = 2;

  helpersGroup.add(new THREE.AxesHelper(0.15));

  toolMesh = new THREE.Mesh(unitSphere, new THREE.MeshBasicMaterial({ color: 0xf0a030 }));
  toolMesh.scale.setScalar(0.015);
  toolMesh.visible = false;
  scene.add(toolMesh);

  const trailGeometry = new THREE.BufferGeometry();
  trailLine = new THREE.Line(trailGeometry, new THREE.LineBasicMaterial({ color: 0xf0a030 }));
  trailLine.frustumCulled = false;
  // the trail's points as dots too, on the same geometry (lines are 1 px wide)
  trailLine.add(new THREE.Points(trailGeometry,
    new THREE.PointsMaterial({ color: 0xf0a030, size: 4, sizeAttenuation: false })));
  trailLine.children[0].frustumCulled = false;
  scene.add(trailLine);
  ensureTrailCapacity(1024);

  new ResizeObserver(resize).observe($('viewport'));
  resize();
}

// A capsule: an open cylinder between two spheres, or one sphere when a == b.
class CapsulePool {
  constructor(parent, materialFor) {
    this.parent = parent;
    this.materialFor = materialFor;
    this.items = [];
  }

  make(i) {
    const m = this.materialFor(i);
    const g = new THREE.Group();
    const cyl = new THREE.Mesh(unitCylinder, m);
    const s1 = new THREE.Mesh(unitSphere, m);
    const s2 = new THREE.Mesh(unitSphere, m);
    g.add(cyl, s1, s2);
    this.parent.add(g);
    return { g, cyl, s1, s2 };
  }

  // Places one capsule per valid link; hides the rest. Returns the count.
  set(links) {
    let n = 0;
    for (const link of links || []) {
      if (!isVec3(link && link.a) || !isVec3(link.b)) continue;
      if (n === this.items.length) this.items.push(this.make(n));
      placeCapsule(this.items[n], link.a, link.b, link.radius);
      this.items[n].g.visible = true;
      n++;
    }
    for (let i = n; i < this.items.length; i++) this.items[i].g.visible = false;
    return n;
  }
}

function placeCapsule(c, a, b, radius) {
  const r = radius > 0 ? radius : 0.005;
  tmpA.fromArray(a);
  tmpB.fromArray(b);
  c.s1.position.copy(tmpA);
  c.s1.scale.setScalar(r);
  const len = tmpA.distanceTo(tmpB);
  if (len < 1e-9) {
    c.cyl.visible = false;
    c.s2.visible = false;
    return;
  }
  c.cyl.visible = true;
  c.s2.visible = true;
  c.s2.position.copy(tmpB);
  c.s2.scale.setScalar(r);
  c.cyl.position.copy(tmpA).add(tmpB).multiplyScalar(0.5);
  tmpDir.copy(tmpB).sub(tmpA).divideScalar(len);
  c.cyl.quaternion.setFromUnitVectors(Y_AXIS, tmpDir);
  c.cyl.scale.set(r, len, r);
}

function isVec3(v) {
  return Array.isArray(v) && v.length >= 3 && v.every((x) => typeof x === 'number' && isFinite(x));
}

function poseMatrix(pose) {
  const m = new THREE.Matrix4();
  if (Array.isArray(pose) && pose.length === 16) m.fromArray(pose);
  return m;
}

function colorOf(c, fallback) {
  if (Array.isArray(c) && c.length >= 3) return new THREE.Color(c[0], c[1], c[2]);
  return new THREE.Color(fallback);
}

// ----------------------------------------------------------- the shapes ----

// key "object/shape" -> { sig, obj, on, cells, kind }
const shapeCache = new Map();

function shapeSignature(s) {
  // Everything that needs a new mesh; a cells shape's `on` only recolours.
  return JSON.stringify([s.kind, s.pose, s.half_extents, s.radius, s.rows, s.cols, s.color, s.on_color]);
}

function buildShape(s) {
  const he = Array.isArray(s.half_extents) ? s.half_extents : [0, 0, 0];
  const color = colorOf(s.color, 0xbbbbbb);
  let obj;
  switch (s.kind) {
    case 'box': {
      const geo = new THREE.BoxBufferGeometry(2 * (he[0] || 0), 2 * (he[1] || 0), 2 * (he[2] || 0));
      obj = new THREE.Group();
      obj.add(new THREE.Mesh(geo, new THREE.MeshStandardMaterial({ color, metalness: 0.0, roughness: 0.8 })));
      obj.add(new THREE.LineSegments(new THREE.EdgesGeometry(geo),
        new THREE.LineBasicMaterial({ color: 0x000000, transparent: true, opacity: 0.35 })));
      break;
    }
    case 'cylinder': {  // along the pose's z (three's cylinders stand along y)
      const r = s.radius > 0 ? s.radius : 0.005;
      const geo = new THREE.CylinderBufferGeometry(r, r, 2 * (he[2] || 0), 24);
      geo.rotateX(Math.PI / 2);
      obj = new THREE.Mesh(geo, new THREE.MeshStandardMaterial({ color, metalness: 0.15, roughness: 0.55 }));
      break;
    }
    case 'sphere': {
      const r = s.radius > 0 ? s.radius : 0.005;
      obj = new THREE.Mesh(new THREE.SphereBufferGeometry(r, 24, 16),
        new THREE.MeshStandardMaterial({ color, metalness: 0.0, roughness: 0.7 }));
      break;
    }
    case 'plane': {
      obj = new THREE.Mesh(new THREE.PlaneBufferGeometry(2 * (he[0] || 0), 2 * (he[1] || 0)),
        new THREE.MeshLambertMaterial({ color, side: THREE.DoubleSide }));
      break;
    }
    case 'cells':
      return buildCells(s, he);
    default:
      return null; // unknown kind: not drawn, not counted
  }
  obj.matrixAutoUpdate = false;
  obj.matrix.copy(poseMatrix(s.pose));
  return { obj, kind: s.kind };
}

function buildCells(s, he) {
  const rows = Math.max(1, Math.floor(s.rows) || 1);
  const cols = Math.max(1, Math.floor(s.cols) || 1);
  const hx = he[0] || 0, hy = he[1] || 0;
  const cw = 2 * hx / cols, ch = 2 * hy / rows;
  const n = rows * cols;
  const pos = new Float32Array(n * 18);
  const nrm = new Float32Array(n * 18);
  const col = new Float32Array(n * 18);
  for (let r = 0; r < rows; r++) {
    for (let c = 0; c < cols; c++) {
      const x0 = -hx + c * cw, x1 = x0 + cw;
      const y0 = -hy + r * ch, y1 = y0 + ch;
      const quad = [x0, y0, x1, y0, x1, y1, x0, y0, x1, y1, x0, y1];
      const base = (r * cols + c) * 18;
      for (let v = 0; v < 6; v++) {
        pos[base + v * 3] = quad[v * 2];
        pos[base + v * 3 + 1] = quad[v * 2 + 1];
        nrm[base + v * 3 + 2] = 1;
      }
    }
  }
  const geo = new THREE.BufferGeometry();
  geo.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  geo.setAttribute('normal', new THREE.BufferAttribute(nrm, 3));
  geo.setAttribute('color', new THREE.BufferAttribute(col, 3));
  const mesh = new THREE.Mesh(geo, new THREE.MeshLambertMaterial({
    vertexColors: THREE.VertexColors, side: THREE.DoubleSide,
    polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
  }));

  // Thin lines between the cells.
  const lines = [];
  for (let c = 0; c <= cols; c++) lines.push(-hx + c * cw, -hy, 0, -hx + c * cw, hy, 0);
  for (let r = 0; r <= rows; r++) lines.push(-hx, -hy + r * ch, 0, hx, -hy + r * ch, 0);
  const lineGeo = new THREE.BufferGeometry();
  lineGeo.setAttribute('position', new THREE.Float32BufferAttribute(lines, 3));
  const grid = new THREE.LineSegments(lineGeo,
    new THREE.LineBasicMaterial({ color: 0x000000, transparent: true, opacity: 0.25 }));

  const obj = new THREE.Group();
  obj.add(mesh, grid);
  obj.matrixAutoUpdate = false;
  obj.matrix.copy(poseMatrix(s.pose));
  return {
    obj, kind: 'cells', mesh, rows, cols, on: null, onCount: 0,
    off: colorOf(s.color, 0xeeeeee), onColor: colorOf(s.on_color, 0x2060d0),
  };
}

function colourCells(entry, on) {
  const str = typeof on === 'string' ? on : '';
  const attr = entry.mesh.geometry.getAttribute('color');
  const a = attr.array;
  const n = entry.rows * entry.cols;
  let count = 0;
  for (let i = 0; i < n; i++) {
    const lit = str.charCodeAt(i) === 49; // '1'
    if (lit) count++;
    const c = lit ? entry.onColor : entry.off;
    for (let v = 0; v < 6; v++) {
      a[i * 18 + v * 3] = c.r;
      a[i * 18 + v * 3 + 1] = c.g;
      a[i * 18 + v * 3 + 2] = c.b;
    }
  }
  attr.needsUpdate = true;
  entry.on = on;
  entry.onCount = count;
}

function disposeObject(obj) {
  obj.traverse((o) => {
    if (o.geometry) o.geometry.dispose();
    if (o.material) o.material.dispose();
  });
}

// One shape of a frame in `cache` under `key`, (re)built into `group` when
// it changed; returns its cache entry, or null for a kind not drawn.
function syncShape(cache, group, key, s) {
  const sig = shapeSignature(s);
  let entry = cache.get(key);
  if (!entry || entry.sig !== sig) {
    if (entry) { group.remove(entry.obj); disposeObject(entry.obj); cache.delete(key); }
    entry = buildShape(s);
    if (!entry) return null;
    entry.sig = sig;
    cache.set(key, entry);
    group.add(entry.obj);
  }
  return entry;
}

// Drops what the frame no longer has.
function pruneShapes(cache, group, seen) {
  for (const [key, entry] of cache) {
    if (!seen.has(key)) { group.remove(entry.obj); disposeObject(entry.obj); cache.delete(key); }
  }
}

// The URDF's <visual> shapes of the robot (links without any are capsules).
const visualCache = new Map();
function drawVisuals(visuals) {
  const seen = new Set();
  let n = 0;
  (visuals || []).forEach((s, i) => {
    if (!s || !syncShape(visualCache, robotGroup, String(i), s)) return;
    seen.add(String(i));
    n++;
  });
  pruneShapes(visualCache, robotGroup, seen);
  return n;
}

function drawObjects(objects) {
  const seen = new Set();
  let nObjects = 0, nShapes = 0, cellsOn = 0, cells = 0;
  (objects || []).forEach((o, oi) => {
    if (!o) return;
    nObjects++;
    (o.shapes || []).forEach((s, si) => {
      if (!s) return;
      const key = oi + '/' + si;
      const entry = syncShape(shapeCache, objectsGroup, key, s);
      if (!entry) return;
      seen.add(key);
      nShapes++;
      if (entry.kind === 'cells') {
        if (entry.on !== s.on) colourCells(entry, s.on);
        cellsOn += entry.onCount;
        cells += entry.rows * entry.cols;
      }
    });
  });
  pruneShapes(shapeCache, objectsGroup, seen);
  return { objects: nObjects, shapes: nShapes, cells_on: cellsOn, cells };
}

// ------------------------------------------------------------ the trail ----

function ensureTrailCapacity(points) {
  if (trailPositions.length >= points * 3) return;
  const bigger = new Float32Array(Math.max(points, trailPositions.length / 3 * 2) * 3);
  bigger.set(trailPositions.subarray(0, trailCount * 3));
  trailPositions = bigger;
  trailLine.geometry.setAttribute('position', new THREE.BufferAttribute(trailPositions, 3));
}

function pushTrail(tool) {
  if (!isVec3(tool)) return;
  ensureTrailCapacity(trailCount + 1);
  trailPositions.set([tool[0], tool[1], tool[2]], trailCount * 3);
  trailCount++;
}

// Replay: the trail holds every frame's tool; the draw range shows the frames
// up to the current one.
const trailIndexOfFrame = [];
function buildReplayTrail(frames) {
  trailCount = 0;
  trailIndexOfFrame.length = 0;
  for (const f of frames) {
    pushTrail(f && f.tool);
    trailIndexOfFrame.push(trailCount); // points up to and including this frame
  }
  trailLine.geometry.getAttribute('position').needsUpdate = true;
}

function showTrail(points) {
  trailLine.geometry.setDrawRange(0, points);
  trailLine.geometry.getAttribute('position').needsUpdate = true;
  trailLine.visible = points > 0;
  return points;
}

// ------------------------------------------------------------- the draw ----

function goals() {
  return (app.doc && Array.isArray(app.doc.goals)) ? app.doc.goals : [];
}
function steps() {
  return (app.doc && Array.isArray(app.doc.steps)) ? app.doc.steps : [];
}
function currentStep() {
  const f = app.frame;
  if (!f || !Number.isInteger(f.step) || f.step < 0) return null;
  return steps()[f.step] || null;
}
function currentGoal() {
  const s = currentStep();
  return s && Number.isInteger(s.goal) ? s.goal : 0;
}

function drawFrame(f) {
  app.frame = f;
  const c = app.counts;
  c.links = robotPool.set(f.links);
  c.visuals = drawVisuals(f.visuals);
  Object.assign(c, drawObjects(f.objects));

  if (isVec3(f.tool)) {
    toolMesh.position.fromArray(f.tool);
    toolMesh.visible = true;
  } else {
    toolMesh.visible = false;
  }

  c.trail = showTrail(app.mode === 'live' ? trailCount : (trailIndexOfFrame[app.index] || 0));

  const step = currentStep();
  // Replay: the step's ghost while its move is under way; live: the frame
  // carries the mind's chosen move until the move is perceived.
  const ghostLinks = Array.isArray(f.ghost) ? f.ghost : (step && typeof f.t === 'number' && f.t < 1 ? step.ghost : null);
  const showGhost = !!(Array.isArray(ghostLinks) && ghostLinks.length);
  const nGhost = showGhost ? ghostPool.set(ghostLinks) : ghostPool.set([]);
  ghostGroup.visible = showGhost && nGhost > 0;
  c.ghost = ghostGroup.visible;

  drawCameraImage(f.camera_image);
  drawActionPanel();
  drawFrameLabel();
}

function drawCameraImage(url) {
  const panel = $('camera-panel');
  const img = $('camera-image');
  if (!url) { panel.hidden = true; return; }
  panel.hidden = false;
  if (img.dataset.src !== url) {
    img.dataset.src = url;
    img.hidden = false;
    $('camera-missing').hidden = true;
    img.src = url;
  }
}

function fmt(x, digits) {
  if (typeof x !== 'number' || !isFinite(x)) return '–';
  const d = digits === undefined ? 3 : digits;
  return Math.abs(x) >= 1000 ? x.toFixed(0) : String(Number(x.toFixed(d)));
}

function drawActionPanel() {
  const doc = app.doc;
  const f = app.frame;
  const stepIndex = f && Number.isInteger(f.step) ? f.step : -1;
  const all = steps();
  const upto = all.slice(0, Math.max(0, Math.min(all.length, stepIndex + 1)));
  const step = currentStep();
  const nGoals = goals().length;

  $('f-goal').textContent = nGoals ? `${currentGoal()} of ${nGoals}` : '–';
  $('f-step').textContent = stepIndex < 0 ? `start (${all.length} steps)` : `${stepIndex + 1} of ${all.length}`;
  $('f-retries').textContent = String(upto.filter((s) => s && s.retry === true).length);
  $('f-rit').textContent = step && typeof step.rit_s === 'number' ? `${fmt(step.rit_s * 1000, 2)} ms` : '–';
  $('f-evals').textContent = step && typeof step.evaluations === 'number' ? String(step.evaluations) : '–';

  const names = Array.isArray(doc.feature_names) ? doc.feature_names : [];
  const nFeatures = Math.max(names.length, nGoals ? (goals()[0] || []).length : 0);
  const box = $('charts');
  while (box.children.length > nFeatures) box.removeChild(box.lastChild);
  while (box.children.length < nFeatures) {
    const div = document.createElement('div');
    div.className = 'chart';
    div.innerHTML = '<div class="chart-title"><span class="name"></span><span class="value"></span></div><canvas></canvas>';
    box.appendChild(div);
  }
  for (let k = 0; k < nFeatures; k++) {
    const div = box.children[k];
    const unit = (doc.units || [])[k] || '';
    div.querySelector('.name').textContent = (names[k] || `feature ${k}`) + (unit ? ` [${unit}]` : '');
    const last = upto.length ? upto[upto.length - 1] : null;
    const v = last && Array.isArray(last.features) ? last.features[k] : undefined;
    div.querySelector('.value').textContent = typeof v === 'number' ? `${fmt(v)}${unit ? ' ' + unit : ''}` : '';
    drawChart(div.querySelector('canvas'), k, upto, currentGoal(), stepIndex >= 0);
  }
}

function drawChart(canvas, k, upto, goal, markGoal) {
  const css = getComputedStyle(document.documentElement);
  const colGoal = css.getPropertyValue('--goal').trim() || '#9fd27a';
  const colPerceived = css.getPropertyValue('--perceived').trim() || '#f0a030';
  const colPredicted = css.getPropertyValue('--predicted').trim() || '#52c4f2';
  const colMuted = css.getPropertyValue('--muted').trim() || '#8c96a3';

  const dpr = window.devicePixelRatio || 1;
  const w = Math.max(50, canvas.clientWidth || 300);
  const h = Math.max(40, canvas.clientHeight || 130);
  if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
    canvas.width = Math.round(w * dpr);
    canvas.height = Math.round(h * dpr);
  }
  const g = canvas.getContext('2d');
  g.setTransform(dpr, 0, 0, dpr, 0, 0);
  g.clearRect(0, 0, w, h);

  const G = goals().map((row) => (Array.isArray(row) ? row[k] : undefined));
  const tolArr = app.doc.tolerance;
  const tol = Array.isArray(tolArr) && typeof tolArr[k] === 'number' ? Math.abs(tolArr[k]) : 0;
  const values = [];
  G.forEach((v) => { if (typeof v === 'number') values.push(v - tol, v + tol); });
  for (const s of upto) {
    if (s && Array.isArray(s.features) && typeof s.features[k] === 'number') values.push(s.features[k]);
    if (s && Array.isArray(s.predicted) && typeof s.predicted[k] === 'number') values.push(s.predicted[k]);
  }
  let lo = values.length ? Math.min(...values) : 0;
  let hi = values.length ? Math.max(...values) : 1;
  if (!(hi > lo)) { lo -= 0.5; hi += 0.5; }
  const pad = (hi - lo) * 0.06;
  lo -= pad; hi += pad;

  const left = 44, right = 8, top = 6, bottom = 18;
  const nx = Math.max(1, G.length - 1);
  const X = (i) => left + (w - left - right) * (i / nx);
  const Yv = (v) => top + (h - top - bottom) * (1 - (v - lo) / (hi - lo));

  // axes and labels
  g.strokeStyle = 'rgba(140,150,163,0.35)';
  g.lineWidth = 1;
  g.beginPath();
  g.moveTo(left, top); g.lineTo(left, h - bottom); g.lineTo(w - right, h - bottom);
  g.stroke();
  g.fillStyle = colMuted;
  g.font = '10px system-ui, sans-serif';
  g.textAlign = 'right';
  g.textBaseline = 'middle';
  g.fillText(fmt(hi, 2), left - 4, Yv(hi));
  g.fillText(fmt(lo, 2), left - 4, Yv(lo));
  g.textAlign = 'center';
  g.textBaseline = 'top';
  const tickEvery = Math.max(1, Math.ceil(G.length / 10));
  for (let i = 0; i < G.length; i += tickEvery) g.fillText(String(i + 1), X(i), h - bottom + 3);

  // current goal
  if (markGoal && G.length) {
    g.strokeStyle = 'rgba(255,255,255,0.75)';
    g.setLineDash([3, 3]);
    g.beginPath();
    g.moveTo(X(goal - 1), top); g.lineTo(X(goal - 1), h - bottom);
    g.stroke();
    g.setLineDash([]);
  }

  // tolerance band and goals line
  const pts = G.map((v, i) => [i, v]).filter((p) => typeof p[1] === 'number');
  if (tol > 0 && pts.length > 1) {
    g.fillStyle = 'rgba(159,210,122,0.13)';
    g.beginPath();
    pts.forEach(([i, v], j) => (j ? g.lineTo(X(i), Yv(v + tol)) : g.moveTo(X(i), Yv(v + tol))));
    for (let j = pts.length - 1; j >= 0; j--) g.lineTo(X(pts[j][0]), Yv(pts[j][1] - tol));
    g.closePath();
    g.fill();
  }
  g.strokeStyle = colGoal;
  g.lineWidth = 1.5;
  g.beginPath();
  pts.forEach(([i, v], j) => (j ? g.lineTo(X(i), Yv(v)) : g.moveTo(X(i), Yv(v))));
  g.stroke();
  g.fillStyle = colGoal;
  for (const [i, v] of pts) { g.beginPath(); g.arc(X(i), Yv(v), 1.8, 0, 2 * Math.PI); g.fill(); }

  // predicted (rings) and perceived (dots) of the steps so far
  for (const s of upto) {
    if (!s || !Number.isInteger(s.goal)) continue;
    const x = X(s.goal - 1);  // goals are numbered from 1, as in the report
    if (Array.isArray(s.predicted) && typeof s.predicted[k] === 'number') {
      g.strokeStyle = colPredicted;
      g.lineWidth = 1.5;
      g.beginPath(); g.arc(x, Yv(s.predicted[k]), 4, 0, 2 * Math.PI); g.stroke();
    }
    if (Array.isArray(s.features) && typeof s.features[k] === 'number') {
      g.fillStyle = colPerceived;
      g.beginPath(); g.arc(x, Yv(s.features[k]), 2.6, 0, 2 * Math.PI); g.fill();
    }
  }
}

function drawFrameLabel() {
  const f = app.frame;
  if (app.mode === 'live') {
    $('live-status').textContent = `${app.liveCount} frames · ${steps().length} steps`;
    return;
  }
  const n = app.frames.length;
  const slider = $('slider');
  slider.max = String(Math.max(0, n - 1));
  slider.value = String(Math.max(0, app.index));
  if (!f) { $('frame-label').textContent = 'no frames'; return; }
  const stepText = Number.isInteger(f.step) && f.step >= 0 ? `move ${f.step + 1}` : 'start';
  const t = typeof f.t === 'number' ? ` · t ${f.t.toFixed(2)}` : '';
  $('frame-label').textContent = `frame ${app.index} / ${n - 1} · ${stepText}${t}`;
}

// -------------------------------------------------------- view and size ----

function fitView() {
  scene.updateMatrixWorld(true);
  const box = new THREE.Box3();
  for (const group of [robotGroup, objectsGroup]) {
    group.traverse((o) => {
      if (!o.visible || !o.geometry) return;
      // visible only if every ancestor is visible
      for (let p = o.parent; p; p = p.parent) if (!p.visible) return;
      if (!o.geometry.boundingBox) o.geometry.computeBoundingBox();
      box.union(o.geometry.boundingBox.clone().applyMatrix4(o.matrixWorld));
    });
  }
  for (let i = 0; i < trailCount; i++) {
    box.expandByPoint(tmpA.fromArray(trailPositions, i * 3));
  }
  const center = new THREE.Vector3();
  let radius = 1;
  if (!box.isEmpty()) {
    box.getCenter(center);
    radius = Math.max(0.1, box.getSize(new THREE.Vector3()).length() / 2);
  }
  const fov = orbitCamera.fov * Math.PI / 180;
  const aspect = Math.max(0.2, orbitCamera.aspect);
  const halfAngle = Math.min(fov, 2 * Math.atan(Math.tan(fov / 2) * aspect)) / 2;
  const distance = radius / Math.sin(halfAngle) * 1.05;
  // From behind the robot's right shoulder, above: the robot faces +x.
  const dir = new THREE.Vector3(-0.9, -1.1, 0.75).normalize();
  orbitCamera.position.copy(center).addScaledVector(dir, distance);
  orbitCamera.near = Math.max(0.001, distance / 200);
  orbitCamera.far = distance * 50;
  orbitCamera.updateProjectionMatrix();
  controls.target.copy(center);
  controls.update();

  // the ground grid, 10 cm cells, under the scene
  if (grid) { helpersGroup.remove(grid); disposeObject(grid); }
  const size = box.isEmpty() ? 2 : Math.max(1, Math.ceil(Math.max(box.max.x - box.min.x, box.max.y - box.min.y) * 1.6 * 5) / 5);
  const divisions = Math.min(100, Math.round(size / 0.1));
  grid = new THREE.GridHelper(size, divisions, 0x5a6472, 0x3a414c);
  grid.rotation.x = Math.PI / 2;      // GridHelper lies in xz; the ground is xy
  grid.position.set(center.x, center.y, box.isEmpty() ? 0 : box.min.z);
  helpersGroup.add(grid);
}

function makeWorldCamera(cam) {
  const w = cam.width, h = cam.height;
  const fx = cam.fx, fy = cam.fy || cam.fx;
  const cx = typeof cam.cx === 'number' ? cam.cx : w / 2;
  const cy = typeof cam.cy === 'number' ? cam.cy : h / 2;
  const near = 0.01, far = 100;
  const c = new THREE.PerspectiveCamera(2 * Math.atan(h / 2 / fy) * 180 / Math.PI, w / h, near, far);
  // OpenCV axes (x right, y down, z forward) -> three's (y up, looking along -z).
  const m = poseMatrix(cam.pose).multiply(new THREE.Matrix4().makeRotationX(Math.PI));
  m.decompose(c.position, c.quaternion, c.scale);
  c.scale.set(1, 1, 1);
  c.updateMatrixWorld(true);
  // The pinhole projection, principal point included (equal to fov/aspect
  // when cx, cy are the image centre). Rows of the clip-space matrix.
  c.projectionMatrix.set(
    2 * fx / w, 0, 1 - 2 * cx / w, 0,
    0, 2 * fy / h, 2 * cy / h - 1, 0,
    0, 0, -(far + near) / (far - near), -2 * far * near / (far - near),
    0, 0, -1, 0,
  );
  c.projectionMatrixInverse.getInverse(c.projectionMatrix);
  return c;
}

function validCamera(cam) {
  return cam && cam.width > 0 && cam.height > 0 && cam.fx > 0 && Array.isArray(cam.pose) && cam.pose.length === 16;
}

function setCameraView(on) {
  const want = !!on && !!worldCamera;
  app.cameraView = want;
  controls.enabled = !want;
  $('btn-camera').classList.toggle('on', want);
  $('viewport').classList.toggle('camera-view', want);
  resize();
  publishState();
}

function resize() {
  if (!renderer) return;
  const vp = $('viewport');
  if (app.cameraView && worldCamera) {
    const cam = app.doc.camera;
    renderer.setSize(cam.width, cam.height);
  } else {
    const w = Math.max(1, vp.clientWidth), h = Math.max(1, vp.clientHeight);
    renderer.setSize(w, h);
    orbitCamera.aspect = w / h;
    orbitCamera.updateProjectionMatrix();
  }
  render();
}

function render() {
  if (!renderer) return;
  renderer.render(scene, app.cameraView && worldCamera ? worldCamera : orbitCamera);
}

// ------------------------------------------------------------- controls ----

function goTo(i) {
  const n = app.frames.length;
  if (!n) return;
  const j = Math.max(0, Math.min(n - 1, i));
  if (j !== app.index) { app.index = j; app.dirty = true; }
}

function isMoveEnd(f) { return f && f.t === 1 && Number.isInteger(f.step) && f.step >= 0; }

function nextMove() {
  for (let i = app.index + 1; i < app.frames.length; i++) if (isMoveEnd(app.frames[i])) return goTo(i);
  goTo(app.frames.length - 1);
}

function previousMove() {
  for (let i = app.index - 1; i > 0; i--) if (isMoveEnd(app.frames[i])) return goTo(i);
  goTo(0);
}

function setPlaying(on) {
  if (app.mode !== 'replay' || !app.frames.length) on = false;
  if (on && app.index >= app.frames.length - 1) goTo(0);
  app.playing = !!on;
  app.lastTick = performance.now();
  const b = $('btn-play');
  b.textContent = app.playing ? 'pause' : 'play';
  b.classList.toggle('on', app.playing);
}

function bindControls() {
  $('btn-play').addEventListener('click', () => setPlaying(!app.playing));
  $('btn-back').addEventListener('click', () => { setPlaying(false); goTo(app.index - 1); });
  $('btn-fwd').addEventListener('click', () => { setPlaying(false); goTo(app.index + 1); });
  $('btn-prev-move').addEventListener('click', () => { setPlaying(false); previousMove(); });
  $('btn-next-move').addEventListener('click', () => { setPlaying(false); nextMove(); });
  $('slider').addEventListener('input', (e) => { setPlaying(false); goTo(parseInt(e.target.value, 10)); });
  $('btn-camera').addEventListener('click', () => setCameraView(!app.cameraView));
  $('btn-fit').addEventListener('click', () => { if (app.cameraView) setCameraView(false); fitView(); });

  document.addEventListener('keydown', (e) => {
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    if (e.target && e.target.tagName === 'INPUT' && e.target.type !== 'range') return;
    const replay = app.mode === 'replay';
    switch (e.key) {
      case ' ': if (replay) setPlaying(!app.playing); break;
      case 'ArrowLeft': if (replay) { setPlaying(false); e.shiftKey ? previousMove() : goTo(app.index - 1); } break;
      case 'ArrowRight': if (replay) { setPlaying(false); e.shiftKey ? nextMove() : goTo(app.index + 1); } break;
      case 'ArrowUp': if (replay) { setPlaying(false); previousMove(); } break;
      case 'ArrowDown': if (replay) { setPlaying(false); nextMove(); } break;
      case 'Home': if (replay) { setPlaying(false); goTo(0); } break;
      case 'End': if (replay) { setPlaying(false); goTo(app.frames.length - 1); } break;
      case 'c': if (worldCamera) setCameraView(!app.cameraView); break;
      case 'f': if (app.cameraView) setCameraView(false); fitView(); break;
      default: return;
    }
    e.preventDefault();
    if (e.key === ' ' && document.activeElement && document.activeElement.tagName === 'BUTTON') {
      document.activeElement.blur(); // space would also click the focused button
    }
  });
}

// ----------------------------------------------------------------- loop ----

function loop(now) {
  requestAnimationFrame(loop);
  if (app.error) return;
  if (app.mode === 'replay' && app.playing) {
    const elapsed = now - app.lastTick;
    if (elapsed >= PLAY_INTERVAL_MS) {
      const advance = Math.floor(elapsed / PLAY_INTERVAL_MS);
      app.lastTick += advance * PLAY_INTERVAL_MS;
      if (app.index + advance >= app.frames.length - 1) {
        goTo(app.frames.length - 1);
        setPlaying(false);
      } else {
        goTo(app.index + advance);
      }
    }
  }
  if (app.mode === 'live' && app.pendingFrame) {
    const f = app.pendingFrame;
    app.pendingFrame = null;
    app.frame = f;
    app.dirty = true;
  }
  if (!app.cameraView) controls.update();
  if (app.dirty) drawNow();
  else render();
}

// Draws the current frame's content, renders, and publishes the state.
function drawNow() {
  app.dirty = false;
  const f = app.mode === 'live' ? app.frame : app.frames[app.index];
  if (f) {
    drawFrame(f);
    if (!app.fitted) { fitView(); app.fitted = true; }
  } else {
    drawActionPanel();
    drawFrameLabel();
  }
  render();
  publishState();
}

// ----------------------------------------------------------------- data ----

function applyDocument(doc) {
  if (!doc || typeof doc !== 'object') throw new Error('the document is not a JSON object');
  app.doc = doc;
  if (!Array.isArray(doc.steps)) doc.steps = [];
  const info = [];
  if (doc.action) info.push(`<b>${escapeHtml(doc.action)}</b>`);
  if (doc.strategy) info.push(`strategy <b>${escapeHtml(doc.strategy)}</b>`);
  if (doc.config) info.push(escapeHtml(doc.config));
  if (doc.report) info.push(escapeHtml(doc.report));
  $('run-info').innerHTML = info.join(' · ');
  $('action-name').textContent = doc.action || '';
  worldCamera = validCamera(doc.camera) ? makeWorldCamera(doc.camera) : null;
  $('btn-camera').hidden = !worldCamera;
  if (!worldCamera && app.cameraView) setCameraView(false);
}

function escapeHtml(s) {
  return String(s).replace(/[&<>"']/g, (ch) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' }[ch]));
}

async function fetchJson(url) {
  const r = await fetch(url, { cache: 'no-store' });
  if (!r.ok) throw new Error(`GET ${url}: HTTP ${r.status}`);
  try {
    return await r.json();
  } catch (e) {
    throw new Error(`GET ${url}: not JSON (${e.message})`);
  }
}

async function startReplay() {
  const doc = await fetchJson('/api/replay');
  applyDocument(doc);
  app.frames = Array.isArray(doc.frames) ? doc.frames : [];
  buildReplayTrail(app.frames);
  $('controls').hidden = false;

  const n = app.frames.length;
  const want = params.get('frame');
  let start = 0;
  if (want === 'last') start = n - 1;
  else if (want !== null && /^-?\d+$/.test(want)) start = parseInt(want, 10);
  app.index = n ? Math.max(0, Math.min(n - 1, start)) : -1;

  if (!n) showMessage('The replay has no frames.', false);
  drawNow();
  if (params.get('view') === 'camera') setCameraView(true);
  setPlaying(params.get('play') === '1' || params.get('play') === 'true');
  publishState();
}

function startLive() {
  $('controls').hidden = true;
  $('live-status').hidden = false;
  $('live-status').textContent = 'connecting…';
  const wsUrl = `${location.protocol === 'https:' ? 'wss:' : 'ws:'}//${location.host}/api/live`;
  let connectedOnce = false;

  const connect = () => {
    let ws;
    try {
      ws = new WebSocket(wsUrl);
    } catch (e) {
      fail(`WebSocket ${wsUrl}: ${e.message}`);
      return;
    }
    let gotDocument = false;
    ws.onmessage = (ev) => {
      let msg;
      try { msg = JSON.parse(ev.data); } catch (e) { console.warn('cgda-view: bad live message', e); return; }
      if (!gotDocument) {
        gotDocument = true;
        connectedOnce = true;
        try { applyDocument(msg); } catch (e) { fail(e.message); ws.close(); return; }
        showMessage('', false);
        if (params.get('view') === 'camera' && !app.cameraView) setCameraView(true);
        app.dirty = true;
        if (!app.frame) { drawNow(); }
        return;
      }
      if (msg && msg.frame) {
        app.liveCount++;
        pushTrail(msg.frame.tool);
        app.pendingFrame = msg.frame;   // only the latest frame is kept
      } else if (msg && msg.step) {
        app.doc.steps.push(msg.step);
        app.dirty = true;
      }
    };
    ws.onopen = () => { $('live-status').textContent = 'connected'; };
    ws.onclose = () => {
      if (app.error) return;
      $('live-status').textContent = 'disconnected, retrying…';
      if (!connectedOnce) showMessage(`No live data yet from ${wsUrl}; retrying…`, false);
      setTimeout(connect, 2000);
    };
    ws.onerror = () => { /* onclose follows and retries */ };
  };
  connect();
}

async function main() {
  writeState({ ready: false });
  try {
    initScene();
  } catch (e) {
    fail(`WebGL is not available: ${e.message || e}`);
    return;
  }
  bindControls();
  try {
    const session = await fetchJson('/api/session');
    app.mode = session && session.mode === 'live' ? 'live' : 'replay';
    const badge = $('mode');
    badge.textContent = app.mode;
    badge.className = `badge ${app.mode}`;
    if (app.mode === 'live') startLive();
    else await startReplay();
  } catch (e) {
    fail(e.message || String(e));
    return;
  }
  requestAnimationFrame(loop);
}

main();
