// The automatic cages' part of `npm run bench` (also runnable alone: `node scripts/bench-cage.mjs
// [--json] [--quick]`): generateCage in wasm (one thread) on the horse of ../shared/data (skipped
// when absent) and the project's models, at the face counts of their hand-made cages; the
// tightness figures (one-sided distance from the cage surface to the mesh surface, mean and
// max relative to the bounding-box diagonal, and cage volume / mesh volume) come from the
// native measurement wasm-core/examples/cagegen_bench.rs on the same input, whose face count
// must agree. Target: under 2 s in wasm for the 50 000-vertex horse.
import { execFileSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const TARGET_HORSE_MS = 2000;

export async function benchCage({ root, lib, say, quick }) {
  await lib.init();
  const cases = [];
  const horse = join(root, '..', 'shared', 'data', 'horse', 'horse.obj');
  if (existsSync(horse)) cases.push({ name: 'horse', mesh: horse, faces: 98 });
  else say('\n(../shared/data/horse not found: the horse cage case is skipped)');
  for (const [name, faces] of [['bar', 144], ['blob', 180], ['star', 300], ['torus', 144]]) {
    cases.push({ name, mesh: join(root, 'public', 'models', `${name}.obj`), faces });
  }
  if (quick) cases.splice(2);
  say('\nautomatic cages (generateCage)');
  say('mesh     vertices  target  faces   wasm ms   native ms   mean    max     volume ratio');
  const rows = [];
  for (const c of cases) {
    const obj = lib.parseObj(readFileSync(c.mesh, 'utf8'), c.mesh);
    const tris = lib.objTriangles(obj);
    let ms = Infinity;
    let cage;
    for (let r = 0; r < (quick ? 1 : 3); r++) {
      const t = performance.now();
      cage = lib.generateCageSync(obj.positions, tris, { faces: c.faces });
      ms = Math.min(ms, performance.now() - t);
    }
    const args = ['run', '--quiet', '--release', '--manifest-path', join(root, 'wasm-core', 'Cargo.toml'), '--example', 'cagegen_bench', '--', c.mesh, String(c.faces)];
    const nat = JSON.parse(execFileSync('cargo', args, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'inherit'] }).trim());
    const faces = cage.faces.length / 3;
    if (faces !== nat.faces) throw new Error(`bench-cage: ${c.name}: wasm made ${faces} faces, native ${nat.faces}`);
    const row = { name: c.name, vertices: obj.positions.length / 3, target: c.faces, faces, wasmMs: ms, nativeMs: nat.ms, mean: nat.mean, max: nat.max, volumeRatio: nat.volume_ratio };
    rows.push(row);
    say(`${c.name.padEnd(8)} ${String(row.vertices).padStart(8)} ${String(c.faces).padStart(7)} ${String(faces).padStart(6)} ${ms.toFixed(0).padStart(9)} ${nat.ms.toFixed(0).padStart(11)}   ${nat.mean.toFixed(4)}  ${nat.max.toFixed(4)}  ${nat.volume_ratio.toFixed(2)}`);
  }
  const h = rows.find((r) => r.name === 'horse');
  if (h) say(`horse in wasm: ${h.wasmMs.toFixed(0)} ms (target < ${TARGET_HORSE_MS} ms: ${h.wasmMs < TARGET_HORSE_MS ? 'ok' : 'MISSED'}); hand-made cage (98 faces): mean 0.029, max 0.091, volume ratio 2.40`);
  return rows;
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const root = join(dirname(fileURLToPath(import.meta.url)), '..');
  const json = process.argv.includes('--json');
  const say = (s) => !json && process.stdout.write(`${s}\n`);
  const lib = await import(join(root, 'dist', 'src', 'index.js'));
  const rows = await benchCage({ root, lib, say, quick: process.argv.includes('--quick') });
  if (json) process.stdout.write(`${JSON.stringify(rows, null, 2)}\n`);
}
