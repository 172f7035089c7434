// The nrg structure viewer: the mesh of structure.ply with orbit controls, and layers for the
// samples (active and inactive, as in Fig. 6 of Huang, Guibas & Mitra 2014), the curves, the
// patches (by patch or by score), the location points and, when present, the texels.
// All data is embedded in the page by `nrg view`; nothing is fetched.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { parsePly } from './ply.js';

const GREY = [0.78, 0.78, 0.78];
const ACTIVE = [220 / 255, 30 / 255, 30 / 255];
const INACTIVE = [150 / 255, 150 / 255, 150 / 255];
// While the view moves, a renderer slower than this per frame draws the coarse surface instead.
const SLOW_FRAME_MS = 40;
const COARSE_TRIANGLES = 12000;  // meshes of more than twice this get a coarse stand-in
const STOP_DELAY_MS = 150;  // the full surface returns this long after the last movement

function embedded(id) {
  const el = document.getElementById(id);
  return el ? el.textContent.trim() : '';
}

function embeddedJson(id) {
  const text = embedded(id);
  return text && text !== 'null' ? JSON.parse(text) : null;
}

function embeddedBytes(id) {
  const text = embedded(id);
  if (!text) return null;
  const bin = atob(text);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) out[i] = bin.charCodeAt(i);
  return out;
}

/** The colour of patch i: golden-angle hues, as structure.ply's face colours. */
function patchColour(i) {
  const h = ((0.618033988749895 * i) % 1) * 6;
  const s = 0.65, v = 0.95, c = v * s, x = c * (1 - Math.abs((h % 2) - 1)), m = v - c;
  const table = [[c, x, 0], [x, c, 0], [0, c, x], [0, x, c], [x, 0, c], [c, 0, x]];
  return table[Math.min(5, Math.floor(h))].map((t) => t + m);
}

/** A cool-to-warm ramp over t in [0, 1]: low scores blue, high scores red. */
function scoreColour(t) {
  const u = Math.min(1, Math.max(0, t));
  const lo = [0.23, 0.3, 0.75], mid = [0.87, 0.87, 0.87], hi = [0.71, 0.02, 0.15];
  const [a, b, s] = u < 0.5 ? [lo, mid, 2 * u] : [mid, hi, 2 * u - 1];
  return a.map((x, k) => x + (b[k] - x) * s);
}

function buildSurface(ply) {
  const vert = ply.elements.vertex, face = ply.elements.face;
  if (!vert || !face) throw new Error('structure.ply has no vertex or face element');
  const { x, y, z } = vert.properties;
  const list = face.properties.vertex_indices || face.properties.vertex_index;
  if (!x || !y || !z || !list) throw new Error('structure.ply lacks x, y, z or vertex_indices');
  const corners = [];
  const faceOfTriangle = [];
  for (let f = 0; f < face.count; ++f) {
    const a = list.offsets[f], b = list.offsets[f + 1];
    for (let k = a + 1; k + 1 < b; ++k) {
      corners.push(list.values[a], list.values[k], list.values[k + 1]);
      faceOfTriangle.push(f);
    }
  }
  const nv = vert.count;
  const position = new Float32Array(3 * nv);
  for (let v = 0; v < nv; ++v) position.set([x[v], y[v], z[v]], 3 * v);
  // Smooth normals: area-weighted face normals summed at the vertices.
  const normal = new Float32Array(3 * nv);
  const p = (v) => new THREE.Vector3(position[3 * v], position[3 * v + 1], position[3 * v + 2]);
  const n = new THREE.Vector3();
  for (let t = 0; t < corners.length; t += 3) {
    const a = p(corners[t]), b = p(corners[t + 1]), c = p(corners[t + 2]);
    n.crossVectors(b.sub(a), c.sub(a));
    for (let k = 0; k < 3; ++k) for (let d = 0; d < 3; ++d) normal[3 * corners[t + k] + d] += n.getComponent(d);
  }
  for (let v = 0; v < nv; ++v) {
    const l = Math.hypot(normal[3 * v], normal[3 * v + 1], normal[3 * v + 2]) || 1;
    for (let d = 0; d < 3; ++d) normal[3 * v + d] /= l;
  }
  const box = new THREE.Box3().setFromBufferAttribute(new THREE.BufferAttribute(position, 3));
  const sphere = new THREE.Sphere(box.getCenter(new THREE.Vector3()), 0);
  for (let v = 0; v < nv; ++v) sphere.radius = Math.max(sphere.radius, sphere.center.distanceTo(p(v)));
  // The input face id of each file face (structure.ply's input_face), else the identity.
  const inputFace = face.properties.input_face;
  return { corners, faceOfTriangle, faceCount: face.count, vertexCount: nv, position, normal, sphere, inputFace };
}

