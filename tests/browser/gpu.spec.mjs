// The GPU deformer (somigliana/gpu) in headless Chromium on WebGPU's software adapter
// (SwiftShader; --enable-unsafe-webgpu for this file only, on a page served from 127.0.0.1,
// which is a secure context): every method and mode against the CPU f64 deformer on the
// project's models after several frames of seeded random poses, a pose change after a
// parameter change, rows split across storage buffers, the deformed mesh's normals, the CPU
// fallback without navigator.gpu, a lost device (gpu-lost, and the CPU taking over in
// createDeformer and the editor), and no buffer left behind by 50 create/dispose cycles. The
// work runs in the page (tests/browser/gpu.page.mjs, imported through vite's /@fs/ route).
import { test } from '@playwright/test';
import { CHROMIUM_ARGS } from './chromium.mjs';
import { assert, baseUrl, root, watchErrors } from './kit.mjs';

test.use({ launchOptions: { executablePath: process.env.CHROMIUM, args: [...CHROMIUM_ARGS, '--enable-unsafe-webgpu'] } });
test.describe.configure({ mode: 'serial' });

/** Largest |GPU − CPU f64| allowed, relative to the cage diameter. */
const TOLERANCE = 1e-5;
const MODULE = `/@fs${root}/tests/browser/gpu.page.mjs`;

/** @type {import('@playwright/test').Page} */
let page;
const errors = [];
/** Console errors other than the favicon that the served Markdown page lacks. */
const pageErrors = () => errors.filter((e) => !e.includes('/favicon.ico'));
/** Calls `fn(lib, arg)` in the page, `lib` being gpu.page.mjs (set up). */
const inPage = (fn, arg) =>
  page.evaluate(
    async ([src, url, a]) => {
      const lib = await import(url);
      await lib.setup();
      return (0, eval)(`(${src})`)(lib, a);
    },
    [fn.toString(), MODULE, arg],
  );

test.beforeAll(async ({ browser }) => {
  page = await browser.newPage();
  watchErrors(page, errors);
  await page.goto(new URL('models/MODELS.md', baseUrl()).href);
});
test.afterAll(async () => {
  await page?.close();
});

test('gpu: the software adapter is found and the shared device counts its buffers', async () => {
  const s = await inPage((lib) => lib.setup());
  assert(s !== null, 'navigator.gpu is missing: is --enable-unsafe-webgpu passed and the page served from 127.0.0.1?');
  assert(typeof s.adapterName === 'string' && s.adapterName.length > 0, `adapter name '${s.adapterName}'`);
  assert(s.live === 0, `${s.live} buffers live before any deformer`);
});

const SOMIGLIANA_MODES = [
  { blend: 0 },
  { blend: 0, bulging: 'swept-volume', sigma: 0.7, nu: 0.45 },
  { blend: 0.5, bulging: 'none', sigma: 0 },
  { blend: 0.5, bulging: 'solid-angle', sigma: 0.6, nu: 0.1 },
  { blend: 1, bulging: 'swept-volume', sigma: 1 },
  { blend: 0.5, rotations: 'point' },
  { blend: 1, rotations: 'point', bulging: 'solid-angle', sigma: 0.5, nu: 0.4 },
];
const CASES = [
  // [model, stride (every n-th mesh vertex), method, modes]
  ['bar', 10, 'somigliana', SOMIGLIANA_MODES],
  ['star', 30, 'somigliana', SOMIGLIANA_MODES],
  ['torus', 20, 'somigliana', SOMIGLIANA_MODES],
  ['blob', 20, 'somigliana', SOMIGLIANA_MODES],
  ['bar', 10, 'green', [{}]],
  ['star', 30, 'green', [{}]],
  ['torus', 20, 'green', [{}]],
  ['blob', 20, 'mvc', [{}]],
  ['star', 30, 'mvc', [{}]],
  ['wave2d', 1, 'somigliana', SOMIGLIANA_MODES],
  ['wave2d', 1, 'green', [{}]],
  ['wave2d', 1, 'mvc', [{}]],
];

