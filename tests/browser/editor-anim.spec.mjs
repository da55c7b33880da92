// The editor's pose library and timeline (web/demo/editor/poselib.ts, timeline.ts) on the
// sample bar: poses saved, applied (one undo step), renamed and deleted from the panel; keys set
// and dragged in time; at a scrubbed time the cage is the library's CageAnimation and the mesh
// is the library's deformation of it (Node, same precision) for each interpolation; play and
// pause; the three interpolations side by side; the library file round trip; the GLB export
// (Khronos validator, one morph target per frame), the OBJ sequence (tar) and a cancelled export;
// the autosave and the share link keep the library. One serial story on one page.
import { test } from '@playwright/test';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import validator from 'gltf-validator';
import { assert, baseUrl, root, shots, watchErrors } from './kit.mjs';

test.describe.configure({ mode: 'serial' });

const VIEWPORT = { width: 1200, height: 800 };
const models = join(root, 'public', 'models');
const objVertices = (text) =>
  text
    .split('\n')
    .filter((l) => /^v\s/.test(l))
    .flatMap((l) => l.trim().split(/\s+/).slice(1, 4).map(Number));
const maxDiff = (a, b) => {
  let m = a.length === b.length ? 0 : Infinity;
  for (let i = 0; i < a.length; i++) m = Math.max(m, Math.abs(a[i] - b[i]));
  return m;
};

let lib;
let restMesh;
let restCage;
let cageFaces;
let diameter;
/** @type {import('@playwright/test').Page} */
let page;
let context;
const errors = [];

test.beforeAll(async ({ browser }) => {
  lib = await import(pathToFileURL(join(root, 'dist', 'src', 'index.js')).href);
  await lib.init();
  restMesh = Float64Array.from(objVertices(readFileSync(join(models, 'bar.obj'), 'utf8')));
  const cageObj = lib.parseObj(readFileSync(join(models, 'bar.cage.obj'), 'utf8'), 'bar.cage.obj');
  restCage = cageObj.positions;
  cageFaces = lib.objTriangles(cageObj);
  let d = 0;
  for (let c = 0; c < 3; c++) {
    const xs = restMesh.filter((_, i) => i % 3 === c);
    d += (Math.max(...xs) - Math.min(...xs)) ** 2;
  }
  diameter = Math.sqrt(d);
  context = await browser.newContext({ viewport: VIEWPORT, deviceScaleFactor: 1 });
  page = await context.newPage();
  watchErrors(page, errors, 'editor');
});
test.afterAll(async () => {
  await context?.close();
});

const hook = (fn, arg) => page.evaluate(fn, arg);
const settle = () => page.evaluate(() => window.__editor.settled());
const button = (label) => page.locator('.lil-controller.lil-function button, .lil-controller.function button').filter({ hasText: label });
const field = (label) => page.locator('.lil-controller').filter({ has: page.locator('.lil-name', { hasText: new RegExp(`^${label.replace(/[()]/g, '\\$&')}$`) }) }).locator('input, select');
const download = async (label) => {
  const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 60_000 }), button(label).click()]);
  return { name: dl.suggestedFilename(), bytes: readFileSync(await dl.path()) };
};
const noErrors = async (where) => {
  const visible = await page.locator('#error').isVisible();
  assert(!visible, `${where}: the error panel shows '${visible ? await page.locator('#error').textContent() : ''}'`);
  assert(errors.length === 0, `${where}: ${errors.join('\n')}`);
};

/** The library's cage at `time` for the page's keys and `interpolation`, and its deformation in Node (f32 coordinates, as the pool's). */
function expected(keys, interpolation, time) {
  const anim = new lib.CageAnimation(restCage, keys.map((k) => ({ time: k.time, positions: k.cage })), { interpolation });
  const cage = anim.at(time);
  const c = lib.Cage.mesh(restCage, cageFaces);
  const d = lib.CageDeformer.create(c, restMesh, { method: 'somigliana', precision: 'f32' });
  try {
    return { cage, mesh: d.deform(cage, lib.DEFAULT_PARAMS) };
  } finally {
    d.dispose();
    c.dispose();
  }
}

async function savePose(name) {
  await field('name').fill(name);
  await button('save current pose as name').click();
}

async function key(pose, time) {
  await field('pose').selectOption(pose);
  await field('key time (s)').fill(String(time));
  await field('key time (s)').press('Enter');
  await button('key pose at key time').click();
}

