// `tetrabot view --video` end to end: short replays made by the real CLI,
// rendered small to MP4 and GIF (and two side by side with --compare), then
// checked with Debian's ffprobe and ffmpeg: the file decodes, has one frame
// per 1/fps of replay time from t = 0 to the end (floor(duration * fps) + 1,
// exactly) and lasts frames / fps (within 0.01 s for MP4, 0.05 s for GIF,
// whose delays are whole centiseconds), a middle frame is not blank, and the
// robot (its sphere's accent colour) is somewhere else on the screen in the
// last frame than in the first. Also: a failing encoder, a TMPDIR with '#'
// and '?' in its name, and Ctrl-C while the frames are captured.
// Usage: node video_test.mjs --cli tetrabot --chromium PATH --ffmpeg PATH --ffprobe PATH
import { execFileSync, spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { startTest } from '../../web/tools/browser.mjs';

const { args, check, failures } = startTest(process.argv.slice(2));
for (const tool of ['ffmpeg', 'ffprobe']) {
  if (!args[tool] || !fs.existsSync(args[tool])) {
    console.error(`${tool} not found (${args[tool]}): run scripts/setup (Debian package ffmpeg)`);
    process.exit(1);
  }
}
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'tetrabot-video-test-'));
const run = (exe, a, opts = {}) => execFileSync(exe, a, { cwd: work, maxBuffer: 1 << 28, ...opts });
const cli = (...a) => run(args.cli, a, { encoding: 'utf8' });

const FPS = 10;
const W = 640;
const H = 360;

// the replay's own duration: its last frame's time
function replayDuration(file) {
  const r = JSON.parse(fs.readFileSync(path.join(work, file), 'utf8'));
  return r.frames.t[r.frames.count - 1] * r.scale.time;
}

function probe(file) {
  const j = JSON.parse(run(args.ffprobe, ['-v', 'error', '-count_frames', '-select_streams', 'v:0',
    '-show_entries', 'stream=codec_name,width,height,pix_fmt,nb_read_frames:format=duration',
    '-of', 'json', file], { encoding: 'utf8' }));
  const s = j.streams[0];
  return { codec: s.codec_name, width: s.width, height: s.height, pixFmt: s.pix_fmt,
    frames: Number(s.nb_read_frames), duration: Number(j.format.duration) };
}

// frame n as RGB bytes
function frame(file, n) {
  return run(args.ffmpeg, ['-v', 'error', '-i', file, '-vf', `select=eq(n\\,${n})`, '-frames:v', '1',
    '-f', 'rawvideo', '-pix_fmt', 'rgb24', '-']);
}

function greyStdDev(px) {
  let sum = 0, sq = 0;
  const n = px.length / 3;
  for (let i = 0; i < n; ++i) {
    const g = (px[3 * i] + px[3 * i + 1] + px[3 * i + 2]) / 3;
    sum += g;
    sq += g * g;
  }
  return Math.sqrt(Math.max(0, sq / n - (sum / n) ** 2));
}

// centroid and count of the pixels of one accent colour (blue 0x2563eb: the
// first robot's sphere and path; red 0xdc2626: the second's) in the lower
// half of the frame, where video mode puts the scene (the panel, with its
// swatches of the same colours, stays in the upper half)
function accent(px, colour) {
  let n = 0, sx = 0, sy = 0;
  for (let i = (W * H) / 2; i < W * H; ++i) {
    const r = px[3 * i], g = px[3 * i + 1], b = px[3 * i + 2];
    const hit = colour === 'blue' ? b > 140 && b - r > 90 && b - g > 50 : r > 140 && r - g > 90 && r - b > 90;
    if (hit) {
      n++;
      sx += i % W;
      sy += Math.floor(i / W);
    }
  }
  return { n, x: n ? sx / n : NaN, y: n ? sy / n : NaN };
}

