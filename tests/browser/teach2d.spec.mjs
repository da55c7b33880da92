// The 2D teaching tool (web/demo/teach.html): the first screen, drawing a cage by clicks,
// dragging a vertex (all three panels change), the heat map of a chosen vertex with its colour
// bar, the explanation panel's seven steps (formulas that fit, a glossary that highlights, the
// engine's own numbers), step 4's labels, the overlays' legend, undo/redo, the right-click menu,
// autosave and share links, the flagging of a self-intersecting or clockwise cage, sliders,
// edits, exports, your own picture (an undo step, kept over a reload, not in a link), a
// phone-sized and a small window, a non-image file, and a clean console throughout. One serial
// story on one page: each test starts from the state the previous one left (the phone,
// share-link and non-image checks open pages of their own).
import { test } from '@playwright/test';
import { readFileSync } from 'node:fs';
import pngjs from 'pngjs';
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
/** Drags the Somigliana panel's vertex `i` by (dx, dy) pixels. */
const dragVertex = async (i, dx, dy, m = 'somigliana') => {
  const h = (await T((m) => window.__teach.screen(m), m))[i];
  await page.mouse.move(h.x, h.y);
  await page.mouse.down();
  await page.mouse.move(h.x + dx / 2, h.y + dy / 2, { steps: 3 });
  await page.mouse.move(h.x + dx, h.y + dy, { steps: 3 });
  await page.mouse.up();
  await settle();
};
const close = (a, b, eps = 1e-9) => a.length === b.length && a.every((x, i) => Math.abs(x - b[i]) <= eps);
/** No horizontal scrolling: nothing is wider than the window. */
const overflow = (p) => p.evaluate(() => ({ scroll: document.scrollingElement.scrollWidth, inner: window.innerWidth }));
const openTeach = async (p, url = new URL('teach.html', baseUrl()).href) => {
  await p.goto(url, { waitUntil: 'load' });
  await p.waitForFunction(() => window.__teach?.ready === true, null, { timeout: 30_000 });
  await p.evaluate(twoFrames);
};
const deg = (a) => (a * 180) / Math.PI;
/** `text` (as the page prints a number) against `value`: within its last printed digit. */
function matches(text, value) {
  const t = Number.parseFloat(text);
  if (!Number.isFinite(t)) return false;
  if (/e/i.test(text)) return Math.abs(t - value) <= 0.01 * Math.abs(value);
  const decimals = (/\.(\d+)/.exec(text)?.[1].length ?? 0);
  return Math.abs(t - value) <= 0.51 * 10 ** -decimals + 1e-12;
}
/** Every engine number shown in the current step's table, checked against a fresh pose2D call. */
async function checkShownAgainstEngine(step) {
  const shown = await page.$$eval('#step-numbers [data-q]', (els) => els.map((e) => ({ q: e.dataset.q, k: e.dataset.k === undefined ? -1 : Number(e.dataset.k), text: e.textContent })));
  const e = await T(() => {
    const p = window.__teach.enginePose();
    return p && Object.fromEntries(Object.entries(p).map(([k, v]) => [k, typeof v === 'number' ? v : Array.from(v)]));
  });
  assert(e, 'the wasm API gave no pose');
  assert(shown.length > 0, `step ${step + 1} shows no engine numbers`);
  for (const { q, k, text } of shown) {
    let ok;
    if (q === 'angle') ok = matches(text, deg(e.angle));
    else if (['edgeLocal', 'edgeAngle', 'vertexLocal', 'vertexAngle'].includes(q)) ok = matches(text, deg(e[q][k]));
    else if (q === 'translation' || q === 'netForce') {
      const [x, y] = text.replace(/[()]/g, '').split(',');
      ok = matches(x, e[q][0]) && matches(y, e[q][1]);
    } else if (q === 'bulgeFactor') ok = matches(text, e.eta[k] / e.lambda[k]);
    else if (k >= 0) ok = matches(text, e[q][k]);
    else ok = matches(text, e[q]);
    assert(ok, `step ${step + 1}: ${q}${k >= 0 ? `[${k}]` : ''} shows '${text}', the wasm API returns ${JSON.stringify(k >= 0 ? e[q]?.[k] : e[q])}`);
  }
  return shown.length;
}

const drawCage = async (m, pts) => {
  await page.click('#mode-draw');
  for (const [x, y] of pts) await clickWorld(m, x, y);
  await clickWorld(m, pts[0][0], pts[0][1]);
};

