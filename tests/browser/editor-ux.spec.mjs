// The 3D editor as a 3D tool (issue: the editor half of "an editor that feels like a 3D tool"):
// the views beside the panel and framed (one view and side by side), the notice stack, the
// layout at 800×600 and on a phone, σ and bulging, handles over the gizmo, the status line's
// idle and precompute states, undo of every setting (kept over a reload), arrow keys, focus
// rings and Tab order, and the cage tools (soft selection, X-mirror, numeric entry, pivots,
// lasso, picking hidden handles, hide and x-ray, the influence view), and a damaged state link
// (a typed message, the sample bar, still usable). One serial story on one page, as the other
// editor suites; WebGL runs on SwiftShader: waits are generous.
import { test } from '@playwright/test';
import { join } from 'node:path';
import { CANVAS_ONLY, assert, baseUrl, decodePng, pixelDiff, share, shots, watchErrors } from './kit.mjs';

test.describe.configure({ mode: 'serial' });

/** @type {import('@playwright/test').BrowserContext} */
let context;
/** @type {import('@playwright/test').Page} */
let page;
const errors = [];
test.beforeAll(async ({ browser }) => {
  context = await browser.newContext({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
  page = await context.newPage();
  watchErrors(page, errors, 'editor-ux');
});
test.afterAll(async () => {
  await context?.close();
});

const hook = (fn, arg) => page.evaluate(fn, arg);
const settle = () => page.evaluate(() => window.__editor.settled());
const waitReady = () => page.waitForFunction(() => window.__editor?.ready === true, null, { timeout: 90_000 });
const control = (label) => page.locator('.lil-controller').filter({ has: page.locator('.lil-name', { hasText: new RegExp(`^${label}`) }) });
const button = (label) => page.locator('.lil-controller.lil-function button, .lil-controller.function button').filter({ hasText: label });
const folder = (title) => page.locator('.lil-title').filter({ hasText: new RegExp(`^${title}$`) });
const box = (sel) => page.locator(sel).boundingBox();
const cage = () => hook(() => window.__editor.cage());
const vertexOf = (c, i) => [c[3 * i], c[3 * i + 1], c[3 * i + 2]];
const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
const overlap = (a, b) => a && b && a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;
const shot = async (name, selector = '#view') => decodePng(await page.locator(selector).screenshot({ ...CANVAS_ONLY, path: join(shots, `${name}.png`) }));
const isOrange = (r, g, b) => r - b > 60;
const isBlue = (r, g, b) => b - r > 60;

/** The projected box (CSS pixels of view A) of the mesh as drawn and of the cage. */
async function modelOnScreen() {
  return hook(() => {
    const e = window.__editor;
    const pts = [...e.meshPositions(), ...e.cage()];
    const s = e.project(pts);
    const xs = s.map((p) => p.x);
    const ys = s.map((p) => p.y);
    return { x0: Math.min(...xs), x1: Math.max(...xs), y0: Math.min(...ys), y1: Math.max(...ys) };
  });
}

/** Fails unless the model lies inside view A and the views lie left of the open panel. */
async function framedBesidePanel(what) {
  const view = await box('#view');
  const gui = await box('#gui');
  const m = await modelOnScreen();
  assert(m.x0 >= 0 && m.y0 >= 0 && m.x1 <= view.width && m.y1 <= view.height, `${what}: the model (${JSON.stringify(m)}) leaves the view (${view.width}×${view.height})`);
  assert(view.x + view.width <= gui.x + 1, `${what}: view A (right edge ${view.x + view.width}) lies under the panel (left edge ${gui.x})`);
  if (await page.locator('#view2').isVisible()) {
    const b = await box('#view2');
    assert(b.x + b.width <= gui.x + 1, `${what}: view B (right edge ${b.x + b.width}) lies under the panel (left edge ${gui.x})`);
    assert(Math.abs(b.width - view.width) <= 2, `${what}: the two views are ${view.width} and ${b.width} wide`);
  }
}

/** Every visible element of the page lies within the window's width, and the page does not scroll sideways. */
async function noHorizontalOverflow(what) {
  const r = await hook(() => {
    const w = window.innerWidth;
    const wide = [];
    for (const el of document.querySelectorAll('body *')) {
      const b = el.getBoundingClientRect();
      const style = getComputedStyle(el);
      if (b.width === 0 || style.visibility === 'hidden' || el.closest('dialog:not([open])')) continue;
      if (b.right > w + 0.5 || b.left < -0.5) wide.push(`${el.tagName.toLowerCase()}#${el.id}.${el.className} ${Math.round(b.left)}…${Math.round(b.right)}`);
    }
    return { scroll: document.documentElement.scrollWidth, width: w, wide: wide.slice(0, 8) };
  });
  assert(r.scroll <= r.width, `${what}: the page is ${r.scroll} px wide on a ${r.width} px screen`);
  assert(r.wide.length === 0, `${what}: elements wider than the screen: ${r.wide.join('; ')}`);
}

test('ux: the view lies beside the panel and frames the model; side by side frames both views', async () => {
  await page.goto(baseUrl(), { waitUntil: 'load' });
  await waitReady();
  await settle();
  await framedBesidePanel('one view');
  await page.screenshot({ path: join(shots, 'ux-1280.png') });
  await control('side by side').locator('select').selectOption({ label: 'Green' });
  await page.waitForFunction(() => window.__editor.compare === 'green', null, { timeout: 60_000 });
  await settle();
  await framedBesidePanel('side by side');
  const hud = (await page.locator('#hud').textContent()) ?? '';
  assert(/Somigliana: deform \d+\.\d ms \| Green: deform \d+\.\d ms/.test(hud), `the status line does not give each view's deformation time: '${hud}'`);
  await page.screenshot({ path: join(shots, 'ux-1280-side-by-side.png') });
  await control('side by side').locator('select').selectOption({ label: 'off' });
  await page.waitForFunction(() => window.__editor.compare === null);
  await settle();
  // Collapsing the panel gives its room back to the view.
  const before = (await box('#view')).width;
  await page.locator('#gui > .lil-title').click();
  await page.waitForFunction((w) => document.getElementById('view').clientWidth > w + 100, before, { timeout: 10_000 });
  await page.locator('#gui > .lil-title').click();
  await page.waitForFunction((w) => Math.abs(document.getElementById('view').clientWidth - w) < 2, before, { timeout: 10_000 });
});

test('ux: notices stack in the dock, expire and cover no control', async () => {
  await page.locator('#view').focus();
  await page.keyboard.press('Control+Shift+z'); // nothing to redo
  await button('copy link to this state').click(); // the link, copied or shown
  const items = page.locator('#notice .notice');
  assert((await items.count()) === 2, `${await items.count()} notices show, expected 2 stacked`);
  const a = await items.nth(0).boundingBox();
  const b = await items.nth(1).boundingBox();
  assert(!overlap(a, b), 'two notices lie on each other');
  for (const sel of ['#gui', '#help', '#hud']) {
    for (const n of [a, b]) assert(!overlap(n, await box(sel)), `a notice covers ${sel}`);
  }
  await page.locator('#notice').waitFor({ state: 'hidden', timeout: 15_000 });
});

test('ux: bulging needs σ > 0: the menu says so at σ = 0, σ is greyed out without a mode, picking a mode sets σ = 1', async () => {
  const sigma = control('σ').locator('input').last();
  const bulging = control('bulging');
  assert((await sigma.inputValue()) === '0', `σ starts at ${await sigma.inputValue()}`);
  assert(/needs σ > 0/.test((await bulging.textContent()) ?? ''), `at σ = 0 the bulging menu reads '${await bulging.textContent()}'`);
  await button('pose: bulge').click(); // bulging acts on a stretched cage
  await settle();
  await bulging.locator('select').selectOption({ label: 'none' });
  await settle();
  assert(await sigma.isDisabled(), 'σ is editable without a bulging mode');
  const sum = await hook(() => window.__editor.checksum());
  await bulging.locator('select').selectOption({ label: 'swept-volume' });
  await settle();
  assert(!(await sigma.isDisabled()), 'σ stays greyed out with a bulging mode');
  assert((await sigma.inputValue()) === '1', `σ reads ${await sigma.inputValue()} after picking a mode, expected 1`);
  assert(!/needs σ/.test((await bulging.textContent()) ?? ''), 'the bulging menu still says it needs σ > 0');
  assert(/needs σ > 0/.test((await page.locator('#notice').textContent()) ?? ''), 'no notice that bulging needs σ > 0');
  const now = await hook(() => window.__editor.checksum());
  assert(Math.abs(now - sum) > 1e-5, 'picking a bulging mode did not change the shape');
  // One undo step puts bulging and σ back together.
  await page.locator('#view').focus();
  await page.keyboard.press('Control+z');
  await settle();
  assert((await bulging.locator('select').inputValue()) === 'none', 'undo did not put bulging back');
  assert((await sigma.inputValue()) === '0', `undo left σ at ${await sigma.inputValue()}`);
  assert(Math.abs((await hook(() => window.__editor.checksum())) - sum) < 1e-6, 'undo did not restore the shape');
});

/** A closed box mesh (12 triangles, faces outward) from `lo` to `hi`, as OBJ text. */
function boxObj(lo, hi) {
  const v = [];
  for (let i = 0; i < 8; i++) v.push([i & 1 ? hi : lo, i & 2 ? hi : lo, i & 4 ? hi : lo]);
  const quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
  const f = quads.flatMap(([a, b, c, d]) => [[a, b, c], [a, c, d]]);
  return `${[...v.map((p) => `v ${p.join(' ')}`), ...f.map((t) => `f ${t.map((i) => i + 1).join(' ')}`)].join('\n')}\n`;
}
const file = (name, text) => ({ name, mimeType: 'text/plain', buffer: Buffer.from(text) });

test('ux: a later import with a cage leaves no stale "no cage given" notice', async () => {
  const open = async (cage) => {
    await button('import mesh / cage').click();
    await page.locator('#import-dialog').waitFor({ state: 'visible', timeout: 10_000 });
    await page.locator('#import-mesh').setInputFiles(file('cube.obj', boxObj(-0.5, 0.5)));
    if (cage) await page.locator('#import-cage').setInputFiles(file('cube.cage.obj', boxObj(-1, 1)));
    else {
      await page.locator('#import-cage-clear').click();
      await page.locator('#import-kind-box').check();
    }
    await page.locator('#import-ok').click();
    await page.locator('#import-dialog').waitFor({ state: 'hidden', timeout: 10_000 });
    await settle();
  };
  await open(false);
  assert(/no cage given/.test((await page.locator('#notice').textContent()) ?? ''), 'importing a mesh alone says nothing about its box cage');
  await open(true);
  assert(await page.locator('#error').isHidden(), `the import failed: ${await page.locator('#error').textContent()}`);
  assert(!/no cage given/.test((await page.locator('#notice').textContent()) ?? ''), 'the "no cage given" notice stays after an import with a cage');
  assert((await hook(() => window.__editor.restCage())).length === 24, 'the cage file was not used');
  await control('model').locator('select').selectOption({ label: 'bar' });
  await page.waitForFunction(() => window.__editor.model === 'bar', null, { timeout: 60_000 });
  await settle();
});

test('ux: at 800×600 the views stay beside the panel and nothing covers the status line', async () => {
  await page.setViewportSize({ width: 800, height: 600 });
  await page.evaluate(() => window.__editor.settled());
  await page.keyboard.press('Home');
  await settle();
  await framedBesidePanel('800×600');
  assert(!overlap(await box('#hud'), await box('#gui')), 'the panel covers the status line at 800×600');
  await noHorizontalOverflow('800×600');
  await page.screenshot({ path: join(shots, 'ux-800x600.png') });
});

test('ux: on a phone (390×844) the panel is a drawer, closed at first, and nothing is wider than the screen', async () => {
  await page.setViewportSize({ width: 390, height: 844 });
  await page.reload({ waitUntil: 'load' });
  await waitReady();
  await settle();
  assert((await page.locator('#gui > .lil-title').getAttribute('aria-expanded')) === 'false', 'the panel is open at first on a phone');
  assert((await box('#view')).width >= 389, 'the view does not fill the phone screen');
  await noHorizontalOverflow('390×844, drawer closed');
  const m = await modelOnScreen();
  assert(m.x0 >= 0 && m.x1 <= 390, `the model (${m.x0}…${m.x1}) leaves the phone's view`);
  await page.screenshot({ path: join(shots, 'ux-390x844.png') });
  await page.locator('#gui > .lil-title').click();
  await page.waitForFunction(() => document.querySelector('#gui > .lil-title').getAttribute('aria-expanded') === 'true');
  await noHorizontalOverflow('390×844, drawer open');
  await page.screenshot({ path: join(shots, 'ux-390x844-drawer.png') });
  await button('import mesh / cage').click();
  await page.locator('#import-dialog').waitFor({ state: 'visible' });
  await noHorizontalOverflow('390×844, import dialog');
  await page.locator('#import-cancel').click();
  await page.setViewportSize({ width: 1280, height: 800 });
  await page.reload({ waitUntil: 'load' });
  await waitReady();
  await settle();
});

test('ux: a shift-click on a handle near the gizmo adds the handle (the handle wins over the gizmo)', async () => {
  await hook(() => window.__editor.select([]));
  const list = await hook(() => window.__editor.handleScreen());
  const view = await box('#view');
  // A handle j within 90 px of the gizmo of handle i, where the gizmo itself is hovered (it would take the press).
  let found = null;
  for (let i = 0; i < list.length && !found; i++) {
    await hook((i) => window.__editor.select([i]), i);
    const g = await hook(() => window.__editor.pivotScreen());
    for (let j = 0; j < list.length && !found; j++) {
      const d = Math.hypot(list[j].x - g.x, list[j].y - g.y);
      const crowded = list.some((o, k) => k !== j && Math.hypot(o.x - list[j].x, o.y - list[j].y) < 14);
      if (j === i || d < 20 || d > 90 || crowded || list[j].x < 10 || list[j].x > view.width - 10) continue;
      await page.mouse.move(view.x + list[j].x, view.y + list[j].y);
      if (await hook(() => window.__editor.gizmoHovered)) found = { i, j };
    }
  }
  assert(found, 'no handle lies on the gizmo of another');
  await page.mouse.move(view.x + list[found.j].x, view.y + list[found.j].y);
  await page.keyboard.down('Shift');
  await page.mouse.down();
  await page.mouse.up();
  await page.keyboard.up('Shift');
  const sel = (await hook(() => window.__editor.selection())).sort((a, b) => a - b);
  assert(JSON.stringify(sel) === JSON.stringify([found.i, found.j].sort((a, b) => a - b)), `shift-click near the gizmo gave the selection ${JSON.stringify(sel)}, expected ${found.i} and ${found.j}`);
  await hook(() => window.__editor.select([]));
});

test('ux: the status line says idle when nothing is drawn, and shows the precompute honestly', async () => {
  await page.waitForFunction(() => /· idle\n/.test(document.getElementById('hud').textContent), null, { timeout: 15_000 });
  await page.evaluate(() => {
    window.__hudTexts = [];
    new MutationObserver(() => window.__hudTexts.push(document.getElementById('hud').textContent)).observe(document.getElementById('hud'), { childList: true, characterData: true, subtree: true });
  });
  await control('deformer').locator('select').selectOption({ label: 'mean value' });
  await page.waitForFunction(() => window.__editor.method === 'mvc', null, { timeout: 60_000 });
  await settle();
  const texts = await page.evaluate(() => window.__hudTexts);
  assert(texts.some((t) => /computing mean value coordinates: [\d,]+ \/ 8,010 points/.test(t)), `the status line never showed the precompute: ${texts.slice(0, 3).join(' / ')}`);
  assert(!texts.some((t) => /\b0 workers/.test(t)), 'the status line showed "0 workers"');
  const last = (await page.locator('#hud').textContent()) ?? '';
  assert(/^mean value: deform \d+\.\d ms/.test(last) && /coordinates mean value \d+\.\d\d s on [1-9]\d* workers/.test(last), `the status line reads '${last}'`);
});

test('ux: undo covers ν and the deformer, and the history survives a reload', async () => {
  const nu = control('ν').locator('input').last();
  await nu.fill('0.2');
  await nu.press('Enter');
  await settle();
  await page.locator('#view').focus();
  await page.keyboard.press('Control+z');
  await settle();
  assert((await nu.inputValue()) === '0.3', `undo left ν at ${await nu.inputValue()}`);
  await page.keyboard.press('Control+z');
  await settle();
  assert((await hook(() => window.__editor.method)) === 'somigliana', 'undo did not put the deformer back');
  await page.keyboard.press('Control+Shift+z');
  await settle();
  assert((await hook(() => window.__editor.method)) === 'mvc', 'redo did not switch the deformer again');
  const sum = await hook(() => window.__editor.checksum());
  // The autosave holds this state and this history: the step back to Somigliana on the undo side, the ν step on the redo side.
  await page.waitForFunction(
    () => {
      const state = window.__editor.stateUrl().split('#state=')[1];
      const h = JSON.parse(localStorage.getItem('somigliana.editor.history') ?? 'null');
      const saved = [...Array(localStorage.length).keys()].some((i) => localStorage.getItem(localStorage.key(i)) === state);
      return saved && h?.undo.at(-1)?.method === 'somigliana' && h.redo.length === 1 && h.redo[0].params.nu === 0.2;
    },
    null,
    { timeout: 10_000 },
  );
  await page.reload({ waitUntil: 'load' });
  await waitReady();
  await settle();
  assert(Math.abs((await hook(() => window.__editor.checksum())) - sum) < 1e-6, 'the reload did not restore the shape');
  await page.locator('#view').focus();
  await page.keyboard.press('Control+Shift+z');
  await settle();
  assert((await nu.inputValue()) === '0.2', `after the reload, redo gives ν = ${await nu.inputValue()}, expected 0.2`);
  await page.keyboard.press('Control+z');
  await page.keyboard.press('Control+z');
  await settle();
  assert((await hook(() => window.__editor.method)) === 'somigliana', 'after the reload, undo did not reach the first deformer');
  // The rotations menu is a setting too: one step there and back.
  const rotations = control('rotations').locator('select');
  const was = await rotations.inputValue();
  await rotations.selectOption({ label: 'per point' });
  await settle();
  await page.locator('#view').focus();
  await page.keyboard.press('Control+z');
  await settle();
  assert((await rotations.inputValue()) === was, `undo left the rotations menu at ${await rotations.inputValue()}`);
});

const restDiag = async () => {
  const r = await hook(() => window.__editor.restCage());
  const lo = [0, 1, 2].map((k) => Math.min(...r.filter((_, i) => i % 3 === k)));
  const hi = [0, 1, 2].map((k) => Math.max(...r.filter((_, i) => i % 3 === k)));
  return { diag: Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]), lo, hi, rest: r };
};
/** A handle well inside view A and away from the others on screen. */
const loneHandle = async () => {
  const list = await hook(() => window.__editor.handleScreen());
  const view = await box('#view');
  let best = -1;
  let bestD = -1;
  list.forEach((h, i) => {
    if (h.x < 60 || h.x > view.width - 60 || h.y < 60 || h.y > view.height - 60) return;
    const d = Math.min(...list.map((o, j) => (j === i ? Infinity : Math.hypot(o.x - h.x, o.y - h.y))));
    if (d > bestD) [best, bestD] = [i, d];
  });
  return best;
};

