#!/usr/bin/env node
// `npm run bench [-- --json] [-- --quick]`: precompute and deformation throughput of every
// method in 2D and 3D, measured in one run, with the ratios the project tracks printed
// beside their targets. Reads ../shared/data/horse when present (skipped cleanly if not).
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const json = process.argv.includes('--json');
const quick = process.argv.includes('--quick');
const say = (s) => !json && process.stdout.write(`${s}\n`);
const lib = await import(join(root, 'dist', 'src', 'index.js'));
await lib.init();

function best(fn, repeats) {
  let t = Infinity;
  let out;
  for (let i = 0; i < repeats; i++) {
    const t0 = performance.now();
    out = fn();
    t = Math.min(t, performance.now() - t0);
  }
  return { ms: t, out };
}

function readObjFile(path) {
  return lib.parseObj(readFileSync(path, 'utf8'), path);
}

const triangles = (obj) => lib.objTriangles(obj);

const results = { machine: { node: process.version, cpus: (await import('node:os')).cpus().length }, cases2d: [], cases3d: [] };

// ---------------------------------------------------------------- 2D
{
  const n = 12;
  const poly = [];
  for (let i = 0; i < 2 * n; i++) {
    const a = (i * Math.PI) / n;
    const r = i % 2 === 0 ? 2 : 1.1;
    poly.push(r * Math.cos(a), r * Math.sin(a));
  }
  const cage = lib.Cage.polygon(poly);
  const grid = [];
  const g = quick ? 60 : 160;
  for (let i = 0; i < g; i++) for (let j = 0; j < g; j++) grid.push(-2 + (4 * (i + 0.5)) / g, -2 + (4 * (j + 0.5)) / g);
  const inside = cage.inside(grid);
  const pts = grid.filter((_, k) => inside[k >> 1]);
  const N = pts.length / 2;
  const def = poly.map((x, i) => (i % 2 === 0 ? x * 1.2 + 0.2 * poly[i + 1] : x + 0.1 * Math.sin(poly[i - 1])));
  say(`\n2D: star cage of ${cage.vertexCount} vertices, ${N} points (wasm in Node)`);
  say('method      precompute ms   points/s      deform ms   deforms/s');
  for (const method of ['somigliana', 'green', 'mvc']) {
    const pre = best(() => lib.CageDeformer.create(cage, pts, { method }), quick ? 1 : 3);
    const d = pre.out;
    const dm = best(() => d.deform(def, { blend: 0 }), quick ? 3 : 15).ms;
    const dmLocal = method === 'somigliana' ? best(() => d.deform(def, { blend: 0.5, sigma: 1 }), quick ? 3 : 15).ms : null;
    const row = { method, points: N, cageVertices: cage.vertexCount, precomputeMs: pre.ms, deformMs: dm, deformLocalMs: dmLocal, storedBytes: d.bytes };
    results.cases2d.push(row);
    say(`${method.padEnd(11)} ${pre.ms.toFixed(1).padStart(12)} ${(N / pre.ms * 1e3).toExponential(2).padStart(12)} ${dm.toFixed(2).padStart(12)} ${(1e3 / dm).toFixed(0).padStart(10)}${dmLocal === null ? '' : `   (blend 0.5: ${dmLocal.toFixed(2)} ms)`}`);
    d.dispose();
  }
  cage.dispose();
}

// ---------------------------------------------------------------- 3D
const cases = [];
const horse = join(root, '..', 'shared', 'data', 'horse');
if (existsSync(join(horse, 'horse.obj'))) {
  cases.push({ name: 'horse (shared/data)', mesh: join(horse, 'horse.obj'), cage: join(horse, 'bounding_meshb.obj'), pose: join(horse, 'deformed_bounding_mesh1b.obj') });
} else {
  say('\n(../shared/data/horse not found: the horse case is skipped)');
}
cases.push({ name: 'star (public/models)', mesh: join(root, 'public/models/star.obj'), cage: join(root, 'public/models/star.cage.obj'), pose: join(root, 'public/models/star.pose-bend.obj') });

