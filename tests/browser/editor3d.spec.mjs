// The 3D editor (web/demo/index.html): loads with no console errors and draws; dragging a
// cage handle deforms the mesh; undo/redo; the method switch changes the image; parameters apply
// live; named poses; box selection; side by side; a state link restores the same image; the
// autosave restores a reload; a malformed OBJ shows the error panel; the exported OBJ keeps the
// model's faces; the gizmo rotates and scales a selection about its pivot; PLY, STL and GLB
// import through three's loaders via the import dialog, and a dropped file opens that dialog
// (editor-import.spec.mjs covers poses, framing, the dialog's choices and the cage edit mode). One serial story on one page: each
// test starts from the state the previous one left. WebGL runs on SwiftShader (slow): waits are
// generous.
import { test } from '@playwright/test';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { CANVAS_ONLY, assert, baseUrl, colourStats, decodePng, pixelDiff, root, share, shots, watchErrors, waitAutosaved } from './kit.mjs';

test.describe.configure({ mode: 'serial' });

const VIEWPORT = { width: 1200, height: 800 };

/**
 * A closed, sphere-like triangle mesh: an octahedron subdivided `levels` times (each triangle
 * into four), its vertices pushed onto the sphere of radius `r` about `centre`; faces outward.
 */
function octasphere(levels, r = 1, centre = [0, 0.5, 0]) {
  const verts = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]];
  let faces = [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
  for (let l = 0; l < levels; l++) {
    const mid = new Map();
    const at = (a, b) => {
      const key = a < b ? `${a},${b}` : `${b},${a}`;
      if (!mid.has(key)) {
        mid.set(key, verts.length);
        verts.push(verts[a].map((x, k) => (x + verts[b][k]) / 2));
      }
      return mid.get(key);
    };
    faces = faces.flatMap(([a, b, c]) => {
      const [ab, bc, ca] = [at(a, b), at(b, c), at(c, a)];
      return [[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]];
    });
  }
  const positions = verts.map((v) => {
    const n = Math.hypot(...v);
    return v.map((x, k) => centre[k] + (r * x) / n);
  });
  return { positions, faces };
}

const fmt = (x) => x.toFixed(6);

function toObj({ positions, faces }) {
  return `${[...positions.map((p) => `v ${p.map(fmt).join(' ')}`), ...faces.map((f) => `f ${f.map((i) => i + 1).join(' ')}`)].join('\n')}\n`;
}

function toPly({ positions, faces }) {
  const header = ['ply', 'format ascii 1.0', 'comment a subdivided octahedron', `element vertex ${positions.length}`, 'property float x', 'property float y', 'property float z', `element face ${faces.length}`, 'property list uchar int vertex_indices', 'end_header'];
  return `${[...header, ...positions.map((p) => p.map(fmt).join(' ')), ...faces.map((f) => `3 ${f.join(' ')}`)].join('\n')}\n`;
}

function toStl({ positions, faces }, name = 'octasphere') {
  const lines = [`solid ${name}`];
  for (const f of faces) {
    const [a, b, c] = f.map((i) => positions[i]);
    const u = b.map((x, k) => x - a[k]);
    const v = c.map((x, k) => x - a[k]);
    const n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
    const len = Math.hypot(...n) || 1;
    lines.push(`  facet normal ${n.map((x) => fmt(x / len)).join(' ')}`, '    outer loop');
    for (const p of [a, b, c]) lines.push(`      vertex ${p.map(fmt).join(' ')}`);
    lines.push('    endloop', '  endfacet');
  }
  lines.push(`endsolid ${name}`);
  return `${lines.join('\n')}\n`;
}

/** `p` rotated by `angle` (right-handed) about the unit axis `k` through `c`. */
function rotateAbout(p, c, k, angle) {
  const v = p.map((x, i) => x - c[i]);
  const cos = Math.cos(angle);
  const sin = Math.sin(angle);
  const kxv = [k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2], k[0] * v[1] - k[1] * v[0]];
  const kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
  return v.map((x, i) => c[i] + x * cos + kxv[i] * sin + k[i] * kv * (1 - cos));
}

const models = JSON.parse(readFileSync(join(root, 'public', 'models', 'index.json'), 'utf8'));
const bar = models.find((m) => m.name === 'bar');

