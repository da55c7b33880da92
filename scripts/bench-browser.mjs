#!/usr/bin/env node
// `npm run bench:browser [-- --json] [-- --quick] [-- --rounds=N] [-- --skip=gpu,editor]`: the precompute in headless Chromium (the
// system browser that tests/browser/find-browser.mjs finds, with tests/browser/chromium.mjs's
// flags) beside the same wasm on the same points in Node, in one run: one worker of the
// library's DeformerPool against Node's CageDeformer.create, the pool with every worker against
// one, and the (point, face) pairs per second; each figure is printed beside its target.
// Cases: the horse at ../shared/data/horse when present (skipped cleanly when absent) and the
// project's largest model (public/models/star). The page is web/demo/bench.html built for
// production (vite build; the library and the worker bundled as a deployed page ships them) and
// served by vite preview on 127.0.0.1, and so is the editor (index.html) of the editor's section;
// other sections use the dev server. The case files are served to the pages under /bench-data/ by this script.
//
// Sections in other modules. After its own measurements this script imports, when the file
// exists, each module of SECTIONS (e.g. scripts/bench-browser-gpu.mjs) and calls its export
//
//   export async function benchBrowser(ctx) → { key, cases?, summary? }
//
// with `ctx`:
//   root      the repository root (absolute path)
//   quick     true with --quick (fewer rounds, fewer points)
//   json      true with --json (then print nothing with `say`: stdout is the JSON)
//   say(s)    prints a line of the table (a no-op with --json)
//   browser   the playwright-core Browser (Chromium), already launched
//   openPage(path = 'bench.html')  a new Page on that path of the vite server, in a context
//             where /bench-data/<id>/{mesh,cage,pose}.obj serve each case's files; for the bench
//             page it resolves once `window.__bench` is ready. Close it when done.
//   serveCases(context)  serves the case files under /bench-data/ (as openPage's context does)
//             to a browser context of the section's own (e.g. a browser launched with other flags)
//   baseUrl   the vite server's URL (ends with '/'): every page of web/demo, and web/src modules
//             at /@fs/<absolute path> (vite's file serving is allowed for the whole repository)
//   lib       the library built for Node (dist/src/index.js), initialised
//   cases     [{ id, name, files: { mesh, cage, pose }, urls: { mesh, cage, pose }, points,
//              cageVertices, cageFaces }]: the cases measured above (points: mesh vertices
//              strictly inside the cage, the bench page's `__bench.points(id)`)
//   target(value, op, goal)  'ok' or 'MISSED' for value op goal (op: '<=' or '>=')
// and stores the result: `cases[id]` (an object per case id) as `<key>` in that case's entry of
// the JSON's `cases`, `summary` as `<key>` at the top level. `--skip=<key>[,<key>]` leaves sections out. A section that throws is reported
// (its message as `<key>: { error }`) and the run goes on.
import { existsSync, readFileSync } from 'node:fs';
import { availableParallelism, cpus, loadavg } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';
import { CHROMIUM_ARGS } from '../tests/browser/chromium.mjs';
import { ensureBrowser } from '../tests/browser/find-browser.mjs';
import { benchCases, serveCases, startBuiltBench, startVite } from './bench-cases.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const json = process.argv.includes('--json');
const quick = process.argv.includes('--quick');
const say = (s) => !json && process.stdout.write(`${s}\n`);
const skip = new Set(process.argv.filter((a) => a.startsWith('--skip=')).flatMap((a) => a.slice(7).split(',')));
const SECTIONS = [{ key: 'gpu', file: join(root, 'scripts', 'bench-browser-gpu.mjs') }];
const TARGETS = { chromiumOverNode: ['<=', 1.2], poolSpeedup: ['>=', 1.8], pairsPerSecond: ['>=', 8e6] };
const EDITOR_TARGET = ['<=', 1.1]; // the editor's precompute over the pool's on the same model

const target = (value, op, goal) => ((op === '<=' ? value <= goal : value >= goal) ? 'ok' : 'MISSED');
const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};

const lib = await import(pathToFileURL(join(root, 'dist', 'src', 'index.js')).href);
await lib.init();

// ---------------------------------------------------------------- cases, server and browser
const cases = benchCases(root, say);

const vite = await startVite(root);
const built = await startBuiltBench(root, ['bench', 'index']);
const browser = await chromium.launch({ executablePath: ensureBrowser(), args: CHROMIUM_ARGS, headless: true });
const context = await browser.newContext();
await serveCases(context, cases);