for (const [name, stride, method, modes] of CASES) {
  test(`gpu: ${method} on ${name} matches the CPU f64 result within ${TOLERANCE} of the cage diameter over random poses`, async () => {
    const seed = name.length * 1000 + method.length;
    const r = await inPage((lib, a) => lib.compare(...a), [name, stride, method, modes, 3, seed]);
    assert(r.points >= 100, `only ${r.points} points`);
    const worst = Math.max(...r.cases.map((c) => c.deviation));
    test.info().annotations.push({ type: 'deviation', description: `${worst.toExponential(2)} of the diameter, ${r.points} points, ${r.cases.length} frames` });
    process.stdout.write(`  ${method} on ${name}: largest GPU − CPU f64 ${worst.toExponential(2)} of the diameter (${r.points} points, ${r.cases.length} frames)\n`);
    for (const c of r.cases) {
      const what = `${method} ${JSON.stringify(c.params)} frame ${c.frame} (seed ${seed}, ${r.points} points)`;
      assert(c.finite, `${what}: a GPU position is not finite`);
      assert(c.moved > 0.05, `${what}: the pose moved the points by only ${c.moved} of the diameter`);
      assert(c.deviation <= TOLERANCE, `${what}: GPU − CPU f64 = ${c.deviation.toExponential(2)} of the diameter`);
    }
    assert(pageErrors().length === 0, pageErrors().join('\n'));
  });
}

test('gpu: a parameter change with the same pose, then a new pose, each match the CPU', async () => {
  const steps = await inPage((lib) => lib.paramChange('bar', 40, 11));
  steps.forEach((s, i) => assert(s.deviation <= TOLERANCE, `step ${i}: ${s.deviation.toExponential(2)} of the diameter`));
  steps.slice(1).forEach((s, i) => assert(s.changed > 1e-3, `step ${i + 1} left the points where step ${i} put them (${s.changed})`));
});

test('gpu: rows split across storage buffers give the same points; a limit below one block is refused', async () => {
  const r = await inPage((lib) => lib.split('star', 60, 5));
  assert(r.buffers[0] === 1 && r.buffers[1] >= 3, `buffers: ${r.buffers.join(' and ')}`);
  assert(r.diff === 0, `split and unsplit results differ by ${r.diff}`);
  assert(r.deviation <= TOLERANCE, `split result: ${r.deviation.toExponential(2)} of the diameter`);
  assert(r.refusal?.code === 'gpu-memory', `refusal: ${JSON.stringify(r.refusal)}`);
  assert(r.refusal.message.includes(String(r.block)) && r.refusal.message.includes(String(r.block - 4)), `the refusal does not name the bytes and the limit: ${r.refusal.message}`);
});

test('gpu: shards (uneven ranges, and a DeformerPool read back) deform as one deformer; a gap between shards is refused', async () => {
  const r = await inPage((lib) => lib.shards('blob', 15, 4));
  assert(r.count[0] === r.count[2] && r.count[1] === r.count[2], `counts ${r.count.join(', ')}`);
  assert(r.buffers[0] === 3 && r.buffers[1] === 2, `row buffers ${r.buffers.join(', ')}`);
  r.deviation.forEach((d, i) => assert(d <= TOLERANCE, `${['ranges', 'pool'][i]}: ${d.toExponential(2)} of the diameter`));
  assert(r.refusal?.code === 'bad-argument' && /shard 1/.test(r.refusal.message), `gap: ${JSON.stringify(r.refusal)}`);
});

test('gpu: a triangle index beyond the points is refused, naming the triangle; the device keeps working', async () => {
  const r = await inPage((lib) => lib.badIndices('torus', 100));
  assert(r.refusal?.code === 'bad-argument' && /triangle 2 has index \d+/.test(r.refusal.message), `refusal: ${JSON.stringify(r.refusal)}`);
  assert(r.after === r.before, `${r.after - r.before} buffers left by the refused create`);
  assert(r.rest <= TOLERANCE, `the rest cage moved the points by ${r.rest} of the diameter`);
});

test('gpu: the vertex normals of the deformed mesh are the area-weighted normals of its positions', async () => {
  const r = await inPage((lib) => lib.normals('bar', 3));
  assert(r.vertices === 8010, `${r.vertices} vertices`);
  assert(r.worst < 1e-3, `largest angle between GPU and recomputed normals: ${r.worst} rad`);
  assert(r.unit < 1e-5, `a GPU normal is off unit length by ${r.unit}`);
});

