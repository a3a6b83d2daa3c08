// Decoding of a tetrabot replay (the format is documented in include/tetrabot/sim/replay.h):
// checks the format name and major version, then turns the quantised integer
// columns into Float32Arrays of metres, radians and newtons.

export const FORMAT = 'tetrabot-replay';
export const MAJOR = 1;

export class ReplayError extends Error {}

const COLUMNS = {
  // name: [numbers per frame, scale key or null for plain integers]
  t: [1, 'time'],
  frame_position: [3, 'position'],
  frame_orientation: [4, 'orientation'],
  sphere_position: [3, 'position'],
  sphere_orientation: [4, 'orientation'],
  spring_vertex: [12, 'position'],
  spring_mount: [12, 'position'],
  spring_force: [4, 'force'],
  motor_angle: [4, 'angle'],
  motor_setpoint: [4, 'angle'],
  frame_contacts: [1, null],
  sphere_contacts: [1, null],
  vertex_contacts: [1, null],
};

// The decoded replay, or a ReplayError with a message for people.
export function decodeReplay(raw, name) {
  const where = name ? `${name}: ` : '';
  if (!raw || typeof raw !== 'object' || raw.format !== FORMAT) {
    throw new ReplayError(`${where}this is not a tetrabot replay (format "${raw && raw.format}").`);
  }
  const v = raw.version;
  if (!Array.isArray(v) || v.length !== 2) {
    throw new ReplayError(`${where}the replay has no valid version.`);
  }
  if (v[0] !== MAJOR) {
    throw new ReplayError(
      `${where}this replay is version ${v[0]}.${v[1]} of the tetrabot replay format; ` +
        `this viewer reads version ${MAJOR}.x only. Make the page again with a tetrabot ` +
        `that knows version ${v[0]} (tetrabot view).`);
  }
  const frames = raw.frames || {};
  const n = frames.count;
  if (!Number.isInteger(n) || n < 1) throw new ReplayError(`${where}frames.count is missing.`);
  const out = { ...raw, count: n, columns: {} };
  for (const [key, [per, scaleKey]] of Object.entries(COLUMNS)) {
    const src = frames[key];
    if (!Array.isArray(src) || src.length !== per * n) {
      throw new ReplayError(`${where}frames.${key} must hold ${per * n} numbers.`);
    }
    if (scaleKey === null) {
      out.columns[key] = Int32Array.from(src);
    } else {
      const q = raw.scale[scaleKey];
      const dst = new Float64Array(src.length);
      for (let i = 0; i < src.length; ++i) dst[i] = src[i] * q;
      out.columns[key] = dst;
    }
  }
  delete out.frames;
  return out;
}

// Index of the last frame at or before time t (binary search on frames.t).
export function frameAt(replay, t) {
  const ts = replay.columns.t;
  let lo = 0;
  let hi = replay.count - 1;
  if (t <= ts[0]) return 0;
  if (t >= ts[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (ts[mid] <= t) lo = mid;
    else hi = mid;
  }
  return lo;
}

// Index of the frame nearest to time t (the earlier of two equally near):
// what a video shows at its frame times, never an interpolated pose.
export function nearestFrame(replay, t) {
  const ts = replay.columns.t;
  const i = frameAt(replay, t);
  return i + 1 < replay.count && ts[i + 1] - t < t - ts[i] ? i + 1 : i;
}

// Pose of both bodies at frame i: positions (m) and quaternions [w, x, y, z].
export function framePose(replay, i) {
  const c = replay.columns;
  const take = (a, per) => Array.from(a.subarray(per * i, per * i + per));
  return {
    t: c.t[i],
    frame: { position: take(c.frame_position, 3), orientation: take(c.frame_orientation, 4) },
    sphere: { position: take(c.sphere_position, 3), orientation: take(c.sphere_orientation, 4) },
  };
}

// Horizontal distance (m) of the frame's centre at frame i from frame 0.
export function distanceAt(replay, i) {
  const p = replay.columns.frame_position;
  return Math.hypot(p[3 * i] - p[0], p[3 * i + 1] - p[1]);
}
