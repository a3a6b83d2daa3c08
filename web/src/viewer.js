// The viewer: one scene with one robot per replay (side by side on one ground
// when comparing), a shared clock, the controls (play, pause, scrub, speed,
// follow, reset view) and the panel (time, distance, speed, gait phase).
// In video mode (`tetrabot view --video`) there are no controls and no
// animation loop: a fixed camera frames every robot's whole path, and each
// seekTime(t) draws the frames nearest to t, so that a capture is the same
// whatever the machine's speed.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { distanceAt, frameAt, framePose, nearestFrame } from './replay.js';
import { Robot } from './robot.js';

const ACCENTS = [0x2563eb, 0xdc2626, 0x16a34a, 0x9333ea, 0xea580c, 0x0891b2];
const SPEEDS = [0.1, 0.25, 0.5, 1, 2, 4];
const SPACING = 1.0;  // m between robots compared side by side

const CSS = `
.tetrabot-viewer{position:relative;overflow:hidden;background:#eef1f5;font:13px/1.35 system-ui,-apple-system,"Segoe UI",sans-serif;color:#1f2937;min-height:360px}
.tetrabot-viewer canvas{display:block;width:100%;height:100%}
.tetrabot-viewer .tv-panel{position:absolute;top:10px;left:10px;background:rgba(255,255,255,.88);border-radius:6px;padding:8px 10px;box-shadow:0 1px 3px rgba(0,0,0,.15);max-width:min(420px,70%)}
.tetrabot-viewer .tv-title{font-weight:600;margin-bottom:4px}
.tetrabot-viewer .tv-robot{margin-top:4px;font-variant-numeric:tabular-nums}
.tetrabot-viewer .tv-swatch{display:inline-block;width:10px;height:10px;border-radius:2px;margin-right:5px;vertical-align:-1px}
.tetrabot-viewer .tv-phase-air{color:#b45309;font-weight:600}
.tetrabot-viewer .tv-warn{color:#b91c1c}
.tetrabot-viewer .tv-legend{margin-top:6px;font-size:11px;color:#4b5563}
.tetrabot-viewer .tv-legend i{display:inline-block;width:80px;height:8px;margin:0 5px;vertical-align:0;background:linear-gradient(90deg,#3b82f6,#ef4444);border-radius:2px}
.tetrabot-viewer .tv-bar{position:absolute;left:0;right:0;bottom:0;display:flex;gap:8px;align-items:center;padding:6px 10px;background:rgba(255,255,255,.9);border-top:1px solid #d1d5db}
.tetrabot-viewer .tv-bar input[type=range]{flex:1;min-width:80px}
.tetrabot-viewer .tv-bar button,.tetrabot-viewer .tv-bar select{font:inherit;padding:2px 8px}
.tetrabot-viewer .tv-time{font-variant-numeric:tabular-nums;min-width:9em;text-align:right}
.tetrabot-viewer .tv-error{position:absolute;inset:0;display:flex;align-items:center;justify-content:center;padding:24px}
.tetrabot-viewer.tv-video{font-size:max(8px,1.8vh)}
.tetrabot-viewer.tv-video .tv-legend{font-size:.85em}
@media (max-height:239px){.tetrabot-viewer.tv-video .tv-panel{display:none}}
.tetrabot-viewer .tv-error div{max-width:560px;background:#fff;border-left:4px solid #b91c1c;padding:14px 18px;border-radius:4px;box-shadow:0 1px 4px rgba(0,0,0,.2)}
`;

function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
}

function injectStyle() {
  if (document.getElementById('tetrabot-viewer-style')) return;
  document.head.append(el('style', { id: 'tetrabot-viewer-style' }, CSS));
}

const hex = (c) => '#' + c.toString(16).padStart(6, '0');

