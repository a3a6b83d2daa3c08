// Text from files is shown as text, never run (issue 19), in a real browser
// (headless Debian chromium, playwright-core): a controller, a robot spec and
// an evolve run whose paths and names hold HTML and script, and experiment
// records whose titles, descriptions, labels, notes and names do, go through
// the real CLI into a viewer page (`simulate --replay`, `view`), a run report
// and an experiments report (`report`). In each page loaded from file://: no
// injected script ran (the title is the expected one, the markers the
// injections would set are unset, no console or page error), no injected
// element exists (no <img>, no element with an onerror attribute, no <b>,
// only the page's own <script> elements), and the names are there as text.
// The same pages through `chromium --dump-dom` hold the text escaped.
// Usage: node escape_test.mjs --build BUILD_DIR --cli tetrabot --chromium /usr/bin/chromium
//        --source SOURCE_DIR
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { CHROMIUM_FLAGS, launch, openPage, startTest, waitForViewer } from '../../web/tools/browser.mjs';

const { args, check, failures } = startTest(process.argv.slice(2));
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'tetrabot-escape-web-'));
const cli = (...a) => execFileSync(args.cli, a, { cwd: work, encoding: 'utf8' });

// ---- what the files hold: each would set a marker (and the title) if it ran
const IMG = `<img src=x onerror="document.title='pwned';window.__pwned=1">`;
const SCRIPT = `</script><script>document.title='pwned';window.__pwned=2</script>`;
const SVG = `<svg onload="window.__pwned=3"></svg>`;
const BOLD = '<b>bold</b>';
const COMMENT = '<!-- & -->';

// a controller in a directory whose path holds the script (its slashes make
// directories) and an <img>, on a robot whose name and path hold them too
const ctlDir = path.join(work, `ctl ${IMG}`, `${SCRIPT} ${BOLD}`);
fs.mkdirSync(ctlDir, { recursive: true });
const controller = path.join(ctlDir, `c ${COMMENT}.json`);
fs.copyFileSync(path.join(args.source, 'scenarios', 'evolved-n2.controller.json'), controller);
const robotName = `${IMG} ${SCRIPT} ${SVG} ${BOLD}`;
const robot = path.join(work, `robot ${BOLD}.yaml`);  // (the slash of </b> makes a directory)
fs.mkdirSync(path.dirname(robot), { recursive: true });
fs.writeFileSync(robot, `format: tetrabot-robot\nversion: 2\nextends: default\nname: ${JSON.stringify(robotName)}\n`);

// the viewer page
cli('simulate', '--controller', controller, '--robot', robot, '--duration', '1', '--replay', 'a.replay.json');
cli('view', 'a.replay.json', '-o', 'view.html');
const viewTitle = `Tetrabot: ${controller} on ${robot}`;

// an evolve run on that robot, in a directory named with markup, and its report
fs.writeFileSync(path.join(work, 'small.yaml'),
  'format: tetrabot-evolve\nversion: 3\nextends: default\nsines_per_motor: 1\n' +
  'duration: 1.0\nga:\n  population: 4\n  survivors: 2\nstop:\n  max_generations: 1\n');
const runName = `run <b>bold ${IMG}`;  // no slash: the last part of the path is the name
const runDir = path.join(work, `runs ${SCRIPT}`, runName);
fs.mkdirSync(path.dirname(runDir), { recursive: true });
cli('evolve', '--config', 'small.yaml', '--robot', robot, '--out', runDir, '--quiet', '--threads', '1');
cli('report', runDir);
const runTitle = `Tetrabot evolve run ${runName}`;

