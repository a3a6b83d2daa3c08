// The viewer in a real browser (headless Debian chromium, playwright-core):
// pages made by the real CLI load from file:// with no console error and no
// network request, draw a 3D scene that is not blank, show at the last frame
// the robot where the simulation says it ends, compare two gaits, and show a
// clear message for a replay of an unknown major version.
// Usage: node viewer_test.mjs --build BUILD_DIR --cli tetrabot --chromium /usr/bin/chromium
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { decodePng, launch, openPage, parseArgs, sceneCoverage, waitForViewer } from '../../web/tools/browser.mjs';

const args = parseArgs(process.argv.slice(2));
args.cli = path.resolve(args.cli);
if (!args.chromium || !fs.existsSync(args.chromium)) {
  console.error(`chromium not found (${args.chromium}): run scripts/setup (Debian package chromium)`);
  process.exit(1);
}
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'tetrabot-web-'));
const cli = (...a) => execFileSync(args.cli, a, { cwd: work, encoding: 'utf8' });

let failures = 0;
const check = (ok, what) => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures++;
};

// ---- pages from the real CLI
const sim = JSON.parse(cli('simulate', '--controller', 'evolved-n2', '--duration', '3', '--replay', 'a.replay.json', '--json'));
cli('simulate', '--controller', 'evolved-n2', '--duration', '3', '--permute', '0,2,3,1', '--replay', 'b.replay.json');
cli('view', 'a.replay.json', '-o', 'a.html');
cli('view', '--compare', 'a.replay.json', 'b.replay.json', '-o', 'compare.html');
// a replay from a future tetrabot: the CLI refuses it, so its page is made by hand
const page = fs.readFileSync(path.join(work, 'a.html'), 'utf8');
const newer = page.replace('"version":[1,1]', '"version":[2,0]');
check(newer !== page, 'the page holds the replay version to edit');
fs.writeFileSync(path.join(work, 'newer.html'), newer);

const browser = await launch(args.build, args.chromium);
try {
  // ---- one replay
  {
    const { page: p, url, log } = await openPage(browser.context, path.join(work, 'a.html'));
    await p.goto(url);
    const state = await waitForViewer(p);
    check(state.ready && state.error === null, `the viewer starts (${JSON.stringify(state)})`);
    await p.waitForFunction(() => window.tetrabotViewer.firstPlayedAt !== null, null, { timeout: 10000 });
    const count = await p.evaluate(() => window.tetrabotViewer.frameCount);
    check(count === 181, `181 frames for 3 s at 60 frames/s (${count})`);
    // it plays by itself: the clock moves without any input (waited for, not
    // timed; and not "frame > 0": the replay loops, and a sample can land on
    // the wrap back to frame 0)
    const t0 = await p.evaluate(() => window.tetrabotViewer.time);
    const advanced = await p
      .waitForFunction((t) => window.tetrabotViewer.playing && window.tetrabotViewer.time !== t, t0, { timeout: 15000 })
      .then(() => true, () => false);
    const t1 = await p.evaluate(() => window.tetrabotViewer.time);
    check(advanced, `it plays by itself (time ${t0} s, then ${t1} s)`);

    // the canvas is not blank: many pixels unlike the background, several colours
    const png = decodePng(await p.locator('canvas').screenshot());
    const { share, colours } = sceneCoverage(png);
    check(share > 0.03 && colours > 50, `the 3D canvas shows a scene (${(100 * share).toFixed(1)} % non-background pixels, ${colours} colours)`);

    // scrub to the last frame with the slider, as a user would
    await p.locator('input[type=range]').fill(String(count - 1));
    const end = await p.evaluate(() => ({
      frame: window.tetrabotViewer.currentFrame,
      playing: window.tetrabotViewer.playing,
      shown: window.tetrabotViewer.shownPose(),
      stored: window.tetrabotViewer.framePose(window.tetrabotViewer.frameCount - 1),
      panel: window.tetrabotViewer.panelText(),
    }));
    check(end.frame === count - 1 && !end.playing, `scrubbing stops at the last frame (${end.frame}, playing ${end.playing})`);
    const gap = Math.max(...end.shown.frame.position.map((x, k) => Math.abs(x - sim.end_position_m[k])));
    check(gap < 2e-4, `the robot is drawn where the simulation ends it (${end.shown.frame.position} vs ${sim.end_position_m}, ${gap} m)`);
    const stored = Math.max(...end.stored.frame.position.map((x, k) => Math.abs(x - sim.end_position_m[k])));
    check(stored < 1e-4 && Math.abs(end.stored.t - 3) < 1e-9, `the replay's last frame is the episode's end (t ${end.stored.t}, ${stored} m)`);
    const panelCm = Number((end.panel.match(/distance ([0-9.]+) cm/) || [])[1]);
    check(Math.abs(panelCm - sim.distance_cm) < 0.06, `the panel gives the distance travelled (${panelCm} cm, simulate says ${sim.distance_cm.toFixed(2)} cm)`);
    check(/on the ground|airborne/.test(end.panel), 'the panel gives the gait phase');

    // play again, pause, speed
    await p.locator('select').selectOption('0.25');
    await p.locator('button', { hasText: 'Play' }).click();
    await p.waitForTimeout(300);
    const again = await p.evaluate(() => [window.tetrabotViewer.playing, window.tetrabotViewer.speed, window.tetrabotViewer.currentFrame]);
    check(again[0] && again[1] === 0.25 && again[2] < count - 1, `play restarts from the beginning at 0.25x (${again})`);

    check(log.errors.length === 0, `no console errors (${log.errors.join(' | ')})`);
    check(log.requests.length === 1 && log.requests[0] === url, `no network request (${log.requests.join(', ')})`);
    await p.close();
  }

  // ---- two gaits side by side
  {
    const { page: p, url, log } = await openPage(browser.context, path.join(work, 'compare.html'));
    await p.goto(url);
    const state = await waitForViewer(p);
    const n = await p.evaluate(() => window.tetrabotViewer.replayCount);
    check(state.ready && n === 2, `compare shows two replays (${n})`);
    await p.evaluate(() => window.tetrabotViewer.seek(90));
    const poses = await p.evaluate(() => [0, 1].map((r) => window.tetrabotViewer.shownPose(r).frame.position));
    const b = await p.evaluate(() => window.tetrabotViewer.framePose(90, 1).frame.position);
    check(Math.hypot(poses[0][0] - poses[1][0], poses[0][1] - poses[1][1]) > 1e-3, 'the two gaits differ');
    check(Math.max(...poses[1].map((x, k) => Math.abs(x - b[k]))) < 1e-6, 'each robot follows its own replay');
    check(log.errors.length === 0 && log.requests.length === 1, `compare: no errors, no requests (${log.errors} ${log.requests})`);
    await p.close();
  }

  // ---- a replay of a newer major version
  {
    const { page: p, url, log } = await openPage(browser.context, path.join(work, 'newer.html'));
    await p.goto(url);
    const state = await waitForViewer(p);
    check(!state.ready && /version 2\.0/.test(state.error || ''), `a newer major is refused (${state.error})`);
    const shown = await p.locator('[role=alert]').textContent();
    check(/Cannot show this replay/.test(shown) && /version 2\.0/.test(shown) && /1\.x/.test(shown), `with a clear message on the page: ${shown}`);
    check(log.errors.length === 0 && log.requests.length === 1, 'and no console error or request');
    await p.close();
  }
} finally {
  await browser.close();
  fs.rmSync(work, { recursive: true, force: true });
}
console.log(failures === 0 ? 'all browser checks passed' : `${failures} browser checks failed`);
process.exit(failures === 0 ? 0 : 1);