test('ux: arrow keys move the selection in the view plane (Shift: ten times as far), one undo step each', async () => {
  await page.keyboard.press('Home');
  await settle();
  const k = await loneHandle();
  const { diag } = await restDiag();
  await hook((k) => window.__editor.select([k]), k);
  const c0 = await cage();
  const s0 = (await hook(() => window.__editor.handleScreen()))[k];
  await page.locator('#view').focus();
  await page.keyboard.press('ArrowRight');
  await settle();
  const c1 = await cage();
  const s1 = (await hook(() => window.__editor.handleScreen()))[k];
  assert(Math.abs(dist(vertexOf(c1, k), vertexOf(c0, k)) - 0.01 * diag) < 1e-9, `ArrowRight moved the vertex by ${dist(vertexOf(c1, k), vertexOf(c0, k))}, expected ${0.01 * diag}`);
  assert(s1.x > s0.x + 0.5 && Math.abs(s1.y - s0.y) < 1, `ArrowRight moved the handle on screen from ${JSON.stringify(s0)} to ${JSON.stringify(s1)}`);
  await page.keyboard.press('Shift+ArrowUp');
  await settle();
  const c2 = await cage();
  const s2 = (await hook(() => window.__editor.handleScreen()))[k];
  assert(Math.abs(dist(vertexOf(c2, k), vertexOf(c1, k)) - 0.1 * diag) < 1e-9, `Shift+ArrowUp moved the vertex by ${dist(vertexOf(c2, k), vertexOf(c1, k))}, expected ${0.1 * diag}`);
  assert(s2.y < s1.y - 5, 'Shift+ArrowUp did not move the handle up on screen');
  const others = c2.filter((x, i) => Math.floor(i / 3) !== k && x !== c0[i]);
  assert(others.length === 0, 'the arrow keys moved unselected vertices');
  await page.keyboard.press('Control+z');
  await page.keyboard.press('Control+z');
  await settle();
  assert(JSON.stringify(await cage()) === JSON.stringify(c0), 'two undos did not put the cage back');
});