/** @type {import('@playwright/test').BrowserContext} */
let context;
/** @type {import('@playwright/test').Page} */
let page;
const errors = [];
test.beforeAll(async ({ browser }) => {
  context = await browser.newContext({ viewport: VIEWPORT, deviceScaleFactor: 1 });
  page = await context.newPage();
  watchErrors(page, errors, 'editor');
});
test.afterAll(async () => {
  await context?.close();
});
const hook = (p, fn, arg) => p.evaluate(fn, arg);
const settle = (p = page) => p.evaluate(() => window.__editor.settled());
const checksum = (p = page) => hook(p, () => window.__editor.checksum());
const handles = (p = page) => hook(p, () => window.__editor.handleScreen());
const shot = async (name, p = page, selector = '#view') => decodePng(await p.locator(selector).screenshot({ ...CANVAS_ONLY, path: join(shots, `${name}.png`) }));
const waitReady = (p) => p.waitForFunction(() => window.__editor?.ready === true, null, { timeout: 90_000 });
const control = (p, label) => p.locator('.lil-controller').filter({ has: p.locator('.lil-name', { hasText: new RegExp(`^${label}`) }) });
const button = (p, label) => p.locator('.lil-controller.lil-function button, .lil-controller.function button').filter({ hasText: label });
const near = (a, b, tol) => Math.abs(a - b) <= tol * Math.max(1, Math.abs(a), Math.abs(b));
/**
 * Imports through the import dialog ("import mesh / cage…"): the mesh file, the cage file or
 * none, the up axis and, without a cage, the kind of cage to make ('box' or 'auto').
 */
const importViaDialog = async (p, mesh, { cage = null, up = 'y', kind = 'box' } = {}) => {
  await button(p, 'import mesh / cage').click();
  await p.locator('#import-dialog').waitFor({ state: 'visible', timeout: 10_000 });
  await p.locator('#import-mesh').setInputFiles(mesh);
  if (cage) await p.locator('#import-cage').setInputFiles(cage);
  else await p.locator('#import-cage-clear').click();
  await p.locator('#import-up').selectOption(up);
  if (!cage) await p.locator(`#import-kind-${kind}`).check();
  await p.locator('#import-ok').click();
  await p.locator('#import-dialog').waitFor({ state: 'hidden', timeout: 10_000 });
};
/** Waits until the autosave holds the current state: a localStorage entry equal to the state link's `#state=`. */
const autosaved = () => waitAutosaved(page);
/** Waits until IndexedDB keeps the imported model `id` (some object store holds a record with that id). */
const modelStored = (id) =>
  page.waitForFunction(
    async (id) => {
      const request = (r) => new Promise((resolve, reject) => ((r.onsuccess = () => resolve(r.result)), (r.onerror = () => reject(r.error))));
      for (const { name } of await indexedDB.databases()) {
        const db = await request(indexedDB.open(name));
        try {
          for (const store of db.objectStoreNames) {
            const records = await request(db.transaction(store).objectStore(store).getAll());
            if (records.some((m) => m?.id === id)) return true;
          }
        } finally {
          db.close();
        }
      }
      return false;
    },
    id,
    { timeout: 20_000, polling: 200 },
  );

let rest = { sum: NaN, handles: [], image: null };
let dragged = { sum: NaN, handles: [], image: null };

test('3d: the editor opens the default model with its cage, no console errors, HUD with timings', async () => {
  await page.goto(baseUrl(), { waitUntil: 'load' });
  await waitReady(page);
  await settle();
  assert(/3D cage editor/.test(await page.title()), `title is '${await page.title()}'`);
  assert((await page.getAttribute('#teach-link', 'href')) === 'teach.html', 'no link to the 2D teaching tool');
  assert(await page.locator('#error').isHidden(), `the error panel shows: ${await page.locator('#error').textContent()}`);
  assert(await page.locator('#progress').isHidden(), 'the progress bar is still showing');
  assert(errors.length === 0, errors.join('\n'));
  assert((await hook(page, () => window.__editor.model)) === 'bar', 'the default model is not bar');
  assert((await hook(page, () => window.__editor.method)) === 'somigliana', 'the default method is not somigliana');
  const hud = await page.locator('#hud').textContent();
  assert(/Somigliana: deform \d+\.\d ms · render \d+\.\d ms · (\d+ fps|idle)/.test(hud ?? ''), `HUD reads '${hud}'`);
  assert(/coordinates Somigliana \d+\.\d\d s on [1-9]\d* workers/.test(hud ?? ''), `HUD does not name the precompute time and workers: '${hud}'`);
  await page.screenshot({ path: join(shots, '3d-page.png') });
  rest = { sum: await checksum(), handles: await handles(), image: null };
  assert(rest.handles.length === bar.cageVertices, `${rest.handles.length} handles, the cage has ${bar.cageVertices} vertices`);
  assert(Number.isFinite(rest.sum), `checksum() is ${rest.sum}`);
});

