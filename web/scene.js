// The 3-D view: the map's points coloured by height, the localized scan at its pose,
// alternative hypotheses, the trajectory, the covariance ellipsoid; orbit and fly
// controls; picking a map point under the cursor. Everything is in the map frame
// (metres from the map package's origin, grid east, north, up).
import * as THREE from '/vendor/three/build/three.module.js';
import { OrbitControls } from '/vendor/three/examples/jsm/controls/OrbitControls.js';
import { FlyControls } from '/vendor/three/examples/jsm/controls/FlyControls.js';
import { symmetricEigen3, positionBlock } from './linalg.js';

THREE.Object3D.DefaultUp.set(0, 0, 1);

export const SCAN_COLOR = 0xff40ff;
export const HYPOTHESIS_COLORS = [0xffa726, 0x29b6f6, 0xd4e157, 0xef5350, 0x8d6e63];
const BACKGROUND = 0x101114;

// Turbo-like ramp: levels tens of metres apart get clearly different hues.
export function heightColor(t, out) {
  const x = Math.min(1, Math.max(0, t));
  const stops = [[0.19, 0.07, 0.23], [0.27, 0.51, 0.99], [0.1, 0.9, 0.75], [0.64, 0.99, 0.24],
                 [0.98, 0.73, 0.22], [0.89, 0.27, 0.05], [0.48, 0.02, 0.01]];
  const f = x * (stops.length - 1), i = Math.min(stops.length - 2, Math.floor(f)), u = f - i;
  for (let k = 0; k < 3; ++k) out[k] = stops[i][k] * (1 - u) + stops[i + 1][k] * u;
  return out;
}

/** The colour of each hypothesis: the accepted pose in the scan's colour, the rest in turn. */
export function hypothesisColors(result) {
  let k = 0;
  return (result.hypotheses || []).map((h, i) =>
    i === 0 && result.localized ? SCAN_COLOR : HYPOTHESIS_COLORS[k++ % HYPOTHESIS_COLORS.length]);
}

function percentile(sorted, q) {
  return sorted[Math.min(sorted.length - 1, Math.max(0, Math.round(q * (sorted.length - 1))))];
}

function matrixFromRows(rows) {
  const m = new THREE.Matrix4();
  m.set(...rows[0], ...rows[1], ...rows[2], ...rows[3]);
  return m;
}

export class MapScene {
  constructor(container, labels) {
    this.container = container;
    this.labels = labels;
    this.renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setClearColor(BACKGROUND);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(60, 1, 0.1, 20000);
    this.camera.position.set(0, -100, 100);
    this.clock = new THREE.Clock();
    this.pointSize = 2;
    this.mapObject = null;
    this.overlay = new THREE.Group();
    this.scene.add(this.overlay);
    this.labelItems = [];
    this.raycaster = new THREE.Raycaster();
    this.useOrbit();
    window.addEventListener('resize', () => this.resize());
    this.resize();
    const loop = () => {
      requestAnimationFrame(loop);
      this.render();
    };
    loop();
  }

  resize() {
    const w = this.container.clientWidth, h = this.container.clientHeight;
    this.renderer.setSize(w, h);
    this.camera.aspect = w / Math.max(1, h);
    this.camera.updateProjectionMatrix();
  }

  render() {
    const dt = this.clock.getDelta();
    if (this.fly) this.fly.update(dt);
    if (this.orbit) this.orbit.update();
    this.renderer.render(this.scene, this.camera);
    this.updateLabels();
  }

  useOrbit() {
    if (this.fly) { this.fly.dispose(); this.fly = null; }
    if (this.orbit) return;
    this.orbit = new OrbitControls(this.camera, this.renderer.domElement);
    this.orbit.screenSpacePanning = true;
    const forward = new THREE.Vector3();
    this.camera.getWorldDirection(forward);
    const d = this.viewDistance || 50;
    this.orbit.target.copy(this.camera.position).addScaledVector(forward, d);
  }

  useFly() {
    if (this.orbit) { this.orbit.dispose(); this.orbit = null; }
    if (this.fly) return;
    this.fly = new FlyControls(this.camera, this.renderer.domElement);
    this.fly.movementSpeed = Math.max(5, (this.viewDistance || 50) / 3);
    this.fly.rollSpeed = 0.6;
    this.fly.dragToLook = true;
  }

  lookAt(target, distance) {
    this.viewDistance = distance;
    const t = new THREE.Vector3(...target);
    this.camera.position.set(t.x + 0.35 * distance, t.y - 0.7 * distance, t.z + 0.6 * distance);
    this.camera.lookAt(t);
    if (this.orbit) { this.orbit.target.copy(t); this.orbit.update(); }
    if (this.fly) this.fly.movementSpeed = Math.max(5, distance / 3);
  }