test('ux: Tab reaches the view and every visible control, each with a visible focus ring', async () => {
  await page.locator('#help-toggle').click(); // the help open: its link is a control too
  await folder('Tools').click();
  await page.evaluate(() => document.activeElement?.blur());
  const expected = await page.evaluate(() => {
    const els = [...document.querySelectorAll('#view, button, input, select, a[href], [tabindex="0"]')];
    return els.filter((el) => el.getClientRects().length && getComputedStyle(el).visibility !== 'hidden' && !el.disabled && !el.closest('dialog')).map((el, i) => (el.dataset.tabProbe = String(i)));
  });
  const reached = new Set();
  const noRing = [];
  for (let n = 0; n < expected.length + 20; n++) {
    await page.keyboard.press('Tab');
    const r = await page.evaluate(() => {
      const el = document.activeElement;
      if (!el || el === document.body) return null;
      // lil-gui's select is transparent over its display: the ring is drawn on the display.
      const ringOn = el.tagName === 'SELECT' && el.nextElementSibling?.classList.contains('lil-display') ? el.nextElementSibling : el;
      const s = getComputedStyle(ringOn);
      return { probe: el.dataset.tabProbe ?? null, ring: s.outlineStyle !== 'none' && parseFloat(s.outlineWidth) >= 1, what: `${el.tagName.toLowerCase()}#${el.id} ${el.textContent?.slice(0, 30) ?? ''}` };
    });
    if (!r) continue;
    if (r.probe !== null) reached.add(r.probe);
    if (!r.ring) noRing.push(r.what);
  }
  const missed = expected.filter((p) => !reached.has(p));
  assert(missed.length === 0, `Tab never reaches ${missed.length} of ${expected.length} controls`);
  assert(noRing.length === 0, `no visible focus ring on: ${noRing.slice(0, 5).join('; ')}`);
  await page.locator('#help-toggle').click();
});

