// The 3D editor's own-mesh workflow (web/demo/index.html): a pose loaded as a deformed-cage OBJ
// gives the CLI's `deform` result and the camera frames it; a pose with another vertex count is
// refused naming the file and both counts; JSON poses; a self-intersecting pose is a warning;
// frame-all, frame-selection and the axis views; rest and deformed cage exports; the import
// dialog (a mesh alone with a made cage, a mesh with a cage of any name, a z-up file); the cage
// edit mode (move a rest vertex, subdivide, collapse, make a box, bind) and an invalid edit whose
// message numbers faces from 1 and blocks binding. The library's own `Cage.mesh` (the built
// dist/) gives the 0-based numbers the editor's messages must show 1-based. One serial story.
import { test } from '@playwright/test';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { CANVAS_ONLY, assert, baseUrl, decodePng, pixelDiff, root, share, shots, watchErrors } from './kit.mjs';

test.describe.configure({ mode: 'serial' });

const VIEWPORT = { width: 1280, height: 800 };
const models = JSON.parse(readFileSync(join(root, 'public', 'models', 'index.json'), 'utf8'));
const bar = models.find((m) => m.name === 'bar');
const modelFile = (name) => join(root, 'public', 'models', name);
const tmp = mkdtempSync(join(tmpdir(), 'somigliana-editor-'));

/** The library as a user of the npm package gets it (built by scripts/build.mjs). */
let lib;
test.beforeAll(async () => {
  lib = await import(pathToFileURL(join(root, 'dist', 'src', 'index.js')).href);
  await lib.init();
});

/** `v` records of OBJ text, flat xyz. */
const objVertices = (text) =>
  text
    .split('\n')
    .filter((l) => /^v\s/.test(l))
    .flatMap((l) => l.trim().split(/\s+/).slice(1, 4).map(Number));
/** `f` records (0-based, polygons as given). */
const objFaces = (text) =>
  text
    .split('\n')
    .filter((l) => /^f\s/.test(l))
    .map((l) => l.trim().split(/\s+/).slice(1).map((t) => Number(t.split('/')[0]) - 1));
const fan = (faces) => faces.flatMap((f) => f.slice(2).flatMap((_, k) => [f[0], f[k + 1], f[k + 2]]));
const toObj = (positions, faces) => `${[...Array.from({ length: positions.length / 3 }, (_, i) => `v ${positions.slice(3 * i, 3 * i + 3).join(' ')}`), ...faces.map((f) => `f ${f.map((i) => i + 1).join(' ')}`)].join('\n')}\n`;
const bbox = (p) => {
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < p.length; i += 3) for (let k = 0; k < 3; k++) [lo[k], hi[k]] = [Math.min(lo[k], p[i + k]), Math.max(hi[k], p[i + k])];
  return { lo, hi, diameter: Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) };
};
const corners = ({ lo, hi }) => [0, 1, 2, 3, 4, 5, 6, 7].flatMap((c) => [c & 1 ? hi[0] : lo[0], c & 2 ? hi[1] : lo[1], c & 4 ? hi[2] : lo[2]]);

/** The 0-based CageError message of the library's `Cage.mesh` for a cage, or null when it is valid. */
function libraryCageError(positions, faces) {
  try {
    lib.Cage.mesh(positions, faces).dispose();
    return null;
  } catch (e) {
    assert(e instanceof lib.CageError, `Cage.mesh threw ${e}`);
    return e;
  }
}
/** The numbers in a CageError message after its code's subject words ("faces 3 and 5", "vertex 7", "2–9"). */
const indexNumbers = (text) => [...text.matchAll(/(?:faces? |vertex |vertices |and |, |\()(\d+)(?=[ ,)–]|$)|(\d+)–(\d+)/g)].flatMap((m) => m.slice(1).filter(Boolean).map(Number));

/** A closed sphere-like mesh (octahedron subdivided `levels` times) of radius `r` about `centre`. */
function octasphere(levels, r, centre) {
  const verts = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]];
  let faces = [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
  for (let l = 0; l < levels; l++) {
    const mid = new Map();
    const at = (a, b) => {
      const key = a < b ? `${a},${b}` : `${b},${a}`;
      if (!mid.has(key)) mid.set(key, verts.push(verts[a].map((x, k) => (x + verts[b][k]) / 2)) - 1);
      return mid.get(key);
    };
    faces = faces.flatMap(([a, b, c]) => {
      const [ab, bc, ca] = [at(a, b), at(b, c), at(c, a)];
      return [[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]];
    });
  }
  const positions = verts.flatMap((v) => v.map((x, k) => centre[k] + (r * x) / Math.hypot(...v)));
  return { positions, faces };
}

/** @type {import('@playwright/test').Page} */
let page;
let context;
const errors = [];
test.beforeAll(async ({ browser }) => {
  context = await browser.newContext({ viewport: VIEWPORT, deviceScaleFactor: 1 });
  page = await context.newPage();
  watchErrors(page, errors, 'editor');
});
test.afterAll(async () => {
  await context?.close();
});

