// The web viewer in headless Chromium (Debian's chromium, driven by playwright-core):
//   node check_viewer.cjs PENUMBRA SCENE WORK_DIR [--screenshot-out FILE]
// with NODE_PATH holding playwright-core and pngjs. It solves SCENE (hsa91, coarse) into
// WORK_DIR/solution, writes the page with `penumbra view`, then
//   1. opens it from the file system: it loads without a console error or page error, and the
//      view from the render camera matches the solution's render.png (tolerances below);
//   2. the mesh overlay by level changes the image where edges are and nowhere else when hidden
//      again, and walking (W held down) moves the camera;
//   3. serves it with `penumbra view --serve 0`: the page loads from http://127.0.0.1 the same
//      way, every file it names is served byte for byte, an unknown path is 404, a POST is 405.
// Exit code 0 when every check holds; each failure is printed.
'use strict';

const { chromium } = require('playwright-core');
const { PNG } = require('pngjs');
const { spawn, spawnSync } = require('child_process');
const fs = require('fs');
const path = require('path');
const http = require('http');

// How close the WebGL image must be to render.png. The CLI renders by ray casting with 2 x 2
// samples a pixel and tone-maps the interpolated radiance; the page rasterises the leaf
// triangles with the tone-mapped vertex colours (8-bit sRGB, decoded to linear), multisampled.
// Interiors agree to a couple of 8-bit steps; pixels on silhouettes and along the light's edge
// differ by up to the whole contrast.
const tolerance = {
  meanAbs: 2.0, // mean |difference| over all channels of all pixels, in 8-bit steps
  farFraction: 0.02, // fraction of pixels whose largest channel difference exceeds `far`
  far: 24, // 8-bit steps
};

const [penumbra, scene, work, ...rest] = process.argv.slice(2);
const solution = path.join(work, 'solution');
const screenshotOut = rest[0] === '--screenshot-out' ? rest[1] : null;
const failures = [];
function check(condition, message) {
  if (!condition) failures.push(message);
  console.log(`${condition ? 'ok  ' : 'FAIL'} ${message}`);
}

function readPng(bytes) {
  return PNG.sync.read(bytes);
}

// Per-pixel differences between two RGBA images of the same size (alpha ignored).
function difference(a, b) {
  if (a.width !== b.width || a.height !== b.height) return null;
  let sum = 0;
  let far = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    let largest = 0;
    for (let c = 0; c < 3; ++c) {
      const d = Math.abs(a.data[i + c] - b.data[i + c]);
      sum += d;
      largest = Math.max(largest, d);
    }
    if (largest > tolerance.far) far += 1;
  }
  const pixels = a.width * a.height;
  return { meanAbs: sum / (3 * pixels), farFraction: far / pixels, changed: (threshold) => changedPixels(a, b, threshold) };
}

function changedPixels(a, b, threshold) {
  let n = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    const d = Math.max(...[0, 1, 2].map((c) => Math.abs(a.data[i + c] - b.data[i + c])));
    if (d > threshold) n += 1;
  }
  return n;
}

async function openPage(browser, url, label) {
  const page = await browser.newPage({ viewport: { width: 1024, height: 768 }, deviceScaleFactor: 1 });
  const errors = [];
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(`console: ${m.text()}`);
  });
  page.on('pageerror', (e) => errors.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()} ${r.failure() && r.failure().errorText}`));
  await page.goto(url);
  let ready = false;
  try {
    await page.waitForFunction(() => window.penumbraViewer && (window.penumbraViewer.ready || window.penumbraViewer.errors.length), null, {
      timeout: 60000,
    });
    ready = await page.evaluate(() => window.penumbraViewer.ready);
    const pageErrors = await page.evaluate(() => window.penumbraViewer.errors);
    for (const e of pageErrors) errors.push(`viewer: ${e}`);
  } catch (e) {
    errors.push(`viewer not ready: ${e.message}`);
  }
  check(ready, `${label}: the viewer is ready`);
  check(errors.length === 0, `${label}: no console or page errors${errors.length ? ': ' + errors.join('; ') : ''}`);
  return page;
}

async function canvasImage(page) {
  // Two animation frames, so that what was asked for is drawn
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  return readPng(await page.locator('#canvas').screenshot());
}

async function compareWithRender(page, label) {
  const shot = await canvasImage(page);
  const render = readPng(fs.readFileSync(path.join(solution, 'render.png')));
  if (screenshotOut && label === 'file') fs.writeFileSync(screenshotOut, PNG.sync.write(shot));
  const d = difference(shot, render);
  check(d !== null, `${label}: screenshot ${shot.width}x${shot.height} has render.png's size ${render.width}x${render.height}`);
  if (!d) return shot;
  console.log(`     ${label}: mean |difference| ${d.meanAbs.toFixed(3)} steps, ${(100 * d.farFraction).toFixed(3)}% of pixels over ${tolerance.far}`);
  check(d.meanAbs <= tolerance.meanAbs, `${label}: mean difference from render.png ${d.meanAbs.toFixed(3)} <= ${tolerance.meanAbs}`);
  check(d.farFraction <= tolerance.farFraction, `${label}: pixels far from render.png ${(100 * d.farFraction).toFixed(3)}% <= ${100 * tolerance.farFraction}%`);
  return shot;
}