test('teach: the page loads, draws three panels and sets __teach.ready with no console errors', async () => {
  await openTeach(page);
  await settle();
  assert((await page.title()) === 'Somigliana — 2D teaching tool', `title is '${await page.title()}'`);
  // The first screen: what a cage and a coordinate function are, why elasticity, a first drag.
  assert(await page.locator('#intro').isVisible(), 'no first screen on the first visit');
  const intro = (await page.locator('#intro').textContent()) ?? '';
  for (const w of ['cage', 'coordinate function', 'MVC', 'Green', 'Somigliana', 'elastic', 'drag']) assert(intro.includes(w), `the first screen does not mention '${w}'`);
  await page.screenshot({ path: join(shots, 'teach-intro.png') });
  await page.click('#intro-close');
  assert(await page.locator('#intro').isHidden(), 'the first screen did not close');
  await page.click('#intro-open');
  assert(await page.locator('#intro').isVisible(), 'the intro button does not bring the first screen back');
  await page.keyboard.press('Escape');
  assert(await page.locator('#intro').isHidden(), 'Esc does not close the first screen');
  // Its "show me" pulls a corner (one undoable edit) so that the three panels differ.
  const rest = await T(() => window.__teach.deformed);
  const s0 = await sums();
  await page.click('#intro-open');
  await page.click('#intro-demo');
  await settle();
  assert(await page.locator('#intro').isHidden(), '“show me” left the first screen open');
  const s1 = await sums();
  assert(!close(await T(() => window.__teach.deformed), rest) && METHODS.every((m) => Math.abs(s1[m] - s0[m]) > 1e-3), '“show me” did not deform the cage');
  await page.keyboard.press('Control+z');
  await settle();
  assert(close(await T(() => window.__teach.deformed), rest), 'the demonstration is not undone by Ctrl+Z');
  const help = (await page.locator('#help').textContent()) ?? '';
  for (const w of ['drag', 'click', 'double-click', 'Shift-click', 'right-click', 'Esc', 'Ctrl+Z', 'Ctrl+Y']) assert(help.includes(w), `the help does not list '${w}'`);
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
});

test('teach: undo and redo every edit (drag, ν, preset) with the buttons, Ctrl+Z, Ctrl+Shift+Z and Ctrl+Y', async () => {
  const s0 = await T(() => ({ d: window.__teach.deformed, depth: window.__teach.undoDepth }));
  await dragVertex(3, 25, 30);
  const s1 = await T(() => ({ d: window.__teach.deformed, depth: window.__teach.undoDepth }));
  assert(s1.depth === s0.depth + 1 && !close(s0.d, s1.d), `the drag made ${s1.depth - s0.depth} undo steps`);
  await page.keyboard.press('Control+z');
  await settle();
  assert(close(await T(() => window.__teach.deformed), s0.d), 'Ctrl+Z did not undo the drag');
  await page.keyboard.press('Control+Shift+Z');
  await settle();
  assert(close(await T(() => window.__teach.deformed), s1.d), 'Ctrl+Shift+Z did not redo the drag');
  await page.keyboard.press('Control+z');
  await page.keyboard.press('Control+y');
  await settle();
  assert(close(await T(() => window.__teach.deformed), s1.d), 'Ctrl+Y did not redo the drag');
  // A parameter: ν, then undo with the button; the slider shows the old value again.
  const sum = (await sums()).somigliana;
  await page.fill('#nu', '0.2');
  await settle();
  assert((await T(() => window.__teach.params.nu)) === 0.2, 'ν did not change');
  await page.click('#undo');
  await settle();
  assert((await T(() => window.__teach.params.nu)) === 0.3 && (await page.inputValue('#nu')) === '0.3', 'undo did not restore ν');
  assert(Math.abs((await sums()).somigliana - sum) < 1e-9, 'undo of ν left another deformation');
  await page.click('#redo');
  await settle();
  assert((await T(() => window.__teach.params.nu)) === 0.2, 'redo did not bring ν back');
  await page.click('#undo');
  // A preset change is undone back to the dragged star.
  await page.selectOption('#preset', 'square');
  await settle();
  assert((await T(() => window.__teach.vertexCount)) === 8, 'the square preset has no 8 vertices');
  await page.keyboard.press('Control+z');
  await settle();
  const back = await T(() => ({ n: window.__teach.vertexCount, d: window.__teach.deformed, mode: window.__teach.mode }));
  assert(back.n === s1.d.length / 2 && close(back.d, s1.d) && back.mode === 'deform', `undo of the preset gave ${JSON.stringify(back)}`);
});