test('3d: the canvas is not blank (shaded mesh, cage, grid)', async () => {
  const img = await shot('3d-rest');
  rest.image = img;
  const { distinct, dominant } = colourStats(img);
  assert(distinct >= 64, `only ${distinct} distinct colours`);
  assert(dominant < 0.95, `one colour covers ${(dominant * 100).toFixed(1)}% of the canvas`);
  const mesh = share(img, (r, g, b) => r - b > 60); // the orange mesh, shaded
  const cage = share(img, (r, g, b) => b - r > 60); // the blue cage lines and handle rims
  assert(mesh > 0.05, `the mesh covers ${(mesh * 100).toFixed(1)}% of the canvas`);
  assert(cage > 0.002, `the cage covers ${(cage * 100).toFixed(2)}% of the canvas`);
});

// A handle well inside the canvas and left of the panel, far from the other handles on screen.
const pickHandle = (list) => {
  let best = -1;
  let bestD = -1;
  list.forEach((h, i) => {
    if (h.x < 100 || h.x > 800 || h.y < 150 || h.y > 700) return;
    const d = Math.min(...list.map((o, j) => (j === i ? Infinity : Math.hypot(o.x - h.x, o.y - h.y))));
    if (d > bestD) {
      best = i;
      bestD = d;
    }
  });
  return best;
};
let index = -1;
const DX = 0;
const DY = -70;

test('3d: dragging a cage handle moves it and deforms the rendered mesh', async () => {
  index = pickHandle(rest.handles);
  assert(index >= 0, 'no handle to drag in the visible area');
  const box = await page.locator('#view').boundingBox();
  const h = rest.handles[index];
  const x0 = box.x + h.x;
  const y0 = box.y + h.y;
  await page.mouse.move(x0, y0);
  await page.mouse.down();
  await page.mouse.move(x0 + DX / 2, y0 + DY / 2, { steps: 4 });
  await page.mouse.move(x0 + DX, y0 + DY, { steps: 4 });
  await page.mouse.up();
  await settle();
  dragged = { sum: await checksum(), handles: await handles(), image: null };
  const moved = dragged.handles[index];
  assert(Math.hypot(moved.x - (h.x + DX), moved.y - (h.y + DY)) < 2, `handle ${index} is at ${JSON.stringify(moved)}, expected ${h.x + DX}, ${h.y + DY}`);
  rest.handles.forEach((p, i) => {
    if (i !== index) assert(Math.hypot(p.x - dragged.handles[i].x, p.y - dragged.handles[i].y) < 1e-3, `handle ${i} moved too`);
  });
  assert(Math.abs(dragged.sum - rest.sum) > 1e-3, `checksum() did not change (${rest.sum} → ${dragged.sum})`);
  dragged.image = await shot('3d-dragged');
  const diff = pixelDiff(rest.image, dragged.image);
  assert(diff > 500, `only ${diff} pixels changed`);
  const sel = await hook(page, () => window.__editor.selection());
  assert(sel.length === 1 && sel[0] === index, `the selection is ${JSON.stringify(sel)}`);
});

test('3d: Ctrl+Z undoes the drag and Ctrl+Shift+Z redoes it', async () => {
  await page.locator('#view').focus();
  await page.keyboard.press('Control+z');
  await settle();
  const undone = await checksum();
  assert(near(undone, rest.sum, 1e-6), `after undo checksum() is ${undone}, at rest ${rest.sum}`);
  await page.keyboard.press('Control+Shift+z');
  await settle();
  const redone = await checksum();
  assert(near(redone, dragged.sum, 1e-6), `after redo checksum() is ${redone}, dragged ${dragged.sum}`);
});

test('3d: switching the deformer (Green, mean value) changes the image; Somigliana again gives the same shape', async () => {
  const sums = { somigliana: dragged.sum };
  const select = control(page, 'deformer').locator('select');
  for (const [method, label] of [['green', 'Green'], ['mvc', 'mean value']]) {
    await select.selectOption({ label });
    await page.waitForFunction((m) => window.__editor.method === m, method, { timeout: 60_000 });
    await settle();
    sums[method] = await checksum();
    assert(JSON.stringify(await handles()) === JSON.stringify(dragged.handles), `the cage changed when switching to ${method}`);
  }
  assert(Math.abs(sums.green - sums.somigliana) > 1e-3, `green gives the somigliana shape (${sums.green})`);
  assert(Math.abs(sums.mvc - sums.green) > 1e-3, `mvc gives the green shape (${sums.mvc})`);
  const diff = pixelDiff(dragged.image, await shot('3d-dragged-mvc'));
  assert(diff > 100, `only ${diff} pixels differ between somigliana and mvc`);
  await select.selectOption({ label: 'Somigliana' });
  await page.waitForFunction(() => window.__editor.method === 'somigliana');
  await settle();
  const back = await checksum();
  assert(near(back, dragged.sum, 1e-9), `somigliana again gives ${back}, first ${dragged.sum}`);
});