// experiment records with markup in every text a report shows
const exName = IMG;  // no slash: it names the directory too
const exDir = path.join(work, `ex ${BOLD}`);
const exPath = path.join(exDir, exName);
fs.mkdirSync(exDir, { recursive: true });
fs.cpSync(path.join(args.source, 'docs', 'results', 'quick', 'prototype-gait'), exPath, { recursive: true });
const result = JSON.parse(fs.readFileSync(path.join(exPath, 'result.json'), 'utf8'));
Object.assign(result, { experiment: exName, title: SCRIPT, description: `${IMG} ${COMMENT}`, robot: BOLD });
result.controller.label = `${SCRIPT} ${SVG}`;
result.controller.source = IMG;
fs.writeFileSync(path.join(exPath, 'result.json'), JSON.stringify(result, null, 2) + '\n');
const prov = JSON.parse(fs.readFileSync(path.join(exPath, 'provenance.json'), 'utf8'));
Object.assign(prov, { command: `tetrabot ${SCRIPT}`, file: IMG, notes: [IMG, SCRIPT, BOLD] });
fs.writeFileSync(path.join(exPath, 'provenance.json'), JSON.stringify(prov, null, 2) + '\n');
cli('report', exDir);
// the pages are whole (figures inline): loaded from a plain path, so that the
// file:// URL needs no escaping of its own
fs.copyFileSync(path.join(runDir, 'report.html'), path.join(work, 'run-report.html'));
fs.copyFileSync(path.join(exDir, 'report.html'), path.join(work, 'ex-report.html'));

// ---- the checks in each page
const inPage = (p) => p.evaluate(() => ({
  title: document.title,
  pwned: window.__pwned ?? null,
  imgs: document.querySelectorAll('img').length,
  onerror: document.querySelectorAll('[onerror],[onload]').length,
  bold: document.querySelectorAll('b').length,
  scripts: Array.from(document.scripts).map((s) => s.type || 'classic'),
  text: document.body.innerText,
  panel: window.tetrabotViewer?.panelText ? window.tetrabotViewer.panelText() : '',
}));

const pages = [
  { name: 'viewer page', file: path.join(work, 'view.html'), title: viewTitle, viewer: true,
    scripts: ['application/json', 'classic'], panelHas: [controller] },
  { name: 'run report', file: path.join(work, 'run-report.html'), title: runTitle, viewer: true,
    scripts: ['application/json', 'classic'], textHas: [runName, robotName], panelHas: [path.join(runDir, 'best.json')] },
  { name: 'experiments report', file: path.join(work, 'ex-report.html'), title: null, viewer: false,
    scripts: [], textHas: [SCRIPT, `${IMG} ${COMMENT}`, `${SCRIPT} ${SVG}`, IMG, BOLD] },
];

const browser = await launch(args.build, args.chromium);
try {
  for (const pg of pages) {
    const { page: p, url, log } = await openPage(browser.context, pg.file);
    await p.goto(url);
    if (pg.viewer) {
      const state = await waitForViewer(p).catch((e) => ({ ready: false, error: e.message.split('\n')[0] }));
      check(state.ready && state.error === null, `${pg.name}: the viewer starts (${JSON.stringify(state)})`);
    }
    await p.waitForTimeout(300);  // an onerror or onload handler would have fired
    const s = await inPage(p);
    check(s.pwned === null, `${pg.name}: no injected script ran (marker ${s.pwned})`);
    if (pg.title !== null) check(s.title === pg.title, `${pg.name}: the title is the names as text (${JSON.stringify(s.title)})`);
    check(s.title !== 'pwned', `${pg.name}: the title was not changed by a script`);
    check(s.imgs === 0 && s.onerror === 0 && s.bold === 0,
      `${pg.name}: no injected element (${s.imgs} img, ${s.onerror} with onerror/onload, ${s.bold} b)`);
    check(JSON.stringify(s.scripts) === JSON.stringify(pg.scripts),
      `${pg.name}: only the page's own scripts (${s.scripts.join(', ') || 'none'})`);
    for (const t of pg.textHas || []) check(s.text.includes(t), `${pg.name}: shows ${JSON.stringify(t)} as text`);
    for (const t of pg.panelHas || []) check(s.panel.includes(t), `${pg.name}: the viewer's panel shows ${JSON.stringify(t)} as text`);
    check(log.errors.length === 0, `${pg.name}: no console or page errors (${log.errors.join(' | ')})`);
    check(log.requests.length === 1 && log.requests[0] === url,
      `${pg.name}: no request but the page (${log.requests.join(', ')})`);
    await p.close();
  }
} finally {
  await browser.close();
}

