// The pages `tetrabot report` writes, in a real browser (headless Debian
// chromium, playwright-core): for a small evolve run and for the shipped
// experiments at tiny scale, made by the real CLI in a fresh directory, each
// report.html loads from file:// with no console error, no page error and no
// network request. The run's report embeds the 3D viewer: it starts, draws a
// scene that is not blank, and scrubbed to the last frame shows the robot
// where the replay (and `simulate`) end it; its four figures are inline SVG
// drawn at a real size. The experiments' report has the claims table (one row
// per claim), every figure drawn, and nothing wider than a 1280 px window,
// nor than an 800 px one.
// Usage: node report_test.mjs --build BUILD_DIR --cli tetrabot --chromium /usr/bin/chromium
//        [--experiments DIR] (default: the source tree's experiments/)
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { decodePng, launch, openPage, parseArgs, sceneCoverage, waitForViewer } from '../../web/tools/browser.mjs';

const started = Date.now();
const args = parseArgs(process.argv.slice(2));
args.cli = path.resolve(args.cli);
if (!args.chromium || !fs.existsSync(args.chromium)) {
  console.error(`chromium not found (${args.chromium}): run scripts/setup (Debian package chromium)`);
  process.exit(1);
}
const experimentsDir = path.resolve(args.experiments ||
  path.join(path.dirname(fileURLToPath(import.meta.url)), '..', '..', 'experiments'));
const experimentFiles = fs.readdirSync(experimentsDir).filter((f) => f.endsWith('.yaml')).sort()
  .map((f) => path.join(experimentsDir, f));
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'tetrabot-report-web-'));
const cli = (...a) => execFileSync(args.cli, a, { cwd: work, encoding: 'utf8' });

let failures = 0;
const check = (ok, what) => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures++;
};

// ---- the two directories and their reports, from the real CLI
const DURATION = 2.0;
fs.writeFileSync(path.join(work, 'small.yaml'),
  'format: tetrabot-evolve\nversion: 1\nextends: default\nsines_per_motor: 1\n' +
  `duration: ${DURATION.toFixed(1)}\nga:\n  population: 8\n  survivors: 4\nstop:\n  max_generations: 3\n`);
cli('evolve', '--config', 'small.yaml', '--out', 'run', '--quiet');
cli('experiment', ...experimentFiles, '--out', 'ex', '--scale', 'tiny', '--quiet');
cli('report', 'run');
cli('report', 'ex');
// the best controller's episode, as `simulate` runs it (the report replays it)
const sim = JSON.parse(cli('simulate', '--robot', 'run/robot.yaml', '--controller', 'run/best.json',
  '--duration', String(DURATION), '--json'));

// the replay embedded in the run's report, read here without the viewer's code
const runHtml = fs.readFileSync(path.join(work, 'run', 'report.html'), 'utf8');
const block = runHtml.match(/<script type="application\/json" class="tetrabot-replay" data-for="replay">([^]*?)<\/script>/);
check(block !== null, 'the run report embeds one replay for the element "replay"');
const replay = block ? JSON.parse(block[1]) : null;
const replayEnd = replay
  ? [0, 1, 2].map((k) => replay.frames.frame_position[3 * (replay.frames.count - 1) + k] * replay.scale.position)
  : [NaN, NaN, NaN];
const replayStart = replay
  ? [0, 1, 2].map((k) => replay.frames.frame_position[k] * replay.scale.position)
  : [NaN, NaN, NaN];
const maxGap = (a, b) => Math.max(...a.map((x, k) => Math.abs(x - b[k])));

// what a page's layout looks like: inline SVGs, their figure, overflow
const layout = (p) => p.evaluate(() => {
  const svgs = Array.from(document.querySelectorAll('svg')).map((s) => {
    const r = s.getBoundingClientRect();
    const cap = s.closest('figure')?.querySelector('figcaption code')?.textContent ?? '';
    return { file: cap, width: r.width, height: r.height, marks: s.querySelectorAll('path,polyline,line,circle,rect').length };
  });
  const wide = Array.from(document.body.querySelectorAll('*'))
    .filter((e) => e.getBoundingClientRect().right > window.innerWidth + 1)
    .slice(0, 5).map((e) => `${e.tagName.toLowerCase()} to ${Math.round(e.getBoundingClientRect().right)} px`);
  return {
    svgs, wide,
    scrollWidth: document.documentElement.scrollWidth,
    innerWidth: window.innerWidth,
  };
});
const VIEWPORT = { width: 1280, height: 800 };
const NARROW = { width: 800, height: 800 };