/**
 * An indexed geometry whose triangles take their file face's colour: a vertex is split once per
 * distinct colour of the faces around it, so a mesh coloured by patches keeps about one vertex
 * per mesh vertex (a third of what per-triangle colours need: software renderers are
 * vertex-bound).
 */
function colouredGeometry(surface, faceColour) {
  const { corners, faceOfTriangle, position, normal } = surface;
  const keyOfColour = new Map();
  const faceKey = new Int32Array(surface.faceCount);
  for (let f = 0; f < surface.faceCount; ++f) {
    const c = `${faceColour[3 * f]},${faceColour[3 * f + 1]},${faceColour[3 * f + 2]}`;
    if (!keyOfColour.has(c)) keyOfColour.set(c, keyOfColour.size);
    faceKey[f] = keyOfColour.get(c);
  }
  const firstKey = new Int32Array(surface.vertexCount).fill(-1);
  const firstCopy = new Int32Array(surface.vertexCount);
  const extra = new Map();
  const source = [], sourceFace = [];
  const index = new Uint32Array(corners.length);
  for (let i = 0; i < corners.length; ++i) {
    const v = corners[i], f = faceOfTriangle[Math.floor(i / 3)], key = faceKey[f];
    let copy;
    if (firstKey[v] < 0) {
      firstKey[v] = key;
      copy = firstCopy[v] = source.length;
      source.push(v);
      sourceFace.push(f);
    } else if (firstKey[v] === key) {
      copy = firstCopy[v];
    } else {
      const id = `${v}:${key}`;
      copy = extra.get(id);
      if (copy === undefined) {
        copy = source.length;
        extra.set(id, copy);
        source.push(v);
        sourceFace.push(f);
      }
    }
    index[i] = copy;
  }
  const m = source.length;
  const pos = new Float32Array(3 * m), nor = new Float32Array(3 * m), col = new Float32Array(3 * m);
  for (let k = 0; k < m; ++k) {
    pos.set(position.subarray(3 * source[k], 3 * source[k] + 3), 3 * k);
    nor.set(normal.subarray(3 * source[k], 3 * source[k] + 3), 3 * k);
    col.set(faceColour.subarray(3 * sourceFace[k], 3 * sourceFace[k] + 3), 3 * k);
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  g.setAttribute('normal', new THREE.BufferAttribute(nor, 3));
  g.setAttribute('color', new THREE.BufferAttribute(col, 3));
  g.setIndex(new THREE.BufferAttribute(index, 1));
  g.boundingSphere = surface.sphere.clone();
  return g;
}

/**
 * A coarse stand-in for the surface while the view moves on a slow renderer: vertex clustering
 * on a grid (Rossignac & Borrel 1993) down to about `target` triangles. Built once; its colour
 * attribute is filled by paintCoarse(). Returns null when the mesh is small enough already.
 */
function coarseSurface(surface, target) {
  const { corners, faceOfTriangle, position, normal, sphere } = surface;
  const nt = faceOfTriangle.length;
  if (nt <= 2 * target) return null;
  // Cell size from the area: a surface of area A meets about A / h² cells of size h.
  let area = 0;
  for (let t = 0; t < corners.length; t += 3) {
    const a = 3 * corners[t], b = 3 * corners[t + 1], c = 3 * corners[t + 2];
    const u = [position[b] - position[a], position[b + 1] - position[a + 1], position[b + 2] - position[a + 2]];
    const v = [position[c] - position[a], position[c + 1] - position[a + 1], position[c + 2] - position[a + 2]];
    area += 0.5 * Math.hypot(u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]);
  }
  const h = Math.sqrt(area / (target / 2));
  if (!(h > 0) || !Number.isFinite(h)) return null;
  const origin = sphere.center.clone().subScalar(sphere.radius);
  const k = Math.ceil((2 * sphere.radius) / h) + 1;
  const index = (x) => Math.min(k - 1, Math.max(0, Math.floor(x / h)));
  const cellOf = new Map();
  const cell = new Int32Array(surface.vertexCount);
  const sum = [];
  for (let v = 0; v < surface.vertexCount; ++v) {
    const ix = index(position[3 * v] - origin.x);
    const iy = index(position[3 * v + 1] - origin.y);
    const iz = index(position[3 * v + 2] - origin.z);
    const key = (iz * k + iy) * k + ix;
    let c = cellOf.get(key);
    if (c === undefined) {
      c = sum.length;
      cellOf.set(key, c);
      sum.push([0, 0, 0, 0, 0, 0, 0]);
    }
    cell[v] = c;
    const acc = sum[c];
    for (let d = 0; d < 3; ++d) {
      acc[d] += position[3 * v + d];
      acc[3 + d] += normal[3 * v + d];
    }
    acc[6] += 1;
  }
  const kept = [];
  const seen = new Set();
  for (let t = 0; t < nt; ++t) {
    const a = cell[corners[3 * t]], b = cell[corners[3 * t + 1]], c = cell[corners[3 * t + 2]];
    if (a === b || b === c || a === c) continue;
    const [p, q, r] = [a, b, c].sort((x, y) => x - y);
    const key = `${p},${q},${r}`;  // two triangles on the same cells would z-fight
    if (seen.has(key)) continue;
    seen.add(key);
    kept.push(t);
  }
  if (!kept.length) return null;
  const pos = new Float32Array(9 * kept.length), nor = new Float32Array(9 * kept.length);
  kept.forEach((t, i) => {
    for (let j = 0; j < 3; ++j) {
      const acc = sum[cell[corners[3 * t + j]]];
      const l = Math.hypot(acc[3], acc[4], acc[5]) || 1;
      for (let d = 0; d < 3; ++d) {
        pos[9 * i + 3 * j + d] = acc[d] / acc[6];
        nor[9 * i + 3 * j + d] = acc[3 + d] / l;
      }
    }
  });
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  g.setAttribute('normal', new THREE.BufferAttribute(nor, 3));
  g.setAttribute('color', new THREE.BufferAttribute(new Float32Array(9 * kept.length), 3));
  g.boundingSphere = sphere.clone();
  return { geometry: g, faceOfTriangle: kept.map((t) => faceOfTriangle[t]) };
}