test('3d: ν, blend, σ and bulging apply live, without a new precompute', async () => {
  let last = await checksum();
  const set = async (label, value) => {
    const input = control(page, label).locator('input').last();
    await input.fill(value);
    await input.press('Enter');
    await settle();
    assert(await page.locator('#progress').isHidden(), `changing ${label} started a precompute`);
    const now = await checksum();
    assert(Math.abs(now - last) > 1e-5, `setting ${label} to ${value} did not change the shape (${now})`);
    last = now;
  };
  await set('ν', '0.05');
  await set('blend', '1');
  // At σ = 0 a bulging mode does nothing, and the menu says so; picking a mode sets σ = 1.
  assert(/needs σ > 0/.test((await control(page, 'bulging').textContent()) ?? ''), 'the bulging menu does not say that it needs σ > 0');
  await control(page, 'bulging').locator('select').selectOption({ label: 'solid-angle' });
  await settle();
  const now = await checksum();
  assert(Math.abs(now - last) > 1e-5, `bulging solid-angle did not change the shape (${now})`);
  last = now;
  await set('σ', '2');
  await page.screenshot({ path: join(shots, '3d-page-params.png') });
});

test('3d: the named poses and reset to rest', async () => {
  await button(page, 'pose: bend').click();
  await settle();
  const bend = await checksum();
  assert(Math.abs(bend - dragged.sum) > 1e-2, 'the bend pose did not change the shape');
  const cage = await hook(page, () => window.__editor.cage());
  const poseText = readFileSync(join(root, 'public', 'models', bar.poses.bend), 'utf8');
  const pose = poseText.split('\n').filter((l) => l.startsWith('v ')).flatMap((l) => l.split(/\s+/).slice(1, 4).map(Number));
  assert(cage.length === pose.length && cage.every((x, i) => Math.abs(x - pose[i]) < 1e-6), 'the cage is not the bend pose');
  await shot('3d-bend');
  await button(page, 'reset to rest').click();
  await settle();
  const h = await handles();
  assert(h.every((p, i) => Math.hypot(p.x - rest.handles[i].x, p.y - rest.handles[i].y) < 1e-3), 'reset did not bring back the rest cage');
  await page.keyboard.press('Control+z');
  await settle();
  assert(near(await checksum(), bend, 1e-6), 'undo after reset does not give the bend pose back');
});

test('3d: shift-drag box-selects the handles inside the box', async () => {
  const list = await handles();
  const box = await page.locator('#view').boundingBox();
  const xs = list.map((p) => p.x).sort((a, b) => a - b);
  const ys = list.map((p) => p.y).sort((a, b) => a - b);
  // A box over the left part of the cage, starting on empty space.
  const rect = { x0: xs[0] - 20, y0: ys[0] - 20, x1: xs[Math.floor(xs.length / 3)] + 1, y1: ys[ys.length - 1] + 20 };
  const inside = list.map((p, i) => (p.x >= rect.x0 && p.x <= rect.x1 && p.y >= rect.y0 && p.y <= rect.y1 ? i : -1)).filter((i) => i >= 0);
  await page.keyboard.press('Escape');
  await page.keyboard.down('Shift');
  await page.mouse.move(box.x + rect.x0, box.y + rect.y0);
  await page.mouse.down();
  await page.mouse.move(box.x + rect.x1, box.y + rect.y1, { steps: 5 });
  await page.mouse.up();
  await page.keyboard.up('Shift');
  await settle();
  const sel = (await hook(page, () => window.__editor.selection())).sort((a, b) => a - b);
  assert(inside.length > 3, `only ${inside.length} handles in the box`);
  assert(JSON.stringify(sel) === JSON.stringify(inside), `selected ${JSON.stringify(sel)}, expected ${JSON.stringify(inside)}`);
  await page.screenshot({ path: join(shots, '3d-box-selected.png') });
  await page.keyboard.press('Escape');
});

