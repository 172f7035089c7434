// Browser test of view.html in headless Chromium (Debian's /usr/bin/chromium, driven by
// playwright-core): the page of `nrg detect --out` loads from disk with no console errors and no
// network, its canvas is not blank, and toggling curves, samples and the patch colouring changes
// the rendered pixels. Then a 100k-face page (stanford-dragon-50k when ../shared/data has it,
// else a procedural torus) is timed. Screenshots go to --artifacts.
//   node test/viewer_test.mjs --nrg BIN --work DIR --artifacts DIR [--data DIR]
// Exit codes: 0 pass, 1 fail, 77 skipped (no Chromium).
import { chromium } from 'playwright-core';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, rmSync, writeFileSync, copyFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';

const args = process.argv.slice(2);
const option = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : fallback;
};
const nrg = resolve(option('--nrg', 'nrg'));
const work = resolve(option('--work', 'viewer-test'));
const artifacts = resolve(option('--artifacts', work));
const data = option('--data', null);
const executablePath = process.env.NRG_CHROMIUM || '/usr/bin/chromium';

if (!existsSync(executablePath)) {
  console.log(`SKIP: no Chromium at ${executablePath} (install the Debian packages chromium and chromium-driver)`);
  process.exit(77);
}

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures += 1;
}

rmSync(work, { recursive: true, force: true });
mkdirSync(work, { recursive: true });
mkdirSync(artifacts, { recursive: true });

// --- the demo structure, written by nrg detect --out
const demo = join(work, 'demo');
execFileSync(nrg, ['--quiet', 'detect', '--out', demo], { stdio: ['ignore', 'ignore', 'inherit'] });
check(existsSync(join(demo, 'view.html')), 'nrg detect --out writes view.html');

const browser = await chromium.launch({
  executablePath,
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--enable-unsafe-swiftshader'],
});

/** Opens a page; returns it with the console errors and network requests it made. */
async function open(file, viewport) {
  const page = await browser.newPage({ viewport });
  const errors = [], requests = [];
  page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('request', (r) => !r.url().startsWith('file:') && !r.url().startsWith('data:') && requests.push(r.url()));
  await page.goto(pathToFileURL(file).href);
  await page.waitForFunction(() => document.body.dataset.ready !== undefined, null, { timeout: 60000 });
  return { page, errors, requests };
}

/** The canvas pixels (RGBA) as read back by a 2D canvas. */
async function pixels(page) {
  return page.evaluate(() => {
    window.nrgViewer.render();
    const src = document.getElementById('view');
    const c = document.createElement('canvas');
    c.width = src.width;
    c.height = src.height;
    const g = c.getContext('2d');
    g.drawImage(src, 0, 0);
    const data = g.getImageData(0, 0, c.width, c.height).data;
    let text = '';  // base64: a typed array as JSON numbers is slow to pass over the protocol
    for (let i = 0; i < data.length; i += 0x8000) text += String.fromCharCode.apply(null, data.subarray(i, i + 0x8000));
    return btoa(text);
  }).then((b64) => Buffer.from(b64, 'base64'));
}

function differing(a, b) {
  let n = 0;
  for (let i = 0; i < a.length; i += 4) {
    if (Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2]) > 24) n += 1;
  }
  return n;
}

