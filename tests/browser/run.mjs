#!/usr/bin/env node
// Browser test of the demo pages: starts vite (its own binary, on a free port), opens the 2D
// page in headless Debian chromium through playwright-core and checks that it loads cleanly,
// draws, deforms when a cage handle is dragged, and reacts to its controls.
//
//   node tests/browser/run.mjs        (CHROMIUM=/path/to/chromium to use another browser)
//
// Prints one line per check and, last, `N passed, M failed`; exits 1 on any failure.
// Screenshots go to test-results/ for inspection.
import { spawn } from 'node:child_process';
import { existsSync, mkdirSync, readdirSync, writeFileSync } from 'node:fs';
import { createServer } from 'node:net';
import { dirname, join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { inflateSync } from 'node:zlib';
import { chromium } from 'playwright-core';
import { CHROMIUM_ARGS } from './chromium.mjs';
import { ensureBrowser } from './find-browser.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const shots = join(root, 'test-results');
const HOST = '127.0.0.1';
/** Screenshots of the drawing alone: the toolbar, status line and error panel are hidden. */
const CANVAS_ONLY = { style: '.panel { visibility: hidden !important; }' };

// ---------------------------------------------------------------------------------------------
// A small PNG decoder (8-bit RGB/RGBA, not interlaced: what chromium writes).

function paeth(a, b, c) {
  const p = a + b - c;
  const pa = Math.abs(p - a);
  const pb = Math.abs(p - b);
  const pc = Math.abs(p - c);
  return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

/** @returns {{ width: number, height: number, channels: number, data: Uint8Array }} */
function decodePng(buf) {
  const signature = [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a];
  if (!signature.every((b, i) => buf[i] === b)) throw new Error('decodePng: not a PNG file');
  let width = 0;
  let height = 0;
  let channels = 0;
  const idat = [];
  for (let at = 8; at < buf.length; ) {
    const length = buf.readUInt32BE(at);
    const type = buf.toString('latin1', at + 4, at + 8);
    const data = buf.subarray(at + 8, at + 8 + length);
    at += 12 + length;
    if (type === 'IHDR') {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      const [depth, colour, , , interlace] = data.subarray(8, 13);
      if (depth !== 8 || (colour !== 2 && colour !== 6) || interlace !== 0) {
        throw new Error(`decodePng: unsupported PNG (bit depth ${depth}, colour type ${colour}, interlace ${interlace})`);
      }
      channels = colour === 6 ? 4 : 3;
    } else if (type === 'IDAT') {
      idat.push(data);
    } else if (type === 'IEND') {
      break;
    }
  }
  if (!channels) throw new Error('decodePng: no IHDR chunk');
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const out = new Uint8Array(height * stride);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    const line = y * (stride + 1) + 1;
    const row = y * stride;
    const prev = row - stride;
    for (let x = 0; x < stride; x++) {
      const a = x >= channels ? out[row + x - channels] : 0;
      const b = y > 0 ? out[prev + x] : 0;
      const c = x >= channels && y > 0 ? out[prev + x - channels] : 0;
      const v = raw[line + x];
      let pred;
      switch (filter) {
        case 0: pred = 0; break;
        case 1: pred = a; break;
        case 2: pred = b; break;
        case 3: pred = (a + b) >> 1; break;
        case 4: pred = paeth(a, b, c); break;
        default: throw new Error(`decodePng: bad filter ${filter} on row ${y}`);
      }
      out[row + x] = (v + pred) & 0xff;
    }
  }
  return { width, height, channels, data: out };
}

/** Distinct RGB colours and the share of the most common one. */
function colourStats(img) {
  const counts = new Map();
  for (let i = 0; i < img.data.length; i += img.channels) {
    const key = (img.data[i] << 16) | (img.data[i + 1] << 8) | img.data[i + 2];
    counts.set(key, (counts.get(key) ?? 0) + 1);
  }
  const top = Math.max(...counts.values());
  return { distinct: counts.size, dominant: top / (img.width * img.height) };
}

/** Pixels whose colour differs by more than `tolerance` in some channel. */
function pixelDiff(a, b, tolerance = 8) {
  if (a.width !== b.width || a.height !== b.height) return a.width * a.height;
  let n = 0;
  for (let i = 0; i < a.data.length; i += a.channels) {
    for (let k = 0; k < 3; k++) {
      if (Math.abs(a.data[i + k] - b.data[i + k]) > tolerance) {
        n++;
        break;
      }
    }
  }
  return n;
}

// ---------------------------------------------------------------------------------------------
// Harness

const results = [];
function log(line) {
  process.stdout.write(`${line}\n`);
}
async function check(name, fn) {
  try {
    await fn();
    results.push(true);
    log(`ok      ${name}`);
  } catch (e) {
    results.push(false);
    log(`FAILED  ${name}\n        ${String(e?.message ?? e).split('\n').join('\n        ')}`);
  }
}
function assert(cond, message) {
  if (!cond) throw new Error(message);
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

function freePort() {
  return new Promise((resolve, reject) => {
    const srv = createServer();
    srv.unref();
    srv.on('error', reject);
    srv.listen(0, HOST, () => {
      const { port } = srv.address();
      srv.close(() => resolve(port));
    });
  });
}

/** Starts vite from the repository root; resolves once it answers HTTP. */
async function startVite() {
  const port = await freePort();
  const child = spawn(join(root, 'node_modules', '.bin', 'vite'), ['--port', String(port), '--strictPort', '--bypass-lock', '--host', HOST], {
    cwd: root,
    stdio: ['ignore', 'pipe', 'pipe'],
    env: { ...process.env, FORCE_COLOR: '0' },
  });
  let output = '';
  child.stdout.on('data', (d) => (output += d));
  child.stderr.on('data', (d) => (output += d));
  const exited = new Promise((resolve) => child.once('exit', (code, signal) => resolve({ code, signal })));
  const url = `http://${HOST}:${port}/`;
  const deadline = Date.now() + 30_000;
  let gone = null;
  exited.then((e) => (gone = e));
  while (Date.now() < deadline) {
    if (gone) throw new Error(`vite exited (${gone.code ?? gone.signal}) before serving:\n${output}`);
    try {
      const res = await fetch(url);
      if (res.ok) return { child, url, exited, output: () => output };
    } catch {
      // not listening yet
    }
    await sleep(150);
  }
  await stopVite({ child, exited });
  throw new Error(`vite did not serve ${url} within 30 s:\n${output}`);
}

/** Stops vite by its own PID: SIGTERM, then SIGKILL after 5 s. */
async function stopVite(vite) {
  const { child, exited } = vite;
  if (child.exitCode !== null || child.signalCode !== null) return;
  child.kill('SIGTERM');
  const done = await Promise.race([exited.then(() => true), sleep(5000).then(() => false)]);
  if (!done) {
    child.kill('SIGKILL');
    await exited;
  }
}

const twoFrames = () => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));