async function openPage(path = 'bench.html', base = vite.url) {
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(new URL(path, base).href);
  if (path === 'bench.html') {
    await page.waitForFunction(() => window.__bench !== undefined, null, { timeout: 60_000 }).catch((e) => {
      throw new Error(`the bench page did not load: ${errors.join('; ') || e.message}`);
    });
  }
  return page;
}

// ---------------------------------------------------------------- precompute: Chromium vs Node
const results = { machine: { node: process.version, cpus: cpus().length, parallelism: availableParallelism(), browser: browser.version() }, targets: TARGETS, cases: [] };
const page = await openPage('bench.html', built.url);
results.machine.page = 'bench.html built for production (vite build), served by vite preview';
const hw = await page.evaluate(() => navigator.hardwareConcurrency);
const workers = Math.max(2, Math.min(hw, 8));
const rounds = Number(process.argv.find((a) => a.startsWith('--rounds='))?.slice(9) ?? (quick ? 1 : 3));
say(`Chromium ${browser.version()} (headless), Node ${process.version}; ${cpus().length} CPUs; pool of ${workers} workers; ${rounds} round(s), Node and Chromium alternating, each variant twice per round in mirrored order (the faster kept)`);
say('precompute on the bench page built for production (vite build, vite preview): the worker is one bundled module, as deployed');
// The speed-up needs the cores to itself: another process's load shows here.
results.machine.loadBefore = loadavg()[0];
say(`load average before: ${results.machine.loadBefore.toFixed(2)} (1 min)`);

