// The 3D view: the base, the six legs and the platform at the estimated pose, the reference
// pose as a ghost, each leg coloured by how close it is to either end of its stroke, and, once
// any is set, the user's frames (docs/frames.md): the work frame's axes on the base, the tool
// frame's on the platform, and the pivot point as an orange ball that moves with it.
// Drag to orbit, wheel to zoom, right-drag to pan; "Reset view" goes back.
import * as THREE from '/vendor/three/build/three.module.js';

const COLOR_OK = 0x3fb950, COLOR_WARN = 0xd29922, COLOR_END = 0xf85149;
// Within these fractions of the stroke from either end a leg turns amber, then red.
const NEAR_END = 0.15, AT_END = 0.05;

export function hasWebGL() {
  try {
    const c = document.createElement('canvas');
    return !!(c.getContext('webgl2') || c.getContext('webgl'));
  } catch { return false; }
}

// Rotation Rz(yaw) Ry(pitch) Rx(roll), as the firmware's model (three's 'ZYX' order).
function setPose(obj, q) {
  obj.position.set(q[0], q[1], q[2]);
  obj.rotation.set(q[3], q[4], q[5], 'ZYX');
  obj.updateMatrixWorld(true);
}

export function legColor(length, min, max) {
  const f = (length - min) / (max - min);
  const margin = Math.min(f, 1 - f);
  if (!Number.isFinite(margin) || margin < AT_END) return COLOR_END;
  return margin < NEAR_END ? COLOR_WARN : COLOR_OK;
}

