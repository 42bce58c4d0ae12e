// Browser test of `stitch view`: a short run made here, its page loaded in
// Debian's headless Chromium (driven by playwright-core), and checks that it
// renders (a picture that is not blank, the thread's pixels where its vertices
// project, no console error), that moving the slider changes the frame and that
// play advances it. Needs the release binary (`cargo build --release`, or set
// STITCH) and /usr/bin/chromium (scripts/install_chromium.sh): without chromium
// the browser tests are skipped with a message. Screenshots are kept in
// target/viewer-test/ (or $VIEWER_SHOTS).
//
//   node --test viewer/test/        (scripts/test_viewer.sh does it all)
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, writeFileSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { PNG } from 'pngjs';
import { chromium } from 'playwright-core';

const here = dirname(fileURLToPath(import.meta.url));
const repo = resolve(here, '../..');
const stitch = process.env.STITCH || join(repo, 'target/release/stitch');
const chromiumPath = process.env.CHROMIUM || '/usr/bin/chromium';
const shots = process.env.VIEWER_SHOTS || join(repo, 'target/viewer-test');
const haveChromium = existsSync(chromiumPath);
const skip = haveChromium ? false : `no ${chromiumPath}: run scripts/install_chromium.sh`;
const W = 1280;
const H = 800;

// Translated coiling at H^ = 0.86, V^ = 0.02: 120 time units from the vertical
// start without snapshots (the start's stretched strand is gone by then), then 50
// more from its checkpoint with a snapshot every 2.
const SETTLE = `
[setup]
height = 0.86
belt_speed = 0.02
duration = 120.0
[output]
snapshot_every = 0.0
checkpoint_every = 0.0
`;
const scenario = (checkpoint) => `
[setup]
checkpoint = "${checkpoint}"
height = 0.86
belt_speed = 0.02
duration = 50.0
[output]
snapshot_every = 2.0
checkpoint_every = 0.0
`;

let work;
let html;
let browser;

function decode(buf) {
  return PNG.sync.read(buf);
}

function pixel(png, x, y) {
  const i = 4 * (png.width * Math.round(y) + Math.round(x));
  return [png.data[i], png.data[i + 1], png.data[i + 2]];
}

function differs(a, b, tol = 12) {
  return Math.max(...a.map((v, k) => Math.abs(v - b[k]))) > tol;
}