// The comparison can fail: a page whose report moves the camera's eye by 10% of the distance to
// its target is far from render.png.
async function checkMovedCamera(browser) {
  const moved = path.join(work, 'moved-solution');
  fs.cpSync(solution, moved, { recursive: true });
  const report = JSON.parse(fs.readFileSync(path.join(moved, 'report.json'), 'utf8'));
  const c = report.render.camera;
  const distance = Math.hypot(...c.eye.map((e, k) => e - c.target[k]));
  c.eye[0] += 0.1 * distance;
  fs.writeFileSync(path.join(moved, 'report.json'), JSON.stringify(report));
  const out = path.join(work, 'moved-page');
  spawnSync(penumbra, ['view', moved, '--out', out]);
  const page = await openPage(browser, `file://${path.resolve(out, 'index.html')}?size=render`, 'moved camera');
  const d = difference(await canvasImage(page), readPng(fs.readFileSync(path.join(solution, 'render.png'))));
  console.log(`     moved camera: mean |difference| ${d.meanAbs.toFixed(3)} steps, ${(100 * d.farFraction).toFixed(3)}% of pixels over ${tolerance.far}`);
  check(d.farFraction > tolerance.farFraction, 'moved camera: the comparison with render.png fails');
  await page.close();
}

async function checkControls(page, before) {
  await page.check('#mesh');
  const meshShown = await canvasImage(page);
  const changed = changedPixels(before, meshShown, 8);
  check(changed > 1000, `mesh overlay: ${changed} pixels change when the mesh is shown`);
  await page.uncheck('#mesh');
  const hidden = await canvasImage(page);
  check(changedPixels(before, hidden, 0) === 0, 'mesh overlay: hiding it again gives back the same image');

  const eye = () => page.evaluate(() => window.penumbraViewer.eye());
  const start = await eye();
  await page.click('#mode');
  await page.locator('#canvas').focus();
  await page.keyboard.down('KeyW');
  await page.waitForTimeout(500);
  await page.keyboard.up('KeyW');
  const moved = await eye();
  const distance = Math.hypot(moved[0] - start[0], moved[1] - start[1], moved[2] - start[2]);
  check(distance > 0, `walk: holding W moves the eye (${distance.toFixed(3)} scene units)`);
  await page.click('#reset');
  const back = await eye();
  check(back.every((x, k) => Math.abs(x - start[k]) < 1e-9), 'render camera: the button puts the eye back');
}

// A request for the path exactly as written (a URL string would be normalised: /../a is /a).
function get(url, method = 'GET', rawPath = null) {
  const u = new URL(url);
  const options = { host: u.hostname, port: u.port, path: rawPath ?? u.pathname, method };
  return new Promise((resolve, reject) => {
    const request = http.request(options, (response) => {
      const chunks = [];
      response.on('data', (c) => chunks.push(c));
      response.on('end', () => resolve({ status: response.statusCode, body: Buffer.concat(chunks) }));
    });
    request.on('error', reject);
    request.end();
  });
}

function startServer(out) {
  return new Promise((resolve, reject) => {
    const server = spawn(penumbra, ['view', solution, '--out', out, '--serve', '0'], { stdio: ['ignore', 'pipe', 'inherit'] });
    let text = '';
    const timer = setTimeout(() => reject(new Error(`no 'serving' line from penumbra view: ${text}`)), 30000);
    server.stdout.on('data', (d) => {
      text += d;
      const m = /at (http:\/\/127\.0\.0\.1:\d+\/)/.exec(text);
      if (m) {
        clearTimeout(timer);
        resolve({ server, url: m[1] });
      }
    });
    server.on('exit', (code) => reject(new Error(`penumbra view --serve exited with ${code}: ${text}`)));
  });
}

async function checkServer(browser) {
  const out = path.join(work, 'served');
  const { server, url } = await startServer(out);
  try {
    const page = await openPage(browser, `${url}?size=render`, 'served');
    await compareWithRender(page, 'served');
    await page.close();
    for (const name of fs.readdirSync(out)) {
      const r = await get(url + name);
      check(r.status === 200 && r.body.equals(fs.readFileSync(path.join(out, name))), `served: ${name} byte for byte`);
    }
    const index = await get(url);
    check(index.status === 200 && index.body.equals(fs.readFileSync(path.join(out, 'index.html'))), 'served: / is index.html');
    check((await get(url + 'nothing.txt')).status === 404, 'served: an unknown file is 404');
    check((await get(url, 'GET', '/../report.json')).status === 404, 'served: a path out of the folder is 404');
    check((await get(url + 'report.json', 'POST')).status === 405, 'served: POST is 405');
  } finally {
    server.kill('SIGTERM');
  }
}

async function main() {
  const out = path.join(work, 'page');
  fs.rmSync(work, { recursive: true, force: true });
  fs.mkdirSync(work, { recursive: true });
  const solved = spawnSync(penumbra, ['solve', scene, '--method', 'hsa91', '--min-area', '0.003', '--out', solution, '--quiet'], {
    encoding: 'utf8',
  });
  check(solved.status === 0, `penumbra solve exits 0 (${solved.stderr.trim()})`);
  const written = spawnSync(penumbra, ['view', solution, '--out', out], { encoding: 'utf8' });
  check(written.status === 0, `penumbra view exits 0 (${written.stderr.trim()})`);
  const browser = await chromium.launch({
    executablePath: process.env.PENUMBRA_CHROMIUM || '/usr/bin/chromium',
    args: ['--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-quic',
      '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  try {
    const url = `file://${path.resolve(out, 'index.html')}?size=render`;
    const page = await openPage(browser, url, 'file');
    const shot = await compareWithRender(page, 'file');
    await checkControls(page, shot);
    await page.close();
    await checkMovedCamera(browser);
    await checkServer(browser);
  } finally {
    await browser.close();
  }
  if (failures.length) {
    console.log(`${failures.length} check(s) failed`);
    process.exit(1);
  }
  console.log('all checks hold');
}

main().catch((e) => {
  console.log(`FAIL ${e.stack || e}`);
  process.exit(1);
});