/** Sets a number field of the panel (the label's controller) and commits it. */
const setNumber = async (label, value) => {
  const input = control(label).locator('input').last();
  await input.fill(String(value));
  await input.press('Enter');
};

test('ux: soft selection moves the vertices within the radius by the falloff of their distance', async () => {
  const { diag, rest } = await restDiag();
  await setNumber('soft selection radius', 0.5);
  const k = await loneHandle();
  await hook((k) => window.__editor.select([k]), k);
  const c0 = await cage();
  await page.locator('#view').focus();
  await page.keyboard.press('Shift+ArrowRight');
  await settle();
  // The handles show their weight: blended from white toward the selection's orange.
  const colours = await hook(() => window.__editor.handleColours());
  const c1 = await cage();
  const d = [0, 1, 2].map((c) => c1[3 * k + c] - c0[3 * k + c]);
  const blueOf = (j) => colours[3 * j + 2];
  let softly = 0;
  let still = 0;
  for (let j = 0; j < rest.length / 3; j++) {
    if (j === k) continue;
    const r = dist(vertexOf(c0, j), vertexOf(c0, k)) / (0.5 * diag);
    const t = Math.max(0, 1 - r);
    const w = t * t * (3 - 2 * t);
    for (let c = 0; c < 3; c++) assert(Math.abs(c1[3 * j + c] - c0[3 * j + c] - w * d[c]) < 1e-9, `vertex ${j} at ${r.toFixed(3)} radii moved ${c1[3 * j + c] - c0[3 * j + c]}, expected ${w * d[c]}`);
    if (w > 0) softly++;
    else still++;
    const wNow = ((t) => t * t * (3 - 2 * t))(Math.max(0, 1 - dist(vertexOf(c1, j), vertexOf(c1, k)) / (0.5 * diag)));
    assert(Math.abs(blueOf(j) - (1 - wNow * (1 - 0x1e / 255))) < 1e-3, `handle ${j} (weight ${wNow.toFixed(3)}) has blue ${blueOf(j)}`);
  }
  assert(softly > 0 && still > 0, `${softly} vertices moved softly, ${still} stayed: the radius does not separate them`);
  await page.keyboard.press('Control+z');
  await settle();
  assert(JSON.stringify(await cage()) === JSON.stringify(c0), 'undo did not put the soft move back');
  await setNumber('soft selection radius', 0);
  await settle();
  const plain = await hook(() => window.__editor.handleColours());
  assert(plain.every((x, i) => Math.floor(i / 3) === k || x === 1), 'the handles stay tinted with the soft selection off');
});

