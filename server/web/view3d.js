// The job's interactive 3D view (three.js, WebGL): the relief — or the part as cut so far, or
// the dry run's carved stock — as a shaded surface, the toolpath over it (cut part in orange,
// still to cut in blue, rapids in grey), and the tool's position at the last acknowledged line.
// Data: the binary grids and the decimated toolpath of GET /api/jobs/{id}/3d/* (docs/api.md).
//
// "Cut so far" is approximated from the decimated path: a grid cell shows the dry run's carved
// height once a cutting vertex at or before the line passed within CUT_RADIUS_MM of it (cells
// not reached yet show the stock top).
import * as THREE from './vendor/three.module.min.js';
import {OrbitControls} from './vendor/OrbitControls.js';
import {binary} from './api.js';

const CUT_RADIUS_MM = 1.0;

// "BGRD" grid (docs/api.md, 3D data) → {cols, rows, ox, oy, px, py, zmin, zmax, z: Float32Array}.
export function parseGrid(buffer) {
  const v = new DataView(buffer);
  if (String.fromCharCode(...new Uint8Array(buffer, 0, 4)) !== 'BGRD') throw new Error('not a basso grid');
  const cols = v.getUint32(8, true), rows = v.getUint32(12, true);
  const f = (o) => v.getFloat32(o, true);
  return {cols, rows, ox: f(16), oy: f(20), px: f(24), py: f(28), zmin: f(32), zmax: f(36),
          z: new Float32Array(buffer.slice(48, 48 + cols * rows * 4))};
}

// "BTPH" toolpath → {count, xyz: Float32Array(3n), line: Uint32Array(n), rapid: Uint8Array(n)}.
export function parsePath(buffer) {
  const v = new DataView(buffer);
  if (String.fromCharCode(...new Uint8Array(buffer, 0, 4)) !== 'BTPH') throw new Error('not a basso toolpath');
  const n = v.getUint32(8, true);
  const xyz = new Float32Array(3 * n), line = new Uint32Array(n), rapid = new Uint8Array(n);
  for (let i = 0, o = 16; i < n; ++i, o += 16) {
    xyz[3 * i] = v.getFloat32(o, true);
    xyz[3 * i + 1] = v.getFloat32(o + 4, true);
    xyz[3 * i + 2] = v.getFloat32(o + 8, true);
    const word = v.getUint32(o + 12, true);
    line[i] = word & 0x7fffffff;
    rapid[i] = word >>> 31;
  }
  return {count: n, xyz, line, rapid};
}

// The first program line that cut each cell of `grid` (Infinity = never reached).
function firstCutLines(grid, path) {
  const first = new Float64Array(grid.cols * grid.rows).fill(Infinity);
  const rc = Math.ceil(CUT_RADIUS_MM / grid.px), rr = Math.ceil(CUT_RADIUS_MM / grid.py);
  const mark = (x, y, line) => {
    const c0 = Math.round((x - grid.ox) / grid.px), r0 = Math.round((y - grid.oy) / grid.py);
    for (let r = Math.max(0, r0 - rr); r <= Math.min(grid.rows - 1, r0 + rr); ++r)
      for (let c = Math.max(0, c0 - rc); c <= Math.min(grid.cols - 1, c0 + rc); ++c) {
        const i = r * grid.cols + c;
        if (line < first[i]) first[i] = line;
      }
  };
  const step = Math.min(grid.px, grid.py);
  for (let i = 1; i < path.count; ++i) {
    if (path.rapid[i] || path.xyz[3 * i + 2] >= 0) continue;
    const ax = path.xyz[3 * i - 3], ay = path.xyz[3 * i - 2], bx = path.xyz[3 * i], by = path.xyz[3 * i + 1];
    const n = Math.max(1, Math.ceil(Math.hypot(bx - ax, by - ay) / step));
    for (let k = 0; k <= n; ++k) mark(ax + ((bx - ax) * k) / n, ay + ((by - ay) * k) / n, path.line[i]);
  }
  return first;
}

// Background cells (NaN) are drawn at the grid's lowest level: the flat ground around a relief.
function surfaceGeometry(grid) {
  const {cols, rows} = grid;
  const pos = new Float32Array(cols * rows * 3);
  for (let r = 0; r < rows; ++r)
    for (let c = 0; c < cols; ++c) {
      const i = r * cols + c;
      pos[3 * i] = grid.ox + c * grid.px;
      pos[3 * i + 1] = grid.oy + r * grid.py;
      pos[3 * i + 2] = isNaN(grid.z[i]) ? grid.zmin : grid.z[i];
    }
  const index = [];
  for (let r = 0; r + 1 < rows; ++r)
    for (let c = 0; c + 1 < cols; ++c) {
      const a = r * cols + c, b = a + 1, d = a + cols, e = d + 1;
      index.push(a, b, e, a, e, d);
    }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  g.setIndex(index);
  g.computeVertexNormals();
  return g;
}

