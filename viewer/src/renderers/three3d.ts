// 3D view (three.js, WebGL) for env "fly" and "dogfight": ground grid, the scene's boxes,
// drones oriented by their `orientation` quaternion with a heading arrow, trails, the
// dogfight's cone of effect (scene cone_length_m / cone_radius_m along cone_axis, body
// frame), a health bar over each drone and a red marker where a crash or interdiction
// event names an agent. World frame ENU, z up (docs/frames.md), drawn as is (camera.up = z).
// Orbit with the mouse (drag rotates, wheel zooms, right-drag pans); "follow" keeps the
// camera's target on the agent. The player falls back to the 2D top-down renderer when
// WebGL is not available.
import * as THREE from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import { Replay, valueAt } from "../data";
import { DrawOptions, TEAM_COLORS } from "./index";
import { isAlive, maxHealth, num, recentEvents } from "./common";

export interface View3D {
  readonly canvas: HTMLCanvasElement;
  draw(frame: number, opts: DrawOptions): void;
  dispose(): void;
}

/** Envs drawn in 3D by default (the player offers the 2D top-down view as well). */
export const ENVS_3D = new Set(["fly", "dogfight"]);

export function webglAvailable(): boolean {
  try {
    const c = document.createElement("canvas");
    return !!(c.getContext("webgl2") || c.getContext("webgl"));
  } catch {
    return false;
  }
}

function boxesOf(scene: Record<string, unknown>): [number[], number[]][] {
  const b = scene.boxes;
  return Array.isArray(b) ? (b.filter((x) => Array.isArray(x) && x.length === 2) as [number[], number[]][]) : [];
}