// ---------------------------------------------------------------------------------------------
// The checks

async function testPage2d(browser, baseUrl) {
  const page = await browser.newPage({ viewport: { width: 1200, height: 800 }, deviceScaleFactor: 1 });
  const errors = [];
  page.on('console', (msg) => {
    if (msg.type() === 'error') errors.push(`console.error: ${msg.text()} (${msg.location().url})`);
  });
  page.on('pageerror', (err) => errors.push(`page error: ${err.message}`));
  const hooks = (fn, arg) => page.evaluate(fn, arg);
  const checksum = () => hooks(() => window.__somigliana.shapeChecksum());
  const handles = () => hooks(() => window.__somigliana.cageScreen());
  const canvas = page.locator('#view');
  const shot = async (name) => {
    const png = await canvas.screenshot({ ...CANVAS_ONLY, path: join(shots, `${name}.png`) });
    return decodePng(png);
  };
  const settle = () => page.evaluate(twoFrames);

  let rest = { sum: NaN, handles: [], image: null };
  let dragged = { sum: NaN, handles: [], image: null };

  await check('2d: the page loads, draws and sets __somigliana.ready with no console or page errors', async () => {
    await page.goto(new URL('2d.html', baseUrl).href, { waitUntil: 'load' });
    await page.waitForFunction(() => window.__somigliana?.ready === true, null, { timeout: 20_000 });
    await settle();
    assert((await page.title()) === 'Somigliana — 2D', `title is '${await page.title()}'`);
    assert(await page.locator('#error').isHidden(), `the error panel shows: ${await page.locator('#error').textContent()}`);
    assert(errors.length === 0, errors.join('\n'));
    const status = await page.locator('#status').textContent();
    assert(/deform \d+\.\d+ ms/.test(status ?? ''), `status line reads '${status}'`);
    assert((await hooks(() => window.__somigliana.method)) === 'somigliana', 'the default method is not somigliana');
    await page.screenshot({ path: join(shots, '2d-page.png') });
    rest = { sum: await checksum(), handles: await handles(), image: null };
    assert(Number.isFinite(rest.sum), `shapeChecksum() is ${rest.sum}`);
    assert(rest.handles.length >= 8 && rest.handles.length <= 12, `${rest.handles.length} cage handles`);
  });

  await check('2d: the canvas is not blank', async () => {
    const img = await shot('2d-rest');
    rest.image = img;
    const { distinct, dominant } = colourStats(img);
    assert(img.width === 1200 && img.height === 800, `canvas screenshot is ${img.width}×${img.height}`);
    assert(distinct >= 16, `only ${distinct} distinct colours`);
    assert(dominant < 0.9, `one colour covers ${(dominant * 100).toFixed(1)}% of the canvas`);
  });

  const index = 4; // a corner vertex (top right)
  const DX = 42;
  const DY = -42; // about 60 px, outward
  await check('2d: dragging a cage handle moves it and deforms the shape', async () => {
    const box = await canvas.boundingBox();
    const h = rest.handles[index];
    assert(h, `no handle ${index}`);
    const x0 = box.x + h.x;
    const y0 = box.y + h.y;
    await page.mouse.move(x0, y0);
    await page.mouse.down();
    await page.mouse.move(x0 + DX / 2, y0 + DY / 2, { steps: 5 });
    await page.mouse.move(x0 + DX, y0 + DY, { steps: 5 });
    await page.mouse.up();
    await settle();
    dragged.handles = await handles();
    dragged.sum = await checksum();
    const moved = dragged.handles[index];
    assert(Math.hypot(moved.x - (h.x + DX), moved.y - (h.y + DY)) < 1.5, `handle ${index} is at ${JSON.stringify(moved)}, expected ${h.x + DX}, ${h.y + DY}`);
    rest.handles.forEach((p, i) => {
      if (i !== index) assert(Math.hypot(p.x - dragged.handles[i].x, p.y - dragged.handles[i].y) < 1e-6, `handle ${i} moved too`);
    });
    assert(Math.abs(dragged.sum - rest.sum) > 1e-3, `shapeChecksum() did not change (${rest.sum} → ${dragged.sum})`);
    dragged.image = await shot('2d-dragged');
    const diff = pixelDiff(rest.image, dragged.image);
    assert(diff > 1000, `only ${diff} pixels changed`);
  });

  await check('2d: switching the method recomputes the shape for the same dragged cage', async () => {
    const sums = { somigliana: dragged.sum };
    for (const method of ['green', 'mvc']) {
      await page.selectOption('#method', method);
      await page.waitForFunction((m) => window.__somigliana.method === m, method, { timeout: 10_000 });
      await settle();
      sums[method] = await checksum();
      const now = await handles();
      assert(JSON.stringify(now) === JSON.stringify(dragged.handles), `the cage changed when switching to ${method}`);
    }
    assert(Math.abs(sums.green - sums.somigliana) > 1e-3, `green gives the somigliana shape (${sums.green})`);
    assert(Math.abs(sums.mvc - sums.somigliana) > 1e-3, `mvc gives the somigliana shape (${sums.mvc})`);
    assert(Math.abs(sums.mvc - sums.green) > 1e-3, `mvc gives the green shape (${sums.mvc})`);
    const diff = pixelDiff(dragged.image, await shot('2d-dragged-mvc'));
    assert(diff > 100, `only ${diff} pixels differ between somigliana and mvc`);
    await page.selectOption('#method', 'somigliana');
    await page.waitForFunction(() => window.__somigliana.method === 'somigliana');
    const back = await checksum();
    assert(Math.abs(back - dragged.sum) < 1e-6, `somigliana again gives ${back}, first ${dragged.sum}`);
  });

  await check('2d: ν, blend and σ/bulging apply live; reset restores the rest cage', async () => {
    let last = await checksum();
    for (const [id, value] of [['#nu', '0'], ['#blend', '1'], ['#sigma', '2'], ['#bulging', 'solid-angle']]) {
      if (id === '#bulging') await page.selectOption(id, value);
      else await page.locator(id).fill(value);
      const now = await checksum();
      assert(Math.abs(now - last) > 1e-4, `setting ${id} to ${value} did not change the shape (${now})`);
      last = now;
    }
    await page.screenshot({ path: join(shots, '2d-page-controls.png') });
    await page.click('#reset');
    await settle();
    const sum = await checksum();
    assert(Math.abs(sum - rest.sum) < 1e-3, `after reset shapeChecksum() is ${sum}, at rest ${rest.sum}`);
    assert(JSON.stringify(await handles()) === JSON.stringify(rest.handles), 'after reset the cage is not the rest cage');
  });

  await check('2d: no console errors, page errors or error panel during the whole run', async () => {
    assert(errors.length === 0, errors.join('\n'));
    assert(await page.locator('#error').isHidden(), `the error panel shows: ${await page.locator('#error').textContent()}`);
  });
  await page.close();
}