try {
  cli('simulate', '--controller', 'demo', '--duration', '2', '--replay', 'a.replay.json');
  cli('simulate', '--controller', 'demo', '--duration', '1.5', '--permute', '0,2,3,1', '--replay', 'b.replay.json');
  const duration = replayDuration('a.replay.json');
  const frames = Math.floor(duration * FPS + 1e-9 * FPS) + 1;
  check(frames === 21, `2 s at ${FPS} frames/s is 21 frames (${frames})`);
  const size = `${W}x${H}`;

  for (const [name, extra, tolerance] of [['a.mp4', [], 0.01], ['a.gif', [], 0.05],
    ['compare.mp4', ['--compare', 'b.replay.json'], 0.01]]) {
    const out = cli('view', 'a.replay.json', ...extra, '--video', name, '--fps', String(FPS), '--size', size);
    check(out.includes(`wrote ${name} (${frames} frames`), `${name}: the CLI says what it wrote (${out.trim().split('\n').pop()})`);
    check(out.includes(`video: ${frames}/${frames} frames`), `${name}: progress lines up to ${frames}/${frames}`);
    const p = probe(name);
    const codec = name.endsWith('.gif') ? 'gif' : 'h264';
    check(p.codec === codec && p.width === W && p.height === H,
      `${name} decodes: ${p.codec} ${p.width}x${p.height} ${p.pixFmt}`);
    if (codec === 'h264') check(p.pixFmt === 'yuv420p', `${name} is yuv420p (${p.pixFmt})`);
    check(p.frames === frames, `${name}: ${frames} frames (${p.frames})`);
    check(Math.abs(p.duration - frames / FPS) <= tolerance,
      `${name}: lasts ${frames / FPS} s within ${tolerance} s (${p.duration} s)`);

    const middle = frame(name, Math.floor(frames / 2));
    check(middle.length === W * H * 3, `${name}: the middle frame is ${W}x${H} RGB (${middle.length} bytes)`);
    const sd = greyStdDev(middle);
    check(sd > 12, `${name}: the middle frame is not blank (grey standard deviation ${sd.toFixed(1)} > 12)`);
    const first = accent(frame(name, 0), 'blue');
    const last = accent(frame(name, frames - 1), 'blue');
    const moved = Math.hypot(last.x - first.x, last.y - first.y);
    check(first.n > 30 && last.n > 30 && moved > 4,
      `${name}: the robot moves on screen: its blue from (${first.x.toFixed(1)}, ${first.y.toFixed(1)}) ` +
      `to (${last.x.toFixed(1)}, ${last.y.toFixed(1)}) px, ${moved.toFixed(1)} px > 4 (${first.n}, ${last.n} px)`);
    if (name === 'compare.mp4') {
      const red = accent(middle, 'red');
      check(red.n > 30, `${name}: the second robot is there too (${red.n} red px)`);
    }
  }
  // an encoder that fails: exit 69, its stderr in the one line, no file left
  fs.writeFileSync(path.join(work, 'bad-ffmpeg'), '#!/bin/sh\necho "no space for frames" >&2\ncat >/dev/null\nexit 1\n', { mode: 0o755 });
  let failed = null;
  try {
    run(args.cli, ['view', 'a.replay.json', '--video', 'bad.mp4', '--fps', '5', '--size', '128x72', '--ffmpeg', './bad-ffmpeg'], { stdio: 'pipe' });
  } catch (e) {
    failed = e;
  }
  const err = failed ? String(failed.stderr) : '';
  check(failed !== null && failed.status === 69 && /ffmpeg failed.*no space for frames/.test(err) && err.trim().split('\n').length === 1,
    `a failing ffmpeg: exit 69 and its stderr in one line (${failed && failed.status}: ${err.trim()})`);
  fs.rmSync(path.join(work, 'bad-ffmpeg'));
  // a TMPDIR whose name holds '#', '?', '%' and a space: the page's file://
  // address percent-encodes the path (unencoded, the '#' began a fragment and
  // chromium found no page), and the temporary directory in it is removed
  const oddTmp = path.join(work, 'tmp #1?%');
  fs.mkdirSync(oddTmp);
  let odd = '';
  try {
    odd = run(args.cli, ['view', 'a.replay.json', '--video', 'odd.mp4', '--fps', '5', '--size', '128x72'],
      { stdio: 'pipe', encoding: 'utf8', env: { ...process.env, TMPDIR: oddTmp } });
  } catch (e) {
    odd = `exit ${e.status}: ${String(e.stderr).trim()}`;
  }
  check(odd.includes('wrote odd.mp4 (11 frames') && probe('odd.mp4').frames === 11,
    `TMPDIR with '#' and '?': the video is made (${odd.trim().split('\n').pop()})`);
  const oddLeft = fs.readdirSync(oddTmp);
  check(oddLeft.length === 0, `TMPDIR with '#' and '?': nothing left in it (${oddLeft.join(' ')})`);
  fs.rmSync(oddTmp, { recursive: true, force: true });
  fs.rmSync(path.join(work, 'odd.mp4'), { force: true });
  // Ctrl-C after the first frames: exit 130, no video, no temporary
  // directory of its own left, its browser and encoder gone
  const tmpBefore = new Set(fs.readdirSync(os.tmpdir()).filter((n) => n.startsWith('tetrabot-video-')));
  const ours = () => execFileSync('ps', ['-eo', 'pid,args'], { encoding: 'utf8' }).split('\n')
    .filter((l) => l.includes('stopped.mp4.tmp') || l.includes(`--user-data-dir=${path.join(os.tmpdir(), 'tetrabot-video-')}`));
  const psBefore = new Set(ours());
  const interrupted = await new Promise((resolve) => {
    const child = spawn(args.cli, ['view', 'a.replay.json', '--video', 'stopped.mp4', '--fps', String(FPS),
      '--size', '320x180'], { cwd: work });
    let err = '';
    let sent = false;
    child.stdout.on('data', (d) => {
      if (!sent && String(d).includes('video: ')) {
        sent = true;
        child.kill('SIGINT');
      }
    });
    child.stderr.on('data', (d) => (err += d));
    child.on('exit', (code) => resolve({ code, err: err.trim(), pid: child.pid }));
  });
  check(interrupted.code === 130 && interrupted.err === 'tetrabot: interrupted: no video written',
    `Ctrl-C: exit 130, one line (${interrupted.code}: ${interrupted.err})`);
  const tmpLeft = fs.readdirSync(os.tmpdir()).filter((n) => n.startsWith('tetrabot-video-') && !tmpBefore.has(n));
  check(tmpLeft.length === 0, `Ctrl-C: no temporary directory left (${tmpLeft.join(' ')})`);
  const orphans = ours().filter((l) => !psBefore.has(l));
  check(orphans.length === 0, `Ctrl-C: no encoder or browser left (${orphans.join(' | ')})`);

  // nothing left beside the videos
  const left = fs.readdirSync(work).sort().join(' ');
  check(left === 'a.gif a.mp4 a.replay.json b.replay.json compare.mp4', `only the videos written (${left})`);
} finally {
  fs.rmSync(work, { recursive: true, force: true });
}
if (failures() > 0) {
  console.log(`${failures()} check(s) failed`);
  process.exit(1);
}
