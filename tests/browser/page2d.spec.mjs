// The minimal 2D page (web/demo/2d.html): it loads cleanly, draws, deforms when a cage handle is
// dragged, and reacts to its controls. One serial story on one page: each test starts from the
// state the previous one left.
import { test } from '@playwright/test';
import { join } from 'node:path';
import { CANVAS_ONLY, assert, baseUrl, colourStats, decodePng, pixelDiff, shots, twoFrames, watchErrors } from './kit.mjs';

test.describe.configure({ mode: 'serial' });

/** @type {import('@playwright/test').Page} */
let page;
const errors = [];
const hooks = (fn, arg) => page.evaluate(fn, arg);
const checksum = () => hooks(() => window.__somigliana.shapeChecksum());
const handles = () => hooks(() => window.__somigliana.cageScreen());
const canvas = () => page.locator('#view');
const shot = async (name) => decodePng(await canvas().screenshot({ ...CANVAS_ONLY, path: join(shots, `${name}.png`) }));
const settle = () => page.evaluate(twoFrames);

let rest = { sum: NaN, handles: [], image: null };
let dragged = { sum: NaN, handles: [], image: null };

test.beforeAll(async ({ browser }) => {
  page = await browser.newPage({ viewport: { width: 1200, height: 800 }, deviceScaleFactor: 1 });
  watchErrors(page, errors);
});
test.afterAll(async () => {
  await page?.close();
});

test('2d: the page loads, draws and sets __somigliana.ready with no console or page errors', async () => {
  await page.goto(new URL('2d.html', baseUrl()).href, { waitUntil: 'load' });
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

test('2d: the canvas is not blank', async () => {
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

test('2d: dragging a cage handle moves it and deforms the shape', async () => {
  const box = await canvas().boundingBox();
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

test('2d: switching the method recomputes the shape for the same dragged cage', async () => {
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

test('2d: ν, blend and σ/bulging apply live; reset restores the rest cage', async () => {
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

test('2d: no console errors, page errors or error panel during the whole run', async () => {
  assert(errors.length === 0, errors.join('\n'));
  assert(await page.locator('#error').isHidden(), `the error panel shows: ${await page.locator('#error').textContent()}`);
});