test('teach: the heat map appears for a chosen vertex (MVC, Green) and the matrix field for Somigliana', async () => {
  const imgs = {};
  for (const m of METHODS) imgs[m] = await shot(m, `teach-before-field-${m}`);
  // Picking a vertex turns its field on.
  assert(!(await page.isChecked('#show-field')), 'the field is on before any pick');
  const h = (await T(() => window.__teach.screen('green')))[2];
  await page.mouse.click(h.x, h.y);
  await settle();
  assert(await page.isChecked('#show-field'), 'picking a vertex did not turn its field on');
  const pick = await T(() => window.__teach.pick);
  assert(pick.kind === 'vertex' && pick.index === 2, `pick is ${JSON.stringify(pick)}`);
  for (const m of ['mvc', 'green']) {
    const st = await T((m) => window.__teach.heat(m), m);
    assert(st && st.index === 2 && st.max > 0.3 && st.max <= 1 + 1e-6, `${m} heat ${JSON.stringify(st)}`);
    // The colour bar gives the heat map's range, and is drawn (a column of many colours at the right).
    const bar = await T((m) => window.__teach.colourBar(m), m);
    assert(bar && Math.abs(bar.min - st.min) < 1e-12 && Math.abs(bar.max - st.max) < 1e-12, `${m} colour bar ${JSON.stringify(bar)} for the heat ${JSON.stringify(st)}`);
    const img = await shot(m, `teach-colour-bar-${m}`);
    const column = new Set();
    const x = img.width - 20;
    for (let y = 70; y < img.height - 50; y += 2) {
      const k = (y * img.width + x) * img.channels;
      column.add((img.data[k] << 16) | (img.data[k + 1] << 8) | img.data[k + 2]);
    }
    assert(column.size >= 12, `${m}: the colour bar column has ${column.size} colours`);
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
  await page.fill('#sigma', '1.5');
  await settle();
  const titles = new Set();
  let checked = 0;
  for (let i = 0; i < count; i++) {
    if (i > 0) await page.click('#step-next');
    await settle();
    assert((await T(() => window.__teach.step)) === i, `step is ${await T(() => window.__teach.step)}, expected ${i}`);
    const title = await page.locator('#step-title').textContent();
    titles.add(title);
    assert((await page.locator('#step-formula .katex').count()) > 0, `step ${i}: no KaTeX formula`);
    const numbers = await page.locator('#step-numbers').textContent();
    assert(/\d\.\d/.test(numbers ?? ''), `step ${i}: no numbers (${numbers})`);
    // The numbers are the engine's: what the wasm API (pose2D) returns for this cage.
    if (i < 6) checked += await checkShownAgainstEngine(i);
    const img = await shot('somigliana', `teach-step-${i + 1}`);
    if (last) assert(pixelDiff(last, img) > 100, `step ${i + 1} highlights nothing new on the canvas`);
    last = img;
  }
  assert(checked >= 40, `only ${checked} engine numbers were compared`);
  assert(titles.size === count, `titles: ${[...titles].join(' | ')}`);
  await page.locator('#explain').screenshot({ path: join(shots, 'teach-explain-7.png') });
  assert(await page.locator('#step-next').isDisabled(), 'next is enabled at the last step');
  // The page's pose is the engine's, number for number.
  const same = await T(() => {
    const a = window.__teach.pose().engine;
    const b = window.__teach.enginePose();
    return Object.keys(b).every((k) => (typeof b[k] === 'number' ? a[k] === b[k] : Array.from(a[k]).every((x, i) => x === b[k][i])));
  });
  assert(same, 'the explanation’s pose differs from a fresh call of the wasm API');
  const probe = await page.locator('#step-numbers').textContent();
  assert(/x̃ \(the library’s deformation\)/.test(probe ?? ''), `step 7 does not show the library’s x̃: ${probe}`);
  await page.fill('#sigma', '0');
  await page.click('#step-buttons button[data-step="0"]');
  assert((await T(() => window.__teach.step)) === 0, 'step button 1 does not go back');
});

test('teach: every symbol is defined under its formula, and hovering one highlights it on the drawing', async () => {
  const need = { 0: ['Σ', 'D', 's, R, t', 'v⁰ᵢ', 'var(V⁰)'], 1: ['R̂ₖ', 'β', 'cay'], 3: ['λₖ', 'ηₖ', 'Sₖ', 'Sʳ'], 4: ['mₖ', 'tₖ', 'c_d'], 5: ['A⁰ₖ', 'B'], 6: ['Tᵢ', 'qᵢ', 'Wᵢ', 'Qᵢ', 'Kₖ', 'M(x)', 'c₁'] };
  for (let i = 0; i < 7; i++) {
    await page.click(`#step-buttons button[data-step="${i}"]`);
    await settle();
    const syms = await page.$$eval('#step-glossary li .sym', (els) => els.map((e) => e.textContent));
    assert(syms.length >= 3, `step ${i + 1} defines ${syms.length} symbols`);
    for (const w of need[i] ?? []) assert(syms.some((s) => s.includes(w)), `step ${i + 1} does not define ${w} (it defines ${syms.join(' | ')})`);
    const entries = page.locator('#step-glossary li[data-show]');
    assert((await entries.count()) > 0, `step ${i + 1}: no glossary entry highlights anything`);
    await page.mouse.move(5, 5);
    await settle();
    const plain = await shot('somigliana', `teach-glossary-${i + 1}-plain`);
    const first = entries.first();
    const key = await first.getAttribute('data-show');
    await first.hover();
    await settle();
    assert((await T(() => window.__teach.highlight)) === key, `hovering '${key}' highlights ${await T(() => window.__teach.highlight)}`);
    const lit = await shot('somigliana', `teach-glossary-${i + 1}-${key}`);
    let yellow = 0;
    for (let k = 0; k < lit.data.length; k += 4) if (lit.data[k] > 220 && lit.data[k + 1] > 180 && lit.data[k + 2] < 90) yellow++;
    assert(pixelDiff(plain, lit) > 150 && yellow > 60, `step ${i + 1}: hovering '${key}' changed ${pixelDiff(plain, lit)} pixels, ${yellow} yellow`);
    await page.mouse.move(5, 5);
    await settle();
    assert((await T(() => window.__teach.highlight)) === null, 'the highlight stays after the pointer leaves');
  }
  await page.click('#step-buttons button[data-step="0"]');
});

test('teach: at 1280 px every step formula fits; step 4 labels never overlap (star and character)', async () => {
  await page.setViewportSize({ width: 1280, height: 800 });
  await settle();
  for (let i = 0; i < 7; i++) {
    await page.click(`#step-buttons button[data-step="${i}"]`);
    await settle();
    const fit = await page.evaluate(() => {
      const f = document.getElementById('step-formula');
      const blocks = [...f.querySelectorAll('.katex-display')].map((b) => ({ sw: b.scrollWidth, cw: b.clientWidth, right: b.querySelector('.katex').getBoundingClientRect().right }));
      return { sw: f.scrollWidth, cw: f.clientWidth, right: f.getBoundingClientRect().right, blocks };
    });
    assert(fit.blocks.length >= 1 && fit.sw <= fit.cw + 1, `step ${i + 1}: the formula is ${fit.sw} px wide in ${fit.cw} px`);
    for (const b of fit.blocks) assert(b.sw <= b.cw + 1 && b.right <= fit.right + 1, `step ${i + 1}: a formula line overflows (${JSON.stringify(b)})`);
  }
  await page.locator('#explain').screenshot({ path: join(shots, 'teach-explain-1280.png') });
  await page.click('#step-buttons button[data-step="3"]');
  for (const preset of ['star', 'person']) {
    await page.selectOption('#preset', preset);
    await settle();
    if (preset === 'person') await dragVertex(4, 30, -20);
    const { shown, total } = await T(() => window.__teach.labels());
    assert(total === (await T(() => window.__teach.vertexCount)) && shown.length >= Math.min(3, total), `${preset}: ${shown.length} of ${total} labels`);
    const w = await page.locator('#panel-somigliana').boundingBox();
    const handles = (await T(() => window.__teach.screen('somigliana'))).map((q) => ({ x: q.x - w.x, y: q.y - w.y }));
    for (let a = 0; a < shown.length; a++) {
      const A = shown[a];
      assert(A.x >= 0 && A.y >= 0 && A.x + A.width <= w.width && A.y + A.height <= w.height, `${preset}: label of edge ${A.edge} leaves the panel`);
      for (const q of handles) assert(!(q.x > A.x - 5 && q.x < A.x + A.width + 5 && q.y > A.y - 5 && q.y < A.y + A.height + 5), `${preset}: the label of edge ${A.edge} covers a handle`);
      for (let b = a + 1; b < shown.length; b++) {
        const B = shown[b];
        const hit = A.x < B.x + B.width && B.x < A.x + A.width && A.y < B.y + B.height && B.y < A.y + A.height;
        assert(!hit, `${preset}: labels of edges ${A.edge} and ${B.edge} overlap`);
      }
    }
    await shot('somigliana', `teach-labels-${preset}`);
  }
  await page.selectOption('#preset', 'star');
  await page.click('#step-buttons button[data-step="0"]');
  await page.setViewportSize({ width: 1500, height: 1000 });
  await settle();
});

test('teach: normals and tractions have a legend and distinct looks', async () => {
  await page.uncheck('#show-tractions');
  await page.uncheck('#show-normals');
  await settle();
  assert((await T(() => window.__teach.legend('somigliana'))).length === 0, 'a legend without overlays');
  const none = await shot('somigliana', 'teach-legend-none');
  await page.check('#show-normals');
  await page.check('#show-tractions');
  await settle();
  const legend = await T(() => window.__teach.legend('somigliana'));
  const n = legend.find((l) => /normal/.test(l.label));
  const t = legend.find((l) => /traction/.test(l.label));
  assert(n && t, `legend: ${JSON.stringify(legend)}`);
  assert(n.colour !== t.colour && Boolean(n.dash) !== Boolean(t.dash) && n.width !== t.width, `normals and tractions look alike: ${JSON.stringify([n, t])}`);
  assert((await T(() => window.__teach.legend('mvc'))).some((l) => /normal/.test(l.label)), 'the MVC panel has no legend for its normals');
  const both = await shot('somigliana', 'teach-legend');
  // The legend box sits at the lower left.
  const crop = (img) => {
    const out = { width: 170, height: 90, channels: 4, data: new Uint8Array(170 * 90 * 4) };
    for (let y = 0; y < 90; y++) for (let x = 0; x < 170; x++) for (let c = 0; c < 4; c++) out.data[(y * 170 + x) * 4 + c] = img.data[((img.height - 120 + y) * img.width + x) * 4 + c];
    return out;
  };
  assert(pixelDiff(crop(none), crop(both)) > 300, 'no legend drawn at the lower left');
  await page.uncheck('#show-normals');
  await page.uncheck('#show-tractions');
});

test('teach: right-click opens a menu (nothing is deleted without a choice); its delete is undoable', async () => {
  const n0 = await T(() => window.__teach.vertexCount);
  const h = (await T(() => window.__teach.screen('somigliana')))[1];
  await page.mouse.click(h.x, h.y, { button: 'right' });
  await settle();
  assert((await T(() => window.__teach.vertexCount)) === n0, 'right-click deleted a vertex');
  assert(await page.locator('#ctx-menu').isVisible(), 'no menu on right-click');
  assert(/delete vertex 1/.test((await page.locator('#ctx-menu').textContent()) ?? ''), 'the menu does not offer to delete vertex 1');
  await page.keyboard.press('Escape');
  assert(await page.locator('#ctx-menu').isHidden(), 'Esc does not close the menu');
  await page.mouse.click(h.x, h.y, { button: 'right' });
  await page.click('#ctx-menu button[data-action="delete"]');
  await settle();
  assert((await T(() => window.__teach.vertexCount)) === n0 - 1, 'the menu’s delete did not delete');
  await page.keyboard.press('Control+z');
  await settle();
  assert((await T(() => window.__teach.vertexCount)) === n0, 'undo did not bring the vertex back');
  // On an edge: insert.
  const v = await T(() => window.__teach.screen('somigliana'));
  await page.mouse.click((v[0].x + v[1].x) / 2, (v[0].y + v[1].y) / 2, { button: 'right' });
  await page.click('#ctx-menu button[data-action="insert"]');
  await settle();
  assert((await T(() => window.__teach.vertexCount)) === n0 + 1, 'the menu’s insert did not insert');
  await page.keyboard.press('Control+z');
  await settle();
});

test('teach: the state is autosaved (reload) and a share link opens the same cage elsewhere', async () => {
  await dragVertex(0, -20, 25);
  await page.fill('#blend', '0.4');
  await settle();
  const before = await T(() => ({ d: window.__teach.deformed, r: window.__teach.rest, p: window.__teach.params }));
  await page.reload({ waitUntil: 'load' });
  await page.waitForFunction(() => window.__teach?.ready === true, null, { timeout: 30_000 });
  await settle();
  assert(await page.locator('#intro').isHidden(), 'the first screen shows again after a reload');
  const after = await T(() => ({ d: window.__teach.deformed, r: window.__teach.rest, p: window.__teach.params }));
  assert(close(after.d, before.d, 2e-6) && close(after.r, before.r, 2e-6) && after.p.blend === 0.4, `after a reload: ${JSON.stringify(after)}`);
  await page.click('#share');
  const url = await page.inputValue('#share-url');
  assert(/#state=[A-Za-z0-9_-]+$/.test(url), `share link ${url}`);
  const other = await page.context().browser().newPage({ viewport: { width: 1280, height: 800 } });
  const otherErrors = [];
  watchErrors(other, otherErrors, 'shared');
  await openTeach(other, url);
  const shared = await other.evaluate(() => ({ d: window.__teach.deformed, p: window.__teach.params }));
  assert(close(shared.d, before.d, 2e-6) && shared.p.blend === 0.4, `the shared link opened ${JSON.stringify(shared)}`);
  assert(otherErrors.length === 0, otherErrors.join('\n'));
  // A damaged link: a readable message, and the page works with the default cage.
  await other.goto('about:blank');
  await openTeach(other, `${url.split('#')[0]}#state=${url.split('#state=')[1].slice(0, 20)}`);
  const msg = `${await other.locator('#error-title').textContent()}: ${await other.locator('#error-message').textContent()}`;
  assert(/bad-state/.test(msg) && /link/.test(msg), `a damaged link shows '${msg}'`);
  assert((await other.evaluate(() => window.__teach.vertexCount)) === 10 && (await other.evaluate(() => window.__teach.validation.ok)), 'no default cage after a damaged link');
  assert(otherErrors.length === 0, otherErrors.join('\n'));
  await other.close();
  await page.fill('#blend', '0.5');
  await settle();
});

test('teach: a phone (390×844) and a small window (800×600): nothing wider than the screen, one panel at a time on the phone; a non-image file gives a readable message', async ({ browser }) => {
  const phone = await browser.newPage({ viewport: { width: 390, height: 844 }, deviceScaleFactor: 1 });
  const phoneErrors = [];
  watchErrors(phone, phoneErrors, 'phone');
  await openTeach(phone);
  await phone.click('#intro-close');
  await phone.evaluate(twoFrames);
  let o = await overflow(phone);
  assert(o.scroll <= o.inner, `at 390×844 the page is ${o.scroll} px wide`);
  assert(await phone.locator('#panel-tabs').isVisible(), 'no panel tabs on a phone');
  const visible = async () => phone.$$eval('#panels canvas', (cs) => cs.filter((c) => c.offsetParent !== null).map((c) => ({ id: c.id, w: c.clientWidth, h: c.clientHeight })));
  let vis = await visible();
  assert(vis.length === 1 && vis[0].id === 'panel-somigliana' && vis[0].w >= 340, `panels shown: ${JSON.stringify(vis)}`);
  await phone.click('#panel-tabs button[data-panel="green"]');
  await phone.evaluate(twoFrames);
  vis = await visible();
  assert(vis.length === 1 && vis[0].id === 'panel-green' && vis[0].w >= 340, `after the Green tab: ${JSON.stringify(vis)}`);
  // Drag on the one visible panel.
  const h = (await phone.evaluate(() => window.__teach.screen('green')))[0];
  await phone.mouse.move(h.x, h.y);
  await phone.mouse.down();
  await phone.mouse.move(h.x + 20, h.y + 20, { steps: 4 });
  await phone.mouse.up();
  await phone.evaluate(twoFrames);
  assert((await phone.evaluate(() => window.__teach.undoDepth)) >= 1, 'dragging on the phone panel did nothing');
  // A glossary entry tapped on the phone shows the Somigliana panel with the highlight.
  await phone.locator('#step-glossary li[data-show]').first().click();
  await phone.evaluate(twoFrames);
  vis = await visible();
  assert(vis.length === 1 && vis[0].id === 'panel-somigliana' && (await phone.evaluate(() => window.__teach.highlight)) !== null, `after a glossary tap: ${JSON.stringify(vis)}`);
  await phone.locator('#step-prev').focus();
  for (let i = 0; i < 7; i++) {
    await phone.click(`#step-buttons button[data-step="${i}"]`);
    await phone.evaluate(twoFrames);
    o = await overflow(phone);
    assert(o.scroll <= o.inner, `at 390×844, step ${i + 1}, the page is ${o.scroll} px wide`);
  }
  await phone.click('#intro-open');
  o = await overflow(phone);
  assert(o.scroll <= o.inner && (await phone.locator('#intro-card').boundingBox()).width <= 390, 'the first screen is wider than the phone');
  await phone.screenshot({ path: join(shots, 'teach-phone.png'), fullPage: true });
  await phone.click('#intro-close');
  // A file that is not a picture: a typed, readable message, no console error, no undo step.
  const depth = await phone.evaluate(() => window.__teach.undoDepth);
  await phone.setInputFiles('#image', { name: 'notes.txt', mimeType: 'text/plain', buffer: Buffer.from('not a picture') });
  await phone.waitForSelector('#error:not([hidden])', { timeout: 10_000 });
  const title = (await phone.locator('#error-title').textContent()) ?? '';
  const message = (await phone.locator('#error-message').textContent()) ?? '';
  assert(/not-an-image/.test(title) && /notes\.txt/.test(message) && /PNG/.test(message), `error: ${title}: ${message}`);
  assert(!/InvalidStateError|DOMException/.test(title + message), `a raw browser error: ${title}: ${message}`);
  assert((await phone.evaluate(() => window.__teach.textureId)) === 'default', 'the picture changed');
  assert((await phone.evaluate(() => window.__teach.undoDepth)) === depth, 'a file that is not a picture made an undo step');
  await phone.setViewportSize({ width: 800, height: 600 });
  await phone.evaluate(twoFrames);
  await phone.evaluate(twoFrames);
  o = await overflow(phone);
  assert(o.scroll <= o.inner, `at 800×600 the page is ${o.scroll} px wide`);
  vis = await visible();
  assert(vis.length === 3 && vis.every((v) => v.w >= 200), `at 800×600 the panels are ${JSON.stringify(vis)}`);
  await phone.screenshot({ path: join(shots, 'teach-800.png') });
  assert(phoneErrors.length === 0, phoneErrors.join('\n'));
  await phone.close();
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

test('teach: the rotations menu switches the Somigliana panel between vertex and point rotations on the bar with its right end moved, and does nothing at blend 0', async () => {
  await page.selectOption('#preset', 'bar');
  await settle();
  // Move the bar's right end.
  for (const v of [16, 17, 18, 19, 20]) await dragVertex(v, 0, -60);
  await page.fill('#blend', '0');
  await page.selectOption('#rotations', 'vertex');
  await settle();
  const v0 = await sums();
  await page.selectOption('#rotations', 'point');
  await settle();
  const p0 = await sums();
  assert(p0.somigliana === v0.somigliana, `at blend 0 the rotation mode changed Somigliana (${v0.somigliana} → ${p0.somigliana})`);
  await page.fill('#blend', '1');
  await settle();
  const p1 = await sums();
  await page.selectOption('#rotations', 'vertex');
  await settle();
  const v1 = await sums();
  assert(Math.abs(p1.somigliana - v1.somigliana) > 1e-3, `at blend 1 the rotation mode did not change Somigliana (${v1.somigliana})`);
  assert(p1.mvc === v1.mvc && p1.green === v1.green, 'the rotation mode changed MVC or Green');
  assert((await T(() => window.__teach.params.rotations)) === 'vertex', 'the page did not take the menu value');
  await page.screenshot({ path: join(shots, 'teach-bar-rotations.png') });
});

test('teach: the bent-bar preset comes posed (90° arc, blend 1, vertex rotations) with the drift visible, and point rotations take the content back into the cage', async () => {
  await page.selectOption('#preset', 'bar-bent');
  await settle();
  const params = await T(() => window.__teach.params);
  assert(params.blend === 1 && params.rotations === 'vertex', `the preset set ${JSON.stringify(params)}`);
  assert((await page.inputValue('#blend')) === '1' && (await page.inputValue('#rotations')) === 'vertex', 'the controls do not show the preset\'s parameters');
  // The pose: the end caps (vertices 16 → 20 and 36 → 0, opposite at rest) turned 90° apart, lengths kept.
  const d = await T(() => window.__teach.deformed);
  const cap = (a, b) => [d[2 * b] - d[2 * a], d[2 * b + 1] - d[2 * a + 1]];
  const [right, left] = [cap(16, 20), cap(36, 0)];
  assert(Math.abs(right[0] * left[0] + right[1] * left[1]) < 1e-9 && Math.abs(Math.hypot(...right) - 0.6) < 1e-9, `the caps are not a 90° bend: ${right} ${left}`);
  const outside = () => T((ms) => Object.fromEntries(ms.map((m) => [m, window.__teach.outsideCage(m)])), METHODS);
  const vertex = await outside();
  await shot('somigliana', 'teach-bar-bent-vertex');
  // The paper's scheme pulls much of the content out of the bent cage; MVC and Green keep (nearly) all of it in.
  assert(vertex.somigliana > 0.2 && vertex.mvc < 0.01 && vertex.green < 0.05, `outside with vertex rotations: ${JSON.stringify(vertex)}`);
  await page.selectOption('#rotations', 'point');
  await settle();
  const point = await outside();
  await shot('somigliana', 'teach-bar-bent-point');
  // The content's outer ring lies 0.12 grid spacings (0.5 % of the bar's length) inside the
  // cage; near the end caps the method moves such points by more than that at every blend,
  // the global variant (blend 0) included. What point rotations must do is keep the drift
  // out: far fewer outside than with vertex rotations, and no more than at blend 0.
  await page.fill('#blend', '0');
  await settle();
  const global = await outside();
  assert(point.somigliana < vertex.somigliana / 5 && point.somigliana <= global.somigliana, `outside with point rotations: ${point.somigliana} (vertex ${vertex.somigliana}, blend 0 ${global.somigliana})`);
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
  // The double-click of the last test picked an edge, which turned its field on: show the content.
  await page.uncheck('#show-field');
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

/** A 96×64 PNG of four coloured quadrants and a diagonal stripe, made here (nothing the page draws itself). */
function quadrantsPng() {
  const png = new pngjs.PNG({ width: 96, height: 64 });
  const colours = [[220, 30, 30], [30, 160, 40], [30, 60, 220], [240, 200, 20]];
  for (let y = 0; y < 64; y++) {
    for (let x = 0; x < 96; x++) {
      const c = Math.abs(x - 1.5 * y) < 4 ? [0, 0, 0] : colours[(x < 48 ? 0 : 1) + (y < 32 ? 0 : 2)];
      png.data.set([...c, 255], 4 * (y * 96 + x));
    }
  }
  return pngjs.PNG.sync.write(png);
}

test('teach: your own picture is one undo step (Ctrl+Z, Ctrl+Shift+Z), is kept over a reload, and the share link says it is not in it', async ({ browser }) => {
  await page.selectOption('#content', 'grid');
  await settle();
  const before = { id: await T(() => window.__teach.textureId), depth: await T(() => window.__teach.undoDepth), img: await shot('somigliana', 'teach-own-before') };
  await page.setInputFiles('#image', { name: 'quadrants.png', mimeType: 'image/png', buffer: quadrantsPng() });
  await page.waitForFunction((id) => window.__teach.textureId !== id, before.id, { timeout: 10_000 });
  await settle();
  const loaded = { id: await T(() => window.__teach.textureId), depth: await T(() => window.__teach.undoDepth), img: await shot('somigliana', 'teach-own-loaded') };
  assert(/^user/.test(loaded.id) && (await T(() => window.__teach.content)) === 'picture', `after loading: ${loaded.id}, content ${await T(() => window.__teach.content)}`);
  assert(loaded.depth === before.depth + 1, `loading a picture made ${loaded.depth - before.depth} undo steps`);
  assert(pixelDiff(before.img, loaded.img) > 1000, 'the loaded picture does not show');
  await page.keyboard.press('Control+z');
  await settle();
  let now = await shot('somigliana', 'teach-own-undone');
  assert((await T(() => window.__teach.textureId)) === before.id && (await T(() => window.__teach.content)) === 'grid', `Ctrl+Z gave picture ${await T(() => window.__teach.textureId)}, content ${await T(() => window.__teach.content)}`);
  assert((await page.inputValue('#content')) === 'grid', 'the content menu does not show the undone content');
  assert(pixelDiff(before.img, now) < 20, `after Ctrl+Z ${pixelDiff(before.img, now)} pixels differ from before the picture`);
  await page.keyboard.press('Control+Shift+Z');
  await settle();
  now = await shot('somigliana', 'teach-own-redone');
  assert((await T(() => window.__teach.textureId)) === loaded.id && (await T(() => window.__teach.content)) === 'picture', 'Ctrl+Shift+Z did not bring the picture back');
  assert(pixelDiff(loaded.img, now) < 20, `after Ctrl+Shift+Z ${pixelDiff(loaded.img, now)} pixels differ from the loaded picture`);
  // The share link: says plainly that the picture is not in it, and carries no picture.
  await page.click('#share');
  const note = (await page.locator('#share-note').textContent()) ?? '';
  assert(/own picture is not in the link/.test(note), `the share note reads '${note}'`);
  const url = await page.inputValue('#share-url');
  const shared = JSON.parse(Buffer.from(url.split('#state=')[1], 'base64url').toString('utf8'));
  assert(!('picture' in shared), `the link carries a picture: ${JSON.stringify(shared.picture)}`);
  const other = await browser.newContext({ viewport: { width: 1500, height: 1000 }, deviceScaleFactor: 1 });
  const op = await other.newPage();
  const otherErrors = [];
  watchErrors(op, otherErrors, 'shared');
  await openTeach(op, url);
  assert((await op.evaluate(() => window.__teach.textureId)) === 'default', 'another browser opening the link shows a picture it cannot have');
  assert(otherErrors.length === 0, otherErrors.join('\n'));
  await other.close();
  // The autosave keeps the picture (IndexedDB) and the reload shows it again.
  await page.waitForFunction((id) => window.__teach.storedPicture === id, loaded.id, { timeout: 10_000 });
  await page.reload({ waitUntil: 'load' });
  await page.waitForFunction(() => window.__teach?.ready === true, null, { timeout: 30_000 });
  await settle();
  now = await shot('somigliana', 'teach-own-reloaded');
  assert((await T(() => window.__teach.textureId)) === loaded.id, `after a reload the picture is ${await T(() => window.__teach.textureId)}`);
  assert(pixelDiff(loaded.img, now) < 0.01 * now.width * now.height, `after a reload ${pixelDiff(loaded.img, now)} pixels differ from the loaded picture`);
});

test('teach: no console errors, page errors or error panel during the whole run', async () => {
  assert(errors.length === 0, errors.join('\n'));
  assert(await page.locator('#error').isHidden(), `error panel: ${await page.locator('#error').textContent()}`);
});