let nativeBuilt = false;
/** One native run of every method's precompute (and, given a pose, deform and stream). */
function native(dim, dir, repeats, withPose) {
  const args = ['run', '--quiet', '--release', '--manifest-path', join(root, 'wasm-core', 'Cargo.toml'), '--example', 'bench_native', '--'];
  if (!nativeBuilt) {
    say('(compiling the native benchmark…)');
    nativeBuilt = true;
  }
  const files = [join(dir, 'cage.f64'), join(dir, 'faces.u32'), join(dir, 'points.f64'), String(repeats)];
  if (withPose) files.push(join(dir, 'pose.f64'));
  const out = execFileSync('cargo', [...args, String(dim), ...files], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'inherit'] });
  return Object.fromEntries(out.trim().split('\n').map((l) => JSON.parse(l)).map((r) => [r.method, r.precomputeMs]));
}

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};
const methods = ['somigliana', 'green', 'mvc'];

// This machine's speed drifts by 10–30 % over seconds (shared host), so every ratio is taken
// between measurements made back to back: wasm and native precomputes alternate round by
// round, deformations and streams alternate pair by pair, and the figure reported is the
// median of the per-round (per-pair) ratios. Absolute times are the best of all rounds.
const rounds = quick ? 1 : 5;
const pairs = quick ? 5 : 21;