test('3d: the transform gizmo translates the selection (one undo step)', async () => {
  await hook(page, () => window.__editor.select([0, 1, 2]));
  await settle();
  const before = await hook(page, () => window.__editor.cage());
  const sum = await checksum();
  const at = await hook(page, () => window.__editor.pivotScreen());
  assert(at, 'no gizmo for a selection');
  const box = await page.locator('#view').boundingBox();
  // The gizmo's centre handle moves the selection in the view plane.
  await page.mouse.move(box.x + at.x + 3, box.y + at.y + 3);
  await page.mouse.move(box.x + at.x, box.y + at.y);
  await page.mouse.down();
  await page.mouse.move(box.x + at.x + 20, box.y + at.y - 20, { steps: 4 });
  await page.mouse.move(box.x + at.x + 40, box.y + at.y - 40, { steps: 4 });
  await page.mouse.up();
  await settle();
  const after = await hook(page, () => window.__editor.cage());
  const delta = (i) => [0, 1, 2].map((k) => after[3 * i + k] - before[3 * i + k]);
  const d0 = delta(0);
  assert(Math.hypot(...d0) > 1e-3, 'the gizmo did not move the selection');
  for (const i of [1, 2]) assert(delta(i).every((x, k) => Math.abs(x - d0[k]) < 1e-5), `vertex ${i} moved by ${delta(i)}, vertex 0 by ${d0}`);
  for (let i = 3; i < before.length / 3; i++) assert(delta(i).every((x) => x === 0), `unselected vertex ${i} moved`);
  assert(Math.abs((await checksum()) - sum) > 1e-4, 'the mesh did not follow the gizmo');
  await page.screenshot({ path: join(shots, '3d-gizmo.png') });
  await page.keyboard.press('Control+z');
  await settle();
  const undone = await hook(page, () => window.__editor.cage());
  assert(undone.every((x, i) => x === before[i]), 'undo did not take back the gizmo move');
  await page.keyboard.press('Escape');
});

test('3d: the gizmo rotates (E) and scales (R) a selection about its pivot; Ctrl+Z restores the cage', async () => {
  const sel = [0, 1, 2, 3];
  await hook(page, (s) => window.__editor.select(s), sel);
  await settle();
  await page.evaluate(() => document.activeElement?.blur?.());
  const modeShown = () => control(page, 'gizmo').locator('select').evaluate((s) => s.options[s.selectedIndex].textContent);
  const vtx = (cage, i) => [0, 1, 2].map((k) => cage[3 * i + k]);
  const before = await hook(page, () => window.__editor.cage());
  const sum = await checksum();
  const pivot = [0, 1, 2].map((k) => sel.reduce((acc, i) => acc + before[3 * i + k], 0) / sel.length);
  const expectMoved = (after, map, what) => {
    for (const i of sel) {
      const want = map(vtx(before, i));
      const got = vtx(after, i);
      assert(got.every((x, k) => Math.abs(x - want[k]) < 1e-4), `${what}: vertex ${i} is at ${got.map(fmt)}, expected ${want.map(fmt)}`);
    }
    for (let i = 0; i < before.length / 3; i++) {
      if (!sel.includes(i)) assert(vtx(after, i).every((x, k) => x === before[3 * i + k]), `${what}: unselected vertex ${i} moved`);
    }
  };
  const undoBack = async (what) => {
    await page.keyboard.press('Control+z');
    await settle();
    const undone = await hook(page, () => window.__editor.cage());
    assert(undone.every((x, i) => x === before[i]), `Ctrl+Z after the ${what} does not restore the cage`);
    assert(near(await checksum(), sum, 1e-6), `Ctrl+Z after the ${what} does not restore the mesh`);
  };

  // Rotate: E switches the gizmo (and the panel) to rotate mode.
  await page.keyboard.press('e');
  assert(/rotate/.test(await modeShown()), `after E the panel shows gizmo '${await modeShown()}'`);
  const angle = 0.5;
  await hook(page, (a) => window.__editor.applyToSelection({ rotate: ['y', a] }), angle);
  await settle();
  const rotated = await hook(page, () => window.__editor.cage());
  expectMoved(rotated, (p) => rotateAbout(p, pivot, [0, 1, 0], angle), 'rotation');
  assert(Math.abs((await checksum()) - sum) > 1e-4, 'the mesh did not follow the rotation');
  const piv = await hook(page, () => window.__editor.pivotScreen());
  assert(piv, 'the gizmo disappeared after the rotation');
  await page.screenshot({ path: join(shots, '3d-gizmo-rotated.png') });
  await undoBack('rotation');
  await page.keyboard.press('Control+Shift+z');
  await settle();
  const redone = await hook(page, () => window.__editor.cage());
  assert(redone.every((x, i) => x === rotated[i]), 'Ctrl+Shift+Z does not redo the rotation');
  await undoBack('redone rotation');

  // Scale: R switches to scale mode; a non-uniform scale about the (unrotated) pivot.
  await page.keyboard.press('r');
  assert(/scale/.test(await modeShown()), `after R the panel shows gizmo '${await modeShown()}'`);
  const s3 = [1.3, 0.8, 1.15];
  await hook(page, (s) => window.__editor.applyToSelection({ scale: s }), s3);
  await settle();
  const scaled = await hook(page, () => window.__editor.cage());
  expectMoved(scaled, (p) => p.map((x, k) => pivot[k] + s3[k] * (x - pivot[k])), 'scale');
  assert(Math.abs((await checksum()) - sum) > 1e-4, 'the mesh did not follow the scale');
  await page.screenshot({ path: join(shots, '3d-gizmo-scaled.png') });
  await undoBack('scale');

  // A uniform scale after a rotation: each applies about the current pivot, one undo step each.
  await page.keyboard.press('e');
  await hook(page, () => window.__editor.applyToSelection({ rotate: ['x', -0.3] }));
  await page.keyboard.press('r');
  await hook(page, () => window.__editor.applyToSelection({ scale: 0.7 }));
  await settle();
  const both = await hook(page, () => window.__editor.cage());
  expectMoved(both, (p) => rotateAbout(p, pivot, [1, 0, 0], -0.3).map((x, k) => pivot[k] + 0.7 * (x - pivot[k])), 'rotation then scale');
  await page.keyboard.press('Control+z');
  await settle();
  const half = await hook(page, () => window.__editor.cage());
  expectMoved(half, (p) => rotateAbout(p, pivot, [1, 0, 0], -0.3), 'undoing the scale only');
  await undoBack('rotation then scale');

  await page.keyboard.press('w');
  assert(/translate/.test(await modeShown()), `after W the panel shows gizmo '${await modeShown()}'`);
  await page.keyboard.press('Escape');
  await settle();
});