test('ux: X-mirror moves the mirror vertex mirrored', async () => {
  const { lo, hi, rest } = await restDiag();
  const cx = (lo[0] + hi[0]) / 2;
  const n = rest.length / 3;
  const tol = 1e-6;
  const partner = (i) => [...Array(n).keys()].find((j) => Math.abs(rest[3 * j] - (2 * cx - rest[3 * i])) < tol && Math.abs(rest[3 * j + 1] - rest[3 * i + 1]) < tol && Math.abs(rest[3 * j + 2] - rest[3 * i + 2]) < tol);
  const list = await hook(() => window.__editor.handleScreen());
  const k = [...Array(n).keys()].find((i) => Math.abs(rest[3 * i] - cx) > 0.1 && partner(i) !== undefined && list[i].x > 60);
  assert(k !== undefined, 'the bar cage has no mirrored vertex pair');
  const m = partner(k);
  await control('X-mirror').locator('input').check();
  await hook((k) => window.__editor.select([k]), k);
  const c0 = await cage();
  await page.locator('#view').focus();
  await page.keyboard.press('Shift+ArrowUp');
  await page.keyboard.press('Shift+ArrowRight');
  await settle();
  const c1 = await cage();
  const d = [0, 1, 2].map((c) => c1[3 * k + c] - c0[3 * k + c]);
  const e = [0, 1, 2].map((c) => c1[3 * m + c] - c0[3 * m + c]);
  assert(Math.hypot(...d) > 1e-3, 'the vertex did not move');
  assert(Math.abs(e[0] + d[0]) < 1e-9 && Math.abs(e[1] - d[1]) < 1e-9 && Math.abs(e[2] - d[2]) < 1e-9, `the mirror vertex ${m} moved ${e}, the vertex ${k} moved ${d}`);
  await page.keyboard.press('Control+z');
  await page.keyboard.press('Control+z');
  await settle();
  await control('X-mirror').locator('input').uncheck();
});