/** Gives each coarse triangle the colour of the file face it came from. */
function paintCoarse(coarse, faceColour) {
  const attr = coarse.geometry.getAttribute('color');
  coarse.faceOfTriangle.forEach((f, i) => {
    for (let j = 0; j < 3; ++j) attr.array.set(faceColour.subarray(3 * f, 3 * f + 3), 9 * i + 3 * j);
  });
  attr.needsUpdate = true;
}

function meanEdgeLength(surface) {
  const { corners, position } = surface;
  let sum = 0, n = 0;
  for (let t = 0; t < corners.length && n < 30000; t += 3, ++n) {
    const a = 3 * corners[t], b = 3 * corners[t + 1];
    sum += Math.hypot(position[a] - position[b], position[a + 1] - position[b + 1], position[a + 2] - position[b + 2]);
  }
  return n ? sum / n : 1;
}

class Viewer {
  constructor() {
    this.structure = embeddedJson('nrg-structure');
    this.texels = embeddedJson('nrg-texels');
    const meshBytes = embeddedBytes('nrg-structure-ply');
    if (!this.structure || !meshBytes) throw new Error('the page holds no structure data; write it with `nrg view DIR`');
    this.surface = buildSurface(parsePly(meshBytes));
    const sampleBytes = embeddedBytes('nrg-samples-ply');
    this.samplesPly = sampleBytes ? parsePly(sampleBytes) : null;

    this.canvas = document.getElementById('view');
    this.renderer = new THREE.WebGLRenderer({ canvas: this.canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xf4f4f2);
    this.camera = new THREE.PerspectiveCamera(40, 1, 1e-3, 1e3);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x555560, 1.6));
    this.light = new THREE.DirectionalLight(0xffffff, 1.6);
    this.camera.add(this.light);
    this.light.position.set(0.3, 0.6, 1);
    this.scene.add(this.camera);