const hook = (fn, arg) => page.evaluate(fn, arg);
const settle = () => page.evaluate(() => window.__editor.settled());
const checksum = () => hook(() => window.__editor.checksum());
const button = (label) => page.locator('.lil-controller.lil-function button, .lil-controller.function button').filter({ hasText: label });
const shot = async (name) => decodePng(await page.locator('#view').screenshot({ ...CANVAS_ONLY, path: join(shots, `${name}.png`) }));
const errorText = async () => ((await page.locator('#error').isVisible()) ? await page.locator('#error').textContent() : '');
const download = async (label) => {
  const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 20_000 }), button(label).click()]);
  return { name: dl.suggestedFilename(), text: readFileSync(await dl.path(), 'utf8') };
};
/** The free part of view A beside the panel, CSS pixels. */
const freeArea = async () => {
  const canvas = await page.locator('#view').boundingBox();
  const gui = await page.locator('#gui').boundingBox();
  return { w: Math.min(canvas.width, gui.x - canvas.x), h: canvas.height };
};
/** How many of the points (flat xyz) project outside the free part of view A. */
const outsideView = async (points) => {
  const { w, h } = await freeArea();
  const s = await hook((p) => window.__editor.project(p), points);
  return s.filter((q) => !(q.x >= 0 && q.x <= w && q.y >= 0 && q.y <= h)).length;
};
/** The deformed mesh and cage as drawn (the editor's y-up frame): the box of both. */
const modelBox = async () => bbox([...(await hook(() => window.__editor.meshPositions())), ...(await hook(() => window.__editor.cage()))]);
const importViaDialog = async (mesh, { cage = null, up = 'y', kind = null } = {}) => {
  await button('import mesh / cage').click();
  await page.locator('#import-dialog').waitFor({ state: 'visible', timeout: 10_000 });
  await page.locator('#import-mesh').setInputFiles(mesh);
  if (cage) await page.locator('#import-cage').setInputFiles(cage);
  else await page.locator('#import-cage-clear').click();
  await page.locator('#import-up').selectOption(up);
  if (kind) await page.locator(`#import-kind-${kind}`).check();
  await page.locator('#import-ok').click();
  await page.locator('#import-dialog').waitFor({ state: 'hidden', timeout: 10_000 });
};
const waitModel = async (id) => {
  await page.waitForFunction((m) => window.__editor.model === m || !document.getElementById('error').hidden, id, { timeout: 120_000 });
  assert(await page.locator('#error').isHidden(), `importing ${id} shows the error panel: ${await errorText()}`);
  await settle();
};
/** Drags the handle of cage vertex `i` by (dx, dy) CSS pixels. */
const dragHandle = async (i, dx, dy) => {
  const h = (await hook(() => window.__editor.handleScreen()))[i];
  const box = await page.locator('#view').boundingBox();
  await page.mouse.move(box.x + h.x, box.y + h.y);
  await page.mouse.down();
  await page.mouse.move(box.x + h.x + dx / 2, box.y + h.y + dy / 2, { steps: 4 });
  await page.mouse.move(box.x + h.x + dx, box.y + h.y + dy, { steps: 4 });
  await page.mouse.up();
  await settle();
};
/** A handle inside the free area, far from the other handles on screen. */
const loneHandle = async () => {
  const list = await hook(() => window.__editor.handleScreen());
  const { w, h } = await freeArea();
  let best = -1;
  let bestD = -1;
  list.forEach((p, i) => {
    if (p.x < 60 || p.x > w - 60 || p.y < 80 || p.y > h - 120) return;
    const d = Math.min(...list.map((o, j) => (j === i ? Infinity : Math.hypot(o.x - p.x, o.y - p.y))));
    if (d > bestD) [best, bestD] = [i, d];
  });
  assert(best >= 0, 'no handle in the visible area');
  return best;
};

test('editor: opens the sample bar', async () => {
  await page.goto(baseUrl(), { waitUntil: 'load' });
  await page.waitForFunction(() => window.__editor?.ready === true, null, { timeout: 90_000 });
  await settle();
  assert((await hook(() => window.__editor.model)) === 'bar', 'the default model is not bar');
  await page.screenshot({ path: join(shots, 'editor-import-start.png') });
});