test('ux: numeric entry moves and turns the selection about the pivot: selection centre, 3D cursor, individual groups', async () => {
  await folder('Transform \\(numeric\\)').click();
  const k = await loneHandle();
  await hook((k) => window.__editor.select([k]), k);
  const c0 = await cage();
  await setNumber('move x', 0.1);
  await button('apply to selection').click();
  await settle();
  const c1 = await cage();
  assert(Math.abs(c1[3 * k] - c0[3 * k] - 0.1) < 1e-12 && c1[3 * k + 1] === c0[3 * k + 1] && c1[3 * k + 2] === c0[3 * k + 2], `move x = 0.1 moved vertex ${k} by ${[0, 1, 2].map((c) => c1[3 * k + c] - c0[3 * k + c])}`);
  await button('clear the fields').click();
  // About the 3D cursor (at the cage's centre): a quarter turn about z.
  await control('pivot').locator('select').selectOption({ label: '3D cursor' });
  await button('cursor to cage centre').click();
  const centre = [0, 1, 2].map((c) => c1.filter((_, i) => i % 3 === c).reduce((a, b) => a + b, 0) / (c1.length / 3));
  await setNumber('rotate z', 90);
  await button('apply to selection').click();
  await settle();
  const c2 = await cage();
  const [vx, vy] = [c1[3 * k] - centre[0], c1[3 * k + 1] - centre[1]];
  const want = [centre[0] - vy, centre[1] + vx, c1[3 * k + 2]];
  assert(dist(vertexOf(c2, k), want) < 1e-9, `a quarter turn about the cursor gave ${vertexOf(c2, k)}, expected ${want}`);
  await button('clear the fields').click();
  // Shift+right-click on the mesh moves the cursor onto the mesh's surface, under the pointer.
  const view = await box('#view');
  const m = await modelOnScreen();
  const at = { x: (m.x0 + m.x1) / 2, y: (m.y0 + m.y1) / 2 };
  await page.keyboard.down('Shift');
  await page.mouse.click(view.x + at.x, view.y + at.y, { button: 'right' });
  await page.keyboard.up('Shift');
  const cur = await hook(() => window.__editor.cursor());
  const [onScreen] = await hook((p) => window.__editor.project(p), cur);
  assert(dist(cur, centre) > 1e-3 && Math.hypot(onScreen.x - at.x, onScreen.y - at.y) < 1.5, `the cursor went to ${cur} (on screen ${JSON.stringify(onScreen)}), clicked at ${JSON.stringify(at)}`);
  const mesh = await hook(() => window.__editor.meshPositions());
  let nearest = Infinity;
  for (let p = 0; p < mesh.length; p += 3) nearest = Math.min(nearest, dist(cur, [mesh[p], mesh[p + 1], mesh[p + 2]]));
  assert(nearest < 0.05 * (await restDiag()).diag, `the cursor is ${nearest} from the mesh`);
  // Individual groups: two vertices with no cage edge between them scale about themselves (stay put).
  const faces = await hook(() => window.__editor.cageFaces());
  const linked = (a, b) => {
    for (let t = 0; t < faces.length; t += 3) if ([faces[t], faces[t + 1], faces[t + 2]].includes(a) && [faces[t], faces[t + 1], faces[t + 2]].includes(b)) return true;
    return false;
  };
  const other = [...Array(c2.length / 3).keys()].find((j) => j !== k && !linked(j, k));
  await hook((s) => window.__editor.select(s), [k, other]);
  await control('pivot').locator('select').selectOption({ label: 'individual groups' });
  await setNumber('scale', 2);
  await button('apply to selection').click();
  await settle();
  assert(JSON.stringify(await cage()) === JSON.stringify(c2), 'scaling two separate vertices about their own centres moved them');
  await control('pivot').locator('select').selectOption({ label: 'selection centre' });
  await button('apply to selection').click();
  await settle();
  const c3 = await cage();
  const mid = [0, 1, 2].map((c) => (c2[3 * k + c] + c2[3 * other + c]) / 2);
  const wantK = [0, 1, 2].map((c) => mid[c] + 2 * (c2[3 * k + c] - mid[c]));
  assert(dist(vertexOf(c3, k), wantK) < 1e-9, `scale 2 about the selection centre gave ${vertexOf(c3, k)}, expected ${wantK}`);
  await button('clear the fields').click();
  for (let i = 0; i < 3; i++) await page.keyboard.press('Control+z');
  await page.locator('#view').focus();
  for (let i = 0; i < 3; i++) await page.keyboard.press('Control+z');
  await settle();
  assert(JSON.stringify(await cage()) === JSON.stringify(c0), 'undo did not put the numeric edits back');
  await folder('Transform \\(numeric\\)').click();
});