    this.edge = meanEdgeLength(this.surface);
    const spacing = this.structure.parameters && this.structure.parameters.spacing;
    this.markerRadius = spacing > 0 ? 0.1 * spacing : 2 * this.edge;

    this.inputToFaces = this.mapInputFaces();
    this.layers = {};
    this.material = new THREE.MeshLambertMaterial({
      vertexColors: true, side: THREE.DoubleSide, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
    });
    this.layers.surface = new THREE.Mesh(new THREE.BufferGeometry(), this.material);
    this.coarseSurface = coarseSurface(this.surface, COARSE_TRIANGLES);
    this.coarse = this.coarseSurface ? new THREE.Mesh(this.coarseSurface.geometry, this.material) : null;
    this.layers.curves = this.buildCurves();
    this.layers.samples = this.buildSamples();
    this.layers.locations = this.buildLocations();
    for (const obj of Object.values(this.layers)) if (obj) this.scene.add(obj);
    this.colouring = 'patch';
    this.patchesOn = true;
    this.texelsOn = false;
    this.recolour();

    this.controls = new OrbitControls(this.camera, this.canvas);
    this.controls.addEventListener('change', () => this.render());
    // A wheel step fires start, change and end at once: wait a little before the full frame.
    this.controls.addEventListener('start', () => {
      clearTimeout(this.stopTimer);
      this.setMoving(true);
    });
    this.controls.addEventListener('end', () => {
      clearTimeout(this.stopTimer);
      this.stopTimer = setTimeout(() => this.setMoving(false), STOP_DELAY_MS);
    });
    this.moving = false;
    this.lastFrameMs = 0;
    this.slowFrameMs = SLOW_FRAME_MS;
    this.frame();
    window.addEventListener('resize', () => this.resize());
    this.resize();
  }

  /** File faces of structure.ply for each input face id of structure.json. */
  mapInputFaces() {
    const map = new Map();
    const s = this.surface;
    for (let f = 0; f < s.faceCount; ++f) {
      const id = s.inputFace ? s.inputFace[f] : f;
      if (!map.has(id)) map.set(id, []);
      map.get(id).push(f);
    }
    return map;
  }

  /** Colours the surface: patches (by patch or score), texels, or plain grey. */
  recolour() {
    const colour = new Float32Array(this.surface.faceCount * 3);
    for (let f = 0; f < this.surface.faceCount; ++f) colour.set(GREY, 3 * f);
    const paint = (inputFaces, rgb) => {
      for (const id of inputFaces) for (const f of this.inputToFaces.get(id) || []) colour.set(rgb, 3 * f);
    };
    if (this.texelsOn && this.texels) {
      (this.texels.texels || []).forEach((t, i) => paint(t.faces || [], patchColour(i)));
    } else if (this.patchesOn) {
      const patches = this.structure.patches || [];
      const scores = patches.map((p) => p.score);
      const lo = Math.min(...scores), hi = Math.max(...scores);
      patches.forEach((p, i) => {
        const rgb = this.colouring === 'score' ? scoreColour(hi > lo ? (p.score - lo) / (hi - lo) : 1) : patchColour(i);
        paint(p.faces || [], rgb);
      });
    }
    const mesh = this.layers.surface;
    mesh.geometry.dispose();
    mesh.geometry = colouredGeometry(this.surface, colour);
    if (this.coarseSurface) paintCoarse(this.coarseSurface, colour);
  }

  buildCurves() {
    const pts = [];
    for (const c of this.structure.curves || []) {
      for (let k = 0; k + 1 < c.points.length; ++k) pts.push(...c.points[k], ...c.points[k + 1]);
    }
    if (!pts.length) return null;
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(pts), 3));
    return new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: 0x14206e }));
  }

  spheres(centres, colours, radius) {
    if (!centres.length) return null;
    const mesh = new THREE.InstancedMesh(new THREE.SphereGeometry(radius, 12, 8), new THREE.MeshLambertMaterial(), centres.length);
    const m = new THREE.Matrix4();
    centres.forEach((c, i) => {
      mesh.setMatrixAt(i, m.makeTranslation(c[0], c[1], c[2]));
      mesh.setColorAt(i, new THREE.Color(...colours[i]));
    });
    return mesh;
  }

  buildSamples() {
    const ply = this.samplesPly;
    if (!ply || !ply.elements.vertex) return null;
    const v = ply.elements.vertex.properties;
    const active = new Set((this.structure.samples && this.structure.samples.active) || []);
    const centres = [], colours = [];
    for (let i = 0; i < ply.elements.vertex.count; ++i) {
      centres.push([v.x[i], v.y[i], v.z[i]]);
      colours.push(active.has(v.input_vertex ? v.input_vertex[i] : -1) ? ACTIVE : INACTIVE);
    }
    return this.spheres(centres, colours, this.markerRadius);
  }

  buildLocations() {
    const points = this.structure.location_points || [];
    const gold = [0.95, 0.72, 0.1];
    return this.spheres(points.map((p) => p.position), points.map(() => gold), 1.6 * this.markerRadius);
  }

  /** Shows or hides a layer: surface, samples, curves, patches, locations or texels. */
  setLayer(name, on) {
    if (name === 'patches') {
      this.patchesOn = on;
      this.recolour();
    } else if (name === 'texels') {
      this.texelsOn = on && !!this.texels;
      this.recolour();
    } else if (this.layers[name]) {
      this.layers[name].visible = on;
    }
    this.render();
  }

  setColouring(mode) {
    this.colouring = mode;
    const scores = (this.structure.patches || []).map((p) => p.score);
    document.getElementById('legend').textContent =
      mode === 'score' && scores.length
        ? `score ${Math.min(...scores).toFixed(3)} (blue) to ${Math.max(...scores).toFixed(3)} (red)`
        : '';
    this.recolour();
    this.render();
  }

  frame() {
    const s = this.surface.sphere;
    const d = s.radius / Math.sin((this.camera.fov * Math.PI) / 360);
    this.camera.near = d / 100;
    this.camera.far = d * 10;
    this.camera.position.copy(s.center).add(new THREE.Vector3(0.35, 0.45, 1).normalize().multiplyScalar(d));
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(s.center);
    this.controls.update();
  }

  resize() {
    const w = this.canvas.clientWidth, h = this.canvas.clientHeight;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / Math.max(1, h);
    this.camera.updateProjectionMatrix();
    this.render();
  }

  /**
   * While the view moves, draws the coarse surface when full frames are slow (software
   * rendering, weak GPUs); on a fast renderer nothing changes.
   */
  setMoving(moving) {
    this.moving = moving;
    this.render();
  }

  /** Triangles of the full and of the coarse surface (0 when there is none). */
  triangleCounts() {
    const count = (g) => (g.index ? g.index.count : g.getAttribute('position').count) / 3;
    return { full: count(this.layers.surface.geometry), coarse: this.coarse ? count(this.coarse.geometry) : 0 };
  }

  /** True when the frame being drawn uses the coarse surface. */
  usesCoarse() {
    return this.moving && !!this.coarse && this.lastFrameMs > this.slowFrameMs && this.layers.surface.visible;
  }

  render() {
    const coarse = this.usesCoarse();
    const full = this.layers.surface;
    if (coarse) {
      full.visible = false;
      this.scene.add(this.coarse);
    }
    const t0 = performance.now();
    this.renderer.render(this.scene, this.camera);
    if (coarse) {
      this.scene.remove(this.coarse);
      full.visible = true;
    } else if (!this.moving) {
      // Time the full frame (finishing it) so the next movement knows whether to go coarse.
      const gl = this.renderer.getContext();
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, this.pixel || (this.pixel = new Uint8Array(4)));
      this.lastFrameMs = performance.now() - t0;
    }
  }

  /**
   * Milliseconds per frame over n frames while orbiting (for the tests and the benchmark); with
   * moving = true, as while the user drags the view.
   */
  timeFrames(n, moving = false) {
    this.render();
    this.moving = moving;
    const gl = this.renderer.getContext();
    const pixel = new Uint8Array(4);
    const t0 = performance.now();
    for (let i = 0; i < n; ++i) {
      this.camera.position.sub(this.controls.target).applyAxisAngle(this.camera.up, 0.05).add(this.controls.target);
      this.camera.lookAt(this.controls.target);
      this.render();
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);  // waits for the frame
    }
    this.moving = false;
    return (performance.now() - t0) / n;
  }
}

