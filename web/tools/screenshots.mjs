// Regenerates the viewer's screenshots in docs/: the default gait
// (evolved-n2 on the default robot) at three instants, and the comparison of
// two motor permutations of it.
// Usage: node web/tools/screenshots.mjs --build build [--out docs] [--chromium /usr/bin/chromium]
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { launch, openPage, parseArgs, waitForViewer } from './browser.mjs';

const args = parseArgs(process.argv.slice(2));
const build = path.resolve(args.build || 'build');
const out = path.resolve(args.out || 'docs');
const cli = path.join(build, 'tetrabot');
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'tetrabot-shots-'));
const run = (...a) => execFileSync(cli, a, { cwd: work, encoding: 'utf8' });

run('simulate', '--controller', 'evolved-n2', '--replay', 'n2.replay.json');
run('simulate', '--controller', 'evolved-n2', '--permute', '0,2,3,1', '--replay', 'n2-p.replay.json');
run('view', 'n2.replay.json', '-o', 'n2.html');
run('view', '--compare', 'n2.replay.json', 'n2-p.replay.json', '-o', 'compare.html');

const browser = await launch(build, args.chromium || '/usr/bin/chromium');
const shots = [
  ['n2.html', 'viewer-evolved-n2.png', 1.0],
  ['n2.html', 'viewer-evolved-n2-end.png', 7.5],
  ['compare.html', 'viewer-compare.png', 7.5],
];
try {
  for (const [page, png, t] of shots) {
    const { page: p, url } = await openPage(browser.context, path.join(work, page));
    await p.setViewportSize({ width: 1100, height: 640 });
    await p.goto(url);
    const state = await waitForViewer(p);
    if (!state.ready) throw new Error(`${page}: ${state.error}`);
    // the frame at time t, the camera reset to follow the robot there
    await p.evaluate((t) => {
      const v = window.tetrabotViewer;
      v.seek(Math.round(t * 60));
    }, t);
    await p.locator('button', { hasText: 'Reset view' }).click();
    await p.waitForTimeout(200);
    await p.screenshot({ path: path.join(out, png) });
    console.log(`wrote ${path.join(out, png)}`);
    await p.close();
  }
} finally {
  await browser.close();
  fs.rmSync(work, { recursive: true, force: true });
}