let poseSum = NaN;
test('editor: an OBJ pose (deformed cage) gives the CLI deform result, and the camera frames it', async () => {
  // Zoom in until the model no longer fits, so that the framing after the pose is seen to act.
  const box = await page.locator('#view').boundingBox();
  await page.mouse.move(box.x + 300, box.y + 400);
  for (let i = 0; i < 6; i++) await page.mouse.wheel(0, -400);
  await settle();
  const rest = await modelBox();
  assert((await outsideView(corners(rest))) > 0, 'zooming in did not take the model out of view (the framing check would prove nothing)');

  // The bend pose, its far end lifted further: a deformed cage no sample pose is.
  const bend = readFileSync(modelFile(bar.poses.bend), 'utf8');
  const v = objVertices(bend);
  for (let i = 0; i < v.length; i += 3) if (v[i] > 0.5) v[i + 1] += 0.3 * v[i];
  const restCageFaces = objFaces(readFileSync(modelFile(bar.cage), 'utf8'));
  const posePath = join(tmp, 'lifted.obj');
  writeFileSync(posePath, toObj(v, restCageFaces));
  await page.locator('#pose-file').setInputFiles(posePath);
  await page.waitForFunction((n) => window.__editor.cage().some((x, i) => x !== 0 && i < n), v.length, { timeout: 20_000 });
  await settle();
  assert(!(await errorText()), `loading the pose shows an error: ${await errorText()}`);
  const cage = await hook(() => window.__editor.cage());
  assert(cage.length === v.length && cage.every((x, i) => Math.abs(x - v[i]) < 1e-12), 'the cage is not the loaded pose');

  // The CLI, same method and parameters (the editor's defaults: somigliana, ν 0.3, blend 0, swept-volume, σ 0), f64.
  const out = join(tmp, 'cli.obj');
  execFileSync(process.execPath, [join(root, 'bin', 'somigliana.js'), 'deform', '--mesh', modelFile(bar.mesh), '--cage', modelFile(bar.cage), '--deformed-cage', posePath, '--out', out, '--method', 'somigliana', '--nu', '0.3', '--blend', '0', '--bulging', 'swept-volume', '--sigma', '0', '--quiet'], { cwd: root });
  const cli = objVertices(readFileSync(out, 'utf8'));
  const editor = objVertices(await hook(() => window.__editor.exportObj()));
  assert(cli.length === editor.length && cli.length === 3 * bar.meshVertices, `${editor.length / 3} editor vertices, ${cli.length / 3} from the CLI`);
  const diameter = bbox(cli).diameter;
  let worst = 0;
  for (let i = 0; i < cli.length; i++) worst = Math.max(worst, Math.abs(cli[i] - editor[i]));
  assert(worst <= 1e-5 * diameter, `the editor's mesh differs from the CLI's by ${worst.toExponential(3)} (diameter ${diameter.toFixed(3)})`);
  const restMesh = objVertices(readFileSync(modelFile(bar.mesh), 'utf8'));
  assert(restMesh.some((x, i) => Math.abs(x - cli[i]) > 0.05 * diameter), 'the pose hardly moves the mesh (a weak comparison)');

  // Framed: every corner of the deformed model's box projects into the free part of the view.
  const framed = await modelBox();
  const off = await outsideView(corners(framed));
  assert(off === 0, `${off} of 8 corners of the deformed model's box are out of view after the pose`);
  poseSum = await checksum();
  await page.screenshot({ path: join(shots, 'editor-import-pose-framed.png') });
});

test('editor: a pose with another vertex count is refused, naming the file and both counts', async () => {
  const before = await checksum();
  await page.locator('#pose-file').setInputFiles({ name: 'tetra-pose.obj', mimeType: 'text/plain', buffer: Buffer.from('v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n') });
  await page.locator('#error').waitFor({ state: 'visible', timeout: 10_000 });
  const text = await errorText();
  assert(/vertex-count-mismatch/.test(text), `the error panel reads '${text}'`);
  assert(/tetra-pose\.obj/.test(text) && /\b4 vertices/.test(text) && new RegExp(`\\b${bar.cageVertices}\\b`).test(text), `the message does not name the file and both counts: '${text}'`);
  assert(/bar\.cage\.obj/.test(text), `the message does not name the rest cage's file: '${text}'`);
  assert((await checksum()) === before, 'the mesh changed after a refused pose');
  await page.locator('#error-close').click();
});