// ---- the DOM as chromium serialises it: the markup is escaped text
for (const pg of pages) {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'tetrabot-chromium-dump-'));
  let dom = '';
  try {
    dom = execFileSync(args.chromium, [...CHROMIUM_FLAGS, `--user-data-dir=${profile}`,
      '--virtual-time-budget=3000', '--dump-dom', 'file://' + pg.file],
    { encoding: 'utf8', maxBuffer: 64 << 20, timeout: 120000, stdio: ['ignore', 'pipe', 'ignore'] });
  } catch (e) {
    dom = e.stdout || '';
  } finally {
    fs.rmSync(profile, { recursive: true, force: true });
  }
  check(dom.includes('</html>'), `${pg.name}: --dump-dom gives the page (${dom.length} characters)`);
  // the tags outside the scripts' text (the viewer's code is not markup)
  const markup = dom.replace(/(<script\b[^>]*>)[\s\S]*?(<\/script>)/gi, '$1$2');
  const injected = [/<img[\s>]/i, /<b>/i, /<[a-z][^>]*\sonerror=/i, /<svg[^>]*\sonload=/i]
    .filter((r) => r.test(markup)).map(String);
  check(injected.length === 0, `${pg.name}: --dump-dom holds no injected <img>, <b>, onerror or onload (${injected.join(', ')})`);
  const scripts = (markup.match(/<script\b/gi) || []).length;
  check(scripts === pg.scripts.length, `${pg.name}: --dump-dom holds ${pg.scripts.length} <script> elements (${scripts})`);
  check(dom.includes('&lt;img src=x onerror="document.title=') || dom.includes('&lt;img src=x onerror=&quot;document.title='),
    `${pg.name}: --dump-dom holds the <img> as escaped text`);
  check(!dom.includes('pwned</title>') && !/<title>pwned/.test(dom), `${pg.name}: --dump-dom's title is not the injected one`);
}

// ---- report.md: outside code spans and code blocks no '<' opens a tag (a
// Markdown renderer would take it as raw HTML); the names are there
const outsideCode = (md) => {
  const kept = [];
  let fence = null;
  for (const line of md.split('\n')) {
    const f = line.match(/^(`{3,})/);
    if (fence) {
      if (f && f[1].length >= fence.length && line.trim() === f[1]) fence = null;
      continue;
    }
    if (f) {
      fence = f[1];
      continue;
    }
    // code spans: a run of backticks to the next run of the same length
    let rest = '';
    for (let i = 0; i < line.length;) {
      if (line[i] === '\\') { rest += line.slice(i, i + 2); i += 2; continue; }
      if (line[i] !== '`') { rest += line[i++]; continue; }
      const run = line.slice(i).match(/^`+/)[0];
      const close = line.slice(i + run.length).search(new RegExp(`(?<!\`)${run}(?!\`)`));
      if (close < 0) { rest += run; i += run.length; continue; }
      i += run.length + close + run.length;
    }
    kept.push(rest);
  }
  return kept.join('\n');
};
for (const [name, file, has] of [['run report.md', path.join(runDir, 'report.md'), runName],
  ['experiments report.md', path.join(exDir, 'report.md'), 'document.title']]) {
  const md = fs.readFileSync(file, 'utf8');
  const tags = outsideCode(md).match(/<[A-Za-z!/?][^\n]{0,40}/g) || [];
  check(tags.length === 0, `${name}: no raw tag outside code (${tags.slice(0, 3).join(' | ')})`);
  check(md.includes('&lt;img src=x onerror='), `${name}: the <img> is escaped text`);
  check(md.includes(has.replace(/</g, '&lt;')), `${name}: shows ${JSON.stringify(has)}`);
}

fs.rmSync(work, { recursive: true, force: true });
console.log(failures() === 0 ? 'all passed' : `${failures()} failed`);
process.exit(failures() === 0 ? 0 : 1);