// Shows `message` in the container instead of a viewer.
export function showError(container, message) {
  injectStyle();
  container.classList.add('tetrabot-viewer');
  container.replaceChildren(
    el('div', { class: 'tv-error', role: 'alert' },
      el('div', {}, el('strong', {}, 'Cannot show this replay. '), message.charAt(0).toUpperCase() + message.slice(1))));
}

export class Viewer {
  // `video`: video mode (above)
  constructor(container, replays, { video = false } = {}) {
    injectStyle();
    container.classList.add('tetrabot-viewer');
    // the whole viewport, however small (the pages' CSS asks for 360 px and more)
    if (video) {
      container.classList.add('tv-video');
      container.style.minHeight = '0';
    }
    this.container = container;
    this.replays = replays;
    this.video = video;
    this.playing = !video;
    this.speed = 1;
    this.follow = !video;
    this.loop = true;
    this.time = 0;
    this.firstPlayedAt = null;
    this.renderCount = 0;
    // the longest replay drives the scrub bar
    this.lead = replays.reduce((b, r, i) => (r.columns.t[r.count - 1] > replays[b].columns.t[replays[b].count - 1] ? i : b), 0);
    this.endTime = Math.max(...replays.map((r) => r.columns.t[r.count - 1]));

    // ---- renderer, scene, camera
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(2, window.devicePixelRatio || 1));
    this.scene = new THREE.Scene();
    this.sky = new THREE.Color(0xeef1f5);
    this.scene.background = this.sky;
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x9ca3af, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(2, -3, 5);
    this.scene.add(sun);
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.05, 80);
    this.camera.up.set(0, 0, 1);

    // ---- ground: a 40 m plane textured with a 10 cm and 1 m grid
    this.ground = new THREE.Mesh(new THREE.PlaneGeometry(40, 40),
      new THREE.MeshStandardMaterial({ map: this.gridTexture(40), roughness: 1 }));
    this.scene.add(this.ground);

    // ---- robots, side by side across the y axis
    this.robots = replays.map((r, i) => {
      const offsetY = (i - (replays.length - 1) / 2) * SPACING;
      const robot = new Robot(r, { offset: [0, offsetY], accent: ACCENTS[i % ACCENTS.length] });
      this.scene.add(robot.root);
      return robot;
    });

    this.buildUi();
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.enableDamping = false;
    // video: the panel's numbers first, so that the framing leaves it its room
    if (video) this.showTime(0);
    this.resetView();
    this.resize();
    new ResizeObserver(() => {
      this.resize();
      if (this.video) this.render();
    }).observe(container);
    this.showTime(0);
    this.last = null;
    this.ready = true;
    if (video) {
      this.videoView();  // again: the panel has its numbers now, and its height
      this.render();
    } else this.renderer.setAnimationLoop((now) => this.tick(now));
  }

  // one 1 m tile: 10 cm lines and a darker 1 m line, repeated `tiles` times
  gridTexture(tiles) {
    const c = document.createElement('canvas');
    c.width = c.height = 512;
    const g = c.getContext('2d');
    g.fillStyle = '#f4f6f9';
    g.fillRect(0, 0, 512, 512);
    g.fillStyle = '#cfd6df';
    for (let k = 1; k < 10; ++k) {
      g.fillRect(k * 51.2 - 1, 0, 2, 512);
      g.fillRect(0, k * 51.2 - 1, 512, 2);
    }
    g.fillStyle = '#8e99a8';
    g.fillRect(0, 0, 3, 512);
    g.fillRect(0, 0, 512, 3);
    const t = new THREE.CanvasTexture(c);
    t.wrapS = t.wrapT = THREE.RepeatWrapping;
    t.repeat.set(tiles, tiles);
    t.anisotropy = this.renderer.capabilities.getMaxAnisotropy();
    t.colorSpace = THREE.SRGBColorSpace;
    return t;
  }

  buildUi() {
    const c = this.container;
    c.replaceChildren(this.renderer.domElement);
    // panel
    this.panel = el('div', { class: 'tv-panel' });
    const title = this.replays.map((r) => r.title).filter(Boolean)[0] || 'Tetrabot replay';
    this.panel.append(el('div', { class: 'tv-title' }, this.replays.length > 1 ? `Comparing ${this.replays.length} gaits` : title));
    this.rows = this.replays.map((r, i) => {
      const row = el('div', { class: 'tv-robot' });
      const name = el('div', {}, el('span', { class: 'tv-swatch', style: `background:${hex(ACCENTS[i % ACCENTS.length])}` }),
        [r.controller, r.robot && r.robot !== 'default' ? `on ${r.robot}` : '', r.engine ? `(${r.engine})` : ''].filter(Boolean).join(' ') || `replay ${i + 1}`);
      const stats = el('div');
      row.append(name, stats);
      if (r.status !== 'ok') row.append(el('div', { class: 'tv-warn' }, `numerically unhealthy: ${r.reason}`));
      this.panel.append(row);
      return stats;
    });
    const maxForce = Math.max(...this.robots.map((r) => r.maxForce));
    this.panel.append(el('div', { class: 'tv-legend' }, 'spring tension 0', el('i'), `${maxForce.toFixed(0)} N · grey: slack · orange: vertex on the ground`));
    c.append(this.panel);
    if (this.video) return;

    // control bar
    this.playButton = el('button', { type: 'button', title: 'play / pause (space)' });
    this.playButton.addEventListener('click', () => (this.playing ? this.pause() : this.play()));
    const lead = this.replays[this.lead];
    this.slider = el('input', { type: 'range', min: '0', max: String(lead.count - 1), step: '1', value: '0', 'aria-label': 'frame' });
    this.slider.addEventListener('input', () => this.seek(Number(this.slider.value)));
    this.speedSelect = el('select', { 'aria-label': 'playback speed' });
    for (const s of SPEEDS) this.speedSelect.append(el('option', s === 1 ? { value: String(s), selected: '' } : { value: String(s) }, `${s}×`));
    this.speedSelect.addEventListener('change', () => (this.speed = Number(this.speedSelect.value)));
    const follow = el('input', { type: 'checkbox', checked: '' });
    follow.addEventListener('change', () => (this.follow = follow.checked));
    const reset = el('button', { type: 'button', title: 'camera back to the robot' }, 'Reset view');
    reset.addEventListener('click', () => this.resetView());
    this.timeLabel = el('span', { class: 'tv-time' });
    const bar = el('div', { class: 'tv-bar' }, this.playButton, this.slider, this.timeLabel, this.speedSelect,
      el('label', {}, follow, ' follow'), reset);
    c.append(bar);
    c.tabIndex = 0;
    c.addEventListener('keydown', (e) => {
      if (e.key === ' ') {
        e.preventDefault();
        this.playing ? this.pause() : this.play();
      } else if (e.key === 'ArrowRight' || e.key === 'ArrowLeft') {
        const i = this.frameIndex() + (e.key === 'ArrowRight' ? 1 : -1);
        this.seek(Math.max(0, Math.min(lead.count - 1, i)));
      }
    });
    this.updateButton();
  }

  updateButton() {
    if (!this.playButton) return;
    this.playButton.textContent = this.playing ? '❚❚ Pause' : '▶ Play';
  }

  // the middle of the robots' frames (what the camera follows)
  centre(out = new THREE.Vector3()) {
    out.set(0, 0, 0);
    for (const r of this.robots) out.add(r.frame.position);
    return out.divideScalar(this.robots.length);
  }

  resetView() {
    if (this.video) {
      this.videoView();
      return;
    }
    const c = this.centre();
    const far = 1.0 + 0.6 * (this.robots.length - 1);
    this.camera.position.set(c.x + 0.8 * far, c.y - 1.25 * far, 0.7 * far);
    this.controls.target.set(c.x, c.y, 0.15);
    this.controls.update();
  }

  // The fixed camera of video mode: from the same side as resetView's, far
  // enough that the sphere around every robot's whole path (its frame's
  // centre from start to end, padded by the robot's size) fits the view.
  videoView() {
    const lo = new THREE.Vector3(Infinity, Infinity, 0);
    const hi = new THREE.Vector3(-Infinity, -Infinity, 0);
    let size = 0;
    for (const robot of this.robots) {
      const r = robot.replay;
      const p = r.columns.frame_position;
      for (let i = 0; i < r.count; ++i) {
        lo.x = Math.min(lo.x, p[3 * i] + robot.offset.x);
        lo.y = Math.min(lo.y, p[3 * i + 1] + robot.offset.y);
        hi.x = Math.max(hi.x, p[3 * i] + robot.offset.x);
        hi.y = Math.max(hi.y, p[3 * i + 1] + robot.offset.y);
      }
      const g = r.geometry;
      for (const v of g.vertices) size = Math.max(size, Math.hypot(...v) + g.vertex_radius);
    }
    size = Math.max(size, 0.1);
    const centre = lo.clone().add(hi).multiplyScalar(0.5);
    centre.z = 0.5 * size;
    const radius = Math.hypot(0.5 * (hi.x - lo.x) + size, 0.5 * (hi.y - lo.y) + size, size);
    // the scene goes below the panel: its image shifted down by half the
    // panel's height, and fitted into the height the panel leaves
    const w = this.container.clientWidth || 800;
    const h = this.container.clientHeight || 500;
    // (a video under 240 px high has no panel: it would cover the scene)
    const top = this.panel.offsetHeight ? Math.min(0.5 * h, this.panel.offsetTop + this.panel.offsetHeight) : 0;
    this.camera.setViewOffset(w, h, 0, -top / 2, w, h);
    const half = Math.tan(THREE.MathUtils.degToRad(this.camera.fov) / 2);
    const vfov = 2 * Math.atan(half * (h - top) / h);
    const hfov = 2 * Math.atan(half * this.camera.aspect);
    const distance = radius / Math.sin(Math.min(vfov, hfov) / 2);
    const dir = new THREE.Vector3(0.8, -1.25, 0.7).normalize();
    this.camera.position.copy(centre).addScaledVector(dir, distance);
    this.camera.far = Math.max(80, 2 * distance + 40);
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(centre);
    this.controls.update();
    this.cacheGround(top);
  }

  // Video mode's ground: drawn once from the fixed camera (with the sky
  // colour) into a texture that becomes the scene's background, so that each
  // frame draws only the robots, their paths and shadows over it. Under
  // SwiftShader the ground's shading was about three quarters of a 1280x720
  // frame. (Nothing is below the ground, so nothing needs its depth.)
  cacheGround(top) {
    const size = this.renderer.getDrawingBufferSize(new THREE.Vector2());
    const key = [size.x, size.y, top, ...this.camera.position.toArray()].join(' ');
    if (key === this.groundKey) return;
    this.groundKey = key;
    if (this.groundTarget) this.groundTarget.dispose();
    this.groundTarget = new THREE.WebGLRenderTarget(size.x, size.y, { type: THREE.HalfFloatType, samples: 4 });
    this.scene.background = this.sky;
    this.ground.visible = true;
    for (const r of this.robots) r.root.visible = false;
    this.renderer.setRenderTarget(this.groundTarget);
    this.renderer.render(this.scene, this.camera);
    this.renderer.setRenderTarget(null);
    for (const r of this.robots) r.root.visible = true;
    this.ground.visible = false;
    this.scene.background = this.groundTarget.texture;
  }

  resize() {
    const w = this.container.clientWidth || 800;
    const h = this.container.clientHeight || 500;
    this.renderer.setSize(w, h, false);
    this.renderer.domElement.style.width = '100%';
    this.renderer.domElement.style.height = '100%';
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    if (this.video) this.videoView();  // the framing depends on the aspect
  }

  frameIndex() {
    return frameAt(this.replays[this.lead], this.time);
  }

  // every robot at the clock's time (its last frame at or before it, or with
  // `pick` = nearestFrame the nearest), the panel and the scrub bar updated
  showTime(t, pick = frameAt) {
    this.time = Math.max(0, Math.min(this.endTime, t));
    const before = this.centre();
    this.robots.forEach((robot, k) => {
      const r = robot.replay;
      const i = pick(r, this.time);
      robot.show(i);
      const d = distanceAt(r, i);
      const ti = r.columns.t[i];
      const airborne = r.columns.frame_contacts[i] === 0;
      this.rows[k].replaceChildren(
        `t ${ti.toFixed(2)} s · distance ${(100 * d).toFixed(1)} cm · speed ${(ti > 0 ? (d / ti) * 60 : 0).toFixed(2)} m/min · `,
        el('span', { class: airborne ? 'tv-phase-air' : '' }, airborne ? 'airborne' : 'on the ground'));
    });
    if (this.follow) {
      const delta = this.centre().sub(before);
      this.camera.position.add(delta);
      this.controls.target.add(delta);
    }
    if (this.video) return;
    const lead = this.replays[this.lead];
    this.slider.value = String(frameAt(lead, this.time));
    this.timeLabel.textContent = `${this.time.toFixed(2)} / ${this.endTime.toFixed(2)} s`;
  }

  // Paused at time t (s, clamped to the replays), each robot at its frame
  // nearest to t (never an interpolated pose), and drawn; returns the lead
  // replay's frame index.
  seekTime(t) {
    this.pause();
    this.showTime(t, nearestFrame);
    this.render();
    return nearestFrame(this.replays[this.lead], this.time);
  }

  seek(i) {
    const lead = this.replays[this.lead];
    const k = Math.max(0, Math.min(lead.count - 1, Math.round(i)));
    this.pause();
    this.showTime(lead.columns.t[k]);
    this.render();
  }

  play() {
    if (this.time >= this.endTime) this.showTime(0);
    this.playing = true;
    this.last = null;
    this.updateButton();
  }

  pause() {
    this.playing = false;
    this.updateButton();
  }

  render() {
    this.controls.update();
    this.renderer.render(this.scene, this.camera);
    this.renderCount++;
  }

  tick(now) {
    if (this.playing) {
      if (this.last !== null) {
        let t = this.time + ((now - this.last) / 1000) * this.speed;
        if (t > this.endTime) {
          if (this.loop) t = 0;
          else {
            t = this.endTime;
            this.pause();
          }
        }
        this.showTime(t);
      }
      this.last = now;
    }
    this.render();
    if (this.playing && this.firstPlayedAt === null) this.firstPlayedAt = performance.now();
  }

  // ---- the state a test reads
  api() {
    const v = this;
    const lead = this.replays[this.lead];
    return {
      ready: true,
      error: null,
      replayCount: this.replays.length,
      frameCount: lead.count,
      endTime: this.endTime,  // s, of the longest replay
      video: this.video,
      get currentFrame() { return v.frameIndex(); },
      get time() { return v.time; },
      get playing() { return v.playing; },
      get speed() { return v.speed; },
      get firstPlayedAt() { return v.firstPlayedAt; },
      get renderCount() { return v.renderCount; },
      seek: (i) => v.seek(i),
      seekTime: (t) => v.seekTime(t),
      play: () => v.play(),
      pause: () => v.pause(),
      setSpeed: (s) => { v.speed = s; },
      // pose stored in replay r at frame i
      framePose: (i, r = 0) => framePose(v.replays[r], i),
      // pose as drawn now for robot r
      shownPose: (r = 0) => v.robots[r].shownPose(),
      panelText: () => v.panel.textContent,
      viewer: v,  // the scene and all, for debugging in the console
    };
  }
}
