// The 2D teaching tool (web/demo/teach.html): drawing a cage by clicks, dragging
// a vertex (all three panels change), the heat map of a chosen vertex, the explanation panel's
// seven steps, the flagging of a self-intersecting or clockwise cage, sliders, edits, exports,
// and a clean console throughout. One serial story on one page: each test starts from the state
// the previous one left.
import { test } from '@playwright/test';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { assert, baseUrl, colourStats, decodePng, pixelDiff, shots, twoFrames, watchErrors } from './kit.mjs';

test.describe.configure({ mode: 'serial' });

const METHODS = ['mvc', 'green', 'somigliana'];

/** @type {import('@playwright/test').Page} */
let page;
const errors = [];
test.beforeAll(async ({ browser }) => {
  page = await browser.newPage({ viewport: { width: 1500, height: 1000 }, deviceScaleFactor: 1, acceptDownloads: true });
  watchErrors(page, errors);
});
test.afterAll(async () => {
  await page?.close();
});
const T = (fn, arg) => page.evaluate(fn, arg);
const settle = async () => {
  await page.evaluate(twoFrames);
  await page.evaluate(twoFrames);
};
const shot = async (method, name) => decodePng(await page.locator(`#panel-${method}`).screenshot({ path: join(shots, `${name}.png`) }));
const sums = () => T((ms) => Object.fromEntries(ms.map((m) => [m, window.__teach.checksum(m)])), METHODS);
const toClient = (m, x, y) => T(([m, x, y]) => window.__teach.worldToClient(m, x, y), [m, x, y]);
const clickWorld = async (m, x, y, opts) => {
  const p = await toClient(m, x, y);
  await page.mouse.click(p.x, p.y, opts);
  await settle();
};
const drawCage = async (m, pts) => {
  await page.click('#mode-draw');
  for (const [x, y] of pts) await clickWorld(m, x, y);
  await clickWorld(m, pts[0][0], pts[0][1]);
};

test('teach: the page loads, draws three panels and sets __teach.ready with no console errors', async () => {
  await page.goto(new URL('teach.html', baseUrl()).href, { waitUntil: 'load' });
  await page.waitForFunction(() => window.__teach?.ready === true, null, { timeout: 30_000 });
  await settle();
  assert((await page.title()) === 'Somigliana — 2D teaching tool', `title is '${await page.title()}'`);
  assert((await page.getAttribute('#editor-link', 'href')) === 'index.html', 'no link back to the editor');
  assert(errors.length === 0, errors.join('\n'));
  assert(await page.locator('#error').isHidden(), `error panel: ${await page.locator('#error').textContent()}`);
  const s = await sums();
  for (const m of METHODS) assert(Number.isFinite(s[m]), `${m} checksum is ${s[m]}`);
  await page.screenshot({ path: join(shots, 'teach-page.png') });
  for (const m of METHODS) {
    const img = await shot(m, `teach-rest-${m}`);
    const { distinct, dominant } = colourStats(img);
    assert(distinct >= 32 && dominant < 0.85, `${m} panel looks blank (${distinct} colours, dominant ${dominant})`);
  }
  const r = await T(() => window.__teach.readouts());
  for (const m of METHODS) {
    assert(r[m].pou < 1e-6, `${m} partition-of-unity error ${r[m].pou}`);
    assert(r[m].repro < 1e-6, `${m} reproduction error ${r[m].repro}`);
  }
});

test('teach: drawing a cage by clicks (clicking the first vertex closes it)', async () => {
  const pts = [
    [-1, -0.9],
    [1.1, -0.8],
    [0.9, 1],
    [-0.2, 1.2],
    [-1.1, 0.4],
  ];
  await page.click('#mode-draw');
  assert((await T(() => window.__teach.mode)) === 'draw', 'not in draw mode');
  for (const [x, y] of pts) await clickWorld('somigliana', x, y);
  await page.screenshot({ path: join(shots, 'teach-drawing.png') });
  assert((await T(() => window.__teach.mode)) === 'draw', 'the cage closed early');
  await clickWorld('somigliana', pts[0][0], pts[0][1]);
  const h = await T(() => ({ mode: window.__teach.mode, n: window.__teach.vertexCount, v: window.__teach.validation }));
  assert(h.mode === 'deform', `mode is ${h.mode} after closing`);
  assert(h.n === 5, `${h.n} vertices`);
  assert(h.v.ok && !h.v.reoriented, JSON.stringify(h.v));
  const s = await sums();
  for (const m of METHODS) assert(Number.isFinite(s[m]), `${m} checksum ${s[m]}`);
});

