// The editor's pose library and timeline (web/demo/editor/poselib.ts, timeline.ts) on the
// sample bar: poses saved, applied (one undo step), renamed and deleted from the panel; keys set
// by the field and by a double-click on the lane, dragged in time; at a scrubbed time the cage is
// the library's CageAnimation and the mesh the library's deformation of it (Node, same
// precision) for each interpolation; play and pause; the three interpolations side by side; the
// library file round trip; the GLB export (Khronos validator; played by three's GLTFLoader it is
// the library's deformation), the OBJ sequence (tar), a cancelled export, and the export's sampling
// and file writing done by its worker (checked on the page-worker messages); the autosave and the share link keep the
// library. One serial story on one page.
import { test } from '@playwright/test';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import validator from 'gltf-validator';
import { playGlb } from '../glb.ts';
import { maxDiff, objVertices, untar, watchMainThread } from './anim-files.mjs';
import { assert, baseUrl, root, shots, watchErrors } from './kit.mjs';

test.describe.configure({ mode: 'serial' });

const VIEWPORT = { width: 1200, height: 800 };
const models = join(root, 'public', 'models');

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

/** The GLB played by three's GLTFLoader (tests/glb.ts) at its first, middle and last frame equals the library's deformation at that time. */
async function checkPlayed(bytes, keys, interpolation, fps) {
  const played = await playGlb(new Uint8Array(bytes));
  const times = lib.frameTimes(keys[0].time, keys[keys.length - 1].time, fps);
  assert(played.morphTargets === times.length && played.times.length === times.length, `${played.morphTargets} morph targets for ${times.length} frames`);
  for (const k of [0, Math.floor(times.length / 2), times.length - 1]) {
    assert(Math.abs(played.times[k] - times[k]) < 1e-6, `frame ${k} plays at ${played.times[k]} s, not ${times[k]} s`);
    const diff = maxDiff(played.frame(k), expected(keys, interpolation, times[k]).mesh);
    assert(diff <= 1e-5 * diameter, `frame ${k} of the GLB as GLTFLoader plays it differs from the library's deformation by ${diff} (diameter ${diameter})`);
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
  await checkPlayed(file.bytes, keys, await hook(() => window.__anim.interpolation), 30);

  // The OBJ sequence: a tar of frame_0000.obj …, frame k the library's deformation at k / 30.
  const tarFile = await download('export frames (OBJ sequence, tar)');
  const entries = untar(tarFile.bytes);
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
    assert((await hook(() => window.__anim.exporting)) === false, 'the editor still counts an export running after the cancel');
    await page.waitForTimeout(500); // a late frame of the cancelled export would download now
    assert(downloads === 0, 'a cancelled export downloaded a file after the cancel');
  } finally {
    page.off('download', count);
  }
  await noErrors('cancel');
});

/**
 * Runs the export behind `label` with `frames` frames and checks, from the messages between the
 * page and its workers, that the export's worker did the sampling and wrote the file: the page
 * sent it one 'start' and one deformed 'frame' per frame, and got back one 'cage' per frame and
 * the finished file. The main thread's long tasks and animation frames meanwhile are printed as
 * figures only (timings belong to benchmarks, not to assertions).
 */
async function watchedExport(label, frames) {
  await page.evaluate(watchMainThread);
  await hook(() => { window.__workerTraffic.length = 0; });
  const [t0, frames0] = await hook(() => [performance.now(), window.__frames]);
  const file = await download(label);
  const [t1, frames1, tasks, traffic] = await hook(() => [performance.now(), window.__frames, window.__longTasks, window.__workerTraffic]);
  const during = tasks.filter((t) => t.start + t.duration > t0 && t.start < t1);
  const longest = Math.max(0, ...during.map((t) => t.duration));
  console.log(`${label}: ${((t1 - t0) / 1000).toFixed(1)} s, ${frames1 - frames0} animation frames, ${during.length} long tasks, the longest ${longest.toFixed(0)} ms`);
  // The pool's own deform traffic goes through other workers; keep the export worker's protocol.
  const kinds = new Set(['start', 'frame', 'cage', 'progress', 'done', 'error']);
  const exp = traffic.filter((m) => kinds.has(m.type));
  const count = (from, type) => exp.filter((m) => m.from === from && m.type === type).length;
  assert(count('page', 'start') === 1, `${label}: the page started ${count('page', 'start')} export workers`);
  assert(count('worker', 'cage') === frames, `${label}: the export's worker sampled ${count('worker', 'cage')} cages for ${frames} frames`);
  assert(count('page', 'frame') === frames, `${label}: the page handed ${count('page', 'frame')} deformed frames to the worker for ${frames}`);
  const done = exp.filter((m) => m.from === 'worker' && m.type === 'done');
  assert(done.length === 1 && done[0].file === file.bytes.length, `${label}: the file did not come from the export's worker (${JSON.stringify(done)}, ${file.bytes.length} bytes downloaded)`);
  return file;
}