export function createView(container) {
  const renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
  renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
  const canvas = renderer.domElement;
  canvas.className = 'view3d';
  canvas.tabIndex = 0;
  canvas.setAttribute('role', 'img');
  canvas.setAttribute('aria-label', '3D view of the relief and toolpath: drag to orbit, wheel to zoom, arrow keys to pan');
  container.append(canvas);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x1d2433);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x404050, 1.4));
  const sun = new THREE.DirectionalLight(0xffffff, 2.2);
  sun.position.set(-1, -1, 2);
  scene.add(sun);
  const camera = new THREE.PerspectiveCamera(40, 1, 0.1, 10000);
  camera.up.set(0, 0, 1);
  const controls = new OrbitControls(camera, canvas);
  controls.listenToKeyEvents(canvas);
  const group = new THREE.Group();
  scene.add(group);
  const data = {relief: null, carved: null, path: null, first: null};
  let mode = 'relief', cutLine = 0, exaggeration = 2;
  let surface = null, lines = null, marker = null;

  const render = () => renderer.render(scene, camera);
  controls.addEventListener('change', render);
  const resize = () => {
    const w = container.clientWidth || 300, hgt = Math.max(240, Math.round(w * 0.6));
    renderer.setSize(w, hgt, false);
    canvas.style.width = '100%';
    camera.aspect = w / hgt;
    camera.updateProjectionMatrix();
    render();
  };
  const observer = new ResizeObserver(resize);
  observer.observe(container);

  function frame() {
    const g = data.relief || data.carved;
    let cx = 0, cy = 0, size = 100;
    if (g) {
      cx = g.ox + (g.cols - 1) * g.px / 2; cy = g.oy + (g.rows - 1) * g.py / 2;
      size = Math.max(g.cols * g.px, g.rows * g.py);
    } else if (data.path && data.path.count) {
      const b = new THREE.Box3().setFromArray(data.path.xyz);
      cx = (b.min.x + b.max.x) / 2; cy = (b.min.y + b.max.y) / 2;
      size = Math.max(b.max.x - b.min.x, b.max.y - b.min.y, 10);
    }
    controls.target.set(cx, cy, 0);
    camera.position.set(cx, cy - size * 1.35, size * 1.15);
    camera.near = size / 1000; camera.far = size * 20;
    camera.updateProjectionMatrix();
    controls.update();
  }

  function shownGrid() {
    if (mode === 'carved' && data.carved) return data.carved;
    if (mode === 'part' && data.carved && data.first) {
      const g = data.carved, z = new Float32Array(g.z.length);
      for (let i = 0; i < z.length; ++i) z[i] = isNaN(g.z[i]) ? NaN : data.first[i] <= cutLine ? g.z[i] : 0;
      return {...g, z, zmax: Math.max(g.zmax, 0)};
    }
    return data.relief || data.carved;
  }

  function rebuildSurface() {
    if (surface) { group.remove(surface); surface.geometry.dispose(); }
    surface = null;
    const g = shownGrid();
    if (!g) return;
    surface = new THREE.Mesh(surfaceGeometry(g), new THREE.MeshStandardMaterial({color: 0xd9c4a0, roughness: 0.8, side: THREE.DoubleSide}));
    group.add(surface);
  }

  function colourPath() {
    if (!lines) return;
    const p = data.path, col = lines.geometry.getAttribute('color');
    let at = -1;
    for (let i = 1; i < p.count; ++i) {
      const done = cutLine > 0 && p.line[i] <= cutLine;
      if (done) at = i;
      const rgb = p.rapid[i] ? [0.55, 0.55, 0.6] : done ? [1.0, 0.55, 0.1] : [0.3, 0.6, 1.0];
      for (const k of [0, 1]) col.setXYZ(2 * (i - 1) + k, ...rgb);
    }
    col.needsUpdate = true;
    marker.visible = at >= 0;
    if (at >= 0) marker.position.set(p.xyz[3 * at], p.xyz[3 * at + 1], p.xyz[3 * at + 2]);
  }

  function buildPath() {
    const p = data.path;
    if (!p || p.count < 2) return;
    const seg = new Float32Array((p.count - 1) * 6);
    for (let i = 1; i < p.count; ++i) seg.set(p.xyz.subarray(3 * i - 3, 3 * i + 3), 6 * (i - 1));
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(seg, 3));
    g.setAttribute('color', new THREE.BufferAttribute(new Float32Array(seg.length), 3));
    lines = new THREE.LineSegments(g, new THREE.LineBasicMaterial({vertexColors: true, transparent: true, opacity: 0.8}));
    group.add(lines);
    const size = data.relief ? data.relief.cols * data.relief.px / 80 : 1;
    marker = new THREE.Mesh(new THREE.SphereGeometry(Math.max(size, 0.5), 16, 12), new THREE.MeshBasicMaterial({color: 0xff3355}));
    group.add(marker);
    colourPath();
  }

  return {
    canvas,
    async load(jobId, {relief = true} = {}) {
      const base = `/api/jobs/${jobId}/3d/`;
      const [r, c, p] = await Promise.all([relief ? binary(base + 'relief') : null, relief ? binary(base + 'carved') : null,
                                           binary(base + 'toolpath')]);
      data.relief = r && parseGrid(r);
      data.carved = c && parseGrid(c);
      data.path = p && parsePath(p);
      data.first = data.carved && data.path ? firstCutLines(data.carved, data.path) : null;
      rebuildSurface();
      buildPath();
      group.scale.z = exaggeration;
      frame();
      resize();
      return {relief: !!data.relief, carved: !!data.carved, path: data.path ? data.path.count : 0};
    },
    setMode(m) { mode = m; rebuildSurface(); render(); },
    setCutLine(line) {
      if (line === cutLine) return;
      cutLine = line;
      if (mode === 'part') rebuildSurface();
      colourPath();
      render();
    },
    setExaggeration(x) { exaggeration = x; group.scale.z = x; render(); },
    resetView() { frame(); render(); },
    dispose() {
      observer.disconnect();
      controls.dispose();
      renderer.dispose();
      renderer.forceContextLoss();
      canvas.remove();
    },
  };
}