let before = null;
test('teach: dragging a vertex changes all three panels', async () => {
  await page.selectOption('#preset', 'star');
  await settle();
  before = { sums: await sums(), imgs: {} };
  for (const m of METHODS) before.imgs[m] = await shot(m, `teach-star-${m}`);
  const h = (await T(() => window.__teach.screen('mvc')))[0];
  await page.mouse.move(h.x, h.y);
  await page.mouse.down();
  await page.mouse.move(h.x + 30, h.y - 20, { steps: 4 });
  await page.mouse.move(h.x + 60, h.y - 40, { steps: 4 });
  await page.mouse.up();
  await settle();
  const after = await sums();
  const moved = (await T(() => window.__teach.screen('somigliana')))[0];
  const orig = (await T(() => window.__teach.worldToClient('somigliana', 0, 1.15)));
  assert(Math.hypot(moved.x - orig.x - 60, moved.y - orig.y + 40) < 2, `vertex 0 is at ${JSON.stringify(moved)} on the Somigliana panel`);
  for (const m of METHODS) {
    assert(Math.abs(after[m] - before.sums[m]) > 1e-3, `${m} checksum did not change (${before.sums[m]} → ${after[m]})`);
    const diff = pixelDiff(before.imgs[m], await shot(m, `teach-dragged-${m}`));
    assert(diff > 800, `${m}: only ${diff} pixels changed`);
  }
  assert(Math.abs(after.mvc - after.green) > 1e-3 && Math.abs(after.green - after.somigliana) > 1e-3, 'two methods give the same shape');
  const err = await T(() => window.__teach.stepCheck());
  assert(err < 1e-6, `the page's step 7 differs from the library by ${err}`);
});

test('teach: the heat map appears for a chosen vertex (MVC, Green) and the matrix field for Somigliana', async () => {
  const imgs = {};
  for (const m of METHODS) imgs[m] = await shot(m, `teach-before-field-${m}`);
  await page.check('#show-field');
  const h = (await T(() => window.__teach.screen('green')))[2];
  await page.mouse.click(h.x, h.y);
  await settle();
  const pick = await T(() => window.__teach.pick);
  assert(pick.kind === 'vertex' && pick.index === 2, `pick is ${JSON.stringify(pick)}`);
  for (const m of ['mvc', 'green']) {
    const st = await T((m) => window.__teach.heat(m), m);
    assert(st && st.index === 2 && st.max > 0.3 && st.max <= 1 + 1e-6, `${m} heat ${JSON.stringify(st)}`);
  }
  // Negative values are highlighted: find a vertex whose MVC or Green coordinate dips below 0
  // on this (non-convex) cage, show it, and look for the violet of negative values.
  const n = await T(() => window.__teach.vertexCount);
  let found = null;
  for (let i = 0; i < n && !found; i++) {
    await page.selectOption('#pick', `v${i}`);
    for (const m of ['mvc', 'green']) {
      const st = await T((m) => window.__teach.heat(m), m);
      if (!found && st.negative > 0) found = { m, i, st };
    }
  }
  assert(found, 'no vertex has a negative MVC or Green coordinate on the star');
  await page.selectOption('#pick', `v${found.i}`);
  await settle();
  const img = await shot(found.m, `teach-negative-${found.m}`);
  let violet = 0;
  for (let k = 0; k < img.data.length; k += img.channels) {
    const [r, g, b] = [img.data[k], img.data[k + 1], img.data[k + 2]];
    if (b > r + 25 && r > g + 25 && b > 150) violet++;
  }
  assert(violet > 20, `negative values of ${found.m} vertex ${found.i} (${found.st.negative} points) show only ${violet} violet pixels`);
  await page.selectOption('#pick', 'v2');
  await settle();
  for (const m of METHODS) {
    const diff = pixelDiff(imgs[m], await shot(m, `teach-field-${m}`));
    assert(diff > 2000, `${m}: the field changed only ${diff} pixels`);
  }
  // An edge: Green's ψ and Somigliana's K n⁰.
  await page.selectOption('#pick', 'e2');
  await settle();
  const e = await T(() => window.__teach.heat('green'));
  assert(e && e.kind === 'edge' && e.index === 2, `edge heat ${JSON.stringify(e)}`);
  await shot('somigliana', 'teach-field-edge-somigliana');
  await page.selectOption('#pick', 'v2');
});