{
  const { page, errors, requests } = await open(join(demo, 'view.html'), { width: 960, height: 640 });
  check((await page.evaluate(() => document.body.dataset.ready)) === 'true', 'the demo page starts');
  const base = await pixels(page);
  const background = [base[0], base[1], base[2]];
  let drawn = 0;
  for (let i = 0; i < base.length; i += 4) {
    if (Math.abs(base[i] - background[0]) + Math.abs(base[i + 1] - background[1]) + Math.abs(base[i + 2] - background[2]) > 24) drawn += 1;
  }
  const share = drawn / (base.length / 4);
  check(share > 0.05, `the canvas is not blank (${(100 * share).toFixed(1)}% of the pixels show the surface)`);
  await page.screenshot({ path: join(artifacts, 'view-demo.png') });

  await page.click('input[data-layer="curves"]');
  const noCurves = await pixels(page);
  const curvePixels = differing(base, noCurves);
  check(curvePixels > 100, `hiding the curves changes ${curvePixels} pixels`);
  await page.click('input[data-layer="curves"]');
  check(differing(base, await pixels(page)) < curvePixels / 10, 'showing them again restores the picture');

  await page.click('input[data-layer="locations"]');
  const noLocations = await pixels(page);
  check(differing(base, noLocations) > 500, 'hiding the location points changes the pixels');
  await page.click('input[data-layer="samples"]');  // the samples were under the location points
  check(differing(noLocations, await pixels(page)) > 500, 'then hiding the samples changes the pixels');
  await page.click('input[data-layer="samples"]');
  await page.click('input[data-layer="locations"]');
  await page.selectOption('#colouring', 'score');
  check(differing(base, await pixels(page)) > 500, 'colouring the patches by score changes the pixels');
  await page.screenshot({ path: join(artifacts, 'view-demo-score.png') });

  check(await page.isDisabled('input[data-layer="texels"]'), 'without texels.json the texels toggle is disabled');
  const summary = await page.evaluate(() => document.getElementById('summary').innerText);
  const structure = JSON.parse(readFileSync(join(demo, 'structure.json'), 'utf8'));
  check(summary.includes(`${structure.patches.length} (`), `the summary shows the ${structure.patches.length} patches`);
  check(summary.includes(structure.lp.status), `the summary shows the LP status (${structure.lp.status})`);
  const ms = await page.evaluate(() => window.nrgViewer.timeFrames(20));
  console.log(`     demo (${structure.mesh.faces} faces): ${ms.toFixed(1)} ms per frame`);
  check(errors.length === 0, `no console errors${errors.length ? `: ${errors.join(' | ')}` : ''}`);
  check(requests.length === 0, `no network requests${requests.length ? `: ${requests.join(' ')}` : ''}`);
  await page.close();
}

// --- texels: a texels.json beside the structure adds the layer (here four bands of faces)
{
  const structure = JSON.parse(readFileSync(join(demo, 'structure.json'), 'utf8'));
  const faces = structure.mesh.faces;
  const band = Math.floor(faces / 4);
  const texels = [0, 1, 2, 3].map((i) => ({ id: i, faces: Array.from({ length: band }, (_, k) => i * band + k) }));
  writeFileSync(join(demo, 'texels.json'), JSON.stringify({ texels }));
  execFileSync(nrg, ['--quiet', 'view', demo], { stdio: ['ignore', 'ignore', 'inherit'] });
  const { page, errors } = await open(join(demo, 'view.html'), { width: 960, height: 640 });
  check(!(await page.isDisabled('input[data-layer="texels"]')), 'with texels.json the texels toggle is enabled');
  const before = await pixels(page);
  await page.click('input[data-layer="texels"]');
  check(differing(before, await pixels(page)) > 1000, 'showing the texels recolours the surface');
  await page.screenshot({ path: join(artifacts, 'view-demo-texels.png') });
  check(errors.length === 0, `no console errors with texels${errors.length ? `: ${errors.join(' | ')}` : ''}`);
  await page.close();
}

// --- a 100k-face page: the structure of the demo drawn on a large mesh written by this test
function readOff(path) {
  const t = readFileSync(path, 'latin1').split(/\s+/).filter((s) => s && !s.startsWith('#'));
  let i = t[0].endsWith('OFF') ? 1 : 0;
  const nv = +t[i], nf = +t[i + 1];
  i += 3;
  const V = [], F = [];
  for (let v = 0; v < nv; ++v, i += 3) V.push([+t[i], +t[i + 1], +t[i + 2]]);
  for (let f = 0; f < nf; ++f) {
    const n = +t[i];
    F.push(t.slice(i + 1, i + 1 + n).map(Number));
    i += n + 1;
  }
  return { V, F };
}

