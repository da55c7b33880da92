// The TypeScript API through the real wasm core, in Node: 2D cages, the three deformers,
// typed errors for every validation failure (random and malformed input, random similarities:
// tests/prop-api.test.ts).
import { beforeAll, describe, expect, it } from 'vitest';
import { Cage, CageDeformer, CageError, SomiglianaError, init } from '../web/src/index.ts';
import { L_SHAPE, SQUARE, maxAbsDiff, rng, star, expectError } from './helpers.ts';

beforeAll(async () => {
  await init();
});

function interior(cage: Cage, count: number, seed: number): Float64Array {
  const r = rng(seed);
  const p = cage.positions;
  let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
  for (let i = 0; i < p.length; i += 2) {
    x0 = Math.min(x0, p[i]);
    x1 = Math.max(x1, p[i]);
    y0 = Math.min(y0, p[i + 1]);
    y1 = Math.max(y1, p[i + 1]);
  }
  const out: number[] = [];
  while (out.length < 2 * count) {
    const q = [x0 + (x1 - x0) * r(), y0 + (y1 - y0) * r()];
    if (cage.inside(q)[0]) out.push(...q);
  }
  return Float64Array.from(out);
}


describe('2D cage validation through the wasm API', () => {
  it('rejects fewer than 3 vertices', () => {
    expectError(() => Cage.polygon([0, 0, 1, 0]), CageError, 'too-few-vertices', /2 vertices; at least 3/);
  });
  it('rejects a zero-length edge and names it', () => {
    expectError(() => Cage.polygon([0, 0, 1, 0, 1, 0, 0, 1]), CageError, 'zero-length-edge', /edge 1–2/);
  });
  it('rejects a self-intersecting polygon and names both edges', () => {
    expectError(() => Cage.polygon([0, 0, 1, 1, 1, 0, 0, 1]), CageError, 'self-intersection', /edges 0–1 and 2–3/);
  });
  it('rejects non-finite coordinates and names the vertex', () => {
    expectError(() => Cage.polygon([0, 0, 1, 0, NaN, 1]), CageError, 'non-finite', /vertex 2/);
    expectError(() => Cage.polygon([0, 0, 1, 0, 1, Infinity]), CageError, 'non-finite', /vertex 2/);
  });
  it('rejects an odd-length coordinate array', () => {
    expectError(() => Cage.polygon([0, 0, 1, 0, 1]), CageError, 'bad-length', /length 5/);
  });
  it('reverses a clockwise polygon and says so', () => {
    const cw = Cage.polygon([0, 0, 0, 2, 2, 2, 2, 0]);
    expect(cw.reoriented).toBe(true);
    expect(cw.warnings.join(' ')).toMatch(/clockwise/);
    const ccw = Cage.polygon(SQUARE);
    expect(ccw.reoriented).toBe(false);
    expect(ccw.warnings).toEqual([]);
    // Same points, same deformation either way round.
    const pts = [0.5, 0.7, 1.2, 1.9];
    const def = [0, 0, 0, 2.5, 2.2, 2.4, 2.1, -0.1]; // the cw cage's vertex order, moved
    const defCcw = [def[0], def[1], def[6], def[7], def[4], def[5], def[2], def[3]];
    const a = CageDeformer.create(cw, pts).deformF64(def, { blend: 0.5, sigma: 1 });
    const b = CageDeformer.create(ccw, pts).deformF64(defCcw, { blend: 0.5, sigma: 1 });
    expect(maxAbsDiff(a, b)).toBeLessThan(1e-6);
  });
});