// ---------------------------------------------------------------------------------------------

async function main() {
  mkdirSync(shots, { recursive: true });
  let vite = null;
  let browser = null;
  const stopAll = async () => {
    const b = browser;
    browser = null;
    await b?.close().catch(() => {});
    const v = vite;
    vite = null;
    if (v) await stopVite(v);
  };
  const onSignal = (sig) => {
    stopAll().finally(() => process.exit(sig === 'SIGINT' ? 130 : 143));
  };
  process.once('SIGINT', onSignal);
  process.once('SIGTERM', onSignal);
  try {
    await check('vite serves the demo pages', async () => {
      vite = await startVite();
    });
    if (vite) {
      await check('chromium starts headless', async () => {
        browser = await chromium.launch({
          executablePath: ensureBrowser(),
          headless: true,
          args: CHROMIUM_ARGS,
        });
      });
    }
    if (vite && browser) {
      await testPage2d(browser, vite.url);
      // Further page suites: each tests/browser/suites/*.mjs exports a default
      // async (browser, baseUrl, kit) => void that reports through kit.check.
      const dir = join(root, 'tests', 'browser', 'suites');
      const kit = { check, assert, sleep, shots, root, decodePng, colourStats, pixelDiff, twoFrames, CANVAS_ONLY };
      const files = existsSync(dir) ? readdirSync(dir).filter((f) => f.endsWith('.mjs')).sort() : [];
      for (const f of files) {
        const suite = await import(pathToFileURL(join(dir, f)).href);
        await check(`${f}: suite loads and runs`, async () => {
          await suite.default(browser, vite.url, kit);
        });
      }
    }
  } finally {
    const viteLog = vite?.output();
    await stopAll();
    if (viteLog) writeFileSync(join(shots, 'vite.log'), viteLog);
  }
  const passed = results.filter(Boolean).length;
  const failed = results.length - passed;
  log(`${passed} passed, ${failed} failed`);
  process.exitCode = failed > 0 ? 1 : 0;
}

main().catch((e) => {
  log(`FAILED  the browser test crashed: ${e?.stack ?? e}`);
  log(`${results.filter(Boolean).length} passed, ${results.filter((r) => !r).length + 1} failed`);
  process.exitCode = 1;
});