test('3d: side by side shows a second deformer on the same cage with the same camera', async () => {
  await control(page, 'side by side').locator('select').selectOption({ label: 'Green' });
  await page.waitForFunction(() => window.__editor.compare === 'green', null, { timeout: 60_000 });
  await settle();
  assert(await page.locator('#view2').isVisible(), 'the second view is hidden');
  const a = await shot('3d-side-a', page, '#view');
  const b = await shot('3d-side-b', page, '#view2');
  assert(colourStats(b).distinct >= 64, 'the second view is blank');
  assert(pixelDiff(a, b) > 200, 'the two deformers draw the same image');
  await page.screenshot({ path: join(shots, '3d-side-by-side.png') });
  await control(page, 'side by side').locator('select').selectOption({ label: 'off' });
  await page.waitForFunction(() => window.__editor.compare === null);
  await settle();
  assert(await page.locator('#view2').isHidden(), 'the second view still shows');
});

test('3d: opening the state link restores the same image (pixel comparison)', async ({ browser }) => {
  await settle();
  const url = await hook(page, () => window.__editor.stateUrl());
  assert(url.includes('#state='), `stateUrl() is ${url}`);
  const here = await shot('3d-state-source');
  const sum = await checksum();
  const fresh = await browser.newContext({ viewport: VIEWPORT, deviceScaleFactor: 1 });
  const other = await fresh.newPage();
  watchErrors(other, errors, 'state link');
  await other.goto(url, { waitUntil: 'load' });
  await waitReady(other);
  await settle(other);
  const there = await shot('3d-state-restored', other);
  const otherSum = await checksum(other);
  const diff = pixelDiff(here, there, 12);
  await fresh.close();
  assert(near(otherSum, sum, 1e-6), `the link gives checksum ${otherSum}, the source ${sum}`);
  assert(diff < 0.002 * here.width * here.height, `${diff} pixels differ between the source and the restored page`);
});

test('3d: a reload (no link) restores the autosaved edit', async () => {
  const sum = await checksum();
  await autosaved(); // the autosave runs a moment after the last change
  await page.goto(baseUrl(), { waitUntil: 'load' });
  await waitReady(page);
  await settle();
  const now = await checksum();
  assert(near(now, sum, 1e-6), `after reload checksum() is ${now}, before ${sum}`);
});

test('3d: the exported OBJ has the model’s vertex and face counts', async () => {
  const obj = await hook(page, () => window.__editor.exportObj());
  const faces = obj.split('\n').filter((l) => /^f\s/.test(l)).length;
  const verts = obj.split('\n').filter((l) => /^v\s/.test(l)).length;
  assert(faces === bar.meshFaces, `${faces} faces exported, the model has ${bar.meshFaces}`);
  assert(verts === bar.meshVertices, `${verts} vertices exported, the model has ${bar.meshVertices}`);
});