for (const c of cases) {
  Object.assign(c, await page.evaluate(([id, u]) => window.__bench.load(id, u.mesh, u.cage), [c.id, c.urls]).then((r) => ({ points: r.points, cageVertices: r.vertices, cageFaces: r.faces })));
  let pts = Float64Array.from(await page.evaluate((id) => window.__bench.points(id), c.id));
  if (quick && pts.length > 3 * 4000) {
    // --quick: the first 4000 points, in the page too.
    pts = pts.slice(0, 3 * 4000);
    await page.evaluate(([id, n]) => window.__bench.truncate(id, n), [c.id, 4000]);
    c.points = 4000;
  }
  const cageObj = lib.parseObj(readFileSync(c.files.cage, 'utf8'), c.files.cage);
  const cage = lib.Cage.mesh(cageObj.positions, lib.objTriangles(cageObj));
  // What two cores gave two independent jobs at that moment: a second page, and the two pages'
  // prestarted one-worker pools of all the points at once (each job the whole precompute).
  const other = await openPage('bench.html', built.url);
  await other.evaluate(([id, u]) => window.__bench.load(id, u.mesh, u.cage), [c.id, c.urls]);
  if (quick) await other.evaluate(([id, n]) => window.__bench.truncate(id, n), [c.id, c.points]);
  const pairs = c.points * c.cageFaces;
  say(`\n${c.name}: ${c.points} points, cage ${c.cageVertices} vertices / ${c.cageFaces} faces (${(pairs / 1e6).toFixed(2)} M point-face pairs)`);
  const perRound = [];
  const nodeRun = () => {
    const t0 = performance.now();
    lib.CageDeformer.create(cage, pts).dispose();
    return performance.now() - t0;
  };
  const poolRun = async (w, prestart) => page.evaluate(([id, w, prestart]) => window.__bench.pool(id, w, { prestart }), [c.id, w, prestart]);
  // Each round runs every variant twice, in mirrored order (Node, cold 1, cold all, prestarted 1,
  // prestarted all, then back), and keeps the faster of the two: another process's burst of work
  // slows one run of a pair, rarely both, and the pairs of a ratio stay side by side in time.
  for (let r = 0; r < rounds; r++) {
    const node1 = nodeRun();
    const main = (await page.evaluate((id) => window.__bench.main(id), c.id)).ms;
    const startOne = Math.max(...(await page.evaluate((id) => window.__bench.startup(id, 1), c.id)));
    const one1 = await poolRun(1, false);
    const startAll = Math.max(...(await page.evaluate(([id, w]) => window.__bench.startup(id, w), [c.id, workers])));
    const all1 = await poolRun(workers, false);
    // Workers started ahead (DeformerPool.prestart, as the editor does at load and after each job).
    const oneWarm1 = (await poolRun(1, true)).ms;
    const allWarm1 = (await poolRun(workers, true)).ms;
    const pair = await Promise.all([page, other].map((p) => p.evaluate((id) => window.__bench.pool(id, 1, { prestart: true }), c.id)));
    const allWarm2 = (await poolRun(workers, true)).ms;
    const oneWarm2 = (await poolRun(1, true)).ms;
    const all2 = await poolRun(workers, false);
    const one2 = await poolRun(1, false);
    const node2 = nodeRun();
    const runs = { node: [node1, node2], one: [one1.ms, one2.ms], all: [all1.ms, all2.ms], oneWarm: [oneWarm1, oneWarm2], allWarm: [allWarm1, allWarm2] };
    const fastest = Object.fromEntries(Object.entries(runs).map(([k, v]) => [k, Math.min(...v)]));
    // Two independent jobs in the time of one would be 2.
    const independent = (2 * fastest.oneWarm) / Math.max(...pair.map((x) => x.ms));
    perRound.push({ ...fastest, main, startOne, startAll, oneFirstProgressMs: one1.firstProgressMs, allFirstProgressMs: all1.firstProgressMs, independentPair: pair.map((x) => x.ms), independent, runs });
  }
  cage.dispose();
  await other.close();
  const best = (k) => Math.min(...perRound.map((x) => x[k]));
  const precompute = {
    chromiumOverNode: median(perRound.map((x) => x.one / x.node)),
    /** The same with the worker prestarted (its start-up before the clock, as in the editor). */
    chromiumOverNodePrestarted: median(perRound.map((x) => x.oneWarm / x.node)),
    /** One prestarted worker over the prestarted pool (the editor's case); `poolSpeedupCold`: workers started by `create`. */
    poolSpeedup: median(perRound.map((x) => x.oneWarm / x.allWarm)),
    poolSpeedupCold: median(perRound.map((x) => x.one / x.all)),
    /** What the headline figures are measured with. */
    measured: { chromiumOverNode: 'one worker started by create', poolSpeedup: 'prestarted workers', pairsPerSecond: 'one prestarted worker' },
    workers,
    /** Per core: one prestarted worker's precompute (compute and messages); `pairsPerSecondCold` with its start-up. */
    pairsPerSecond: pairs / (best('oneWarm') / 1e3),
    pairsPerSecondCold: pairs / (best('one') / 1e3),
    nodePairsPerSecond: pairs / (best('node') / 1e3),
    ms: {
      node: best('node'), chromiumMain: best('main'), chromiumOneWorker: best('one'), chromiumPool: best('all'),
      chromiumOneWorkerPrestarted: best('oneWarm'), chromiumPoolPrestarted: best('allWarm'), startupOneWorker: best('startOne'), startupPool: best('startAll'),
    },
    /** Two pages' one-worker pools of all the points at once: 2·(one worker) / (the slower of the two), what two independent whole jobs got (each faults in all the rows' memory, twice the pool's). */
    independentSpeedup: median(perRound.map((x) => x.independent)),
    /** The same ratios with each worker's start-up (no points) taken off: what the compute itself gives. */
    lessStartup: {
      chromiumOverNode: median(perRound.map((x) => (x.one - x.startOne) / x.node)),
      poolSpeedup: median(perRound.map((x) => (x.one - x.startOne) / (x.all - x.startAll))),
    },
    rounds: perRound,
  };
  results.cases.push({ id: c.id, name: c.name, points: c.points, cageVertices: c.cageVertices, cageFaces: c.cageFaces, precompute });
  say('precompute (best of rounds)        ms');
  say(`Node, CageDeformer.create   ${precompute.ms.node.toFixed(0).padStart(10)}`);
  say(`Chromium, page thread       ${precompute.ms.chromiumMain.toFixed(0).padStart(10)}`);
  say(`Chromium, pool of 1 worker  ${precompute.ms.chromiumOneWorker.toFixed(0).padStart(10)}`);
  say(`Chromium, pool of ${workers} workers ${precompute.ms.chromiumPool.toFixed(0).padStart(10)}`);
  say(`Chromium, 1 worker prestarted ${precompute.ms.chromiumOneWorkerPrestarted.toFixed(0).padStart(7)}`);
  say(`Chromium, ${workers} workers prestarted ${precompute.ms.chromiumPoolPrestarted.toFixed(0).padStart(6)}`);
  say(`worker start-up, no points: 1 worker ${precompute.ms.startupOneWorker.toFixed(0)} ms, ${workers} at once ${precompute.ms.startupPool.toFixed(0)} ms`);
  say('figure                 value       target          measured with');
  const beside = {
    chromiumOverNode: `prestarted: ${precompute.chromiumOverNodePrestarted.toFixed(3)}`,
    poolSpeedup: `started by create: ${precompute.poolSpeedupCold.toFixed(3)}`,
    pairsPerSecond: `with its start-up: ${precompute.pairsPerSecondCold.toExponential(2)}`,
  };
  for (const [k, [op, goal]] of Object.entries(TARGETS)) {
    const v = precompute[k];
    const shown = k === 'pairsPerSecond' ? v.toExponential(2) : v.toFixed(3);
    say(`${k.padEnd(20)} ${shown.padStart(9)}   ${op === '<=' ? '≤' : '≥'} ${String(k === 'pairsPerSecond' ? goal.toExponential(0) : goal).padEnd(6)} ${target(v, op, goal).padEnd(7)} ${precompute.measured[k]} (${beside[k]})`);
  }
  say(`two independent one-worker pages at once: speed-up ${precompute.independentSpeedup.toFixed(3)} (two whole jobs on two cores at that moment)`);
  say(`less start-up: chromiumOverNode ${precompute.lessStartup.chromiumOverNode.toFixed(3)}, poolSpeedup ${precompute.lessStartup.poolSpeedup.toFixed(3)}`);
  say(`(Node: ${precompute.nodePairsPerSecond.toExponential(2)} pairs/s; ratios are medians of per-round ratios, each run the faster of the round's two)`);
}
await page.close();