test('editor: an export samples and writes its file in its worker, and runs again after a cancel', async () => {
  // 120 frames a second over the keys' 2.5 s: 301 morph targets of the bar's 8010 vertices (29 MB),
  // enough that writing the GLB on the main thread is a long task (the commit that moved it says how long).
  await field('frames a second').fill('120');
  await field('frames a second').press('Enter');
  assert((await hook(() => window.__anim.fps)) === 120, 'the frame rate field did not set 120');
  const keys = await hook(() => window.__anim.keys());
  const span = (fps) => lib.frameTimes(keys[0].time, keys[keys.length - 1].time, fps).length;
  const glb = await watchedExport('export animation (GLB)', span(120));
  const interpolation = await hook(() => window.__anim.interpolation);
  await checkPlayed(glb.bytes, keys, interpolation, 120);
  // 76 OBJ files of 0.6 MB at 30 frames a second: their text written on the main thread is a long task too.
  await field('frames a second').fill('30');
  await field('frames a second').press('Enter');
  const tarFile = await watchedExport('export frames (OBJ sequence, tar)', span(30));
  const entries = untar(tarFile.bytes);
  const times = lib.frameTimes(keys[0].time, keys[keys.length - 1].time, 30);
  assert(entries.length === times.length, `the tar holds ${entries.length} files for ${times.length} frames`);
  const k = times.length - 2;
  const diff = maxDiff(objVertices(entries[k].text), expected(keys, interpolation, times[k]).mesh);
  assert(diff <= 1e-5 * diameter, `frame ${k} of the OBJ sequence differs from the library's by ${diff}`);
  assert((await hook(() => window.__anim.exporting)) === false, 'the editor counts an export running after it finished');
  await noErrors('export off the main thread');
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

test('editor: a double-click on the lane keys the chosen pose at that frame; like the field, keying is no undo step', async () => {
  const fps = await hook(() => window.__anim.fps);
  /** Applies 'bend' (one undo step), keys `pose` with `place`, undoes once: the cage before the apply comes back and the key stays. */
  const keyThenUndo = async (pose, place) => {
    await field('pose').selectOption('start');
    await button('apply pose').click();
    await settle();
    const before = await hook(() => window.__editor.cage());
    await field('pose').selectOption('bend');
    await button('apply pose').click();
    await settle();
    await field('pose').selectOption(pose);
    const time = await place();
    const keyed = (await hook(() => window.__anim.keys())).find((k) => Math.abs(k.time - time) < 1e-9);
    assert(keyed?.pose === pose, `no key of '${pose}' at ${time} s: ${JSON.stringify((await hook(() => window.__anim.keys())).map((k) => [k.time, k.pose]))}`);
    await button('undo (Ctrl+Z)').click();
    await settle();
    assert(maxDiff(await hook(() => window.__editor.cage()), before) < 1e-12, `after keying '${pose}' one undo did not bring back the cage before the apply`);
    const kept = (await hook(() => window.__anim.keys())).some((k) => Math.abs(k.time - time) < 1e-9 && k.pose === pose);
    assert(kept, `the undo after keying '${pose}' removed the key`);
  };
  // The field.
  const keys0 = await hook(() => window.__anim.keys());
  const fieldTime = Math.round((keys0[keys0.length - 1].time + 0.3) * fps) / fps;
  await keyThenUndo('bulge', async () => {
    await field('key time (s)').fill(String(fieldTime));
    await field('key time (s)').press('Enter');
    await button('key pose at key time').click();
    return fieldTime;
  });
  // The lane: the markers' centres give the lane's seconds per pixel; the middle of the widest
  // gap between keys, 0.3 frames off the grid, is snapped to the frame.
  const keys = await hook(() => window.__anim.keys());
  const markers = page.locator('.timeline-key');
  assert((await markers.count()) === keys.length, `${await markers.count()} markers for ${keys.length} keys`);
  const centre = async (i) => {
    const b = await markers.nth(i).boundingBox();
    return { x: b.x + b.width / 2, y: b.y + b.height / 2 };
  };
  const first = await centre(0);
  const last = await centre(keys.length - 1);
  const perSecond = (last.x - first.x) / (keys[keys.length - 1].time - keys[0].time);
  let gap = 0;
  for (let i = 1; i < keys.length; i++) if (keys[i].time - keys[i - 1].time > keys[gap + 1].time - keys[gap].time) gap = i - 1;
  const frame = Math.round(((keys[gap].time + keys[gap + 1].time) / 2) * fps);
  const laneTime = frame / fps;
  await keyThenUndo('twist 2', async () => {
    await page.mouse.dblclick(first.x + (laneTime + 0.3 / fps - keys[0].time) * perSecond, first.y);
    return laneTime;
  });
  const placed = (await hook(() => window.__anim.keys())).find((k) => k.pose === 'twist 2' && Math.abs(k.time - laneTime) < 1e-9);
  assert(placed && Math.abs(placed.time * fps - frame) < 1e-9, `the lane's key is at ${placed?.time} s, not frame ${frame} (${laneTime} s)`);
  // A scrubbed time between the new keys shows the library's result for the new keys.
  await scrubAndCheck(Math.round((laneTime + 0.1) * fps) / fps, await hook(() => window.__anim.interpolation));
  await noErrors('lane key');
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
