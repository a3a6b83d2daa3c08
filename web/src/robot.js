// The robot as three.js objects, built once from a replay's geometry and
// posed per frame: the frame (tubes and vertex spheres), the central sphere
// with its four disks and cranks, the four springs coloured by tension, the
// path traced on the ground and a soft shadow.
import * as THREE from 'three';

const SLACK = new THREE.Color(0x8a94a6);
const LOW = new THREE.Color(0x3b82f6);
const HIGH = new THREE.Color(0xef4444);
const CONTACT = new THREE.Color(0xff9f1c);
const BLACK = new THREE.Color(0x000000);

// Colour of a spring pulling with `force` N out of a maximum `max` N.
export function tensionColour(force, max, out = new THREE.Color()) {
  if (!(force > 0)) return out.copy(SLACK);
  return out.copy(LOW).lerp(HIGH, Math.min(1, force / max));
}

// a coil of unit length along +y, to be scaled to a spring's length
function coilGeometry(radius, wire) {
  const turns = 9;
  const points = [];
  for (let k = 0; k <= turns * 24; ++k) {
    const a = (k / 24) * 2 * Math.PI;
    points.push(new THREE.Vector3(radius * Math.cos(a), k / (turns * 24), radius * Math.sin(a)));
  }
  return new THREE.TubeGeometry(new THREE.CatmullRomCurve3(points), turns * 24, wire, 5, false);
}

// a sphere in two colours by octant, so that its rotation shows
function beachBall(radius, a, b) {
  const g = new THREE.SphereGeometry(radius, 32, 20);
  const pos = g.attributes.position;
  const colours = new Float32Array(pos.count * 3);
  const ca = new THREE.Color(a);
  const cb = new THREE.Color(b);
  for (let i = 0; i < pos.count; ++i) {
    const c = pos.getX(i) * pos.getY(i) * pos.getZ(i) >= 0 ? ca : cb;
    c.toArray(colours, 3 * i);
  }
  g.setAttribute('color', new THREE.BufferAttribute(colours, 3));
  return g;
}

function shadowTexture() {
  const c = document.createElement('canvas');
  c.width = c.height = 64;
  const g = c.getContext('2d');
  const grad = g.createRadialGradient(32, 32, 0, 32, 32, 32);
  grad.addColorStop(0, 'rgba(0,0,0,0.35)');
  grad.addColorStop(1, 'rgba(0,0,0,0)');
  g.fillStyle = grad;
  g.fillRect(0, 0, 64, 64);
  return new THREE.CanvasTexture(c);
}

const Y = new THREE.Vector3(0, 1, 0);

// Places `mesh` (unit length along +y) from point a to point b.
function stretch(mesh, a, b, tmp) {
  tmp.subVectors(b, a);
  const len = tmp.length();
  mesh.position.copy(a);
  mesh.quaternion.setFromUnitVectors(Y, tmp.divideScalar(len || 1));
  mesh.scale.set(1, len, 1);
}