// ---------------------------------------------------------------- the editor's precompute beside the pool's
// The editor (index.html, built for production as the bench page is: on the dev server its
// worker loads as source modules, which lengthens its precompute) computes a model's
// coordinates with a DeformerPool of prestarted workers while it keeps drawing; with its frames light during the precompute (only the
// progress bar moves) its figure should be the pool's on the bench page, which draws nothing.
// Measured on the star (a model the editor lists; the horse needs an import), each round in a
// fresh browser context (an empty IndexedDB, so that the editor computes instead of reading),
// alternating with the bench page's prestarted pool on the same points. The editor's figure is
// its status line's (its cache key, the IndexedDB lookup and DeformerPool.create); the page's
// performance measures (coordcache.ts) split it, and `compute` is the interval the pool's is.
const star = cases.find((c) => c.id === 'star');
if (star && !skip.has('editor')) try {
  const editorRun = async () => {
    const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
    const ed = await ctx.newPage();
    const errors = [];
    ed.on('pageerror', (e) => errors.push(e.message));
    await ed.goto(new URL('index.html', built.url).href);
    await ed.waitForFunction(() => window.__editor?.ready === true, null, { timeout: 120_000 }).catch((e) => {
      throw new Error(`the editor did not load: ${errors.join('; ') || e.message}`);
    });
    // The start-up model's coordinates go to IndexedDB after its precompute (the workers
    // serialize them, the page writes tens of MB): let that finish before the clock starts.
    await ed.waitForFunction(() => window.__coordCache?.stored >= 1, null, { timeout: 20_000 }).catch(() => undefined);
    await ed.evaluate(() => {
      performance.clearMeasures();
      return window.__editor.settled();
    });
    const model = ed.locator('.lil-controller').filter({ has: ed.locator('.lil-name', { hasText: /^model/ }) }).locator('select');
    await model.selectOption({ label: 'star' });
    // Polled by a timer: playwright's default polls every animation frame, and those frames (a
    // commit each, compositor and GPU-process work) ran on the workers' cores during the editor's
    // precompute only, the bench page's pool being awaited without polling.
    await ed.waitForFunction(() => window.__editor.model === 'star' && Number.isFinite(window.__editor.precomputeMs('somigliana')), null, { timeout: 120_000, polling: 100 });
    const ms = await ed.evaluate(() => window.__editor.precomputeMs('somigliana'));
    const points = await ed.evaluate(() => window.__editor.meshPositions().length / 3);
    // The last of each of cachedPool's measures: this precompute's steps.
    const steps = await ed.evaluate(() => Object.fromEntries(performance.getEntriesByType('measure').filter((e) => e.name.startsWith('coordinates: ')).map((e) => [e.name.slice(13), e.duration])));
    await ctx.close();
    return { ms, points, steps };
  };
  const editorRounds = [];
  // As above, each round measures both twice in mirrored order (pool, editor, editor, pool) and keeps the faster.
  for (let r = 0; r < (quick ? 1 : rounds); r++) {
    const bp = await openPage('bench.html', built.url);
    await bp.evaluate(([id, u]) => window.__bench.load(id, u.mesh, u.cage), [star.id, star.urls]);
    if (quick) await bp.evaluate(([id, n]) => window.__bench.truncate(id, n), [star.id, star.points]);
    const poolRun = async () => (await bp.evaluate(([id, w]) => window.__bench.pool(id, w, { prestart: true }), [star.id, workers])).ms;
    const pool1 = await poolRun();
    const ed1 = await editorRun();
    const ed2 = await editorRun();
    const pool2 = await poolRun();
    await bp.close();
    const ed = ed1.ms <= ed2.ms ? ed1 : ed2;
    const editorMs = ed.ms;
    const poolMs = Math.min(pool1, pool2);
    const editorPoints = ed1.points;
    // Per point: the editor computes every mesh vertex, the bench page those inside the cage.
    const perPoint = (ms) => ms / editorPoints / (poolMs / star.points);
    editorRounds.push({ editorMs, editorPoints, poolMs, poolPoints: star.points, steps: ed.steps, ratio: perPoint(editorMs), computeRatio: perPoint(ed.steps.compute ?? NaN), runs: { editor: [ed1.ms, ed2.ms], pool: [pool1, pool2] } });
  }
  const editor = {
    model: 'star',
    editorOverPool: median(editorRounds.map((x) => x.ratio)),
    /** DeformerPool.create alone in the editor (no cache key or lookup) over the pool's: the same interval on both sides. */
    computeOverPool: median(editorRounds.map((x) => x.computeRatio)),
    measured: 'both built for production; the editor whole (cache key, IndexedDB lookup, DeformerPool.create), the pool DeformerPool.create',
    target: EDITOR_TARGET,
    ms: { editor: Math.min(...editorRounds.map((x) => x.editorMs)), pool: Math.min(...editorRounds.map((x) => x.poolMs)) },
    rounds: editorRounds,
  };
  results.editor = editor;
  const fastest = editorRounds.reduce((a, x) => (x.editorMs < a.editorMs ? x : a));
  const step = (k) => (fastest.steps[k] ?? NaN).toFixed(0);
  say(`\neditor (index.html), star, ${editorRounds[0].editorPoints} points, both pages built for production: precompute ${editor.ms.editor.toFixed(0)} ms (cache key ${step('key')}, IndexedDB lookup ${step('lookup')}, DeformerPool.create ${step('compute')}); the bench page's prestarted pool of ${workers} on ${star.points} points ${editor.ms.pool.toFixed(0)} ms (DeformerPool.create)`);
  say(`editorOverPool       ${editor.editorOverPool.toFixed(3).padStart(9)}   ≤ ${String(EDITOR_TARGET[1]).padEnd(6)} ${target(editor.editorOverPool, ...EDITOR_TARGET)}   the editor's whole precompute (per point; median of ${editorRounds.length} round(s), each the faster of two)`);
  say(`computeOverPool      ${editor.computeOverPool.toFixed(3).padStart(9)}   (DeformerPool.create on both sides, the same interval)`);
} catch (e) {
  say(`\neditor section failed: ${e.message}`);
  results.editor = { error: e.message };
}

// ---------------------------------------------------------------- sections in other modules
for (const s of SECTIONS) {
  if (!existsSync(s.file) || skip.has(s.key)) continue;
  try {
    const mod = await import(pathToFileURL(s.file).href);
    const ctx = { root, quick, json, say, browser, openPage, serveCases: (c) => serveCases(c, cases), baseUrl: vite.url, lib, cases: cases.map((c) => ({ ...c })), target };
    const out = (await mod.benchBrowser(ctx)) ?? {};
    const key = out.key ?? s.key;
    for (const [id, v] of Object.entries(out.cases ?? {})) {
      const row = results.cases.find((r) => r.id === id);
      if (row) row[key] = v;
    }
    if (out.summary !== undefined) results[key] = out.summary;
  } catch (e) {
    say(`\n${s.key} section failed: ${e.message}`);
    results[s.key] = { error: e.message };
  }
}

await browser.close();
await built.close();
vite.close();
results.machine.loadAfter = loadavg()[0];
say(`load average after: ${results.machine.loadAfter.toFixed(2)} (1 min; this run's own work included)`);
if (json) process.stdout.write(`${JSON.stringify(results, null, 2)}\n`);