describe('2D deformers', () => {
  it('Somigliana and Green reject points outside with the count and first indices', () => {
    const cage = Cage.polygon(L_SHAPE);
    const pts = [0.5, 0.5, 2, 2, 0.5, 2.5, 5, 5, 2, 0];
    for (const method of ['somigliana', 'green'] as const) {
      expectError(() => CageDeformer.create(cage, pts, { method }), SomiglianaError, 'points-outside', /3 of 5 points.*first: 1, 3, 4/);
    }
    // MVC accepts them and reproduces them at rest.
    const d = CageDeformer.create(cage, pts, { method: 'mvc' });
    expect(maxAbsDiff(d.deform(L_SHAPE), pts)).toBeLessThan(1e-5);
  });

  it('validates every parameter with a message naming it', () => {
    const cage = Cage.polygon(SQUARE);
    const d = CageDeformer.create(cage, [1, 1]);
    expectError(() => d.deform(SQUARE, { nu: 0.5 }), SomiglianaError, 'invalid-parameter', /nu = 0.5.*\[0, 0\.5\)/);
    expectError(() => d.deform(SQUARE, { nu: -0.1 }), SomiglianaError, 'invalid-parameter', /nu/);
    expectError(() => d.deform(SQUARE, { blend: 1.5 }), SomiglianaError, 'invalid-parameter', /blend/);
    expectError(() => d.deform(SQUARE, { sigma: -1 }), SomiglianaError, 'invalid-parameter', /sigma/);
    expectError(() => d.deform(SQUARE, { bulging: 'puff' as never }), SomiglianaError, 'bad-argument', /bulging mode 'puff'/);
    expectError(() => d.deform([0, 0, 1, 0, 1, 1]), CageError, 'vertex-count-mismatch', /3 vertices; the rest cage has 4/);
    expectError(() => d.deform([0, 0, 1, 0, 1, NaN, 0, 1]), CageError, 'non-finite', /vertex 2/);
    expectError(() => d.deform(SQUARE, {}, new Float32Array(3)), SomiglianaError, 'bad-argument', /output buffer has length 3/);
    expectError(() => CageDeformer.create(cage, [1, 1], { method: 'bogus' as never }), SomiglianaError, 'bad-argument', /method 'bogus'/);
  });

  it('refuses work beyond the memory limit with the estimate', () => {
    const cage = Cage.polygon(star());
    const pts = interior(cage, 100, 3);
    // 100 points × (4·10 + 3·10) numbers × 4 bytes = 28 000 bytes.
    expectError(() => CageDeformer.create(cage, pts, { memoryLimit: 10_000 }), SomiglianaError, 'memory-limit', /about 0\.0 MB.*limit is 0\.0 MB/);
    const d = CageDeformer.create(cage, pts, { memoryLimit: 28_000 });
    expect(d.bytes).toBe(28_000);
  });

  // The rest pose and similarities for every method on random points: tests/prop-api.test.ts.

  it('changes ν, blend and bulging live without recomputing, and they matter', () => {
    const cage = Cage.polygon(SQUARE);
    const pts = interior(cage, 20, 9);
    const d = CageDeformer.create(cage, pts);
    const bent = [0, 0, 2, 0.4, 2.5, 2.3, -0.2, 1.9];
    const base = d.deform(bent);
    expect(maxAbsDiff(d.deform(bent, { nu: 0.1 }), base)).toBeGreaterThan(1e-4);
    expect(maxAbsDiff(d.deform(bent, { blend: 0.8 }), base)).toBeGreaterThan(1e-4);
    expect(maxAbsDiff(d.deform(bent, { sigma: 1.5 }), base)).toBeGreaterThan(1e-4);
    // The same call again gives the same answer (no hidden state).
    expect(maxAbsDiff(d.deform(bent), base)).toBe(0);
  });

  it('computes shards that agree with the whole, with progress and cancel', async () => {
    const cage = Cage.polygon(L_SHAPE);
    const pts = interior(cage, 300, 11);
    const whole = CageDeformer.create(cage, pts);
    const def = L_SHAPE.map((x, i) => x + 0.1 * Math.sin(i));
    const seen: number[] = [];
    const a = await CageDeformer.compute(cage, pts, { range: [0, 120], chunk: 50, onProgress: (done) => seen.push(done) });
    const b = await CageDeformer.compute(cage, pts, { range: [120, 300] });
    expect(seen).toEqual([50, 100, 120]);
    expect(a.start).toBe(0);
    expect(b.start).toBe(120);
    const joined = new Float32Array([...a.deform(def), ...b.deform(def)]);
    expect(maxAbsDiff(joined, whole.deform(def))).toBe(0);
    const ctl = new AbortController();
    const job = CageDeformer.compute(cage, pts, { chunk: 10, onProgress: (done) => done >= 50 && ctl.abort(), signal: ctl.signal });
    await expect(job).rejects.toMatchObject({ code: 'cancelled' });
    expectError(() => CageDeformer.create(cage, pts, { range: [10, 400] }), SomiglianaError, 'bad-argument', /range \[10, 400\)/);
  });

  it('exposes the ν-free rows, and the partition of unity holds in them', () => {
    const cage = Cage.polygon(star());
    const pts = interior(cage, 30, 13);
    const d = CageDeformer.create(cage, pts, { precision: 'f64' });
    expect(d.rowLength).toBe(4 * 10 + 3 * 10);
    for (const nu of [0, 0.3, 0.45]) expect(d.partitionOfUnityError(nu)).toBeLessThan(1e-12);
    const g = CageDeformer.create(cage, pts, { method: 'green', precision: 'f64' });
    const row = g.row(0);
    let sum = 0;
    for (let i = 0; i < 10; i++) sum += row[i];
    expect(Math.abs(sum - 1)).toBeLessThan(1e-12);
    expect(g.partitionOfUnityError()).toBeLessThan(1e-12);
  });

  it('disposed objects fail with a clear error instead of trapping', () => {
    const cage = Cage.polygon(SQUARE);
    const d = CageDeformer.create(cage, [1, 1]);
    d.dispose();
    d.dispose();
    expect(() => d.deform(SQUARE)).toThrow(/disposed/);
    cage.dispose();
    expect(() => CageDeformer.create(cage, [1, 1])).toThrow(/disposed/);
  });
});

// Random and malformed input (never a trap, only typed errors): tests/prop-api.test.ts.