export class PlatformView {
  constructor(canvas, geometry) {
    this.canvas = canvas;
    this.g = geometry;
    // No multisampling, and at most twice the CSS pixels: a tablet, or a browser
    // drawing in software, keeps up (and keeps the page answering the operator).
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: false, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x0b0e12);
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.01, 20);
    this.camera.up.set(0, 0, 1);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x303030, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.5);
    sun.position.set(1, -1, 2);
    this.scene.add(sun);
    this.build();
    this.resetView();
    this.bindControls();
    this.dirty = true;
  }

  build() {
    const g = this.g;
    const rb = Math.max(...g.base_m.map((p) => Math.hypot(p[0], p[1])));
    const rp = Math.max(...g.platform_m.map((p) => Math.hypot(p[0], p[1])));
    this.scale = rb;
    const grid = new THREE.GridHelper(rb * 6, 12, 0x2e3640, 0x1d2229);
    grid.rotation.x = Math.PI / 2;
    this.scene.add(grid);
    this.scene.add(new THREE.AxesHelper(rb * 0.6));
    const baseMesh = new THREE.Mesh(new THREE.CylinderGeometry(rb * 1.08, rb * 1.08, rb * 0.06, 48),
      new THREE.MeshStandardMaterial({ color: 0x505a66, metalness: 0.2, roughness: 0.7 }));
    baseMesh.rotation.x = Math.PI / 2;
    baseMesh.position.z = -rb * 0.03;
    this.scene.add(baseMesh);
    const disk = (radius, material) => {
      const m = new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, radius * 0.06, 48), material);
      m.rotation.x = Math.PI / 2;
      return m;
    };
    this.platform = new THREE.Group();
    this.platform.add(disk(rp * 1.1, new THREE.MeshStandardMaterial({ color: 0xc9d1d9, metalness: 0.3, roughness: 0.5 })));
    this.platform.add(new THREE.AxesHelper(rp * 0.8));
    this.scene.add(this.platform);
    this.ghost = new THREE.Group();
    const ghostMat = new THREE.MeshBasicMaterial({ color: 0x9aa7b8, wireframe: true, transparent: true, opacity: 0.55 });
    this.ghost.add(disk(rp * 1.1, ghostMat));
    this.scene.add(this.ghost);
    this.legs = [];
    const legGeom = new THREE.CylinderGeometry(rb * 0.035, rb * 0.035, 1, 12);
    for (let i = 0; i < 6; i++) {
      const m = new THREE.Mesh(legGeom, new THREE.MeshStandardMaterial({ color: COLOR_OK, roughness: 0.5 }));
      this.scene.add(m);
      this.legs.push(m);
      const joint = new THREE.Mesh(new THREE.SphereGeometry(rb * 0.05, 12, 8), new THREE.MeshStandardMaterial({ color: 0x8b95a3 }));
      joint.position.set(...g.base_m[i]);
      this.scene.add(joint);
    }
    // The user's frames: hidden until telemetry reports one that is not the default.
    this.workFrame = new THREE.Group();
    this.workFrame.add(new THREE.AxesHelper(rb * 0.9));
    this.workFrame.add(new THREE.Mesh(new THREE.OctahedronGeometry(rb * 0.05),
      new THREE.MeshBasicMaterial({ color: 0x58a6ff })));
    this.workFrame.visible = false;
    this.scene.add(this.workFrame);
    this.toolFrame = new THREE.Group();
    this.toolFrame.add(new THREE.AxesHelper(rp * 0.6));
    this.toolFrame.add(new THREE.Mesh(new THREE.OctahedronGeometry(rp * 0.05),
      new THREE.MeshBasicMaterial({ color: 0xbc8cff })));
    this.toolFrame.visible = false;
    this.platform.add(this.toolFrame);
    this.pivot = new THREE.Mesh(new THREE.SphereGeometry(rb * 0.06, 16, 12),
      new THREE.MeshBasicMaterial({ color: 0xff9f1c }));
    this.pivot.visible = false;
    this.platform.add(this.pivot);
    this.frames = null;
    this.pose = g.home.slice();
    this.reference = g.home.slice();
    this.legLengths = null;
  }

  // Telemetry's frames: {work: [6], tool: [6], pivot: [3], default}.
  setFrames(f) {
    if (!f || !Array.isArray(f.work) || !Array.isArray(f.tool) || !Array.isArray(f.pivot)) return;
    const key = JSON.stringify(f);
    if (key === this.frames) return;
    this.frames = key;
    const shown = !f.default;
    this.workFrame.visible = this.toolFrame.visible = this.pivot.visible = shown;
    if (shown) {
      setPose(this.workFrame, f.work);
      this.toolFrame.position.set(f.tool[0], f.tool[1], f.tool[2]);
      this.toolFrame.rotation.set(f.tool[3], f.tool[4], f.tool[5], 'ZYX');
      this.pivot.position.set(f.pivot[0], f.pivot[1], f.pivot[2]);
    }
    this.dirty = true;
  }

  resetView() {
    const r = this.scale;
    this.target = new THREE.Vector3(0, 0, this.g.home[2] * 0.5);
    this.orbit = { az: -0.9, el: 0.4, dist: r * 5 };
    this.dirty = true;
  }

  bindControls() {
    let drag = null;
    this.canvas.addEventListener('contextmenu', (e) => e.preventDefault());
    this.canvas.addEventListener('pointerdown', (e) => {
      drag = { x: e.clientX, y: e.clientY, pan: e.button === 2 || e.shiftKey };
      this.canvas.setPointerCapture(e.pointerId);
    });
    this.canvas.addEventListener('pointermove', (e) => {
      if (!drag) return;
      const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
      drag.x = e.clientX; drag.y = e.clientY;
      if (drag.pan) {
        const s = this.orbit.dist / 600;
        const right = new THREE.Vector3(Math.sin(this.orbit.az), -Math.cos(this.orbit.az), 0);
        this.target.addScaledVector(right, -dx * s).add(new THREE.Vector3(0, 0, dy * s));
      } else {
        this.orbit.az -= dx * 0.008;
        this.orbit.el = Math.max(-0.2, Math.min(1.5, this.orbit.el + dy * 0.008));
      }
      this.dirty = true;
    });
    this.canvas.addEventListener('pointerup', () => { drag = null; });
    this.canvas.addEventListener('wheel', (e) => {
      e.preventDefault();
      this.orbit.dist = Math.max(this.scale * 1.5, Math.min(this.scale * 30, this.orbit.dist * Math.exp(e.deltaY * 0.001)));
      this.dirty = true;
    }, { passive: false });
  }

  update(pose, reference, legLengths) {
    if (pose && pose.every(Number.isFinite)) this.pose = pose;
    if (reference && reference.every(Number.isFinite)) this.reference = reference;
    this.legLengths = legLengths;
    this.dirty = true;
  }

  // Draws if anything changed; true when it drew.
  render() {
    const w = this.canvas.clientWidth, h = this.canvas.clientHeight;
    if (w === 0 || h === 0) return false;
    if (this.canvas.width !== Math.round(w * this.renderer.getPixelRatio()) ||
        this.canvas.height !== Math.round(h * this.renderer.getPixelRatio())) {
      this.renderer.setSize(w, h, false);
      this.camera.aspect = w / h;
      this.camera.updateProjectionMatrix();
      this.dirty = true;
    }
    if (!this.dirty) return false;
    this.dirty = false;
    const o = this.orbit;
    this.camera.position.set(this.target.x + o.dist * Math.cos(o.el) * Math.cos(o.az),
      this.target.y + o.dist * Math.cos(o.el) * Math.sin(o.az), this.target.z + o.dist * Math.sin(o.el));
    this.camera.lookAt(this.target);
    setPose(this.platform, this.pose);
    setPose(this.ghost, this.reference);
    const up = new THREE.Vector3(0, 1, 0);
    for (let i = 0; i < 6; i++) {
      const b = new THREE.Vector3(...this.g.base_m[i]);
      const p = new THREE.Vector3(...this.g.platform_m[i]).applyMatrix4(this.platform.matrixWorld);
      const d = p.clone().sub(b);
      const leg = this.legs[i];
      leg.position.copy(b).addScaledVector(d, 0.5);
      leg.scale.set(1, d.length(), 1);
      leg.quaternion.setFromUnitVectors(up, d.clone().normalize());
      const measured = this.legLengths && Number.isFinite(this.legLengths[i]) ? this.legLengths[i] : d.length();
      leg.material.color.setHex(legColor(measured, this.g.leg_min_m, this.g.leg_max_m));
    }
    this.renderer.render(this.scene, this.camera);
    return true;
  }
}