/** Scrubs to `t` with the timeline's slider; checks the cage and the mesh against the library. */
async function scrubAndCheck(t, interpolation) {
  await page.locator('#timeline-scrub').fill(String(t));
  await settle();
  const time = await hook(() => window.__anim.time);
  assert(Math.abs(time - t) < 1e-9, `the playhead is at ${time} s after scrubbing to ${t} s`);
  const keys = await hook(() => window.__anim.keys());
  const want = expected(keys, interpolation, time);
  const cage = await hook(() => window.__editor.cage());
  assert(maxDiff(cage, want.cage) < 1e-12, `${interpolation} at ${t} s: the cage is not the library's CageAnimation (max difference ${maxDiff(cage, want.cage)})`);
  const mesh = await hook(() => window.__editor.meshPositions());
  const diff = maxDiff(mesh, want.mesh);
  assert(diff <= 1e-5 * diameter, `${interpolation} at ${t} s: the mesh differs from the library's deformation by ${diff} (diameter ${diameter})`);
  return mesh;
}

test('editor: poses saved in the library are keyed on the timeline; a scrubbed time shows the library result', async () => {
  await page.goto(baseUrl(), { waitUntil: 'load' });
  await page.waitForFunction(() => window.__editor?.ready === true, null, { timeout: 90_000 });
  await savePose('start');
  await button('pose: bend').click();
  await settle();
  await savePose('bend');
  await button('pose: twist').click();
  await settle();
  await savePose('twist');
  const poses = await hook(() => window.__anim.poses());
  assert(JSON.stringify(poses) === JSON.stringify(['start', 'bend', 'twist']), `the library holds ${JSON.stringify(poses)}`);
  const saved = await hook(() => window.__anim.keys());
  assert(saved.length === 0, 'keys before any was set');
  await key('start', 0);
  await key('bend', 1);
  await key('twist', 2.5);
  const keys = await hook(() => window.__anim.keys());
  assert(JSON.stringify(keys.map((k) => [k.time, k.pose])) === JSON.stringify([[0, 'start'], [1, 'bend'], [2.5, 'twist']]), `keys ${JSON.stringify(keys.map((k) => [k.time, k.pose]))}`);
  const bend = objVertices(readFileSync(join(models, 'bar.pose-bend.obj'), 'utf8'));
  assert(maxDiff(keys[1].cage, bend) < 1e-12, 'the saved pose "bend" is not the bend pose');
  await page.locator('#timeline').waitFor({ state: 'visible' });

  const sim = await scrubAndCheck(0.7, 'similarity');
  await field('interpolation').selectOption('smooth');
  const smooth = await scrubAndCheck(0.7, 'smooth');
  assert(maxDiff(sim, smooth) > 1e-3 * diameter, 'smooth and similarity give the same mesh between keys');
  await scrubAndCheck(1.8, 'smooth');
  await field('interpolation').selectOption('linear');
  await scrubAndCheck(2.1, 'linear');
  await noErrors('scrubbing');
});

test('editor: a key dragged on the timeline moves in time; play and pause', async () => {
  const marker = page.locator('.timeline-key').filter({ hasText: 'bend' });
  const box = await marker.boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 60, box.y + box.height / 2, { steps: 5 });
  await page.mouse.up();
  const keys = await hook(() => window.__anim.keys());
  assert(keys[1].pose === 'bend' && keys[1].time > 1.05 && keys[1].time < 2.5, `the dragged key is at ${keys[1].time} s`);
  await scrubAndCheck(1.2, 'linear');

  await page.locator('#timeline-play').click();
  await page.waitForFunction(() => window.__anim.playing && window.__anim.time > 1.5, null, { timeout: 30_000 });
  await page.locator('#timeline-play').click();
  assert(!(await hook(() => window.__anim.playing)), 'pause did not stop the playback');
  await settle();
  const t = await hook(() => window.__anim.time);
  const want = expected(await hook(() => window.__anim.keys()), 'linear', t);
  const diff = maxDiff(await hook(() => window.__editor.meshPositions()), want.mesh);
  assert(diff <= 1e-5 * diameter, `after play and pause at ${t} s the mesh differs from the library's by ${diff}`);
  assert(Math.abs(t * 30 - Math.round(t * 30)) < 1e-6, `the paused time ${t} is not a frame time k / 30`);
  await noErrors('play');
});

