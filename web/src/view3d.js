// The 3D view: estimated and true trajectories, the plane map as semi-transparent polygons, the
// true planes' outlines, and the drift detections with the planes they matched. {G} is z-up
// (gravity along -z), so the camera's up is +z. Renders on demand (after a control moves).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { Line2 } from 'three/addons/lines/Line2.js';
import { LineGeometry } from 'three/addons/lines/LineGeometry.js';
import { LineMaterial } from 'three/addons/lines/LineMaterial.js';

// Kept in step with tests/report (the screenshot test looks for these two colours).
export const COLORS = { est: '#e6550d', gt: '#3182bd', drift: '#d6006f', ghost: '#888888', truth: '#7a7a7a' };
const PLANE_OPACITY = 0.25;

/// A distinct, light hue per plane id (golden-ratio steps around the colour wheel).
function planeColor(id) {
  const c = new THREE.Color();
  c.setHSL((id * 0.61803398875) % 1, 0.55, 0.55);
  return c;
}

function centroid(flat) {
  const n = flat.length / 3;
  const c = new THREE.Vector3();
  for (let i = 0; i < n; i++) c.add(new THREE.Vector3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]));
  return n > 0 ? c.divideScalar(n) : c;
}

/// One mesh for many convex polygons (fan triangles, a colour per polygon) and one set of edges.
function polygonsObject(polys, opacity) {
  const pos = [], col = [], epos = [], ecol = [];
  for (const { flat, color } of polys) {
    const n = flat.length / 3;
    if (n < 3) continue;
    for (let k = 1; k + 1 < n; k++) {
      for (const v of [0, k, k + 1]) {
        pos.push(flat[3 * v], flat[3 * v + 1], flat[3 * v + 2]);
        col.push(color.r, color.g, color.b);
      }
    }
    for (let k = 0; k < n; k++) {
      const a = k, b = (k + 1) % n;
      epos.push(flat[3 * a], flat[3 * a + 1], flat[3 * a + 2], flat[3 * b], flat[3 * b + 1], flat[3 * b + 2]);
      const d = color.clone().multiplyScalar(0.7);
      ecol.push(d.r, d.g, d.b, d.r, d.g, d.b);
    }
  }
  const group = new THREE.Group();
  if (pos.length > 0) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
    g.setAttribute('color', new THREE.Float32BufferAttribute(col, 3));
    group.add(new THREE.Mesh(g, new THREE.MeshBasicMaterial({
      vertexColors: true, transparent: true, opacity, side: THREE.DoubleSide, depthWrite: false })));
  }
  if (epos.length > 0) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(epos, 3));
    g.setAttribute('color', new THREE.Float32BufferAttribute(ecol, 3));
    group.add(new THREE.LineSegments(g, new THREE.LineBasicMaterial({
      vertexColors: true, transparent: true, opacity: Math.min(1, opacity * 2.5) })));
  }
  return group;
}

function segmentsObject(flat, color, opacity) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(flat, 3));
  return new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color, transparent: opacity < 1, opacity }));
}

export class View3D {
  constructor(container, view) {
    this.container = container;
    this.view = view;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color('#ffffff');
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.05, 5000);
    this.camera.up.set(0, 0, 1);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.screenSpacePanning = true;
    this.controls.addEventListener('change', () => this.render());
    this.lineMaterials = [];
    this.layers = {};
    this.build();
    this.resetView();
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  /// The paths' bounding box (the planes may reach far beyond what was driven).
  pathBox() {
    const box = new THREE.Box3();
    for (const path of [this.view.est, this.view.gt]) {
      if (!path) continue;
      for (let i = 0; i + 2 < path.p.length; i += 3)
        box.expandByPoint(new THREE.Vector3(path.p[i], path.p[i + 1], path.p[i + 2]));
    }
    if (box.isEmpty()) box.expandByPoint(new THREE.Vector3());
    return box;
  }

  /// The lowest point of the map and the paths: the grid lies there, under everything.
  groundHeight() {
    let z = this.box.min.z;
    for (const p of this.view.planes || []) for (let i = 2; i < p.outline.length; i += 3) z = Math.min(z, p.outline[i]);
    return z - 0.01;
  }

  addLayer(name, object, visible) {
    object.visible = visible;
    this.layers[name] = object;
    this.scene.add(object);
  }

  pathObject(path, color, width, order) {
    const g = new LineGeometry();
    g.setPositions(path.p);
    const m = new LineMaterial({ color, linewidth: width, depthTest: false, transparent: true });
    this.lineMaterials.push(m);
    const line = new Line2(g, m);
    line.computeLineDistances();
    line.renderOrder = order;  // on top of the planes: the path stays visible under a ceiling
    return line;
  }