export class Robot {
  // `offset`: [x, y] added to every world position (side-by-side comparison)
  constructor(replay, { offset = [0, 0], accent = 0x2563eb } = {}) {
    this.replay = replay;
    this.offset = new THREE.Vector3(offset[0], offset[1], 0);
    this.root = new THREE.Group();
    const geo = replay.geometry;
    this.maxForce = Math.max(1, ...replay.columns.spring_force);

    // ---- frame: tubes and vertex spheres in the frame's body frame
    this.frame = new THREE.Group();
    const metal = new THREE.MeshStandardMaterial({ color: 0x9aa3ad, metalness: 0.6, roughness: 0.35 });
    const verts = geo.vertices.map((v) => new THREE.Vector3(...v));
    const tmp = new THREE.Vector3();
    for (const [a, b] of geo.edges) {
      const tube = new THREE.Mesh(new THREE.CylinderGeometry(geo.tube_radius, geo.tube_radius, 1, 12), metal);
      tube.geometry.translate(0, 0.5, 0);
      stretch(tube, verts[a], verts[b], tmp);
      this.frame.add(tube);
    }
    this.vertexMeshes = verts.map((v) => {
      const m = new THREE.Mesh(
        new THREE.SphereGeometry(geo.vertex_radius, 20, 14),
        new THREE.MeshStandardMaterial({ color: 0x4b5563, roughness: 0.5, emissive: 0x000000 }));
      m.position.copy(v);
      this.frame.add(m);
      return m;
    });
    this.root.add(this.frame);

    // ---- sphere: body, four disks and cranks in the sphere's body frame
    this.sphere = new THREE.Group();
    this.sphereMaterial = new THREE.MeshStandardMaterial({ vertexColors: true, roughness: 0.45, emissive: 0x000000 });
    this.sphere.add(new THREE.Mesh(beachBall(geo.sphere_radius, accent, 0xf3f4f6), this.sphereMaterial));
    const diskMaterial = new THREE.MeshStandardMaterial({ color: 0x374151, roughness: 0.6 });
    const crankMaterial = new THREE.MeshStandardMaterial({ color: 0xfacc15, roughness: 0.4 });
    this.cranks = geo.mounts.map((m) => {
      const u = new THREE.Vector3(...m.u);
      const w = new THREE.Vector3(...m.w);
      const centre = new THREE.Vector3(...m.centre);
      const axis = new THREE.Vector3().crossVectors(u, w).normalize();
      const disk = new THREE.Mesh(new THREE.CylinderGeometry(m.radius, m.radius, 0.004, 24), diskMaterial);
      disk.position.copy(centre);
      disk.quaternion.setFromUnitVectors(Y, axis);
      this.sphere.add(disk);
      const crank = new THREE.Mesh(new THREE.CylinderGeometry(0.003, 0.003, 1, 8), crankMaterial);
      crank.geometry.translate(0, 0.5, 0);
      this.sphere.add(crank);
      return { mesh: crank, centre, u, w, radius: m.radius };
    });
    this.root.add(this.sphere);

    // ---- springs, in world coordinates
    const coil = coilGeometry(0.009, 0.002);
    this.springs = [0, 1, 2, 3].map(() => {
      const s = new THREE.Mesh(coil, new THREE.MeshStandardMaterial({ color: SLACK, roughness: 0.4 }));
      this.root.add(s);
      return s;
    });

    // ---- path on the ground and a soft shadow under the frame
    const n = replay.count;
    const p = replay.columns.frame_position;
    const path = new Float32Array(3 * n);
    for (let i = 0; i < n; ++i) {
      path[3 * i] = p[3 * i] + this.offset.x;
      path[3 * i + 1] = p[3 * i + 1] + this.offset.y;
      path[3 * i + 2] = 0.0015;
    }
    const pathGeometry = new THREE.BufferGeometry();
    pathGeometry.setAttribute('position', new THREE.BufferAttribute(path, 3));
    this.path = new THREE.Line(pathGeometry, new THREE.LineBasicMaterial({ color: accent }));
    this.path.frustumCulled = false;
    this.root.add(this.path);
    this.shadow = new THREE.Mesh(
      new THREE.CircleGeometry(0.32, 32),
      new THREE.MeshBasicMaterial({ map: shadowTexture(), transparent: true, depthWrite: false }));
    this.shadow.position.z = 0.001;
    this.root.add(this.shadow);

    this.index = -1;
    this.tmpA = new THREE.Vector3();
    this.tmpB = new THREE.Vector3();
    this.tmpC = new THREE.Vector3();
  }

  // Poses every part at frame i.
  show(i) {
    const c = this.replay.columns;
    const o = this.offset;
    this.index = i;
    const fp = c.frame_position;
    const fq = c.frame_orientation;
    this.frame.position.set(fp[3 * i] + o.x, fp[3 * i + 1] + o.y, fp[3 * i + 2]);
    this.frame.quaternion.set(fq[4 * i + 1], fq[4 * i + 2], fq[4 * i + 3], fq[4 * i]).normalize();
    const sp = c.sphere_position;
    const sq = c.sphere_orientation;
    this.sphere.position.set(sp[3 * i] + o.x, sp[3 * i + 1] + o.y, sp[3 * i + 2]);
    this.sphere.quaternion.set(sq[4 * i + 1], sq[4 * i + 2], sq[4 * i + 3], sq[4 * i]).normalize();
    const contacts = c.vertex_contacts[i];
    for (let k = 0; k < 4; ++k) {
      // crank from the disk centre to the mount point at the motor angle
      const cr = this.cranks[k];
      const th = c.motor_angle[4 * i + k];
      this.tmpA.copy(cr.u).multiplyScalar(Math.cos(th) * cr.radius);
      this.tmpA.addScaledVector(cr.w, Math.sin(th) * cr.radius).add(cr.centre);
      stretch(cr.mesh, cr.centre, this.tmpA, this.tmpC);
      // spring from its vertex to its mount point
      const v = 12 * i + 3 * k;
      this.tmpA.set(c.spring_vertex[v] + o.x, c.spring_vertex[v + 1] + o.y, c.spring_vertex[v + 2]);
      this.tmpB.set(c.spring_mount[v] + o.x, c.spring_mount[v + 1] + o.y, c.spring_mount[v + 2]);
      stretch(this.springs[k], this.tmpB, this.tmpA, this.tmpC);
      tensionColour(c.spring_force[4 * i + k], this.maxForce, this.springs[k].material.color);
      // vertices on the ground glow
      this.vertexMeshes[k].material.emissive.copy((contacts >> k) & 1 ? CONTACT : BLACK);
    }
    this.sphereMaterial.emissive.setHex(c.sphere_contacts[i] > 0 ? 0x7f1d1d : 0x000000);
    this.path.geometry.setDrawRange(0, i + 1);
    this.shadow.position.x = this.frame.position.x;
    this.shadow.position.y = this.frame.position.y;
  }

  // The pose as drawn (without the side-by-side offset): what the page shows.
  shownPose() {
    const q = (g) => [g.quaternion.w, g.quaternion.x, g.quaternion.y, g.quaternion.z];
    const p = (g) => [g.position.x - this.offset.x, g.position.y - this.offset.y, g.position.z];
    return {
      frameIndex: this.index,
      frame: { position: p(this.frame), orientation: q(this.frame) },
      sphere: { position: p(this.sphere), orientation: q(this.sphere) },
    };
  }
}