const browser = await launch(args.build, args.chromium);
try {
  // ---- the evolve run's report, with the 3D viewer
  {
    const { page: p, url, log } = await openPage(browser.context, path.join(work, 'run', 'report.html'));
    await p.setViewportSize(VIEWPORT);
    await p.goto(url);
    const state = await waitForViewer(p).catch((e) => ({ ready: false, error: `it never started: ${e.message.split('\n')[0]}` }));
    check(state.ready && state.error === null, `run report: the embedded viewer starts (${JSON.stringify(state)})`);
    // the rest needs a started viewer (a missing one would only time out)
    if (state.ready) {
      const inReplay = await p.evaluate(() => document.querySelector('#replay canvas') !== null);
      check(inReplay, 'run report: the viewer draws into the element "replay"');
      const count = await p.evaluate(() => window.tetrabotViewer.frameCount);
      const expected = Math.round(DURATION * 60) + 1;
      check(count === expected && replay && count === replay.frames.count,
        `run report: ${expected} frames for ${DURATION} s at 60 frames/s (${count}, replay ${replay?.frames.count})`);

      // the canvas is not blank: many pixels unlike the background, several colours
      await p.locator('#replay').scrollIntoViewIfNeeded();
      await p.waitForTimeout(300);
      // (the panel and the control bar lie over the canvas: hidden for the shot, so only the scene counts)
      const shot = inReplay
        ? await p.locator('#replay canvas').screenshot({ timeout: 20000, style: '#replay .tv-panel, #replay .tv-bar { visibility: hidden !important }' }).catch((e) => e)
        : new Error('no canvas');
      const png = shot instanceof Error ? { width: 0, height: 0, channels: 4, pixels: [] } : decodePng(shot);
      const { share, colours } = sceneCoverage(png);
      check(png.width >= 400 && png.height >= 300 && share > 0.03 && colours > 50,
        `run report: the 3D canvas (${shot instanceof Error ? shot.message.split('\n')[0] : `${png.width}x${png.height}`}) shows a scene (${(100 * share).toFixed(1)} % non-background pixels, ${colours} colours)`);

      // scrub to the last frame with the slider, as a user would
      await p.locator('#replay input[type=range]').fill(String(count - 1));
      const end = await p.evaluate(() => ({
        frame: window.tetrabotViewer.currentFrame,
        playing: window.tetrabotViewer.playing,
        shown: window.tetrabotViewer.shownPose().frame.position,
      }));
      check(end.frame === count - 1 && !end.playing, `run report: scrubbing stops at the last frame (${end.frame}, playing ${end.playing})`);
      const moved = maxGap(replayEnd, replayStart);
      const toReplay = maxGap(end.shown, replayEnd);
      check(toReplay < 2e-4 && moved > 5 * 2e-4,
        `run report: the robot is drawn where the replay ends it (${end.shown} vs ${replayEnd}, ${toReplay} m; it moved ${moved} m)`);
      const toSim = maxGap(replayEnd, sim.end_position_m);
      check(toSim < 1e-4, `run report: the replay ends where simulate ends the best controller (${toSim} m)`);
    } else {
      check(false, 'run report: the viewer checks (canvas, frames, last frame) cannot run');
    }

    // the four figures, inline and drawn at a real size
    const l = await layout(p);
    for (const name of ['fitness', 'convergence', 'motors', 'path']) {
      const s = l.svgs.filter((x) => x.file === `figures/${name}.svg`);
      check(s.length === 1 && s[0].width > 100 && s[0].height > 100 && s[0].marks > 3,
        `run report: figure ${name} is inline SVG drawn at ${s.map((x) => `${x.width}x${x.height} with ${x.marks} marks`)}`);
    }
    check(l.svgs.length === 4, `run report: four inline SVGs (${l.svgs.length})`);
    check(l.scrollWidth <= l.innerWidth + 1 && l.wide.length === 0,
      `run report: nothing wider than the ${l.innerWidth} px window (page ${l.scrollWidth} px${l.wide.length ? '; ' + l.wide.join(', ') : ''})`);

    check(log.errors.length === 0, `run report: no console or page errors (${log.errors.join(' | ')})`);
    check(log.requests.length === 1 && log.requests[0] === url, `run report: no network request (${log.requests.join(', ')})`);
    await p.close();
  }

  // ---- the experiments' report: tables and figures, no viewer
  {
    const { page: p, url, log } = await openPage(browser.context, path.join(work, 'ex', 'report.html'));
    await p.setViewportSize(VIEWPORT);
    await p.goto(url);
    await p.waitForLoadState('load');
    await p.waitForTimeout(200);
    const claims = await p.evaluate(() => {
      const h = Array.from(document.querySelectorAll('h2')).find((e) => e.textContent.trim() === 'Paper versus this implementation');
      let t = h ? h.nextElementSibling : null;
      while (t && t.tagName !== 'TABLE' && t.tagName !== 'H2') t = t.nextElementSibling;
      if (!h || !t || t.tagName !== 'TABLE') return null;
      const rows = Array.from(t.querySelectorAll('tr'));
      return {
        header: Array.from(rows[0].querySelectorAll('th'), (c) => c.textContent),
        data: rows.filter((r) => r.querySelector('td')).map((r) => r.querySelectorAll('td').length),
        verdicts: t.querySelectorAll('td.v-reproduced,td.v-not-reproduced,td.v-differs').length,
      };
    });
    check(claims !== null, 'experiments report: the "Paper versus this implementation" table is there');
    // the paper's 14 claims, the robust experiment's row (issue 15), the
    // library comparison's best optimiser per n (issue 16; n = 2 and 4 at the tiny scale)
    // and the steering experiment's row
    check(claims && claims.data.length === 18 && claims.data.every((n) => n === claims.header.length),
      `experiments report: 18 data rows, each with every column (${claims && claims.data.length} rows of ${claims && claims.header.join(' | ')})`);
    check(claims && claims.header.includes('Verdict') && claims.verdicts > 0,
      `experiments report: verdicts are marked (${claims && claims.verdicts} coloured)`);

    const l = await layout(p);
    const sizes = l.svgs.map((s) => `${s.file} ${Math.round(s.width)}x${Math.round(s.height)}`);
    check(l.svgs.length >= 5 && l.svgs.every((s) => s.width > 100 && s.height > 100 && s.marks > 3),
      `experiments report: every inline SVG is drawn at a real size (${sizes.join(', ')})`);
    check(l.scrollWidth <= l.innerWidth + 1 && l.wide.length === 0,
      `experiments report: nothing wider than the ${l.innerWidth} px window (page ${l.scrollWidth} px${l.wide.length ? '; ' + l.wide.join(', ') : ''})`);
    // fonts differ between machines (a table 1 % too wide failed on one with
    // other fonts): the tables must wrap, so a much narrower window fits too
    await p.setViewportSize(NARROW);
    await p.waitForTimeout(100);
    const n = await layout(p);
    check(n.scrollWidth <= n.innerWidth + 1 && n.wide.length === 0,
      `experiments report: nothing wider than a ${n.innerWidth} px window either (page ${n.scrollWidth} px${n.wide.length ? '; ' + n.wide.join(', ') : ''})`);
    const viewer = await p.evaluate(() => window.tetrabotViewer === undefined && document.querySelector('canvas') === null);
    check(viewer, 'experiments report: no viewer on the page');

    check(log.errors.length === 0, `experiments report: no console or page errors (${log.errors.join(' | ')})`);
    check(log.requests.length === 1 && log.requests[0] === url, `experiments report: no network request (${log.requests.join(', ')})`);
    await p.close();
  }
} finally {
  await browser.close();
  fs.rmSync(work, { recursive: true, force: true });
}
console.log(`${failures === 0 ? 'all report browser checks passed' : `${failures} report browser checks failed`} (${((Date.now() - started) / 1000).toFixed(1)} s)`);
process.exit(failures === 0 ? 0 : 1);
