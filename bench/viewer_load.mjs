// Measures the viewer on a 60 s replay at 60 frames/s: the replay's and the
// page's size, and the time from navigation start to the first played frame
// in headless chromium (median of several fresh page loads). Not a test.
// Usage: node bench/viewer_load.mjs --build build [--runs 7] [--chromium /usr/bin/chromium]
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { launch, openPage, parseArgs, waitForViewer } from '../web/tools/browser.mjs';

const args = parseArgs(process.argv.slice(2));
const build = path.resolve(args.build || 'build');
const runs = Number(args.runs || 7);
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'tetrabot-load-'));
const cli = (...a) => execFileSync(path.join(build, 'tetrabot'), a, { cwd: work, encoding: 'utf8' });
cli('simulate', '--controller', 'evolved-n2', '--duration', '60', '--replay', 'r.replay.json');
cli('view', 'r.replay.json', '-o', 'r.html');
const replayBytes = fs.statSync(path.join(work, 'r.replay.json')).size;
const pageBytes = fs.statSync(path.join(work, 'r.html')).size;

const times = [];
const browser = await launch(build, args.chromium || '/usr/bin/chromium');
try {
  for (let i = 0; i < runs; ++i) {
    const { page, url } = await openPage(browser.context, path.join(work, 'r.html'));
    await page.goto(url);
    const state = await waitForViewer(page);
    if (!state.ready) throw new Error(state.error);
    await page.waitForFunction(() => window.tetrabotViewer.firstPlayedAt !== null);
    // performance.now() counts from the navigation's start
    times.push(await page.evaluate(() => window.tetrabotViewer.firstPlayedAt));
    await page.close();
  }
} finally {
  await browser.close();
  fs.rmSync(work, { recursive: true, force: true });
}
times.sort((a, b) => a - b);
const median = times[Math.floor(times.length / 2)];
console.log(`replay   ${(replayBytes / 1e6).toFixed(2)} MB (60 s at 60 frames/s, 3601 frames)`);
console.log(`page     ${(pageBytes / 1e6).toFixed(2)} MB (viewer and replay)`);
console.log(`load     ${(median / 1000).toFixed(2)} s median from navigation to the first played frame ` +
  `(${runs} runs, ${(times[0] / 1000).toFixed(2)}..${(times[times.length - 1] / 1000).toFixed(2)} s)`);