test('ux: Alt-drag draws a lasso that selects the handles inside it', async () => {
  await hook(() => window.__editor.select([]));
  const list = await hook(() => window.__editor.handleScreen());
  const view = await box('#view');
  const k = await loneHandle();
  const c = list[k];
  // A five-pointed outline about the handle, 40 px across.
  const outline = [...Array(5).keys()].map((i) => ({ x: c.x + 40 * Math.cos((2 * Math.PI * i) / 5), y: c.y + 40 * Math.sin((2 * Math.PI * i) / 5) }));
  const inside = (p) => {
    let r = false;
    for (let i = 0, j = outline.length - 1; i < outline.length; j = i++) {
      const [a, b] = [outline[i], outline[j]];
      if (a.y > p.y !== b.y > p.y && p.x < ((b.x - a.x) * (p.y - a.y)) / (b.y - a.y) + a.x) r = !r;
    }
    return r;
  };
  const want = list.map((p, i) => (inside(p) ? i : -1)).filter((i) => i >= 0);
  await page.keyboard.down('Alt');
  await page.mouse.move(view.x + outline[0].x, view.y + outline[0].y);
  await page.mouse.down();
  for (const p of [...outline.slice(1), outline[0]]) await page.mouse.move(view.x + p.x, view.y + p.y, { steps: 3 });
  await page.mouse.up();
  await page.keyboard.up('Alt');
  const sel = (await hook(() => window.__editor.selection())).sort((a, b) => a - b);
  assert(want.includes(k) && JSON.stringify(sel) === JSON.stringify(want), `the lasso selected ${JSON.stringify(sel)}, expected ${JSON.stringify(want)}`);
  assert(JSON.stringify(await hook(() => window.__editor.camera())) !== '' && (await page.locator('#lasso').isHidden()), 'the lasso outline stays');
  await hook(() => window.__editor.select([]));
});

test('ux: clicking again at the same spot picks the handle behind', async () => {
  // From the side (3) the bar's cross-sections line up: handles lie on each other.
  let pair = null;
  for (const key of ['3', '1', '7']) {
    await page.locator('#view').focus();
    await page.keyboard.press(key);
    await settle();
    const list = await hook(() => window.__editor.handleScreen());
    const view = await box('#view');
    for (let a = 0; a < list.length && !pair; a++) {
      for (let b = a + 1; b < list.length && !pair; b++) {
        const d = Math.hypot(list[a].x - list[b].x, list[a].y - list[b].y);
        const alone = list.every((o, i) => i === a || i === b || Math.hypot(o.x - list[a].x, o.y - list[a].y) > 16);
        if (d < 3 && alone && list[a].x > 20 && list[a].x < view.width - 20 && list[a].y > 20 && list[a].y < view.height - 20) pair = { a, b, at: { x: view.x + (list[a].x + list[b].x) / 2, y: view.y + (list[a].y + list[b].y) / 2 } };
      }
    }
    if (pair) break;
  }
  assert(pair, 'no two handles lie on each other in the axis views');
  await page.mouse.click(pair.at.x, pair.at.y);
  const first = await hook(() => window.__editor.selection());
  await page.mouse.click(pair.at.x, pair.at.y);
  const second = await hook(() => window.__editor.selection());
  await page.mouse.click(pair.at.x, pair.at.y);
  const third = await hook(() => window.__editor.selection());
  const both = [pair.a, pair.b];
  assert(first.length === 1 && second.length === 1 && both.includes(first[0]) && both.includes(second[0]) && first[0] !== second[0], `two clicks selected ${first} then ${second}, expected ${pair.a} and ${pair.b} in turn`);
  assert(third[0] === first[0], `the third click selected ${third}, expected ${first} again`);
  await hook(() => window.__editor.select([]));
  await page.keyboard.press('Home');
  await settle();
});

test('ux: hide mesh, hide cage and x-ray', async () => {
  const normal = await shot('ux-show-normal');
  const toggle = async (label, on) => {
    const input = control(label).locator('input');
    if (on) await input.check();
    else await input.uncheck();
    await settle();
  };
  await toggle('hide mesh', true);
  const noMesh = await shot('ux-hide-mesh');
  assert(share(noMesh, isOrange) < 0.002 && share(noMesh, isBlue) > 0.002, `hide mesh: orange ${share(noMesh, isOrange)}, blue ${share(noMesh, isBlue)}`);
  await toggle('hide mesh', false);
  await toggle('hide cage', true);
  const noCage = await shot('ux-hide-cage');
  assert(share(noCage, isBlue) < 0.0005 && share(noCage, isOrange) > 0.05, `hide cage: blue ${share(noCage, isBlue)}, orange ${share(noCage, isOrange)}`);
  await toggle('hide cage', false);
  await toggle('x-ray', true);
  const xray = await shot('ux-xray');
  assert(share(xray, isOrange) < 0.5 * share(normal, isOrange), `x-ray: the mesh is as opaque as before (orange ${share(xray, isOrange)} of ${share(normal, isOrange)})`);
  assert(share(xray, isBlue) > 0.5 * share(normal, isBlue), `x-ray hides the cage (blue ${share(xray, isBlue)} of ${share(normal, isBlue)})`);
  await toggle('x-ray', false);
});

