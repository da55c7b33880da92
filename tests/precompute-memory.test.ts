// The stored rows do not depend on what the wasm memory held before: the precompute writes zeros
// itself only over memory that an earlier allocation used, and leaves the pages that
// `memory.grow` adds (zero already) for the rows to touch first (precompute.rs, `try_zeroed`).
// Rows computed in fresh memory, in memory a disposed deformer of other numbers left behind,
// and in a block that reaches past both are byte for byte the same.
import { beforeAll, describe, expect, it } from 'vitest';
import { Cage, CageDeformer, init } from '../web/src/index.ts';
import { CUBE, CUBE_FACES, rng } from './helpers.ts';

beforeAll(async () => {
  await init();
});

/** `n` points strictly inside the cube [0, 2]³, drawn with `seed`. */
function inner(n: number, seed: number): Float64Array {
  const r = rng(seed);
  return Float64Array.from({ length: 3 * n }, () => 0.05 + 1.9 * r());
}

const hex = (b: Uint8Array): string => Buffer.from(b.buffer, b.byteOffset, b.byteLength).toString('hex');

describe('precompute memory', () => {
  it('gives the same rows in fresh memory, in memory used before, and across both', () => {
    const cage = Cage.mesh(CUBE, CUBE_FACES);
    const pose = CUBE.map((x, i) => x * 1.1 + 0.05 * Math.sin(i));
    // 20 000 points of 120 numbers: blocks of about 10 MB, past the allocator's small-block pools.
    const p = inner(20_000, 7);
    const first = CageDeformer.create(cage, p);
    const bytes = hex(first.toBytes());
    const moved = first.deform(pose, { nu: 0.3 });
    first.dispose();
    // Other numbers in the memory the first rows held (f64 rows of other points, larger).
    CageDeformer.create(cage, inner(20_000, 8), { method: 'green', precision: 'f64' }).dispose();
    const again = CageDeformer.create(cage, p);
    expect(hex(again.toBytes())).toBe(bytes);
    again.dispose();
    // A block larger than anything freed so far: part reused, part grown (or all grown).
    const twice = new Float64Array(2 * p.length);
    twice.set(p);
    twice.set(p, p.length);
    const big = CageDeformer.create(cage, twice);
    const out = big.deform(pose, { nu: 0.3 });
    big.dispose();
    expect(Array.from(out.subarray(0, moved.length))).toEqual(Array.from(moved));
    expect(Array.from(out.subarray(moved.length))).toEqual(Array.from(moved));
    cage.dispose();
  });
});