function torus(nu, nv) {
  const V = [], F = [];
  for (let i = 0; i < nu; ++i) {
    for (let j = 0; j < nv; ++j) {
      const u = (2 * Math.PI * i) / nu, w = (2 * Math.PI * j) / nv, r = 1 + 0.4 * Math.cos(w);
      V.push([r * Math.cos(u), r * Math.sin(u), 0.4 * Math.sin(w)]);
      const a = i * nv + j, b = ((i + 1) % nu) * nv + j, c = ((i + 1) % nu) * nv + ((j + 1) % nv), d = i * nv + ((j + 1) % nv);
      F.push([a, b, c], [a, c, d]);
    }
  }
  return { V, F };
}

function binaryPly({ V, F }) {
  const header = `ply\nformat binary_little_endian 1.0\nelement vertex ${V.length}\nproperty double x\nproperty double y\n` +
    `property double z\nelement face ${F.length}\nproperty list uchar int vertex_indices\nproperty int input_face\nend_header\n`;
  const buf = Buffer.alloc(header.length + 24 * V.length + 17 * F.length);
  let o = buf.write(header, 0, 'latin1');
  for (const p of V) for (const x of p) o = buf.writeDoubleLE(x, o);
  F.forEach((f, k) => {
    o = buf.writeUInt8(3, o);
    for (const v of f) o = buf.writeInt32LE(v, o);
    o = buf.writeInt32LE(k, o);
  });
  return buf;
}

{
  const dragon = data && join(data, 'stanford-dragon-50k.off');
  const mesh = dragon && existsSync(dragon) ? readOff(dragon) : torus(250, 200);
  const name = dragon && existsSync(dragon) ? 'stanford-dragon-50k' : 'a procedural 250x200 torus';
  const big = join(work, 'big');
  mkdirSync(big, { recursive: true });
  for (const f of ['structure.json', 'samples.ply']) copyFileSync(join(demo, f), join(big, f));
  writeFileSync(join(big, 'structure.ply'), binaryPly(mesh));
  execFileSync(nrg, ['--quiet', 'view', big], { stdio: 'inherit' });
  const t0 = Date.now();
  const { page, errors } = await open(join(big, 'view.html'), { width: 1280, height: 800 });
  const loadSeconds = (Date.now() - t0) / 1000;
  check((await page.evaluate(() => document.body.dataset.ready)) === 'true', `the page of ${name} (${mesh.F.length} faces) starts`);
  const ms = await page.evaluate(() => window.nrgViewer.timeFrames(10));
  const moving = await page.evaluate(() => window.nrgViewer.timeFrames(10, true));
  const tris = await page.evaluate(() => window.nrgViewer.triangleCounts());
  console.log(`     ${name} (${mesh.F.length} faces): loads in ${loadSeconds.toFixed(1)} s; ${ms.toFixed(1)} ms per full ` +
    `frame, ${moving.toFixed(1)} ms per frame while the view moves (${tris.coarse} coarse triangles; software ` +
    'rendering by SwiftShader, no GPU)');
  check(tris.coarse > 0 && tris.coarse < 0.3 * tris.full, `a coarse stand-in of ${tris.coarse} triangles exists for ${tris.full}`);
  // Both renderer speeds, whatever this machine's is: a slow one goes coarse while dragging.
  for (const slow of [true, false]) {
    await page.evaluate((s) => { window.nrgViewer.slowFrameMs = s ? -1 : Infinity; }, slow);
    await page.mouse.move(800, 400);
    await page.mouse.down();
    await page.mouse.move(900, 420, { steps: 5 });
    check((await page.evaluate(() => window.nrgViewer.usesCoarse())) === slow,
      `on a ${slow ? 'slow' : 'fast'} renderer dragging draws the ${slow ? 'coarse' : 'full'} surface`);
    await page.mouse.up();
    await page.waitForTimeout(400);
    check(!(await page.evaluate(() => window.nrgViewer.usesCoarse())), 'after the drag the full surface is drawn again');
  }
  await page.screenshot({ path: join(artifacts, 'view-large.png') });
  check(errors.length === 0, `no console errors on the large page${errors.length ? `: ${errors.join(' | ')}` : ''}`);
  await page.close();
}

await browser.close();
console.log(failures ? `${failures} check(s) failed` : 'viewer: all checks passed');
process.exit(failures ? 1 : 0);