export function makeView3D(r: Replay, width: number, height: number): View3D {
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  renderer.setSize(width, height, false);
  renderer.setClearColor(0xffffff);
  const canvas = renderer.domElement;
  canvas.className = "cs-canvas cs-canvas-3d";
  const scene = new THREE.Scene();
  scene.add(new THREE.AmbientLight(0xffffff, 0.7));
  const sun = new THREE.DirectionalLight(0xffffff, 0.8);
  sun.position.set(30, -20, 60);
  scene.add(sun);

  // Extent of the flight: positions over all frames, and the boxes.
  const pos = r.channels.get("position");
  const n = r.agents.length;
  let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity, z0 = Infinity, z1 = -Infinity;
  if (pos) {
    for (let i = 0; i < pos.data.length; i += pos.dim) {
      const x = pos.data[i], y = pos.data[i + 1], z = pos.dim > 2 ? pos.data[i + 2] : 0;
      if (!Number.isFinite(x) || !Number.isFinite(y)) continue;
      x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y); z0 = Math.min(z0, z); z1 = Math.max(z1, z);
    }
  }
  if (!(x0 <= x1)) { x0 = -10; x1 = 10; y0 = -10; y1 = 10; z0 = 0; z1 = 0; }
  const ground = num(r.scene.ground_z, 0);
  const span = Math.max(10, x1 - x0, y1 - y0, z1 - z0);
  const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;

  const grid = new THREE.GridHelper(Math.ceil(span * 2), Math.min(100, Math.ceil(span * 2) / 2), 0x999999, 0xdddddd);
  grid.rotation.x = Math.PI / 2; // GridHelper lies in x-z; ours is the x-y ground
  grid.position.set(cx, cy, ground);
  scene.add(grid);
  const boxMat = new THREE.MeshLambertMaterial({ color: 0x9aa4b0, transparent: true, opacity: 0.85 });
  for (const [lo, hi] of boxesOf(r.scene)) {
    const g = new THREE.BoxGeometry(hi[0] - lo[0], hi[1] - lo[1], (hi[2] ?? 1) - (lo[2] ?? 0));
    const m = new THREE.Mesh(g, boxMat);
    m.position.set((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, ((lo[2] ?? 0) + (hi[2] ?? 1)) / 2);
    scene.add(m);
  }

  // Drones: a body disc, a heading arrow along body x, the cone, a health bar.
  const oneTeam = r.agents.every((a) => a.team === r.agents[0]?.team);
  const coneLen = num(r.scene.cone_length_m, 0), coneRad = num(r.scene.cone_radius_m, 0);
  const axis = Array.isArray(r.scene.cone_axis) ? (r.scene.cone_axis as number[]) : [1, 0, 0];
  const drones: { group: THREE.Group; body: THREE.Mesh; bar?: THREE.Mesh; trail: THREE.Line }[] = [];
  const size = Math.max(0.3, span / 60);
  for (let i = 0; i < n; i++) {
    const color = new THREE.Color(TEAM_COLORS[(oneTeam && n > 1 ? i : r.agents[i].team) % TEAM_COLORS.length]);
    const group = new THREE.Group();
    const body = new THREE.Mesh(new THREE.CylinderGeometry(size, size, size * 0.4, 16), new THREE.MeshLambertMaterial({ color }));
    body.rotation.x = Math.PI / 2; // cylinder axis y -> body z
    group.add(body);
    const arrow = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(0, 0, 0), size * 3, color.getHex(), size, size * 0.6);
    group.add(arrow);
    if (coneLen > 0) {
      const cone = new THREE.Mesh(new THREE.ConeGeometry(coneRad, coneLen, 24, 1, true),
        new THREE.MeshBasicMaterial({ color, transparent: true, opacity: 0.15, side: THREE.DoubleSide, depthWrite: false }));
      // ConeGeometry points along +y with its apex at +h/2: turn it so the apex sits at the
      // drone and it opens along the cone axis.
      const dir = new THREE.Vector3(axis[0] ?? 1, axis[1] ?? 0, axis[2] ?? 0).normalize();
      cone.quaternion.setFromUnitVectors(new THREE.Vector3(0, -1, 0), dir);
      cone.position.copy(dir.clone().multiplyScalar(coneLen / 2));
      group.add(cone);
    }
    scene.add(group);
    let bar: THREE.Mesh | undefined;
    if (r.channels.has("health")) {
      bar = new THREE.Mesh(new THREE.BoxGeometry(size * 4, size * 0.5, size * 0.5), new THREE.MeshBasicMaterial({ color: 0x2ca02c }));
      scene.add(bar);
    }
    const trail = new THREE.Line(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color, transparent: true, opacity: 0.6 }));
    scene.add(trail);
    drones.push({ group, body, bar, trail });
  }
  const marks = new THREE.Group();
  scene.add(marks);
  const markMat = new THREE.MeshBasicMaterial({ color: 0xd62728 });

  const camera = new THREE.PerspectiveCamera(50, width / height, 0.1, span * 50);
  camera.up.set(0, 0, 1);
  // Look at the middle of the flown volume from the south-west, above it.
  const cz = Math.max(ground + 1, (z0 + z1) / 2);
  camera.position.set(cx - span * 0.9, cy - span * 1.1, cz + span * 0.8);
  const controls = new OrbitControls(camera, canvas);
  controls.target.set(cx, cy, cz);
  controls.update();

  let drawn = false;
  const render = () => renderer.render(scene, camera);
  controls.addEventListener("change", () => { if (drawn) render(); });

  return {
    canvas,
    draw(frame: number, opts: DrawOptions) {
      drawn = true;
      for (let i = 0; i < n; i++) {
        const d = drones[i];
        const p = valueAt(r, "position", frame, i);
        if (!p) continue;
        const z = p.length > 2 ? p[2] : 0;
        d.group.position.set(p[0], p[1], z);
        const q = valueAt(r, "orientation", frame, i);
        if (q) d.group.quaternion.set(q[1], q[2], q[3], q[0]); // replay w,x,y,z; three x,y,z,w
        const alive = isAlive(r, frame, i);
        (d.body.material as THREE.MeshLambertMaterial).opacity = alive ? 1 : 0.3;
        (d.body.material as THREE.MeshLambertMaterial).transparent = !alive;
        if (d.bar) {
          const h = valueAt(r, "health", frame, i);
          const hp = h ? Math.max(0.02, Math.min(1, h[0] / maxHealth(r, i))) : 1;
          d.bar.scale.x = hp;
          d.bar.position.set(p[0], p[1], z + size * 2.5);
          (d.bar.material as THREE.MeshBasicMaterial).color.set(hp > 0.3 ? 0x2ca02c : 0xd62728);
        }
        d.trail.visible = opts.trails && !!pos;
        if (d.trail.visible && pos) {
          const from = Math.max(0, frame - opts.trailFrames * 3);
          const pts = new Float32Array((frame - from + 1) * 3);
          for (let f = from; f <= frame; f++) {
            const o = (f * n + i) * pos.dim, k = (f - from) * 3;
            pts[k] = pos.data[o]; pts[k + 1] = pos.data[o + 1]; pts[k + 2] = pos.dim > 2 ? pos.data[o + 2] : 0;
          }
          d.trail.geometry.setAttribute("position", new THREE.BufferAttribute(pts, 3));
          d.trail.geometry.computeBoundingSphere();
        }
      }
      marks.clear();
      for (const { e } of recentEvents(r, frame, 25)) {
        const a = typeof e.agent === "number" ? valueAt(r, "position", frame, e.agent) : undefined;
        if (!a) continue;
        const m = new THREE.Mesh(new THREE.SphereGeometry(size * 1.2, 12, 8), markMat);
        m.position.set(a[0], a[1], a.length > 2 ? a[2] : 0);
        marks.add(m);
      }
      if (opts.follow >= 0) {
        const p = valueAt(r, "position", frame, opts.follow);
        if (p) {
          const target = new THREE.Vector3(p[0], p[1], p.length > 2 ? p[2] : 0);
          camera.position.add(target.clone().sub(controls.target));
          controls.target.copy(target);
          controls.update();
        }
      }
      render();
    },
    dispose() { controls.dispose(); renderer.dispose(); },
  };
}