  build() {
    const v = this.view;
    this.box = this.pathBox();
    const size = this.box.getSize(new THREE.Vector3()).length() || 1;
    const grid = new THREE.GridHelper(Math.ceil(size * 1.5), Math.min(200, Math.ceil(size * 1.5)), 0xcccccc, 0xeeeeee);
    grid.rotation.x = Math.PI / 2;  // GridHelper lies in x-z; {G}'s ground is x-y
    const c = this.box.getCenter(new THREE.Vector3());
    grid.position.set(c.x, c.y, this.groundHeight());
    this.addLayer('grid', grid, true);
    this.buildPlanes(size);
    if (v.true_planes && v.true_planes.length > 0) {
      const flat = [];
      for (const tp of v.true_planes) {
        const n = tp.polygon.length / 3;
        for (let k = 0; k < n; k++) {
          const a = k, b = (k + 1) % n;
          flat.push(...tp.polygon.slice(3 * a, 3 * a + 3), ...tp.polygon.slice(3 * b, 3 * b + 3));
        }
      }
      this.addLayer('true planes', segmentsObject(flat, COLORS.truth, 0.6), false);
    }
    // The truth wider and below, so the estimate on top of it shows where they part.
    if (v.gt) this.addLayer('true path', this.pathObject(v.gt, COLORS.gt, 4.5, 10), true);
    this.addLayer('estimate', this.pathObject(v.est, COLORS.est, 2, 11), true);
    this.buildDrift(size);
  }

  /// The map in three layers: planes, ghosts (merged into another by drift suppression), and
  /// the ceiling (hidden at first: seen from above it would cover the path).
  buildPlanes(size) {
    const v = this.view;
    this.centroids = new Map();
    const top = this.box.max.z + 0.2;
    const planes = [], ceiling = [], ghosts = [], links = [];
    for (const p of v.planes || []) {
      const c = centroid(p.outline);
      this.centroids.set(p.id, c);
      const entry = { flat: p.outline, color: planeColor(p.id) };
      if (p.merged_into >= 0) ghosts.push({ flat: p.outline, color: new THREE.Color(COLORS.ghost) });
      else if (Math.abs(p.n[2]) > 0.9 && c.z > top) ceiling.push(entry);
      else planes.push(entry);
    }
    for (const p of v.planes || []) {
      if (p.merged_into < 0 || !this.centroids.has(p.merged_into)) continue;
      const a = this.centroids.get(p.id), b = this.centroids.get(p.merged_into);
      links.push(a.x, a.y, a.z, b.x, b.y, b.z);
    }
    this.addLayer('planes', polygonsObject(planes, PLANE_OPACITY), true);
    if (ceiling.length > 0) this.addLayer('ceiling', polygonsObject(ceiling, PLANE_OPACITY), false);
    if (ghosts.length > 0) {
      const g = polygonsObject(ghosts, 0.18);
      if (links.length > 0) g.add(segmentsObject(links, COLORS.drift, 0.9));
      this.addLayer('merged planes', g, true);
    }
    this.planeCounts = { planes: planes.length, ceiling: ceiling.length, ghosts: ghosts.length };
  }

  /// A mark where each detection fired, and lines from it to the centroids of the planes it
  /// paired (local → map), so the matched pairs can be followed.
  buildDrift(size) {
    const v = this.view;
    if (!v.drift || v.drift.length === 0) return;
    const group = new THREE.Group();
    const r = Math.max(0.05, size * 0.006);
    const mat = new THREE.MeshBasicMaterial({ color: COLORS.drift, depthTest: false });
    const flat = [];
    for (const d of v.drift) {
      const s = new THREE.Mesh(new THREE.SphereGeometry(r, 16, 12), mat);
      s.position.set(d.p[0], d.p[1], d.p[2]);
      s.renderOrder = 12;
      group.add(s);
      for (const [local, global] of d.pairs) {
        const a = this.centroids.get(local), b = this.centroids.get(global);
        if (a) flat.push(d.p[0], d.p[1], d.p[2], a.x, a.y, a.z);
        if (a && b) flat.push(a.x, a.y, a.z, b.x, b.y, b.z);
      }
    }
    if (flat.length > 0) group.add(segmentsObject(flat, COLORS.drift, 0.8));
    this.addLayer('drift', group, true);
  }

  /// Seen from above and behind the start, the whole path in view.
  resetView() {
    const c = this.box.getCenter(new THREE.Vector3());
    const s = this.box.getSize(new THREE.Vector3());
    // Half the path's diagonal, at least 2 m, with a margin for the walls around it.
    const r = Math.max(2, 0.5 * Math.hypot(s.x, s.y, s.z));
    const dist = (r / Math.tan((this.camera.fov * Math.PI) / 360)) * 1.25;
    this.controls.target.copy(c);
    this.camera.position.set(c.x - dist * 0.35, c.y - dist * 0.55, c.z + dist * 0.76);
    this.camera.near = Math.max(0.01, dist / 1000);
    this.camera.far = dist * 20;
    this.camera.updateProjectionMatrix();
    this.controls.update();
    this.render();
  }

  setVisible(name, visible) {
    if (this.layers[name]) this.layers[name].visible = visible;
    this.render();
  }

  resize() {
    const w = this.container.clientWidth, h = this.container.clientHeight;
    if (w === 0 || h === 0) return;
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    for (const m of this.lineMaterials) m.resolution.set(w, h);
    this.render();
  }

  render() {
    this.renderer.render(this.scene, this.camera);
  }
}