for (const c of cases) {
  const mesh = readObjFile(c.mesh);
  const cageObj = readObjFile(c.cage);
  const pose = readObjFile(c.pose).positions;
  const cage = lib.Cage.mesh(cageObj.positions, triangles(cageObj));
  let pts = mesh.positions;
  const inside = cage.inside(pts);
  const keep = [];
  for (let i = 0; i < inside.length; i++) if (inside[i]) keep.push(pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]);
  const outside = inside.length - keep.length / 3;
  pts = Float64Array.from(keep);
  if (quick) pts = pts.slice(0, 3 * 2000);
  const N = pts.length / 3;
  const V = cage.vertexCount;
  const F = cage.faceCount;
  say(`\n3D: ${c.name}: ${N} points${outside ? ` (${outside} mesh vertices outside the cage left out)` : ''}, cage ${V} vertices / ${F} faces`);
  const dir = mkdtempSync(join(tmpdir(), 'somigliana-bench-'));
  writeFileSync(join(dir, 'cage.f64'), Buffer.from(Float64Array.from(cageObj.positions).buffer));
  writeFileSync(join(dir, 'faces.u32'), Buffer.from(triangles(cageObj).buffer));
  writeFileSync(join(dir, 'points.f64'), Buffer.from(Float64Array.from(pts).buffer));
  writeFileSync(join(dir, 'pose.f64'), Buffer.from(Float64Array.from(pose).buffer));

  const wasmRounds = [];
  const nativeRounds = [];
  const deformers = {};
  let nativeDeform = null;
  for (let r = 0; r < rounds; r++) {
    const w = {};
    for (const method of methods) {
      const t = best(() => lib.CageDeformer.create(cage, pts, { method }), 1);
      w[method] = t.ms;
      if (deformers[method]) deformers[method].dispose();
      deformers[method] = t.out;
    }
    wasmRounds.push(w);
    const n = native(3, dir, 1, r === 0);
    if (r === 0) nativeDeform = { deformMs: n.deform, streamMs: n.stream };
    nativeRounds.push(n);
  }
  const minOf = (rs, m) => Math.min(...rs.map((x) => x[m]));
  const wasm = Object.fromEntries(methods.map((m) => [m, minOf(wasmRounds, m)]));
  const nat = Object.fromEntries(methods.map((m) => [m, minOf(nativeRounds, m)]));

  const s = deformers.somigliana;
  // Warm up first (V8 starts wasm functions in its baseline compiler and tiers up hot ones).
  for (let i = 0; i < 5; i++) {
    s.deform(pose, { blend: 0 });
    s.streamChecksum();
  }
  const dPairs = [];
  for (let i = 0; i < pairs; i++) {
    const d = best(() => s.deform(pose, { blend: 0 }), 1).ms;
    const st = best(() => s.streamChecksum(), 1).ms;
    dPairs.push({ d, st });
  }
  const deformMs = Math.min(...dPairs.map((p) => p.d));
  const streamMs = Math.min(...dPairs.map((p) => p.st));
  const deformLocalMs = best(() => s.deform(pose, { blend: 0.5, bulging: 'swept-volume', sigma: 1 }), quick ? 2 : 5).ms;
  const greenDeformMs = best(() => deformers.green.deform(pose), quick ? 3 : 10).ms;
  const mvcDeformMs = best(() => deformers.mvc.deform(pose), quick ? 3 : 10).ms;
  const ideal = 4 * N * (9 * V + 4 * F);
  const perRound = (f) => median(wasmRounds.map((w, i) => f(w, nativeRounds[i])));
  const ratios = {
    somiglianaOverGreenPrecompute: { value: perRound((w) => w.somigliana / w.green), target: 4 },
    somiglianaOverGreenPrecomputeNative: { value: perRound((_, n) => n.somigliana / n.green), target: 4 },
    wasmOverNativePrecompute: { value: perRound((w, n) => w.somigliana / n.somigliana), target: 1.3 },
    deformOverStream: { value: median(dPairs.map((p) => p.d / p.st)), target: 2 },
    storedOverIdealBytes: { value: s.bytes / ideal, target: 1.1 },
  };
  // Per core: (point, face) pairs of the Somigliana precompute per second in wasm, target ≥ 8 M.
  const pairsPerSecond = { value: (N * F) / (median(wasmRounds.map((w) => w.somigliana)) / 1e3), best: (N * F) / (wasm.somigliana / 1e3), target: 8e6 };
  const spread = {
    wasmOverNativePrecompute: wasmRounds.map((w, i) => w.somigliana / nativeRounds[i].somigliana),
    deformOverStream: [Math.min(...dPairs.map((p) => p.d / p.st)), Math.max(...dPairs.map((p) => p.d / p.st))],
  };
  const row = {
    name: c.name, points: N, cageVertices: V, cageFaces: F, rounds, pairs,
    precomputeMs: { wasm, native: nat }, precomputeRounds: { wasm: wasmRounds, native: nativeRounds },
    deformMs, deformLocalMs, streamMs, greenDeformMs, mvcDeformMs, native: nativeDeform,
    storedBytes: s.bytes, ratios, spread, pairsPerSecond,
  };
  results.cases3d.push(row);
  say('method      wasm precompute ms   native ms   deform ms');
  say(`somigliana  ${wasm.somigliana.toFixed(0).padStart(18)} ${nat.somigliana.toFixed(0).padStart(11)} ${deformMs.toFixed(2).padStart(11)}   (blend 0.5 + bulging: ${deformLocalMs.toFixed(2)} ms)`);
  say(`green       ${wasm.green.toFixed(0).padStart(18)} ${nat.green.toFixed(0).padStart(11)} ${greenDeformMs.toFixed(2).padStart(11)}`);
  say(`mvc         ${wasm.mvc.toFixed(0).padStart(18)} ${nat.mvc.toFixed(0).padStart(11)} ${mvcDeformMs.toFixed(2).padStart(11)}`);
  say(`stored ${(s.bytes / 1e6).toFixed(1)} MB; streaming them once: ${streamMs.toFixed(2)} ms (native: deform ${nativeDeform.deformMs.toFixed(2)} ms, stream ${nativeDeform.streamMs.toFixed(2)} ms)`);
  say(`ratios: medians of ${rounds} alternating wasm/native rounds and of ${pairs} deform/stream pairs`);
  say('ratio                                   value   target   spread');
  const fmt = (xs) => (xs ? xs.map((x) => x.toFixed(2)).join(' … ') : '');
  for (const [k, r] of Object.entries(ratios)) say(`${k.padEnd(38)} ${r.value.toFixed(3).padStart(6)}   ≤ ${String(r.target).padEnd(4)} ${r.value <= r.target ? 'ok    ' : 'MISSED'} ${fmt(k === 'deformOverStream' ? spread.deformOverStream : k === 'wasmOverNativePrecompute' ? spread.wasmOverNativePrecompute : null)}`);
  say(`${'pairsPerSecond (wasm, Somigliana)'.padEnd(38)} ${(pairsPerSecond.value / 1e6).toFixed(2).padStart(5)}M   ≥ ${pairsPerSecond.target / 1e6}M   ${pairsPerSecond.value >= pairsPerSecond.target ? 'ok    ' : 'MISSED'} (median of ${rounds} rounds; best ${(pairsPerSecond.best / 1e6).toFixed(2)}M)`);
  for (const d of Object.values(deformers)) d.dispose();
  cage.dispose();
}

// ---------------------------------------------------------------- CLI (scripts/bench-cli.mjs)
results.cli = await (await import('./bench-cli.mjs')).benchCli({ root, lib, say, quick });

// ---------------------------------------------------------------- automatic cages (scripts/bench-cage.mjs)
results.cage = await (await import('./bench-cage.mjs')).benchCage({ root, lib, say, quick });

if (json) process.stdout.write(`${JSON.stringify(results, null, 2)}\n`);