test('gpu: the three.js adapter reads back positions and normals; a waiting frame is replaced by a newer one', async () => {
  const r = await inPage((lib) => lib.threeAdapter('torus', 9));
  assert(r.drawn.join() === 'true,false,true', `drawn: ${r.drawn.join(', ')}`);
  assert(r.version >= 1, 'the position attribute was not marked for upload');
  assert(r.deviation <= TOLERANCE, `geometry vs CPU f64: ${r.deviation.toExponential(2)} of the diameter`);
  assert(r.angle < 1e-3, `GPU normals vs three's computeVertexNormals of the CPU points: ${r.angle} rad`);
});

test('gpu: with three.js WebGPURenderer on the same device the geometry is drawn from GPU copies of the positions', async () => {
  const r = await inPage((lib) => lib.webgpuRenderer('torus', 12));
  assert(r.refusedBefore, 'deformOnGPU took a renderer without the geometry’s buffers');
  assert(r.ok, 'deformOnGPU refused the WebGPURenderer after a draw');
  assert(r.deviation <= TOLERANCE, `the vertex buffer vs CPU f64: ${r.deviation.toExponential(2)} of the diameter`);
  assert(r.rest === 0, `the JavaScript positions changed (${r.rest}): the points went through JavaScript`);
  assert(r.outside <= 0, `a deformed point is ${r.outside} outside the bounding sphere`);
});

test('gpu: createDeformer picks the GPU and says so', async () => {
  for (const [name, stride] of [['torus', 50], ['wave2d', 1]]) {
    const r = await inPage((lib, a) => lib.auto(...a), [name, stride, 2]);
    assert(r.backend === 'gpu', `${name}: backend ${r.backend} (${r.reason})`);
    assert(/^GPU \(.+\)$/.test(r.reason), `${name}: reason '${r.reason}'`);
    assert(r.deviation <= TOLERANCE, `${name}: ${r.deviation.toExponential(2)} of the diameter`);
  }
});

test('gpu: 50 create/dispose cycles leave no buffer behind; a disposed deformer refuses to deform', async () => {
  const r = await inPage((lib) => lib.cycles('torus', 100, 50));
  assert(r.after === r.before, `live buffers ${r.before} before, ${r.after} after (${r.created} created)`);
  assert(r.created > 50 * 5, `only ${r.created} buffers created`);
  for (let i = 0; i < r.own.length; i += 2) {
    assert(r.own[i] > 0 && r.own[i + 1] === 0, `cycle ${i / 2}: ${r.own[i]} buffers live, ${r.own[i + 1]} after dispose`);
  }
  const e = await inPage((lib) => lib.useAfterDispose('torus', 100));
  assert(e?.code === 'disposed', `deform after dispose: ${JSON.stringify(e)}`);
  const s = await inPage((lib) => lib.liveBuffers());
  assert(s.error === null, `the device reported: ${s.error}`);
  assert(pageErrors().length === 0, pageErrors().join('\n'));
});