test('editor: the three interpolations side by side are the library results', async () => {
  await field('interpolation').selectOption('similarity');
  await page.locator('#timeline-scrub').fill('0.5');
  await field('three interpolations side by side').check();
  await page.waitForFunction(() => window.__anim.sides().length === 2 && window.__anim.sides().every((s) => s.positions.some((x) => x !== 0)), null, { timeout: 30_000 });
  await settle();
  const keys = await hook(() => window.__anim.keys());
  const t = await hook(() => window.__anim.time);
  for (const side of await hook(() => window.__anim.sides())) {
    const want = expected(keys, side.mode, t);
    const diff = maxDiff(side.positions, want.mesh);
    assert(diff <= 1e-5 * diameter, `the ${side.mode} mesh beside differs from the library's by ${diff}`);
  }
  await page.screenshot({ path: join(shots, 'editor-anim-side-by-side.png') });
  await field('three interpolations side by side').uncheck();
  assert((await hook(() => window.__anim.sides().length)) === 0, 'the side meshes stay after turning the comparison off');
  await noErrors('side by side');
});

test('editor: apply is one undo step; rename carries the keys; delete drops them; the library file round trip', async () => {
  await field('pose').selectOption('bend');
  const before = await hook(() => window.__editor.cage());
  await button('apply pose').click();
  await settle();
  const bend = objVertices(readFileSync(join(models, 'bar.pose-bend.obj'), 'utf8'));
  assert(maxDiff(await hook(() => window.__editor.cage()), bend) < 1e-12, 'apply did not set the pose');
  await button('undo (Ctrl+Z)').click();
  await settle();
  assert(maxDiff(await hook(() => window.__editor.cage()), before) < 1e-12, 'one undo did not bring back the cage before apply');

  await field('pose').selectOption('twist');
  await field('name').fill('twist 2');
  await button('rename pose to name').click();
  let keys = await hook(() => window.__anim.keys());
  assert(keys[2].pose === 'twist 2', `the key of the renamed pose names '${keys[2].pose}'`);

  const file = await download('export library (JSON)');
  const data = JSON.parse(file.bytes.toString('utf8'));
  assert(data.format === 'somigliana-pose-library' && data.version === 1 && data.vertexCount === 74, `library file header ${JSON.stringify({ ...data, poses: undefined })}`);
  assert(JSON.stringify(data.poses.map((p) => p.name)) === JSON.stringify(['start', 'bend', 'twist 2']), 'the file does not list the poses');
  assert(maxDiff(data.poses[1].vertices, bend) < 1e-12, 'the file does not hold the bend pose');
  assert(data.timeline.keys.length === 3 && data.timeline.interpolation === 'similarity', `the file's timeline ${JSON.stringify(data.timeline)}`);

  await field('pose').selectOption('start');
  await button('delete pose').click();
  keys = await hook(() => window.__anim.keys());
  assert(keys.length === 2 && !keys.some((k) => k.pose === 'start'), 'deleting a pose kept its key');
  await page.locator('#poselib-library-file').setInputFiles({ name: 'bar-poses.json', mimeType: 'application/json', buffer: file.bytes });
  await settle();
  assert(JSON.stringify(await hook(() => window.__anim.poses())) === JSON.stringify(['start', 'bend', 'twist 2']), 'importing the library file did not restore the poses');
  assert((await hook(() => window.__anim.keys())).length === 3, 'importing the library file did not restore the keys');

  // A pose as a deformed cage OBJ: importing one adds it under its file name.
  await page.locator('#poselib-pose-file').setInputFiles({ name: 'bulge.obj', mimeType: 'text/plain', buffer: readFileSync(join(models, 'bar.pose-bulge.obj')) });
  await settle();
  assert((await hook(() => window.__anim.poses())).includes('bulge'), 'the imported OBJ pose is not in the library');
  await noErrors('library');
});