test('editor: a JSON pose applies; a self-intersecting pose is shown as a warning with 1-based face numbers', async () => {
  const json = JSON.parse((await download('export cage pose (JSON)')).text);
  const cage = await hook(() => window.__editor.cage());
  assert(json.vertices.every((x, i) => x === cage[i]), 'the exported JSON pose is not the cage');
  await button('reset to rest').click();
  await settle();
  await page.locator('#pose-file').setInputFiles({ name: 'again.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify({ vertices: json.vertices })) });
  await page.waitForFunction((s) => Math.abs(window.__editor.checksum() - s) < 1e-6 * Math.abs(s), poseSum, { timeout: 20_000 });
  assert(await page.locator('#cage-status').isHidden(), `a valid pose shows a cage status: ${await page.locator('#cage-status').textContent()}`);

  // Vertex 0 of the rest cage pushed through the bar to well beyond its far side.
  const restCage = await hook(() => window.__editor.restCage());
  const faces = await hook(() => window.__editor.cageFaces());
  const { lo, hi } = bbox(restCage);
  const bad = restCage.slice();
  for (let k = 0; k < 3; k++) bad[k] = lo[k] + hi[k] - restCage[k] + 0.5 * (hi[k] - lo[k]) * Math.sign(lo[k] + hi[k] - 2 * restCage[k]);
  const expected = libraryCageError(bad, faces);
  assert(expected?.code === 'self-intersection', `the crafted pose is not self-intersecting for the library: ${expected?.message}`);
  await page.locator('#pose-file').setInputFiles({ name: 'crossed.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify({ vertices: bad })) });
  await page.locator('#cage-status.warning').waitFor({ state: 'visible', timeout: 20_000 });
  await settle();
  const status = await page.locator('#cage-status').textContent();
  assert(/self-intersection/.test(status) && /still defined/.test(status), `the warning reads '${status}'`);
  const want = indexNumbers(expected.message.replace(/^[^:]*: /, '')).map((n) => n + 1);
  const got = indexNumbers(status.replace(/^[^\]]*\]: /, ''));
  assert(want.length > 0 && want.every((n) => got.includes(n)), `the warning names faces ${JSON.stringify(got)}, the library's 0-based ${JSON.stringify(want.map((n) => n - 1))} + 1 expected`);
  assert(!(await errorText()), `a self-intersecting pose shows an error: ${await errorText()}`);
  assert((await hook(() => window.__editor.marked)) > 0, 'the intersecting faces are not drawn');
  assert(Number.isFinite(await checksum()), 'the mesh is not deformed by the self-intersecting pose');
  await page.screenshot({ path: join(shots, 'editor-import-pose-warning.png') });
  await page.locator('#view').focus();
  await page.keyboard.press('Control+z');
  await settle();
  assert(await page.locator('#cage-status').isHidden(), 'the warning stays after undoing the pose');
});

test('editor: front / side / top views (1 / 3 / 7), frame selection (F) and frame all (Home)', async () => {
  await page.locator('#view').focus();
  const dir = async () => {
    const c = await hook(() => window.__editor.camera());
    const d = c.position.map((x, k) => x - c.target[k]);
    const n = Math.hypot(...d);
    return d.map((x) => x / n);
  };
  for (const [key, axis] of [['1', [0, 0, 1]], ['3', [1, 0, 0]], ['7', [0, 1, 0]]]) {
    await page.keyboard.press(key);
    await settle();
    const d = await dir();
    assert(d.every((x, k) => Math.abs(x - axis[k]) < 1e-3), `key ${key} looks from ${d.map((x) => x.toFixed(3))}, expected ${axis}`);
    assert((await outsideView(corners(await modelBox()))) === 0, `after key ${key} the model is not all in view`);
  }
  await page.screenshot({ path: join(shots, 'editor-import-top.png') });
  await page.keyboard.press('1');
  await hook(() => window.__editor.select([0, 1]));
  await page.keyboard.press('f');
  await settle();
  const cage = await hook(() => window.__editor.cage());
  const c = await hook(() => window.__editor.camera());
  const centre = [0, 1, 2].map((k) => (cage[k] + cage[3 + k]) / 2);
  assert(c.target.every((x, k) => Math.abs(x - centre[k]) < 1e-9), `F aims at ${c.target}, the selection's centre is ${centre}`);
  const span = Math.hypot(...c.position.map((x, k) => x - c.target[k]));
  await page.keyboard.press('Escape');
  await page.keyboard.press('Home');
  await settle();
  const all = await hook(() => window.__editor.camera());
  assert(Math.hypot(...all.position.map((x, k) => x - all.target[k])) > 2 * span, 'frame all is not further away than the frame of two vertices');
  assert((await outsideView(corners(await modelBox()))) === 0, 'after Home the model is not all in view');
  await button('front view (1)').click();
  await settle();
  assert((await dir()).every((x, k) => Math.abs(x - [0, 0, 1][k]) < 1e-3), 'the front view button does not look from +z');
});

test('editor: a named pose keeps the camera when the model stays in view, and frames it when it would leave', async () => {
  await page.keyboard.press('Home');
  await settle();
  const at = await hook(() => window.__editor.camera());
  await button('pose: twist').click();
  await settle();
  const still = await hook(() => window.__editor.camera());
  assert((await outsideView(corners(await modelBox()))) === 0, 'the twisted model is not all in view');
  assert(JSON.stringify(still) === JSON.stringify(at), 'the camera moved although the twisted model stays in view');
  const box = await page.locator('#view').boundingBox();
  await page.mouse.move(box.x + 300, box.y + 400);
  for (let i = 0; i < 6; i++) await page.mouse.wheel(0, -400);
  await settle();
  assert((await outsideView(corners(await modelBox()))) > 0, 'zooming in did not take the model out of view');
  await button('pose: bend').click();
  await settle();
  assert((await outsideView(corners(await modelBox()))) === 0, 'the bend pose is not framed although the model was out of view');
});

test('editor: the rest and the deformed cage export as OBJ', async () => {
  await button('pose: bend').click();
  await settle();
  const rest = await download('export rest cage (OBJ)');
  const deformed = await download('export deformed cage (OBJ)');
  assert(/rest-cage\.obj$/.test(rest.name) && /deformed-cage\.obj$/.test(deformed.name), `named ${rest.name}, ${deformed.name}`);
  const fileRest = objVertices(readFileSync(modelFile(bar.cage), 'utf8'));
  const r = objVertices(rest.text);
  assert(r.length === fileRest.length && r.every((x, i) => Math.abs(x - fileRest[i]) < 1e-12), 'the rest cage export is not the rest cage');
  const cage = await hook(() => window.__editor.cage());
  const d = objVertices(deformed.text);
  assert(d.every((x, i) => x === cage[i]), 'the deformed cage export is not the current cage');
  const bend = objVertices(readFileSync(modelFile(bar.poses.bend), 'utf8'));
  assert(d.every((x, i) => Math.abs(x - bend[i]) < 1e-9), 'the deformed cage export is not the bend pose');
  assert(objFaces(deformed.text).length === bar.cageFaces, `the deformed cage export has ${objFaces(deformed.text).length} faces`);
  // The export loads back as a pose.
  await button('reset to rest').click();
  await page.locator('#pose-file').setInputFiles({ name: 'exported.obj', mimeType: 'text/plain', buffer: Buffer.from(deformed.text) });
  await page.waitForFunction((c) => window.__editor.cage().every((x, i) => x === c[i]), cage, { timeout: 20_000 });
});

const ball = octasphere(3, 0.8, [0.2, 0.9, -0.1]);
test('editor: the import dialog takes a mesh alone and makes an automatic cage (face count and offset sliders) that deforms it', async () => {
  await button('import mesh / cage').click();
  await page.locator('#import-dialog').waitFor({ state: 'visible' });
  for (const label of ['mesh', 'cage (optional)', 'up axis (y / z)']) assert(await page.locator('#import-form label', { hasText: label }).first().isVisible(), `the dialog has no '${label}' field`);
  assert(await page.locator('#import-kind-auto').isChecked(), 'the automatic cage is not the default for a mesh alone');
  await page.locator('#import-mesh').setInputFiles({ name: 'ball.obj', mimeType: 'text/plain', buffer: Buffer.from(toObj(ball.positions, ball.faces)) });
  await page.locator('#import-cage-clear').click();
  await page.locator('#import-faces').fill('120');
  await page.locator('#import-offset').fill('0.03');
  assert((await page.locator('#import-faces-value').textContent()) === '120', 'the face-count slider does not show its value');
  await page.screenshot({ path: join(shots, 'editor-import-dialog.png') });
  // The progress panel's texts while the cage is made (collected as they change, no timing).
  await page.evaluate(() => {
    window.__progressTexts = [];
    new MutationObserver(() => window.__progressTexts.push(document.getElementById('progress-text').textContent)).observe(document.getElementById('progress-text'), { childList: true, characterData: true, subtree: true });
  });
  await page.locator('#import-ok').click();
  await waitModel('custom:ball.obj');
  assert((await outsideView(corners(await modelBox()))) === 0, 'the camera does not frame the imported model');
  const cage = await hook(() => window.__editor.cage());
  const faces = await hook(() => window.__editor.cageFaces());
  assert(libraryCageError(cage, faces) === null, 'the automatic cage is not a valid cage for the library');
  const inside = lib.Cage.mesh(cage, faces);
  assert(inside.inside(ball.positions).every((x) => x === 1), 'a mesh vertex lies outside the automatic cage');
  inside.dispose();
  const own = lib.generateCageSync(ball.positions, ball.faces.flat(), { faces: 120, offset: 0.03 });
  assert(own.faces.length === faces.length && Array.from(own.faces).every((x, i) => x === faces[i]), `the cage is not the library's generateCage with the dialog's face count and offset (${faces.length / 3} faces, the library ${own.faces.length / 3})`);
  const progress = await page.evaluate(() => window.__progressTexts);
  assert(progress.some((t) => /automatic cage for ball\.obj \(120 faces/.test(t)), `no progress of the automatic cage was shown: ${JSON.stringify(progress.slice(0, 3))}`);
  const notice = (await page.locator('#notice').textContent()) ?? '';
  assert(new RegExp(`automatic cage of ${faces.length / 3} faces`).test(notice), `no notice of the automatic cage: '${notice}'`);
  const before = { sum: await checksum(), image: await shot('editor-import-ball') };
  await page.screenshot({ path: join(shots, 'editor-import-ball-page.png') });
  await dragHandle(await loneHandle(), 30, -40);
  assert(Math.abs((await checksum()) - before.sum) > 1e-3, 'dragging a handle does not deform the imported mesh');
  assert(pixelDiff(before.image, await shot('editor-import-ball-dragged')) > 200, 'the drawing did not change with the drag');
});

test('editor: the Cage panel’s face-count slider rebuilds the automatic cage and binds the mesh to it', async () => {
  const before = (await hook(() => window.__editor.cageFaces())).length / 3;
  const input = page.locator('.lil-controller').filter({ has: page.locator('.lil-name', { hasText: /^automatic: faces/ }) }).locator('input').last();
  await input.fill('60');
  await input.press('Enter');
  await page.waitForFunction((n) => window.__editor.cageFaces().length / 3 !== n, before, { timeout: 60_000 });
  await settle();
  const cage = await hook(() => window.__editor.cage());
  const faces = await hook(() => window.__editor.cageFaces());
  const own = lib.generateCageSync(ball.positions, ball.faces.flat(), { faces: 60, offset: 0.03 });
  assert(own.faces.length === faces.length && Array.from(own.positions).every((x, i) => Math.abs(x - cage[i]) < 1e-12), `the rebuilt cage (${faces.length / 3} faces) is not generateCage's with 60 faces (${own.faces.length / 3})`);
  assert((await hook(() => window.__editor.restCage())).length === cage.length, 'the mesh is not bound to the rebuilt cage');
  const sum = await checksum();
  await dragHandle(await loneHandle(), -30, 30);
  assert(Math.abs((await checksum()) - sum) > 1e-3, 'the mesh does not follow the rebuilt cage');
});

test('editor: the automatic cage shows progress and can be cancelled; the model stays', async () => {
  const big = octasphere(5, 1, [0, 1, 0]);
  await importViaDialog({ name: 'big.obj', mimeType: 'text/plain', buffer: Buffer.from(toObj(big.positions, big.faces)) }, { kind: 'auto' });
  await page.locator('#progress').waitFor({ state: 'visible', timeout: 20_000 });
  assert(/automatic cage for big\.obj/.test((await page.locator('#progress-text').textContent()) ?? ''), 'the progress panel does not name the automatic cage');
  await page.locator('#progress-cancel').click();
  await page.locator('#progress').waitFor({ state: 'hidden', timeout: 20_000 });
  await settle();
  assert(!(await errorText()), `cancelling shows an error: ${await errorText()}`);
  assert(/cancelled/i.test((await page.locator('#notice').textContent()) ?? ''), 'no notice of the cancellation');
  assert((await hook(() => window.__editor.model)) === 'custom:ball.obj', `after cancelling the model is ${await hook(() => window.__editor.model)}`);
});

// A z-up body and a cage file whose name says nothing: the dialog names which is which.
const body = octasphere(1, 0.8, [0, 0, 0.9]);
const cubeQuads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
const cube = [0, 1, 2, 3, 4, 5, 6, 7].flatMap((c) => [c & 4 ? 1.2 : -1.2, c & 2 ? 1.2 : -1.2, c & 1 ? 2.1 : -0.3]);
test('editor: the dialog imports a z-up mesh with a cage of any name; a bad cage file is named with its 1-based f records', async () => {
  // A cage with one quad turned inside out: the error names the file and the quad's record.
  const flipped = cubeQuads.map((f, i) => (i === 3 ? [...f].reverse() : f));
  const expected = libraryCageError(cube, fan(flipped));
  assert(expected?.code === 'inconsistent-orientation', `the library says ${expected?.message}`);
  await importViaDialog({ name: 'body.obj', mimeType: 'text/plain', buffer: Buffer.from(toObj(body.positions, body.faces)) }, { cage: { name: 'wrapper-bad.obj', mimeType: 'text/plain', buffer: Buffer.from(toObj(cube, flipped)) }, up: 'z' });
  await page.locator('#error').waitFor({ state: 'visible', timeout: 20_000 });
  const text = await errorText();
  const records = indexNumbers(expected.message.replace(/^[^:]*: /, '')).map((t) => Math.floor(t / 2) + 1);
  assert(/wrapper-bad\.obj/.test(text) && /inconsistent-orientation/.test(text), `the error reads '${text}'`);
  assert(records.includes(4) && records.every((n) => new RegExp(`\\b${n}\\b`).test(text)), `the error does not name f records ${records}: '${text}'`);
  await page.locator('#error-close').click();

  await importViaDialog({ name: 'body.obj', mimeType: 'text/plain', buffer: Buffer.from(toObj(body.positions, body.faces)) }, { cage: { name: 'wrapper.obj', mimeType: 'text/plain', buffer: Buffer.from(toObj(cube, cubeQuads)) }, up: 'z' });
  await waitModel('custom:body.obj');
  assert((await outsideView(corners(await modelBox()))) === 0, 'the camera does not frame the imported z-up model');
  const rest = await hook(() => window.__editor.restCage());
  const turned = cube.map((_, i) => [cube[i - (i % 3)], cube[i - (i % 3) + 2], -cube[i - (i % 3) + 1]][i % 3]);
  assert(rest.length === 24 && rest.every((x, i) => x === turned[i]), 'the cage is not wrapper.obj turned z-up → y-up');
  const exported = objVertices(await hook(() => window.__editor.exportObj()));
  assert(exported.every((x, i) => Math.abs(x - body.positions[i]) < 1e-6), 'the exported mesh is not in the file’s z-up frame');
  const restExport = objVertices((await download('export rest cage (OBJ)')).text);
  assert(restExport.every((x, i) => x === cube[i]), 'the rest cage export is not in the file’s frame');
  await page.screenshot({ path: join(shots, 'editor-import-zup.png') });
});

let edited = null;
test('editor: cage edit — move a rest vertex, subdivide a face, collapse an edge; the cage stays valid and binds', async () => {
  await page.locator('#view').focus();
  await page.keyboard.press('Tab');
  await page.waitForFunction(() => window.__editor.editing, null, { timeout: 10_000 });
  await settle();
  const file = objVertices(await hook(() => window.__editor.exportObj()));
  assert(file.every((x, i) => Math.abs(x - body.positions[i]) < 1e-6), 'the mesh is not at rest in the cage edit mode');
  const status = async () => (await page.locator('#cage-status').textContent()) ?? '';
  assert(/valid cage, 8 vertices, 12 faces/.test(await status()), `the cage status reads '${await status()}'`);
  await button('reset to rest').click();
  assert(/bind the edited cage first/.test((await page.locator('#notice').textContent()) ?? ''), 'a pose in the cage edit mode is not refused with a notice');

  // Move a rest vertex: the edited cage changes, the bound rest cage and the mesh do not.
  const i = await loneHandle();
  const before = await hook(() => window.__editor.cage());
  const sum = await checksum();
  await dragHandle(i, 12, -10);
  const moved = await hook(() => window.__editor.cage());
  assert([0, 1, 2].some((k) => moved[3 * i + k] !== before[3 * i + k]), 'the rest vertex did not move');
  assert((await checksum()) === sum, 'the mesh moved with a rest vertex');
  assert(/valid cage/.test(await status()), `after the move the status reads '${await status()}'`);

  // Subdivide face 0 (select its three vertices): +3 vertices, +6 faces (4 for it, 2 per neighbour).
  const faces0 = await hook(() => window.__editor.cageFaces());
  await hook((s) => window.__editor.select(s), faces0.slice(0, 3));
  await button('subdivide selected faces').click();
  await settle();
  const sub = await hook(() => window.__editor.cage());
  const faces1 = await hook(() => window.__editor.cageFaces());
  assert(sub.length / 3 === 11 && faces1.length / 3 === 18, `after subdividing: ${sub.length / 3} vertices, ${faces1.length / 3} faces`);
  assert(libraryCageError(sub, faces1) === null, 'the subdivided cage is invalid for the library');
  assert(/valid cage, 11 vertices, 18 faces/.test(await status()), `after subdividing the status reads '${await status()}'`);

  // Collapse the edge from the new midpoint 8 to an end of the edge it splits: −1 vertex, −2 faces.
  const mid = sub.slice(24, 27);
  const end = faces0.slice(0, 3).find((a) => faces0.slice(0, 3).some((b) => b !== a && [0, 1, 2].every((k) => Math.abs((sub[3 * a + k] + sub[3 * b + k]) / 2 - mid[k]) < 1e-12)));
  await hook((s) => window.__editor.select(s), [end, 8]);
  await button('collapse selected edge').click();
  await settle();
  edited = { positions: await hook(() => window.__editor.cage()), faces: await hook(() => window.__editor.cageFaces()) };
  assert(edited.positions.length / 3 === 10 && edited.faces.length / 3 === 16, `after collapsing: ${edited.positions.length / 3} vertices, ${edited.faces.length / 3} faces`);
  assert(libraryCageError(edited.positions, edited.faces) === null, 'the collapsed cage is invalid for the library');
  assert(/valid cage, 10 vertices, 16 faces/.test(await status()), `after collapsing the status reads '${await status()}'`);
  assert((await hook(() => window.__editor.marked)) === 0, 'faces of a valid cage are drawn red');
  await page.screenshot({ path: join(shots, 'editor-import-cage-edit.png') });

  // Bind: the precompute runs from the edited cage; dragging deforms the mesh.
  await button('bind (leave cage edit').click();
  await page.waitForFunction(() => !window.__editor.editing, null, { timeout: 10_000 });
  await settle();
  assert(!(await errorText()), `binding shows an error: ${await errorText()}`);
  const rest = await hook(() => window.__editor.restCage());
  assert(rest.length === edited.positions.length && rest.every((x, k) => x === edited.positions[k]), 'the bound rest cage is not the edited cage');
  const bound = await checksum();
  await dragHandle(await loneHandle(), -20, -30);
  assert(Math.abs((await checksum()) - bound) > 1e-3, 'the mesh does not follow the cage bound after the edit');
});

test('editor: an invalid cage edit is drawn red with 1-based numbers and blocks binding; undo and a new box cage bind again', async () => {
  await page.locator('#view').focus();
  await page.keyboard.press('Tab');
  await page.waitForFunction(() => window.__editor.editing, null, { timeout: 10_000 });
  await settle();
  const clean = await shot('editor-import-edit-valid');
  // Vertex 0 dragged across the cage to beyond the vertex farthest from it on screen.
  const list = await hook(() => window.__editor.handleScreen());
  const far = list.reduce((b, p, j) => (Math.hypot(p.x - list[0].x, p.y - list[0].y) > Math.hypot(list[b].x - list[0].x, list[b].y - list[0].y) ? j : b), 0);
  await dragHandle(0, 1.3 * (list[far].x - list[0].x), 1.3 * (list[far].y - list[0].y));
  const positions = await hook(() => window.__editor.cage());
  const faces = await hook(() => window.__editor.cageFaces());
  const expected = libraryCageError(positions, faces);
  assert(expected, 'the drag across the cage left it valid for the library');
  await page.locator('#cage-status.invalid').waitFor({ state: 'visible', timeout: 10_000 });
  const status = (await page.locator('#cage-status').textContent()) ?? '';
  assert(status.includes(expected.code) && /binding blocked/.test(status), `the status reads '${status}', the library's code is ${expected.code}`);
  const want = indexNumbers(expected.message.replace(/^[^:]*: /, '')).map((n) => n + 1);
  const got = indexNumbers(status.replace(/^[^\]]*\]: /, ''));
  assert(want.length > 0 && JSON.stringify(got.slice(0, want.length)) === JSON.stringify(want), `the status numbers ${JSON.stringify(got)}; the library's 0-based ${JSON.stringify(want.map((n) => n - 1))} + 1 expected`);
  assert((await hook(() => window.__editor.marked)) > 0, 'no face is drawn red');
  const img = await shot('editor-import-edit-invalid');
  const red = (r, g, b) => r > 150 && g < 110 && b < 110;
  assert(share(img, red) > share(clean, red) + 0.002, 'the invalid faces are not drawn red');
  await page.screenshot({ path: join(shots, 'editor-import-edit-invalid-page.png') });

  await button('bind (leave cage edit').click();
  await page.locator('#error').waitFor({ state: 'visible', timeout: 10_000 });
  assert(/Binding needs a valid cage/.test(await errorText()), `the error reads '${await errorText()}'`);
  assert(await hook(() => window.__editor.editing), 'binding an invalid cage left the cage edit mode');
  assert(await page.locator('#progress').isHidden(), 'binding an invalid cage started a precompute');
  await page.locator('#error-close').click();

  await page.locator('#view').focus();
  await page.keyboard.press('Control+z');
  await page.waitForFunction(() => document.getElementById('cage-status').textContent.includes('valid cage,'), null, { timeout: 10_000 });
  assert((await hook(() => window.__editor.marked)) === 0, 'red faces stay after the undo');

  await button('delete cage, make a box').click();
  await settle();
  const box = { positions: await hook(() => window.__editor.cage()), faces: await hook(() => window.__editor.cageFaces()) };
  assert(box.positions.length / 3 === 26 && libraryCageError(box.positions, box.faces) === null, `the new box cage has ${box.positions.length / 3} vertices`);
  await page.locator('#view').focus();
  await page.keyboard.press('Tab');
  await page.waitForFunction(() => !window.__editor.editing, null, { timeout: 10_000 });
  await settle();
  assert(!(await errorText()), `binding the box shows an error: ${await errorText()}`);
  assert((await hook(() => window.__editor.restCage())).length === box.positions.length, 'the box cage is not bound');
  const sum = await checksum();
  await dragHandle(await loneHandle(), 25, 25);
  assert(Math.abs((await checksum()) - sum) > 1e-3, 'the mesh does not follow the new box cage');
});

test('editor: subdivide keeps any cage closed and its surface; collapse removes one vertex and two faces', async () => {
  // The editor's own functions (the page's module), on a sphere cage with seeded random selections.
  const sphere = octasphere(1, 1, [0, 0, 0]);
  const faces = sphere.faces.flat();
  const area = (p, f) => {
    let a = 0;
    for (let t = 0; t < f.length; t += 3) {
      const [u, v, w] = [0, 1, 2].map((c) => p.slice(3 * f[t + c], 3 * f[t + c] + 3));
      const e1 = v.map((x, k) => x - u[k]);
      const e2 = w.map((x, k) => x - u[k]);
      a += Math.hypot(e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]) / 2;
    }
    return a;
  };
  let seed = 7;
  const random = () => ((seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648);
  const nv = sphere.positions.length / 3;
  const cases = Array.from({ length: 12 }, () => Array.from({ length: nv }, (_, i) => i).filter(() => random() < 0.45));
  const results = await page.evaluate(
    async ({ positions, faces, cases }) => {
      const { subdivide, collapse } = await import('/editor/cageedit.ts');
      const p = Float64Array.from(positions);
      const f = Uint32Array.from(faces);
      const sub = cases.map((sel) => {
        const r = subdivide(p, f, new Set(sel));
        return r && { positions: Array.from(r.positions), faces: Array.from(r.faces) };
      });
      const col = [];
      for (let t = 0; t < f.length; t += 9) {
        const r = collapse(p, f, Math.min(f[t], f[t + 1]), Math.max(f[t], f[t + 1]));
        col.push(r && { positions: Array.from(r.positions), faces: Array.from(r.faces) });
      }
      return { sub, col, none: collapse(p, f, 0, 1) };
    },
    { positions: sphere.positions, faces, cases },
  );
  let subdivided = 0;
  results.sub.forEach((r, k) => {
    const sel = new Set(cases[k]);
    const chosen = sphere.faces.filter((t) => t.every((v) => sel.has(v)));
    if (chosen.length === 0) return assert(r === null, `case ${k}: no face selected, yet a result`);
    subdivided++;
    const edges = new Set(chosen.flatMap((t) => t.map((a, i) => [a, t[(i + 1) % 3]].sort((x, y) => x - y).join(','))));
    assert(r.positions.length / 3 === nv + edges.size, `case ${k}: ${r.positions.length / 3} vertices, ${nv} + ${edges.size} split edges expected`);
    const err = libraryCageError(r.positions, r.faces);
    assert(err === null, `case ${k}: the subdivided cage is invalid: ${err?.message}`);
    assert(Math.abs(area(r.positions, r.faces) - area(sphere.positions, faces)) < 1e-9, `case ${k}: the surface area changed`);
  });
  assert(subdivided >= 6, `only ${subdivided} of the random cases selected a face`);
  for (const r of results.col) {
    assert(r && r.positions.length / 3 === nv - 1 && r.faces.length / 3 === sphere.faces.length - 2, `a collapse gave ${r?.positions.length / 3} vertices, ${r?.faces.length / 3} faces`);
    assert(libraryCageError(r.positions, r.faces) === null, 'collapsing an edge of the sphere cage made it invalid');
  }
  assert(results.none === null || sphere.faces.some((t) => t.includes(0) && t.includes(1)), 'a collapse of two vertices without an edge gave a result');
});

test('editor: two dropped files open the dialog with the larger as the mesh; swap exchanges them', async () => {
  const dataTransfer = await page.evaluateHandle(() => new DataTransfer());
  await dataTransfer.evaluate((dt, [mesh, cage]) => {
    dt.items.add(new File([cage], 'b.obj', { type: 'text/plain' }));
    dt.items.add(new File([mesh], 'a.obj', { type: 'text/plain' }));
  }, [toObj(body.positions, body.faces), toObj(cube, cubeQuads)]);
  await page.dispatchEvent('#view', 'dragenter', { dataTransfer });
  await page.dispatchEvent('#view', 'drop', { dataTransfer });
  await page.locator('#import-dialog').waitFor({ state: 'visible', timeout: 10_000 });
  const names = () => page.evaluate(() => ['import-mesh', 'import-cage'].map((id) => document.getElementById(id).files[0]?.name ?? null));
  assert(JSON.stringify(await names()) === '["a.obj","b.obj"]', `the dialog names ${JSON.stringify(await names())}`);
  await page.locator('#import-swap').click();
  assert(JSON.stringify(await names()) === '["b.obj","a.obj"]', `after swap the dialog names ${JSON.stringify(await names())}`);
  await page.locator('#import-swap').click();
  await page.locator('#import-up').selectOption('z');
  await page.locator('#import-ok').click();
  await waitModel('custom:a.obj');
  const rest = await hook(() => window.__editor.restCage());
  assert(rest.length === cube.length, `the cage of a.obj has ${rest.length / 3} vertices, b.obj has ${cube.length / 3}`);
});

test('editor: no console errors or page errors during the whole run', async () => {
  assert(errors.length === 0, errors.join('\n'));
});