test('gpu: a lost device rejects with gpu-lost and its reason; createDeformer moves to the CPU workers and matches the CPU', async () => {
  const r = await inPage((lib) => lib.deviceLoss('torus', 50, 21));
  process.stdout.write(`  lost: '${r.lost}'; createDeformer after it: '${r.auto.reason}'\n`);
  assert(r.before <= TOLERANCE, `before the loss: ${r.before.toExponential(2)} of the diameter`);
  assert(r.reasonBefore === null, `lostReason before the loss: ${r.reasonBefore}`);
  assert(typeof r.lost === 'string' && r.lost.length > 0 && r.lostReason === r.lost, `lost: '${r.lost}', lostReason: '${r.lostReason}'`);
  for (const [what, e] of [['the frame in flight', r.flight], ['deform', r.after], ['update', r.update], ['timeFrame', r.timed]]) {
    assert(e?.name === 'SomiglianaError' && e.code === 'gpu-lost', `${what} after the loss: ${JSON.stringify(e)}`);
    assert(e.message.includes(`the GPU device was lost (${r.lost})`), `${what}: the message does not give the reason: ${e.message}`);
  }
  assert(r.live > 0 && r.disposed.live === 0, `buffers: ${r.live} live after the loss, ${r.disposed.live} after dispose`);
  assert(r.disposed.again?.code === 'disposed', `deform after dispose: ${JSON.stringify(r.disposed.again)}`);
  const a = r.auto;
  assert(a.backendBefore === 'gpu' && a.backend === 'cpu' && a.gpu, `createDeformer: backend ${a.backendBefore}, then ${a.backend} (gpu gone: ${a.gpu})`);
  assert(/^CPU, 2 workers: GPU device lost \(.+\)$/.test(a.reason), `reason after the loss: '${a.reason}'`);
  for (const k of ['first', 'during', 'fallback']) assert(a[k] <= TOLERANCE, `createDeformer, ${k} frame: ${a[k].toExponential(2)} of the diameter`);
  assert(r.noFallback.backend === 'gpu' && r.noFallback.error?.code === 'gpu-lost', `cpuFallback false after the loss: ${JSON.stringify(r.noFallback)}`);
  assert(r.unhandled.length === 0, `unhandled rejections: ${r.unhandled.join('; ')}`);
  assert(pageErrors().length === 0, pageErrors().join('\n'));
  const s = await inPage((lib) => lib.liveBuffers());
  assert(s.error === null, `the shared device reported: ${s.error}`);
});

/** Drags the editor's first three cage handles by (dx, −dx) and returns its status line and
 * its mesh against the CPU f64 deformation of the dragged cage (bar.obj at rest). */
async function dragAndCompare(p, dx) {
  await p.evaluate(() => window.__editor.select([0, 1, 2]));
  await p.evaluate(() => window.__editor.settled());
  const at = await p.evaluate(() => window.__editor.pivotScreen());
  assert(at, 'no gizmo for a selection');
  const box = await p.locator('#view').boundingBox();
  await p.mouse.move(box.x + at.x + 3, box.y + at.y + 3);
  await p.mouse.move(box.x + at.x, box.y + at.y);
  await p.mouse.down();
  await p.mouse.move(box.x + at.x + dx, box.y + at.y - dx, { steps: 6 });
  await p.mouse.up();
  await p.evaluate(() => window.__editor.settled());
  return p.evaluate(
    async ([url]) => {
      const ed = window.__editor;
      const { Cage, CageDeformer, init } = await import(url);
      await init();
      const state = JSON.parse(new TextDecoder().decode(Uint8Array.from(atob(ed.stateUrl().split('#state=')[1].replace(/-/g, '+').replace(/_/g, '/')), (c) => c.charCodeAt(0))));
      const rest = ed.restCage();
      const cage = Cage.mesh(rest, ed.cageFaces());
      const mesh = ed.meshPositions();
      // The editor's mesh at rest is bar.obj (y-up, as the editor's frame).
      const obj = await (await fetch('/models/bar.obj')).text();
      const points = obj.split('\n').filter((l) => l.startsWith('v ')).flatMap((l) => l.trim().split(/\s+/).slice(1, 4).map(Number));
      const cpu = CageDeformer.create(cage, points, { precision: 'f64' });
      const want = cpu.deformF64(ed.cage(), state.params ?? {});
      let dev = 0;
      let moved = 0;
      for (let i = 0; i < want.length; i++) {
        dev = Math.max(dev, Math.abs(want[i] - mesh[i]));
        moved = Math.max(moved, Math.abs(points[i] - mesh[i]));
      }
      cpu.dispose();
      cage.dispose();
      return { hud: document.getElementById('hud').textContent, dev, moved, n: want.length / 3, params: state.params };
    },
    [`/@fs${root}/web/src/index.ts`],
  );
}