test('teach: the explanation panel steps through all seven stages with formulas and numbers', async () => {
  await page.uncheck('#show-field');
  await page.check('#show-tractions');
  await page.fill('#blend', '0.5');
  await settle();
  const count = await T(() => window.__teach.stepCount);
  assert(count === 7, `${count} steps`);
  let last = null;
  const titles = new Set();
  for (let i = 0; i < count; i++) {
    if (i > 0) await page.click('#step-next');
    await settle();
    assert((await T(() => window.__teach.step)) === i, `step is ${await T(() => window.__teach.step)}, expected ${i}`);
    const title = await page.locator('#step-title').textContent();
    titles.add(title);
    assert((await page.locator('#step-formula .katex').count()) > 0, `step ${i}: no KaTeX formula`);
    const numbers = await page.locator('#step-numbers').textContent();
    assert(/\d\.\d/.test(numbers ?? ''), `step ${i}: no numbers (${numbers})`);
    const img = await shot('somigliana', `teach-step-${i + 1}`);
    if (last) assert(pixelDiff(last, img) > 100, `step ${i + 1} highlights nothing new on the canvas`);
    last = img;
  }
  assert(titles.size === count, `titles: ${[...titles].join(' | ')}`);
  await page.locator('#explain').screenshot({ path: join(shots, 'teach-explain-7.png') });
  assert(await page.locator('#step-next').isDisabled(), 'next is enabled at the last step');
  const err = await T(() => window.__teach.stepCheck());
  assert(err < 1e-6, `with β = 0.5 the page's step 7 differs from the library by ${err}`);
  await page.click('#step-buttons button[data-step="0"]');
  assert((await T(() => window.__teach.step)) === 0, 'step button 1 does not go back');
});

test('teach: ν, blend, bulging and σ change the Somigliana panel only', async () => {
  let last = await sums();
  for (const [id, value] of [['#nu', '0.1'], ['#blend', '1'], ['#sigma', '2'], ['#bulging', 'solid-angle']]) {
    if (id === '#bulging') await page.selectOption(id, value);
    else await page.fill(id, value);
    await settle();
    const now = await sums();
    assert(Math.abs(now.somigliana - last.somigliana) > 1e-5, `${id} = ${value} did not change Somigliana`);
    assert(now.mvc === last.mvc && now.green === last.green, `${id} changed MVC or Green`);
    last = now;
  }
  await page.screenshot({ path: join(shots, 'teach-params.png') });
});

test('teach: a self-intersecting cage is flagged (visible panel, red edges), without console errors', async () => {
  await page.click('#mode-draw');
  for (const [x, y] of [
    [-1, -1],
    [1, 1],
    [1, -1],
    [-1, 1],
  ])
    await clickWorld('mvc', x, y);
  await page.locator('#panel-mvc').screenshot({ path: join(shots, 'teach-drawing-crossing.png') });
  await clickWorld('mvc', -1, -1);
  const v = await T(() => window.__teach.validation);
  assert(!v.ok && v.code === 'self-intersection', JSON.stringify(v));
  assert(v.crossings.length > 0, 'no crossing edges found to highlight');
  const text = await page.locator('#validation').textContent();
  assert(/self-intersection/.test(text ?? ''), `validation panel reads '${text}'`);
  assert(await page.locator('#validation').evaluate((el) => el.classList.contains('bad')), 'the validation panel is not marked bad');
  await page.screenshot({ path: join(shots, 'teach-self-intersection.png') });
  assert(errors.length === 0, errors.join('\n'));
});

test('teach: a clockwise cage is reoriented and the page says so; edit mode fixes a cage live', async () => {
  await drawCage('green', [
    [-1, -1],
    [-1, 1],
    [1, 1],
    [1, -1],
  ]);
  const v = await T(() => window.__teach.validation);
  assert(v.ok && v.reoriented, JSON.stringify(v));
  assert(/clockwise/.test((await page.locator('#validation').textContent()) ?? ''), 'the orientation fix is not said');
  // Edit the rest cage: drag a vertex across the opposite edge → invalid; back → valid.
  await page.click('#mode-edit');
  const h = (await T(() => window.__teach.screen('mvc')))[0];
  const far = await toClient('mvc', 1.4, 0.6);
  await page.mouse.move(h.x, h.y);
  await page.mouse.down();
  await page.mouse.move(far.x, far.y, { steps: 6 });
  await settle();
  const bad = await T(() => window.__teach.validation);
  await page.mouse.move(h.x, h.y, { steps: 6 });
  await page.mouse.up();
  await settle();
  const good = await T(() => window.__teach.validation);
  assert(!bad.ok, `dragging vertex 0 across the cage left it valid: ${JSON.stringify(bad)}`);
  assert(good.ok, `dragging it back left it invalid: ${JSON.stringify(good)}`);
});