  setPointSize(size) {
    this.pointSize = size;
    this.scene.traverse((o) => {
      if (o.isPoints) o.material.size = size * (o.userData.sizeScale || 1);
    });
  }

  /** The map cloud (parseCloud's result); returns the height range used for colour. */
  setMap(cloud) {
    if (this.mapObject) {
      this.scene.remove(this.mapObject);
      this.mapObject.geometry.dispose();
      this.mapObject.material.dispose();
    }
    this.clearResult();
    const n = cloud.count, pos = cloud.positions;
    const zs = new Float32Array(n);
    for (let i = 0; i < n; ++i) zs[i] = pos[3 * i + 2];
    const sorted = Float32Array.from(zs).sort();
    const zmin = n ? percentile(sorted, 0.01) : 0, zmax = n ? percentile(sorted, 0.99) : 1;
    const colors = new Float32Array(3 * n), c = [0, 0, 0];
    for (let i = 0; i < n; ++i) {
      heightColor((zs[i] - zmin) / Math.max(1e-6, zmax - zmin), c);
      colors.set(c, 3 * i);
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    geometry.setAttribute('color', new THREE.BufferAttribute(colors, 3));
    geometry.computeBoundingBox();
    geometry.computeBoundingSphere();
    const material = new THREE.PointsMaterial({ size: this.pointSize, vertexColors: THREE.VertexColors,
                                                sizeAttenuation: false });
    this.mapObject = new THREE.Points(geometry, material);
    this.scene.add(this.mapObject);
    this.mapBox = geometry.boundingBox;
    this.viewWholeMap();
    return { zmin, zmax };
  }

  viewWholeMap() {
    if (!this.mapBox) return;
    const center = new THREE.Vector3(), size = new THREE.Vector3();
    this.mapBox.getCenter(center);
    this.mapBox.getSize(size);
    this.lookAt([center.x, center.y, center.z], Math.max(20, 0.8 * Math.max(size.x, size.y, size.z)));
  }

  /** The map point nearest the ray under the pointer (map frame), or null. */
  pick(clientX, clientY) {
    if (!this.mapObject) return null;
    const rect = this.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((clientX - rect.left) / rect.width) * 2 - 1,
                                  -((clientY - rect.top) / rect.height) * 2 + 1);
    this.raycaster.setFromCamera(ndc, this.camera);
    const dist = this.camera.position.distanceTo(this.orbit ? this.orbit.target : this.camera.position);
    this.raycaster.params.Points.threshold = Math.max(0.15, 0.004 * Math.max(dist, 10));
    const hits = this.raycaster.intersectObject(this.mapObject);
    if (!hits.length) return null;
    hits.sort((a, b) => a.distanceToRay - b.distanceToRay || a.distance - b.distance);
    const best = hits.slice(0, 8).sort((a, b) => a.distance - b.distance)[0];
    return [best.point.x, best.point.y, best.point.z];
  }

  clearResult() {
    for (const o of [...this.overlay.children]) {
      this.overlay.remove(o);
      if (o.geometry && !o.userData.sharedGeometry) o.geometry.dispose();
      if (o.material) o.material.dispose();
    }
    this.labelItems = [];
    this.labels.textContent = '';
  }

  addLabel(text, position, color) {
    const el = document.createElement('div');
    el.className = 'label';
    el.textContent = text;
    el.style.color = '#' + color.toString(16).padStart(6, '0');
    this.labels.appendChild(el);
    this.labelItems.push({ el, position: new THREE.Vector3(...position) });
  }

  updateLabels() {
    const w = this.renderer.domElement.clientWidth, h = this.renderer.domElement.clientHeight;
    for (const { el, position } of this.labelItems) {
      const p = position.clone().project(this.camera);
      const visible = p.z > -1 && p.z < 1;
      el.style.display = visible ? '' : 'none';
      el.style.left = ((p.x + 1) / 2) * w + 'px';
      el.style.top = ((1 - p.y) / 2) * h + 'px';
    }
  }