async function openPage() {
  browser ??= await chromium.launch({
    executablePath: chromiumPath,
    args: ['--no-sandbox', '--disable-gpu', '--enable-unsafe-swiftshader', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  const page = await browser.newPage({ viewport: { width: W, height: H } });
  const errors = [];
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(m.text());
  });
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(`file://${html}`);
  await page.waitForFunction(() => window.stitchViewer && window.stitchViewer.ready, null, { timeout: 30000 });
  return { page, errors };
}

// The 3D view only (the canvas), as a decoded PNG.
async function viewShot(page, name) {
  const buf = await page.locator('#view canvas.gl').screenshot();
  if (name) writeFileSync(join(shots, name), buf);
  return decode(buf);
}

before(() => {
  mkdirSync(shots, { recursive: true });
  assert.ok(existsSync(stitch), `no stitch binary at ${stitch}: run cargo build --release (or set STITCH)`);
  work = mkdtempSync(join(tmpdir(), 'stitch-viewer-'));
  writeFileSync(join(work, 'settle.toml'), SETTLE);
  execFileSync(stitch, ['run', join(work, 'settle.toml'), '--out', join(work, 'settle'), '--quiet']);
  writeFileSync(join(work, 'run.toml'), scenario(join(work, 'settle', 'checkpoint.json')));
  execFileSync(stitch, ['run', join(work, 'run.toml'), '--out', join(work, 'run'), '--quiet']);
  execFileSync(stitch, ['view', join(work, 'run')]);
  html = join(work, 'run', 'viewer.html');
});

after(async () => {
  if (browser) await browser.close();
  if (work) rmSync(work, { recursive: true, force: true });
});

test('the page embeds every snapshot and is self-contained', () => {
  const text = readFileSync(html, 'utf8');
  const meta = JSON.parse(text.match(/<script id="stitch-meta" type="application\/json">(.*?)<\/script>/s)[1]);
  const pvd = readFileSync(join(work, 'run', 'thread.pvd'), 'utf8');
  assert.equal(meta.frames.length, (pvd.match(/<DataSet /g) || []).length);
  // t = 120, 122, ..., 168 and the final state at 170.
  assert.equal(meta.frames.length, 26);
  assert.ok(Math.abs(meta.frames[0].t - 120) < 1e-9, `first frame at ${meta.frames[0].t}`);
  assert.ok(meta.record.samples >= 490, `${meta.record.samples} samples`);
  assert.equal(meta.nozzle_diameter > 0, true);
  // Nothing is fetched: no external script, style or image.
  assert.doesNotMatch(text, /<(script|link|img)[^>]+(src|href)=/i);
});

test('renders the thread where its vertices project', { skip }, async () => {
  const { page, errors } = await openPage();
  await page.screenshot({ path: join(shots, 'viewer.png') });
  const withThread = await viewShot(page, 'view_last_frame.png');
  // Not blank: many colours, and not one colour over most of the picture.
  const counts = new Map();
  for (let i = 0; i < withThread.data.length; i += 4 * 7) {
    const key = withThread.data.slice(i, i + 3).join(',');
    counts.set(key, (counts.get(key) || 0) + 1);
  }
  const total = withThread.data.length / (4 * 7);
  assert.ok(counts.size > 200, `${counts.size} colours only`);
  assert.ok(Math.max(...counts.values()) < 0.9 * total, 'one colour covers the picture');

  // The thread's pixels: hide it and compare. Where a vertex projects (off the
  // nozzle, which hides the top vertices) the picture must change; nowhere far from
  // the projected centre-line may it change.
  const proj = await page.evaluate(() => window.stitchViewer.projectedThread());
  const rect = await page.locator('#view canvas.gl').boundingBox();
  const top = await page.evaluate(() => window.stitchViewer.frames.at(-1).h);
  await page.evaluate(() => window.stitchViewer.setThreadVisible(false));
  const without = await viewShot(page, 'view_without_thread.png');
  await page.evaluate(() => window.stitchViewer.setThreadVisible(true));
  const posZ = await page.evaluate(() => Array.from(window.stitchViewer.frames.at(-1).pos.filter((_, k) => k % 3 === 2)));
  const visible = proj.filter(([, , i]) => posZ[i] < top - 0.02);
  assert.ok(visible.length > 50, `${visible.length} vertices on screen`);
  let hit = 0;
  for (const [x, y] of visible) {
    if (differs(pixel(withThread, x - rect.x, y - rect.y), pixel(without, x - rect.x, y - rect.y))) hit++;
  }
  assert.ok(hit >= 0.9 * visible.length, `the thread covers ${hit} of ${visible.length} projected vertices`);
  let changed = 0;
  let far = 0;
  for (let y = 0; y < withThread.height; y += 2) {
    for (let x = 0; x < withThread.width; x += 2) {
      if (!differs(pixel(withThread, x, y), pixel(without, x, y), 24)) continue;
      changed++;
      const near = proj.some(([px, py, , r]) => Math.hypot(px - rect.x - x, py - rect.y - y) < r + 6);
      if (!near) far++;
    }
  }
  assert.ok(changed > 200, `${changed} pixels changed`);
  assert.ok(far <= 0.02 * changed, `${far} of ${changed} changed pixels lie away from the thread`);
  assert.deepEqual(errors, []);
  await page.close();
});

test('the slider and play change the frame', { skip }, async () => {
  const { page, errors } = await openPage();
  const n = await page.evaluate(() => window.stitchViewer.frames.length);
  assert.equal(await page.evaluate(() => window.stitchViewer.frame), n - 1);
  const last = await viewShot(page);
  const readLast = await page.locator('#readout').textContent();
  // Move the slider to its start with the keyboard, as a user would.
  await page.locator('#slider').focus();
  await page.keyboard.press('Home');
  assert.equal(await page.evaluate(() => window.stitchViewer.frame), 0);
  const first = await viewShot(page, 'view_first_frame.png');
  const readFirst = await page.locator('#readout').textContent();
  assert.notEqual(readFirst, readLast);
  assert.match(readFirst, /t̂ = 120\.00/);
  let diff = 0;
  for (let i = 0; i < first.data.length; i += 4) {
    if (differs([first.data[i], first.data[i + 1], first.data[i + 2]], [last.data[i], last.data[i + 1], last.data[i + 2]])) diff++;
  }
  assert.ok(diff > 500, `only ${diff} pixels differ between the first and the last frame`);
  await page.keyboard.press('ArrowRight');
  assert.equal(await page.evaluate(() => window.stitchViewer.frame), 1);
  // Play advances the frames; pause stops them.
  await page.locator('#play').click();
  await page.waitForFunction(() => window.stitchViewer.frame >= 4, null, { timeout: 10000 });
  await page.locator('#play').click();
  const stopped = await page.evaluate(() => window.stitchViewer.frame);
  await page.waitForTimeout(400);
  assert.equal(await page.evaluate(() => window.stitchViewer.frame), stopped);
  // The colour field and the exaggeration change the picture and are labelled.
  await page.locator('#field').selectOption('dissipation_total');
  assert.match(await page.locator('#colorbar-name').textContent(), /dissipation, total .* log scale/);
  await page.locator('#exag').selectOption('5');
  assert.match(await page.locator('#scale-warning').textContent(), /exaggerated ×5/);
  await page.screenshot({ path: join(shots, 'viewer_dissipation_x5.png') });
  assert.deepEqual(errors, []);
  await page.close();
});

test('the bundled script is what viewer/src builds', () => {
  execFileSync(process.execPath, [join(repo, 'viewer/build.mjs'), '--check'], { stdio: 'pipe' });
});