test('gpu: the editor deforms on the GPU, says so in its status line, and matches the CPU; when its device is lost it deforms on the CPU workers and says why', async ({ browser }) => {
  const p = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const errs = [];
  watchErrors(p, errs, 'editor');
  // The page's WebGPU devices, so that the test can destroy the editor's.
  await p.addInitScript(() => {
    const request = GPUAdapter.prototype.requestDevice;
    window.__devices = [];
    GPUAdapter.prototype.requestDevice = async function (...args) {
      const d = await request.apply(this, args);
      window.__devices.push(d);
      return d;
    };
  });
  try {
    await p.goto(baseUrl(), { waitUntil: 'load' });
    await p.waitForFunction(() => window.__editor?.ready === true, null, { timeout: 90_000 });
    await p.waitForFunction(() => /deforms on GPU \(.+\)/.test(document.getElementById('hud').textContent), null, { timeout: 60_000 });
    const r = await dragAndCompare(p, 40);
    assert(/deforms on GPU \(.+\)/.test(r.hud) && /render \d+\.\d ms/.test(r.hud) && /deform \d+\.\d ms/.test(r.hud), `status line: '${r.hud}'`);
    assert(r.moved > 1e-3, `the mesh did not follow the cage (${r.moved})`);
    assert(r.dev <= 1e-5 * 4.4, `editor mesh vs CPU f64: ${r.dev} (params ${JSON.stringify(r.params)})`);

    const devices = await p.evaluate(() => window.__devices.length);
    assert(devices === 1, `the editor requested ${devices} devices`);
    await p.evaluate(() => window.__devices[0].destroy());
    await p.waitForFunction(() => /deforms on CPU, \d+ workers?: GPU device lost \(.+\)/.test(document.getElementById('hud').textContent), null, { timeout: 20_000 });
    const s = await dragAndCompare(p, -60);
    process.stdout.write(`  editor after the loss: '${/deforms on [^·]*/.exec(s.hud)?.[0]}'\n`);
    assert(/deforms on CPU, \d+ workers?: GPU device lost \(.+\)/.test(s.hud), `status line after the loss: '${s.hud}'`);
    assert(Math.abs(s.moved - r.moved) > 1e-3 && s.moved > 1e-3, `the mesh did not follow the cage after the loss (moved ${s.moved}, before ${r.moved})`);
    assert(s.dev <= 1e-5 * 4.4, `editor mesh after the loss vs CPU f64: ${s.dev} (params ${JSON.stringify(s.params)})`);
    assert(errs.filter((e) => !e.includes('/favicon.ico')).length === 0, errs.join('\n'));
    const panel = await p.evaluate(() => (document.getElementById('error').hidden ? null : document.getElementById('error-message').textContent));
    assert(panel === null, `the error panel shows after the loss: ${panel}`);
  } finally {
    await p.close();
  }
});

test('gpu: without navigator.gpu, createDeformer falls back to the CPU workers and says why', async ({ browser }) => {
  const p = await browser.newPage();
  const errs = [];
  watchErrors(p, errs, 'no-gpu page');
  await p.addInitScript(() => Object.defineProperty(Navigator.prototype, 'gpu', { get: () => undefined, configurable: true }));
  try {
    await p.goto(new URL('models/MODELS.md', baseUrl()).href);
    const r = await p.evaluate(
      async ([url]) => {
        const lib = await import(url);
        await lib.setup();
        const d3 = await lib.auto('torus', 50, 2);
        const d2 = await lib.auto('wave2d', 1, 3);
        return { d3, d2, gpu: navigator.gpu === undefined };
      },
      [MODULE],
    );
    assert(r.gpu, 'navigator.gpu is still there');
    assert(r.d3.backend === 'cpu' && /^CPU, 2 workers: WebGPU is not available/.test(r.d3.reason), `3D: ${r.d3.backend}, '${r.d3.reason}'`);
    assert(r.d2.backend === 'cpu' && /^CPU, this thread: WebGPU is not available/.test(r.d2.reason), `2D: ${r.d2.backend}, '${r.d2.reason}'`);
    // The CPU path computes in f32 storage: within a few 1e-7 of the diameter (docs/math.md#precision).
    assert(r.d3.deviation <= TOLERANCE && r.d2.deviation <= TOLERANCE, `CPU fallback deviations ${r.d3.deviation}, ${r.d2.deviation}`);
    assert(errs.filter((e) => !e.includes('/favicon.ico')).length === 0, errs.join('\n'));
  } finally {
    await p.close();
  }
});