  /**
   * Draws a localization result: `scan` (parseCloud of the upload, its own frame) at the
   * best pose and at each alternative hypothesis (always when not localized, e.g.
   * ambiguous; for an accepted pose only if `alternativesToo`), the trajectory, and the
   * covariance ellipsoid. Labels give each hypothesis's rank and score.
   */
  showResult(result, scan, alternativesToo = false, refocus = true) {
    this.clearResult();
    let geometry = null;
    if (scan) {
      geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(scan.positions, 3));
      geometry.computeBoundingSphere();
    }
    const shiftOrigin = scan ? new THREE.Matrix4().makeTranslation(...scan.origin) : null;
    const place = (rows, color, sizeScale, opacity) => {
      if (!geometry) return;
      const material = new THREE.PointsMaterial({ color, size: this.pointSize * sizeScale,
                                                  sizeAttenuation: false, transparent: opacity < 1,
                                                  opacity });
      const obj = new THREE.Points(geometry, material);
      obj.userData = { sharedGeometry: true, sizeScale };
      obj.matrixAutoUpdate = false;
      obj.matrix.copy(matrixFromRows(rows)).multiply(shiftOrigin);
      this.overlay.add(obj);
    };
    const hyps = result.hypotheses || [];
    const colors = hypothesisColors(result);
    hyps.forEach((h, i) => {
      if (result.localized && (i === 0 || !alternativesToo)) return;
      const color = colors[i];
      place(h.pose_map.matrix, color, 1, 0.75);
      this.addLabel('#' + h.rank + ' score ' + h.score.toFixed(3), h.pose_map.position, color);
    });
    if (result.localized && result.pose_map) {
      place(result.pose_map.matrix, SCAN_COLOR, 1, 0.7);
      this.addLabel('scan', result.pose_map.position, SCAN_COLOR);
      this.addAxes(result.pose_map.matrix);
      this.addEllipsoid(result);
    }
    const traj = result.trajectory_crs || [];
    if (traj.length > 1) {
      const pts = traj.map((p) => new THREE.Vector3(...p.pose_map.position));
      const line = new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts),
                                  new THREE.LineBasicMaterial({ color: 0xffffff, depthTest: false,
                                                                 transparent: true }));
      line.renderOrder = 10;  // after the (transparent) scan: drawn over the roof it runs under
      this.overlay.add(line);
    }
    if (this.scanGeometry) this.scanGeometry.dispose();
    this.scanGeometry = geometry;  // shared by the placed copies
    const focus = result.pose_map ? result.pose_map.position : hyps.length ? hyps[0].pose_map.position : null;
    if (focus && refocus) this.lookAt(focus, 80);
    return focus;
  }

  addAxes(rows) {
    const axes = new THREE.AxesHelper(3);
    axes.material.depthTest = false;
    axes.material.transparent = true;
    axes.renderOrder = 12;
    axes.matrixAutoUpdate = false;
    axes.matrix.copy(matrixFromRows(rows));
    this.overlay.add(axes);
  }

  /** The position covariance as a 1-sigma ellipsoid, magnified to be seen; returns the factor. */
  addEllipsoid(result) {
    const cov = result.quality && result.quality.covariance;
    if (!cov) return null;
    const { values, vectors } = symmetricEigen3(positionBlock(cov, 1e4));
    const sigma = values.map((v) => Math.sqrt(Math.max(v, 0)));
    const largest = Math.max(...sigma, 1e-9);
    const magnify = largest < 0.5 ? Math.ceil(0.5 / largest) : 1;
    const sphere = new THREE.Mesh(new THREE.SphereBufferGeometry(1, 24, 16),
                                  new THREE.MeshBasicMaterial({ color: 0x80ff80, wireframe: true,
                                                                transparent: true, opacity: 0.8,
                                                                depthTest: false }));
    sphere.renderOrder = 11;
    const basis = new THREE.Matrix4().makeBasis(new THREE.Vector3(...vectors[0]),
                                                new THREE.Vector3(...vectors[1]),
                                                new THREE.Vector3(...vectors[2]));
    const scale = new THREE.Matrix4().makeScale(...sigma.map((s) => Math.max(s * magnify, 1e-3)));
    const p = result.pose_map.position;
    sphere.matrixAutoUpdate = false;
    sphere.matrix.makeTranslation(p[0], p[1], p[2]).multiply(basis).multiply(scale);
    this.overlay.add(sphere);
    this.ellipsoid = { sigma, magnify, vectors };
    return this.ellipsoid;
  }

  /** Share of canvas pixels that are not background (the test's proof that it drew). */
  drawnFraction() {
    const src = this.renderer.domElement;
    const w = 160, h = Math.max(1, Math.round((160 * src.height) / Math.max(1, src.width)));
    const c = document.createElement('canvas');
    c.width = w;
    c.height = h;
    const ctx = c.getContext('2d');
    ctx.drawImage(src, 0, 0, w, h);
    const data = ctx.getImageData(0, 0, w, h).data;
    const bg = [(BACKGROUND >> 16) & 255, (BACKGROUND >> 8) & 255, BACKGROUND & 255];
    let drawn = 0;
    for (let i = 0; i < data.length; i += 4) {
      if (Math.abs(data[i] - bg[0]) + Math.abs(data[i + 1] - bg[1]) + Math.abs(data[i + 2] - bg[2]) > 24) ++drawn;
    }
    return drawn / (w * h);
  }
}