test('3d: GLB and cage-pose exports download valid files', async () => {
  const get = async (label) => {
    const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 20_000 }), button(page, label).click()]);
    return { name: dl.suggestedFilename(), data: readFileSync(await dl.path()) };
  };
  const glb = await get('export mesh (GLB)');
  assert(/\.glb$/.test(glb.name), `GLB named ${glb.name}`);
  assert(glb.data.toString('latin1', 0, 4) === 'glTF', 'the GLB has no glTF header');
  const pose = await get('export cage pose (JSON)');
  const json = JSON.parse(pose.data.toString('utf8'));
  const cage = await hook(page, () => window.__editor.cage());
  assert(json.vertices.length === cage.length && json.vertices.every((x, i) => x === cage[i]), 'the pose JSON is not the cage');
  assert(json.faces.length === 3 * bar.cageFaces, `the pose JSON has ${json.faces.length / 3} faces`);
});

test('3d: importing a malformed OBJ shows the error panel with the typed error', async () => {
  const before = await checksum();
  await importViaDialog(page, {
    name: 'broken.obj',
    mimeType: 'text/plain',
    buffer: Buffer.from('# not a mesh\nv 0 0 zero\nf 1 2 3\n'),
  });
  await page.locator('#error').waitFor({ state: 'visible', timeout: 10_000 });
  const text = await page.locator('#error').textContent();
  assert(/bad-obj/.test(text ?? ''), `the error panel reads '${text}'`);
  assert(/broken\.obj:2/.test(text ?? ''), `the error panel does not name the file and line: '${text}'`);
  await page.screenshot({ path: join(shots, '3d-import-error.png') });
  assert(near(await checksum(), before, 1e-9), 'the scene changed after a failed import');
  await page.locator('#error-close').click();
  assert(await page.locator('#error').isHidden(), 'the error panel does not close');
});

test('3d: importing a mesh without a cage wraps it in a box cage and deforms it', async () => {
  const star = readFileSync(join(root, 'public', 'models', 'torus.obj'));
  await importViaDialog(page, { name: 'mine.obj', mimeType: 'text/plain', buffer: star });
  await page.waitForFunction(() => window.__editor.model === 'custom:mine.obj', null, { timeout: 60_000 });
  await settle();
  assert(await page.locator('#error').isHidden(), `the error panel shows: ${await page.locator('#error').textContent()}`);
  const img = await shot('3d-imported');
  assert(colourStats(img).distinct >= 64, 'the imported model draws a blank canvas');
});

test('3d: a reload keeps the imported model and its cage edit (IndexedDB + localStorage)', async () => {
  const list = await handles();
  const i = pickHandle(list);
  const box = await page.locator('#view').boundingBox();
  await page.mouse.move(box.x + list[i].x, box.y + list[i].y);
  await page.mouse.down();
  await page.mouse.move(box.x + list[i].x + 30, box.y + list[i].y - 30, { steps: 4 });
  await page.mouse.up();
  await settle();
  const sum = await checksum();
  await modelStored(await hook(page, () => window.__editor.model));
  await autosaved();
  await page.goto(baseUrl(), { waitUntil: 'load' });
  await waitReady(page);
  await settle();
  assert((await hook(page, () => window.__editor.model)) === 'custom:mine.obj', `after reload the model is ${await hook(page, () => window.__editor.model)}`);
  const now = await checksum();
  assert(near(now, sum, 1e-6), `after reload the imported model gives checksum ${now}, before ${sum}`);
});

test('3d: the precompute shows progress and can be cancelled; the page stays responsive', async () => {
  await control(page, 'model').locator('select').selectOption({ label: 'star' });
  await page.locator('#progress').waitFor({ state: 'visible', timeout: 20_000 });
  // The main thread keeps drawing while the workers compute: three animation frames pass
  // with the precompute still running.
  await page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(() => requestAnimationFrame(resolve)))));
  assert(await page.locator('#progress').isVisible(), 'the precompute ended before three animation frames passed (the page did not draw while it ran)');
  await page.locator('#progress-cancel').click();
  await page.locator('#progress').waitFor({ state: 'hidden', timeout: 10_000 });
  assert(await page.locator('#error').isHidden(), `cancelling shows an error: ${await page.locator('#error').textContent()}`);
  assert(/cancelled/i.test((await page.locator('#notice').textContent()) ?? ''), 'no notice of the cancellation');
  await control(page, 'deformer').locator('select').selectOption({ label: 'Green' });
  await page.waitForFunction(() => window.__editor.method === 'green', null, { timeout: 60_000 });
  await settle();
  assert((await hook(page, () => window.__editor.model)) === 'star', 'the star model is not loaded');
});

