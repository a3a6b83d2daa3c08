// Regenerates the pictures of `tetrabot report`'s pages in docs/: the report
// of a small evolve run (figures and the embedded 3D replay, shown at its last
// frame) and the report of the shipped experiments at tiny scale, each the
// whole page at 1280 px wide. Both directories are made here by the CLI, in a
// temporary directory (the experiments take a few seconds).
// Usage: node web/tools/report_screenshots.mjs --build build [--out docs]
//        [--experiments experiments] [--chromium /usr/bin/chromium]
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { launch, openPage, parseArgs, waitForViewer } from './browser.mjs';

const args = parseArgs(process.argv.slice(2));
const build = path.resolve(args.build || 'build');
const out = path.resolve(args.out || 'docs');
const experiments = path.resolve(args.experiments || 'experiments');
const cli = path.join(build, 'tetrabot');
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'tetrabot-report-shots-'));
const run = (...a) => execFileSync(cli, a, { cwd: work, encoding: 'utf8' });

fs.writeFileSync(path.join(work, 'small.yaml'),
  'format: tetrabot-evolve\nversion: 1\nextends: default\nsines_per_motor: 1\nduration: 2.0\n' +
  'ga:\n  population: 8\n  survivors: 4\nstop:\n  max_generations: 3\n');
run('evolve', '--config', 'small.yaml', '--out', 'run', '--quiet');
const files = fs.readdirSync(experiments).filter((f) => f.endsWith('.yaml')).sort().map((f) => path.join(experiments, f));
run('experiment', ...files, '--out', 'ex', '--scale', 'tiny', '--quiet');
run('report', 'run');
run('report', 'ex');

const browser = await launch(build, args.chromium || '/usr/bin/chromium');
const shots = [
  ['run/report.html', 'report-run.png', true],
  ['ex/report.html', 'report-experiments.png', false],
];
try {
  for (const [page, png, viewer] of shots) {
    const { page: p, url, log } = await openPage(browser.context, path.join(work, page));
    await p.setViewportSize({ width: 1280, height: 800 });
    await p.goto(url);
    if (viewer) {
      const state = await waitForViewer(p);
      if (!state.ready) throw new Error(`${page}: ${state.error}`);
      // the last frame, the camera reset to follow the robot there
      await p.evaluate(() => window.tetrabotViewer.seek(window.tetrabotViewer.frameCount - 1));
      await p.locator('#replay button', { hasText: 'Reset view' }).click();
      await p.waitForTimeout(300);
    }
    if (log.errors.length) throw new Error(`${page}: ${log.errors.join(' | ')}`);
    await p.screenshot({ path: path.join(out, png), fullPage: true });
    console.log(`wrote ${path.join(out, png)}`);
    await p.close();
  }
} finally {
  await browser.close();
  fs.rmSync(work, { recursive: true, force: true });
}