test('teach: insert (double-click an edge) and delete (shift-click) vertices', async () => {
  await page.selectOption('#preset', 'square');
  await settle();
  const n0 = await T(() => window.__teach.vertexCount);
  const mid = await toClient('somigliana', -0.5, -1);
  await page.mouse.dblclick(mid.x, mid.y);
  await settle();
  const n1 = await T(() => window.__teach.vertexCount);
  assert(n1 === n0 + 1, `${n0} → ${n1} vertices after a double-click on an edge`);
  const h = (await T(() => window.__teach.screen('somigliana')))[2];
  await page.keyboard.down('Shift');
  await page.mouse.click(h.x, h.y);
  await page.keyboard.up('Shift');
  await settle();
  const n2 = await T(() => window.__teach.vertexCount);
  assert(n2 === n1 - 1, `${n1} → ${n2} vertices after shift-click`);
  const s = await sums();
  for (const m of METHODS) assert(Number.isFinite(s[m]), `${m} checksum ${s[m]}`);
});

test('teach: content (grid, glyph, character preset) and overlays draw', async () => {
  await page.selectOption('#preset', 'person');
  await page.check('#show-normals');
  for (const c of ['grid', 'glyph', 'picture']) {
    await page.selectOption('#content', c);
    await settle();
    const img = await shot('somigliana', `teach-content-${c}`);
    const { distinct } = colourStats(img);
    assert(distinct >= 16, `${c}: ${distinct} colours`);
  }
  const n = await T(() => window.__teach.vertexCount);
  assert(n >= 15, `the character preset has ${n} vertices`);
  await page.selectOption('#content', 'glyph');
  await page.selectOption('#preset', 'l-shape');
  await settle();
  const h = (await T(() => window.__teach.screen('somigliana')))[2];
  await page.mouse.move(h.x, h.y);
  await page.mouse.down();
  await page.mouse.move(h.x + 40, h.y - 60, { steps: 5 });
  await page.mouse.up();
  await settle();
  await page.screenshot({ path: join(shots, 'teach-glyph-l.png') });
});

test('teach: export PNG and SVG', async () => {
  const [png] = await Promise.all([page.waitForEvent('download'), page.click('#export-png')]);
  assert(png.suggestedFilename() === 'somigliana-2d.png', png.suggestedFilename());
  const pngPath = join(shots, 'teach-export.png');
  await png.saveAs(pngPath);
  const img = decodePng(readFileSync(pngPath));
  assert(img.width > 1200 && img.height > 300, `exported PNG is ${img.width}×${img.height}`);
  const [svg] = await Promise.all([page.waitForEvent('download'), page.click('#export-svg')]);
  const svgPath = join(shots, 'teach-export.svg');
  await svg.saveAs(svgPath);
  const text = readFileSync(svgPath, 'utf8');
  assert(text.startsWith('<?xml') && text.includes('<svg') && text.trim().endsWith('</svg>'), 'not an SVG document');
  assert((text.match(/<path /g) ?? []).length > 20, 'the SVG has few paths');
  assert(text.includes('Somigliana') && text.includes('Green'), 'the SVG lacks the panel titles');
  // The user's own picture: load the exported PNG as the texture.
  const before = await shot('mvc', 'teach-before-user-image');
  await page.setInputFiles('#image', pngPath);
  await page.waitForFunction(() => window.__teach.textureId.startsWith('user'), null, { timeout: 10_000 });
  await settle();
  const diff = pixelDiff(before, await shot('mvc', 'teach-user-image'));
  assert(diff > 1000, `the user's image changed only ${diff} pixels`);
});

test('teach: no console errors, page errors or error panel during the whole run', async () => {
  assert(errors.length === 0, errors.join('\n'));
  assert(await page.locator('#error').isHidden(), `error panel: ${await page.locator('#error').textContent()}`);
});