function fillSummary(viewer) {
  const s = viewer.structure;
  const patches = s.patches || [];
  const count = (k) => patches.filter((p) => p.pattern === k).length;
  const lp = s.lp || {};
  const rows = [
    ['pattern', s.pattern],
    ['mesh', `${s.mesh ? s.mesh.vertices : '?'} vertices, ${s.mesh ? s.mesh.faces : '?'} faces`],
    ['location points', (s.location_points || []).length],
    ['curves', (s.curves || []).length],
    ['patches', `${patches.length} (${count('tri')} tri, ${count('quad')} quad)`],
    ['samples', `${(s.samples && s.samples.input || []).length} input, ${(s.samples && s.samples.active || []).length} active`],
    ['LP', `${lp.status || '?'}, ${lp.integral ? 'integral' : 'fractional, rounded'}, ${lp.solves ?? '?'} solves`],
    ['LP size', `${lp.variables ?? '?'} variables, ${lp.constraints ?? '?'} constraints`],
    ['LP objective', typeof lp.objective === 'number' ? lp.objective.toFixed(4) : '?'],
    ['iterations', `${s.iterations ?? '?'}${s.converged ? ' (converged)' : ''}`],
  ];
  for (const [k, v] of Object.entries(s.timings || {})) rows.push([`t ${k}`, `${Number(v).toFixed(2)} s`]);
  const table = document.getElementById('summary');
  for (const [k, v] of rows) {
    const tr = table.insertRow();
    tr.insertCell().textContent = k;
    tr.insertCell().textContent = String(v);
  }
}

function wire(viewer) {
  for (const box of document.querySelectorAll('input[data-layer]')) {
    box.addEventListener('change', () => viewer.setLayer(box.dataset.layer, box.checked));
    if (box.dataset.layer === 'texels') {
      box.disabled = !viewer.texels;
      box.parentElement.title = viewer.texels ? '' : 'no texels.json in this folder';
    }
    if (box.dataset.layer !== 'texels' && !box.checked) viewer.setLayer(box.dataset.layer, false);
  }
  document.getElementById('colouring').addEventListener('change', (e) => viewer.setColouring(e.target.value));
}

function start() {
  try {
    const viewer = new Viewer();
    fillSummary(viewer);
    wire(viewer);
    window.nrgViewer = viewer;
    document.body.dataset.ready = 'true';
  } catch (err) {
    document.getElementById('error').textContent = `nrg viewer: ${err.message}`;
    console.error(err);
    document.body.dataset.ready = 'error';
  }
}

if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', start);
else start();
