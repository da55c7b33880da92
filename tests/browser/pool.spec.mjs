// DeformerPool (web/src/pool.ts): its pools of one and of two workers deform exactly as one
// CageDeformer, and read back their toBytes (refusing buffers out of order or missing).
// DeformerPool.prestart: workers started ahead are the ones the next pool
// computes with (no new Worker while it is created), the coordinates they give deform exactly as
// those of workers started by `create`, their progress reaches the caller, and
// `releasePrestarted` terminates the ones left waiting. On the bench page (nothing drawn), with
// the pool module loaded by vite from web/src.
import { test } from '@playwright/test';
import { assert, baseUrl, root, watchErrors } from './kit.mjs';

test.describe.configure({ mode: 'serial' });

/** @type {import('@playwright/test').Page} */
let page;
const errors = [];

test.beforeAll(async ({ browser }) => {
  page = await browser.newPage();
  watchErrors(page, errors);
  await page.goto(new URL('bench.html', baseUrl()).href, { waitUntil: 'load' });
  await page.waitForFunction(() => window.__bench !== undefined, null, { timeout: 60_000 });
});
test.afterAll(async () => {
  await page?.close();
});

test('pool: a prestarted pool computes in the prestarted workers and deforms as a cold one', async () => {
  const r = await page.evaluate(async (src) => {
    const { DeformerPool } = await import(/* @vite-ignore */ `/@fs${src}/web/src/pool.ts`);
    const { parseObj, objTriangles, init } = await import(/* @vite-ignore */ `/@fs${src}/web/src/index.ts`);
    await init();
    const text = async (u) => (await fetch(u)).text();
    const mesh = parseObj(await text('/models/bar.obj'));
    const cageObj = parseObj(await text('/models/bar.cage.obj'));
    const cage = { positions: cageObj.positions, faces: objTriangles(cageObj) };
    const points = mesh.positions;
    const pose = parseObj(await text('/models/bar.pose-bend.obj')).positions;
    // Counts the workers the page constructs.
    let made = 0;
    const Real = window.Worker;
    window.Worker = class extends Real {
      constructor(...a) {
        super(...a);
        made++;
      }
    };
    try {
      const cold = await DeformerPool.create(cage, points, { workers: 2 });
      const coldMade = made;
      const a = await cold.deform(pose, { nu: 0.3, blend: 0.5 });
      cold.dispose();
      made = 0;
      await DeformerPool.prestart(2);
      const prestartMade = made;
      let progress = 0;
      const warm = await DeformerPool.create(cage, points, { workers: 2, onProgress: () => progress++ });
      const warmMade = made - prestartMade;
      const b = await warm.deform(pose, { nu: 0.3, blend: 0.5 });
      warm.dispose();
      let same = a.length === b.length && a.length === points.length;
      for (let i = 0; same && i < a.length; i++) same = a[i] === b[i];
      // Left waiting, then released: the next pool starts its own workers again.
      made = 0;
      await DeformerPool.prestart(2);
      DeformerPool.releasePrestarted();
      const afterRelease = made;
      const third = await DeformerPool.create(cage, points, { workers: 2 });
      const thirdMade = made - afterRelease;
      third.dispose();
      return { coldMade, prestartMade, warmMade, same, progress, afterRelease, thirdMade, n: a.length };
    } finally {
      window.Worker = Real;
    }
  }, root);
  assert(r.coldMade === 2, `a cold pool of 2 constructed ${r.coldMade} workers`);
  assert(r.prestartMade === 2, `prestart(2) constructed ${r.prestartMade} workers`);
  assert(r.warmMade === 0, `the pool after prestart(2) constructed ${r.warmMade} more workers (it did not take the prestarted ones)`);
  assert(r.same, `the prestarted pool's ${r.n} deformed numbers differ from the cold pool's`);
  assert(r.progress > 0, 'the prestarted pool reported no progress');
  assert(r.afterRelease === 2 && r.thirdMade === 2, `after releasePrestarted the next pool constructed ${r.thirdMade} workers (prestart made ${r.afterRelease})`);
  assert(errors.length === 0, errors.join('\n'));
});

test('pool: pools of one and of two workers deform bit for bit as CageDeformer.create; their stored bytes read back; out-of-order or missing buffers are refused', async () => {
  const r = await page.evaluate(async (src) => {
    const { DeformerPool } = await import(/* @vite-ignore */ `/@fs${src}/web/src/pool.ts`);
    const { parseObj, objTriangles, init, Cage, CageDeformer } = await import(/* @vite-ignore */ `/@fs${src}/web/src/index.ts`);
    await init();
    const text = async (u) => (await fetch(u)).text();
    const mesh = parseObj(await text('/models/bar.obj'));
    const cageObj = parseObj(await text('/models/bar.cage.obj'));
    const faces = objTriangles(cageObj);
    const arrays = { positions: cageObj.positions, faces };
    const points = Float64Array.from(mesh.positions);
    const n = points.length / 3;
    const pose = parseObj(await text('/models/bar.pose-bend.obj')).positions;
    const params = { nu: 0.3, blend: 0.5 };
    const cage = Cage.mesh(cageObj.positions, faces);
    const one = CageDeformer.create(cage, points);
    const want = one.deform(pose, params);
    one.dispose();
    const same = (a) => a.length === want.length && a.every((x, i) => Object.is(x, want[i]));
    const code = async (f) => {
      try {
        (await f()).dispose();
        return 'accepted';
      } catch (e) {
        return e.code;
      }
    };
    const out = { n };
    const p1 = await DeformerPool.create(arrays, points, { workers: 1 });
    out.one = same(await p1.deform(pose, params));
    p1.dispose();
    const p2 = await DeformerPool.create(arrays, points, { workers: 2 });
    out.two = same(await p2.deform(pose, params));
    const bytes = await p2.toBytes();
    p2.dispose();
    out.buffers = bytes.length;
    out.starts = bytes.map((b) => {
      const d = CageDeformer.fromBytes(cage, b);
      const s = [d.start, d.count];
      d.dispose();
      return s;
    });
    const p3 = await DeformerPool.create(arrays, points, { workers: 2, stored: bytes });
    out.reread = same(await p3.deform(pose, params)) && p3.workers === 2;
    p3.dispose();
    const swapped = [bytes[1], bytes[0], ...bytes.slice(2)];
    out.swapped = await code(() => DeformerPool.create(arrays, points, { workers: 2, stored: swapped }));
    out.missing = await code(() => DeformerPool.create(arrays, points, { workers: 2, stored: bytes.slice(0, -1) }));
    cage.dispose();
    return out;
  }, root);
  assert(r.one, 'a pool of one worker deforms differently from CageDeformer.create');
  assert(r.two, 'a pool of two workers deforms differently from CageDeformer.create');
  assert(r.buffers === 2, `toBytes of a pool of two gave ${r.buffers} buffers`);
  let at = 0;
  for (const [s, c] of r.starts) {
    assert(s === at && c > 0, `toBytes' buffers are not the points in order: ${JSON.stringify(r.starts)}`);
    at += c;
  }
  assert(at === r.n, `toBytes' buffers cover ${at} of ${r.n} points`);
  assert(r.reread, 'the pool read back from its toBytes deforms differently');
  assert(r.swapped === 'bad-bytes' && r.missing === 'bad-bytes', `swapped buffers: ${r.swapped}, a missing buffer: ${r.missing}`);
  assert(errors.length === 0, errors.join('\n'));
});
