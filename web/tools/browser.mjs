// Shared by the browser tests (tests/web), the load benchmark (bench) and the
// screenshot script (web/tools/screenshots.mjs): headless Debian chromium
// driven by playwright-core from a build directory's node_modules, with no
// network, and a small PNG decoder for pixel checks.
import { createRequire } from 'node:module';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import zlib from 'node:zlib';

export const CHROMIUM_FLAGS = [
  '--headless', '--no-sandbox', '--disable-gpu', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
  // WebGL without a GPU: SwiftShader through ANGLE
  '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
  // a page that chromium thinks is in the background gets no animation frames:
  // the viewer would not play (seen once in ten runs on a loaded machine)
  '--disable-background-timer-throttling', '--disable-renderer-backgrounding',
  '--disable-backgrounding-occluded-windows',
];

// Command-line options "--name value" as an object.
export function parseArgs(argv) {
  const out = {};
  for (let i = 0; i < argv.length; ++i) {
    if (!argv[i].startsWith('--')) throw new Error(`unexpected argument ${argv[i]}`);
    out[argv[i].slice(2)] = argv[i + 1];
    ++i;
  }
  return out;
}

// A browser test's start: its options (--build, --cli made absolute,
// --chromium, which must exist, else exit 1) and a check(ok, what) that
// prints one line and counts the failures (failures()).
export function startTest(argv) {
  const args = parseArgs(argv);
  if (args.cli) args.cli = path.resolve(args.cli);
  if (!args.chromium || !fs.existsSync(args.chromium)) {
    console.error(`chromium not found (${args.chromium}): run scripts/setup (Debian package chromium)`);
    process.exit(1);
  }
  let failed = 0;
  const check = (ok, what) => {
    console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
    if (!ok) failed++;
  };
  return { args, check, failures: () => failed };
}

// playwright-core from a build directory (`cmake` installs web/'s packages into BUILD/web).
export function loadPlaywright(buildDir) {
  const require = createRequire(path.join(path.resolve(buildDir), 'web', 'node_modules', 'x.js'));
  return require('playwright-core');
}

// A fresh chromium with an empty profile; close() removes the profile.
export async function launch(buildDir, chromiumPath = '/usr/bin/chromium') {
  const { chromium } = loadPlaywright(buildDir);
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'tetrabot-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: chromiumPath,
    headless: true,
    args: CHROMIUM_FLAGS,
    viewport: { width: 1000, height: 640 },
  });
  return {
    context,
    async close() {
      await context.close();
      fs.rmSync(profile, { recursive: true, force: true });
    },
  };
}

// A page that records console errors, page errors and every request; every
// request other than the page's own file is aborted.
export async function openPage(context, file) {
  const url = 'file://' + path.resolve(file);
  const page = await context.newPage();
  const log = { errors: [], requests: [] };
  page.on('console', (m) => { if (m.type() === 'error') log.errors.push(m.text()); });
  page.on('pageerror', (e) => log.errors.push(String(e)));
  page.on('request', (r) => log.requests.push(r.url()));
  await page.route('**/*', (route) =>
    route.request().url() === url ? route.continue() : route.abort());
  return { page, url, log };
}

// Waits until the viewer has started (or shown an error).
export async function waitForViewer(page, timeout = 20000) {
  await page.waitForFunction(
    () => window.tetrabotViewer && (window.tetrabotViewer.ready || window.tetrabotViewer.error),
    null, { timeout });
  return page.evaluate(() => ({ ready: window.tetrabotViewer.ready, error: window.tetrabotViewer.error }));
}

// Decodes an 8-bit RGB or RGBA, non-interlaced PNG (what chromium writes).
export function decodePng(buf) {
  let at = 8;
  let width = 0, height = 0, channels = 0;
  const idat = [];
  while (at < buf.length) {
    const len = buf.readUInt32BE(at);
    const type = buf.toString('ascii', at + 4, at + 8);
    const data = buf.subarray(at + 8, at + 8 + len);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      const colourType = data[9];
      if (data[8] !== 8 || data[12] !== 0 || (colourType !== 2 && colourType !== 6)) {
        throw new Error('decodePng: only 8-bit RGB(A) non-interlaced');
      }
      channels = colourType === 6 ? 4 : 3;
    } else if (type === 'IDAT') {
      idat.push(data);
    }
    at += 12 + len;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const px = Buffer.alloc(height * stride);
  for (let y = 0; y < height; ++y) {
    const filter = raw[y * (stride + 1)];
    const src = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const row = px.subarray(y * stride, (y + 1) * stride);
    const up = y > 0 ? px.subarray((y - 1) * stride, y * stride) : Buffer.alloc(stride);
    for (let x = 0; x < stride; ++x) {
      const a = x >= channels ? row[x - channels] : 0;
      const b = up[x];
      const c = x >= channels ? up[x - channels] : 0;
      let v = src[x];
      if (filter === 1) v += a;
      else if (filter === 2) v += b;
      else if (filter === 3) v += (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c;
        const pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
        v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      row[x] = v & 255;
    }
  }
  return { width, height, channels, pixels: px };
}

// How much of a screenshot is scene rather than background: the share of
// pixels that differ from the viewer's background colour (#eef1f5) by more
// than 30 in summed RGB, and the number of distinct colours (5 bits a channel).
export function sceneCoverage(png, bg = [0xee, 0xf1, 0xf5]) {
  let differ = 0;
  const colours = new Set();
  for (let i = 0; i < png.width * png.height; ++i) {
    const o = i * png.channels;
    const px = [png.pixels[o], png.pixels[o + 1], png.pixels[o + 2]];
    if (Math.abs(px[0] - bg[0]) + Math.abs(px[1] - bg[1]) + Math.abs(px[2] - bg[2]) > 30) differ++;
    colours.add((px[0] >> 3) * 1024 + (px[1] >> 3) * 32 + (px[2] >> 3));
  }
  return { share: png.width * png.height > 0 ? differ / (png.width * png.height) : 0, colours: colours.size };
}