test('editor: the GLB export is valid and has one morph target per frame', async () => {
  const file = await download('export animation (GLB)');
  assert(/\.glb$/.test(file.name), `the download is ${file.name}`);
  const report = await validator.validateBytes(new Uint8Array(file.bytes));
  const bad = report.issues.messages.filter((m) => m.severity === 0);
  assert(bad.length === 0, `validator errors: ${JSON.stringify(bad.slice(0, 3))}`);
  const keys = await hook(() => window.__anim.keys());
  const frames = lib.frameTimes(keys[0].time, keys[keys.length - 1].time, 30).length;
  const json = JSON.parse(file.bytes.subarray(20, 20 + file.bytes.readUInt32LE(12)).toString('utf8'));
  assert(json.meshes[0].primitives[0].targets.length === frames, `${json.meshes[0].primitives[0].targets.length} morph targets for ${frames} frames`);
  assert(json.animations[0].samplers[0].interpolation === 'LINEAR', 'the weights sampler is not LINEAR');

  // The OBJ sequence: a tar of frame_0000.obj …, frame k the library's deformation at k / 30.
  const tarFile = await download('export frames (OBJ sequence, tar)');
  const entries = [];
  for (let at = 0; at + 512 <= tarFile.bytes.length; ) {
    const name = tarFile.bytes.subarray(at, at + 100).toString('utf8').replace(/\0.*$/s, '');
    if (!name) break;
    const size = parseInt(tarFile.bytes.subarray(at + 124, at + 136).toString('utf8'), 8);
    entries.push({ name, text: tarFile.bytes.subarray(at + 512, at + 512 + size).toString('utf8') });
    at += 512 + Math.ceil(size / 512) * 512;
  }
  assert(entries.length === frames && entries[0].name === 'frame_0000.obj' && entries[frames - 1].name === `frame_${String(frames - 1).padStart(4, '0')}.obj`, `the tar holds ${entries.length} files (${entries[0]?.name} …) for ${frames} frames`);
  const k = Math.floor(frames / 2);
  const want = expected(keys, await hook(() => window.__anim.interpolation), lib.frameTimes(keys[0].time, keys[keys.length - 1].time, 30)[k]);
  const diff = maxDiff(objVertices(entries[k].text), want.mesh);
  assert(diff <= 1e-5 * diameter, `frame ${k} of the OBJ sequence differs from the library's by ${diff}`);
  await noErrors('export');
});

test('editor: cancelling the export stops it with no download', async () => {
  let downloads = 0;
  const count = () => downloads++;
  page.on('download', count);
  try {
    await button('export animation (GLB)').click();
    await page.waitForFunction(() => /exporting the animation: frame \d+/.test(document.getElementById('progress-text').textContent), null, { timeout: 20_000 });
    await page.locator('#progress-cancel').click();
    await page.locator('#notice').filter({ hasText: 'Export cancelled.' }).waitFor({ timeout: 20_000 });
    await settle();
    assert(downloads === 0, 'a cancelled export still downloaded a file');
    assert(await page.locator('#progress').isHidden(), 'the progress panel stays after the cancel');
  } finally {
    page.off('download', count);
  }
  await noErrors('cancel');
});

test('editor: the autosave and the share link keep the library', async () => {
  const poses = await hook(() => window.__anim.poses());
  const keys = (await hook(() => window.__anim.keys())).map((k) => [k.time, k.pose]);
  await page.waitForTimeout(600); // the autosave runs 250 ms after the last change
  await page.reload({ waitUntil: 'load' });
  await page.waitForFunction(() => window.__editor?.ready === true, null, { timeout: 90_000 });
  assert(JSON.stringify(await hook(() => window.__anim.poses())) === JSON.stringify(poses), 'the reload lost the pose library');
  assert(JSON.stringify((await hook(() => window.__anim.keys())).map((k) => [k.time, k.pose])) === JSON.stringify(keys), 'the reload lost the keys');
  const url = await hook(() => window.__editor.stateUrl());
  const other = await context.browser().newContext({ viewport: VIEWPORT });
  const p2 = await other.newPage();
  try {
    await p2.goto(url, { waitUntil: 'load' });
    await p2.waitForFunction(() => window.__editor?.ready === true, null, { timeout: 90_000 });
    assert(JSON.stringify(await p2.evaluate(() => window.__anim.poses())) === JSON.stringify(poses), 'the share link does not carry the pose library');
  } finally {
    await other.close();
  }
  await noErrors('reload');
});

test('editor: the 120° turn demo shows the three side by side; similarity keeps the size, linear shrinks it', async () => {
  await button('demo: a 120° turn').click();
  await page.waitForFunction(() => window.__anim.sides().length === 2 && Math.abs(window.__anim.time - 1) < 1e-9, null, { timeout: 30_000 });
  await settle();
  await page.waitForFunction(() => window.__anim.sides().every((s) => s.positions.some((x) => x !== 0)), null, { timeout: 30_000 });
  await page.screenshot({ path: join(shots, 'editor-anim-turn.png') });
  const scale = (p) => lib.fitSimilarity(restMesh, p, 3).scale;
  const centre = scale(await hook(() => window.__editor.meshPositions()));
  assert(Math.abs(centre - 1) < 1e-4, `the similarity mesh halfway through the turn has scale ${centre}`);
  const sides = await hook(() => window.__anim.sides());
  const linear = sides.find((s) => s.mode === 'linear');
  assert(scale(linear.positions) < 0.8, `the linear mesh halfway through the turn has scale ${scale(linear.positions)}`);
  await noErrors('turn demo');
});