test('ux: the influence view paints the weight of the selected cage vertex, with a colour bar', async () => {
  const k = await loneHandle();
  await hook((k) => window.__editor.select([k]), k);
  await settle();
  const plain = share(await shot('ux-influence-before'), isOrange);
  await control('influence of the selected vertex').locator('input').check();
  const inf = await hook(() => window.__editor.influence());
  assert(inf && inf.vertex === k, `the influence view shows ${JSON.stringify(inf?.vertex)}, expected ${k}`);
  const mesh = await hook(() => window.__editor.meshPositions());
  const rest = await hook(() => window.__editor.restCage());
  const v = vertexOf(rest, k);
  let near = 0;
  let far = 0;
  for (let p = 0; p < mesh.length / 3; p++) {
    const d = dist([mesh[3 * p], mesh[3 * p + 1], mesh[3 * p + 2]], v);
    if (d < dist(vertexOf(mesh, near), v)) near = p;
    if (d > dist(vertexOf(mesh, far), v)) far = p;
  }
  assert(inf.weights.length === mesh.length / 3, `${inf.weights.length} weights for ${mesh.length / 3} points`);
  assert(inf.weights[near] > 4 * inf.weights[far], `the nearest point's weight ${inf.weights[near]} is not well above the farthest's ${inf.weights[far]}`);
  const bar = (await page.locator('#influence-bar').textContent()) ?? '';
  const max = Math.max(...inf.weights);
  assert(bar.includes(`cage vertex ${k + 1}`) && bar.includes(max.toPrecision(3)), `the colour bar reads '${bar}' (vertex ${k + 1}, max ${max.toPrecision(3)})`);
  const img = await shot('ux-influence');
  assert(share(img, isOrange) < 0.01, `the mesh is still orange (${share(img, isOrange)})`);
  await page.screenshot({ path: join(shots, 'ux-influence-page.png') });
  // Side by side: view B paints Green's φ of the same vertex, with its own range on the bar.
  await control('side by side').locator('select').selectOption({ label: 'Green' });
  await page.waitForFunction(() => window.__editor.compare === 'green', null, { timeout: 60_000 });
  const green = await hook(() => window.__editor.influence('green'));
  assert(green && green.weights[near] > 4 * green.weights[far], `Green's weight near ${green?.weights[near]}, far ${green?.weights[far]}`);
  const rows = await page.locator('#influence-bar .bar-row').allTextContents();
  assert(rows.length === 2 && /^Somigliana/.test(rows[0]) && /^Green/.test(rows[1]) && rows[1].includes(Math.max(...green.weights).toPrecision(3)), `the colour bar rows read ${JSON.stringify(rows)}`);
  await page.screenshot({ path: join(shots, 'ux-influence-side-by-side.png') });
  const painted = await shot('ux-influence-b', '#view2');
  await control('influence of the selected vertex').locator('input').uncheck();
  await settle();
  const plainB = await shot('ux-influence-b-off', '#view2');
  assert(pixelDiff(painted, plainB) > 0.02 * painted.width * painted.height, `view B looks the same painted and not (${pixelDiff(painted, plainB)} pixels differ)`);
  await control('influence of the selected vertex').locator('input').check();
  await hook(() => window.__editor.influence());
  await control('side by side').locator('select').selectOption({ label: 'off' });
  await page.waitForFunction(() => window.__editor.compare === null);
  await control('influence of the selected vertex').locator('input').uncheck();
  await settle();
  const after = share(await shot('ux-influence-off'), isOrange);
  assert(after > 0.9 * plain && plain > 0.02, `the mesh stays painted after the influence view is off (orange ${after}, before ${plain})`);
  assert(await page.locator('#influence-bar').isHidden(), 'the colour bar stays');
});

test('ux: a damaged #state= link shows a typed, readable message and opens the sample bar, which works', async ({ browser }) => {
  // A context of its own: its autosave must not replace the story's.
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
  const p = await ctx.newPage();
  const own = [];
  watchErrors(p, own, 'damaged link');
  const good = await hook(() => window.__editor.stateUrl());
  const damaged = `${good.split('#')[0]}#state=${good.split('#state=')[1].slice(0, 17)}x`;
  await p.goto(damaged, { waitUntil: 'load' });
  await p.waitForFunction(() => window.__editor?.ready === true, null, { timeout: 90_000 });
  await p.evaluate(() => window.__editor.settled());
  await p.waitForSelector('#error:not([hidden])', { timeout: 10_000 });
  const title = (await p.locator('#error-title').textContent()) ?? '';
  const message = (await p.locator('#error-message').textContent()) ?? '';
  assert(/StateError \[bad-state\]/.test(title) && /state in the link is not readable/.test(message) && /sample bar/.test(message), `a damaged link shows '${title}: ${message}'`);
  assert(!/SyntaxError|InvalidCharacterError|DOMException|JSON/.test(title + message), `a raw parser error: ${title}: ${message}`);
  assert((await p.evaluate(() => window.__editor.model)) === 'bar', 'no sample bar after a damaged link');
  // Still usable: the message closes, and an arrow key moves a selected handle (one undo step).
  await p.click('#error-close');
  assert(await p.locator('#error').isHidden(), 'the message does not close');
  await p.evaluate(() => window.__editor.select([0]));
  const c0 = await p.evaluate(() => window.__editor.cage());
  await p.locator('#view').focus();
  await p.keyboard.press('ArrowRight');
  await p.evaluate(() => window.__editor.settled());
  const c1 = await p.evaluate(() => window.__editor.cage());
  assert(c1.some((x, i) => x !== c0[i]), 'after a damaged link the arrow key moves nothing');
  await p.keyboard.press('Control+z');
  await p.evaluate(() => window.__editor.settled());
  assert(JSON.stringify(await p.evaluate(() => window.__editor.cage())) === JSON.stringify(c0), 'after a damaged link undo does not work');
  assert(own.length === 0, own.join('\n'));
  await ctx.close();
});

test('ux: no console errors or page errors during the whole run', async () => {
  assert(errors.length === 0, errors.join('\n'));
});