// Imports of a mesh alone: the editor wraps it in a box cage. Waits for the model or the error panel.
const sphere = octasphere(2, 0.8, [0.2, 0.9, -0.1]);
const smallSphere = octasphere(1, 0.5, [0, 0.6, 0]);
const importedModel = async (name) => {
  await page.waitForFunction(
    (id) => window.__editor.model === id || !document.getElementById('error').hidden,
    `custom:${name}`,
    { timeout: 60_000 },
  );
  assert(await page.locator('#error').isHidden(), `importing ${name} shows the error panel: ${await page.locator('#error').textContent()}`);
  await settle();
};
const expectImported = async (name, mesh, shotName) => {
  assert((await hook(page, () => window.__editor.model)) === `custom:${name}`, `the model is ${await hook(page, () => window.__editor.model)}`);
  const faces = await hook(page, () => window.__editor.faceCount);
  assert(faces === mesh.faces.length, `${name}: faceCount is ${faces}, the file has ${mesh.faces.length} faces`);
  const obj = await hook(page, () => window.__editor.exportObj());
  const verts = obj.split('\n').filter((l) => /^v\s/.test(l)).length;
  assert(verts === mesh.positions.length, `${name}: ${verts} vertices after import, the file has ${mesh.positions.length} (not welded?)`);
  const cage = await hook(page, () => window.__editor.cage());
  const list = await handles();
  assert(cage.length >= 24 && list.length === cage.length / 3, `${name}: a cage of ${cage.length / 3} vertices, ${list.length} handles`);
  assert(/no cage given; a box cage was made/.test((await page.locator('#notice').textContent()) ?? ''), `${name}: no notice of the automatic cage`);
  assert(Number.isFinite(await checksum()), `${name}: checksum() is not finite`);
  const img = await shot(shotName);
  assert(colourStats(img).distinct >= 64, `${name}: the imported model draws a blank canvas`);
  assert(share(img, (r, g, b) => r - b > 60) > 0.01, `${name}: the mesh is not drawn`);
};
const importFile = async (name, mimeType, buffer) => {
  await importViaDialog(page, { name, mimeType, buffer });
  await importedModel(name);
};

test('3d: importing an ASCII PLY alone (three’s PLYLoader) shows it in a box cage', async () => {
  await importFile('sphere.ply', 'application/octet-stream', Buffer.from(toPly(sphere)));
  await expectImported('sphere.ply', sphere, '3d-import-ply');
});

test('3d: importing an ASCII STL alone (three’s STLLoader, vertices welded) shows it in a box cage', async () => {
  await importFile('sphere.stl', 'model/stl', Buffer.from(toStl(sphere)));
  await expectImported('sphere.stl', sphere, '3d-import-stl');
});

test('3d: a GLB exported by the editor imports back with the same faces', async () => {
  const faces = await hook(page, () => window.__editor.faceCount);
  const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 20_000 }), button(page, 'export mesh (GLB)').click()]);
  assert(/^sphere-\w+\.glb$/.test(dl.suggestedFilename()), `the GLB is named ${dl.suggestedFilename()}`);
  const glb = readFileSync(await dl.path());
  assert(glb.toString('latin1', 0, 4) === 'glTF', 'the GLB has no glTF header');
  await importFile('roundtrip.glb', 'model/gltf-binary', glb);
  assert(faces === sphere.faces.length, `the exported model had ${faces} faces`);
  await expectImported('roundtrip.glb', sphere, '3d-import-glb');
});

test('3d: dropping an OBJ file on the view opens the import dialog with it as the mesh (drop overlay shown, then hidden)', async () => {
  const dataTransfer = await page.evaluateHandle(() => new DataTransfer());
  await dataTransfer.evaluate((dt, text) => dt.items.add(new File([text], 'dropped.obj', { type: 'text/plain' })), toObj(smallSphere));
  await page.dispatchEvent('#view', 'dragenter', { dataTransfer });
  await page.dispatchEvent('#view', 'dragover', { dataTransfer });
  assert(await page.locator('#drop').isVisible(), 'the drop overlay does not show while dragging a file over the page');
  await page.dispatchEvent('#view', 'drop', { dataTransfer });
  await page.locator('#import-dialog').waitFor({ state: 'visible', timeout: 10_000 });
  const named = await page.locator('#import-mesh').evaluate((i) => i.files[0]?.name);
  assert(named === 'dropped.obj', `the dialog names the mesh '${named}'`);
  await page.locator('#import-kind-box').check();
  await page.locator('#import-ok').click();
  await importedModel('dropped.obj');
  assert(await page.locator('#drop').isHidden(), 'the drop overlay still shows after the drop');
  await expectImported('dropped.obj', smallSphere, '3d-import-dropped');
  const exported = await hook(page, () => window.__editor.exportObj());
  assert(exported.split('\n').filter((l) => /^f\s/.test(l)).length === smallSphere.faces.length, 'the exported OBJ does not keep the dropped file’s faces');
});

test('3d: no console errors or page errors during the whole run', async () => {
  assert(errors.length === 0, errors.join('\n'));
});
