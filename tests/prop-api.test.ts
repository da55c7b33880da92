// Property tests of the wasm API wrappers (Cage.polygon / Cage.mesh, CageDeformer.create,
// deform / deformF64) through the real wasm core:
// - arbitrary, malformed and near-valid input (NaN, infinities, wrong lengths, huge and
//   fractional indices, bad options and parameters) never hangs and never throws anything but
//   a CageError / SomiglianaError: no RuntimeError from a wasm trap, no TypeError; every
//   success is finite (MVC may be infinite outside its domain) and the module stays healthy;
// - the rest cage reproduces the points, a similarity of the rest cage maps them by that
//   similarity (every method), and Somigliana is equivariant for every parameter combination.
import fc from 'fast-check';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { Cage, CageDeformer, init, parseObj } from '../web/src/index.ts';
import type { Bulging, DeformParams, Method } from '../web/src/index.ts';
import type { Result, Use } from './prop-api-entry.ts';
import { BoundedModule, params, seeded } from './prop-support.ts';
import type { Outcome } from './prop-support.ts';
import { CUBE, CUBE_FACES, L_SHAPE, SQUARE, TET, TET_FACES, flipAll, icosphere, maxAbsDiff, similarity2, star } from './helpers.ts';

const ROOT = join(import.meta.dirname, '..');
const api = new BoundedModule(join(import.meta.dirname, 'prop-api-entry.ts'), [], { fn: 'setup', args: [join(ROOT, 'web', 'pkg', 'somigliana_core_bg.wasm')] });
beforeAll(async () => {
  await init();
  await api.load();
});
afterAll(() => api.close());

const METHODS: Method[] = ['somigliana', 'green', 'mvc'];
const BULGING: Bulging[] = ['none', 'solid-angle', 'swept-volume'];
/** Every combination of the Somigliana parameters the guarantees (docs/math.md#guarantees) are checked for. */
const COMBOS: Required<DeformParams>[] = [];
for (const blend of [0, 0.5, 1]) for (const bulging of BULGING) for (const sigma of [0, 1.5]) for (const nu of [0, 0.3, 0.45]) COMBOS.push({ blend, bulging, sigma, nu, rotations: 'vertex' });

// ---------------------------------------------------------------------------------------
// Arbitraries

const WEIRD = [NaN, Infinity, -Infinity, 0, -0, 1e308, -1e308, 1e-308, 5e-324];
/** A coordinate: mostly ordinary, sometimes one of the numbers that break naive code. */
const coord = (lo: number, hi: number) => fc.oneof({ weight: 12, arbitrary: fc.double({ min: lo, max: hi, noNaN: true }) }, { weight: 1, arbitrary: fc.constantFrom(...WEIRD) });
const HUGE_INDEX = [-1, -2, 0.5, NaN, Infinity, 2 ** 31, 2 ** 32 - 1, 2 ** 32, 1e10];

/** `undefined` (the default) most of the time, else a value from `a`. */
function rarely<T>(a: fc.Arbitrary<T>): fc.Arbitrary<T | undefined> {
  return fc.oneof({ weight: 9, arbitrary: fc.constant(undefined) }, { weight: 1, arbitrary: a });
}

/** Options as a caller might pass them, valid or not. */
const options = fc.record(
  {
    method: fc.oneof({ weight: 10, arbitrary: fc.constantFrom(...METHODS) }, { weight: 1, arbitrary: fc.constantFrom('Somigliana', '', 'harmonic') as unknown as fc.Arbitrary<Method> }),
    precision: fc.oneof({ weight: 10, arbitrary: fc.constantFrom('f32', 'f64') as fc.Arbitrary<'f32' | 'f64'> }, { weight: 1, arbitrary: fc.constant('f16' as 'f32') }),
    memoryLimit: rarely(fc.constantFrom(0, -1, NaN, 100, 1e20)),
    range: rarely(fc.tuple(fc.oneof(fc.nat(8), fc.constantFrom(-1, 0.5, NaN)), fc.oneof(fc.nat(8), fc.constantFrom(-1, 2.5, 1e9)))),
  },
  { requiredKeys: ['method', 'precision'] },
);

/** Deformation parameters, valid or not. */
const deformParams = fc.record(
  {
    nu: fc.oneof({ weight: 8, arbitrary: fc.double({ min: 0, max: 0.49, noNaN: true }) }, { weight: 1, arbitrary: fc.constantFrom(0.5, 0.7, -0.1, NaN, Infinity) }),
    blend: fc.oneof({ weight: 8, arbitrary: fc.double({ min: 0, max: 1, noNaN: true }) }, { weight: 1, arbitrary: fc.constantFrom(-1, 2, NaN) }),
    sigma: fc.oneof({ weight: 8, arbitrary: fc.double({ min: 0, max: 3, noNaN: true }) }, { weight: 1, arbitrary: fc.constantFrom(-2, NaN, Infinity) }),
    bulging: fc.oneof({ weight: 8, arbitrary: fc.constantFrom(...BULGING) }, { weight: 1, arbitrary: fc.constant('bulge' as Bulging) }),
  },
  { requiredKeys: [] },
);

/** The deformed cage: the rest cage moved a little, sometimes with NaN or the wrong length. */
function deformedOf(rest: number[]): fc.Arbitrary<number[]> {
  return fc.tuple(fc.array(fc.double({ min: -0.3, max: 0.3, noNaN: true }), { minLength: rest.length, maxLength: rest.length }), fc.oneof({ weight: 15, arbitrary: fc.constant(0) }, { weight: 1, arbitrary: fc.constantFrom(1, -1, 2, -3) }), rarely(fc.nat())).map(([d, extra, nan]) => {
    const out = rest.map((x, i) => (Number.isFinite(x) ? x : 0) + d[i]);
    if (extra > 0) out.push(...Array(extra).fill(0.5));
    if (extra < 0) out.splice(out.length + extra, -extra);
    if (nan !== undefined && out.length) out[nan % out.length] = NaN;
    return out;
  });
}

/** Points: inside-ish (from the rest positions' box), sometimes weird, sometimes a bad length. */
function pointsNear(rest: number[], dim: number): fc.Arbitrary<number[]> {
  const finite = rest.filter(Number.isFinite);
  const lo = finite.length ? Math.min(...finite) : 0;
  const hi = finite.length ? Math.max(...finite) : 1;
  const span = Math.min(hi - lo, 1e6) || 1;
  const near = fc.oneof({ weight: 4, arbitrary: coord(lo + 0.3 * span, lo + 0.7 * span) }, { weight: 1, arbitrary: coord(lo - 0.2 * span, lo + 1.2 * span) });
  return fc.tuple(fc.array(near, { maxLength: dim * 6 }), fc.oneof({ weight: 15, arbitrary: fc.constant(false) }, { weight: 1, arbitrary: fc.constant(true) })).map(([p, keepOdd]) => {
    const n = p.length - (p.length % dim);
    return keepOdd ? p : p.slice(0, n);
  });
}

/** 2D use: a random polygon (0–8 vertices, sometimes an odd count, a duplicated vertex). */
const use2d: fc.Arbitrary<Use> = fc
  .tuple(
    fc.oneof(
      { weight: 3, arbitrary: fc.array(coord(-2, 2), { maxLength: 16 }) },
      { weight: 2, arbitrary: fc.constantFrom(SQUARE, L_SHAPE, star(), star().reverse()) },
    ),
    fc.oneof({ weight: 12, arbitrary: fc.constant(false) }, { weight: 1, arbitrary: fc.constant(true) }),
    fc.oneof({ weight: 6, arbitrary: fc.constant(false) }, { weight: 1, arbitrary: fc.constant(true) }),
  )
  .map(([p, odd, dup]) => {
    const q = odd ? [...p, 0.25] : [...p];
    if (dup && q.length >= 6) q.splice(2, 2, q[0], q[1]);
    return q;
  })
  .chain((poly) =>
    fc.record({
      positions: fc.constant(poly),
      points: pointsNear(poly, 2),
      options,
      deformed: deformedOf(poly),
      params: deformParams,
      f64: fc.boolean(),
    }),
  );

const OCT = [1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1];
const OCT_FACES = [0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5];

interface Similarity {
  s: number;
  R: number[]; // column-major 3×3
  t: number[];
}

/** A uniformly random rotation from a random unit quaternion, a scale in [0.3, 2.8] and a shift. */
const similarity: fc.Arbitrary<Similarity> = fc
  .tuple(fc.array(fc.double({ min: -1, max: 1, noNaN: true }), { minLength: 4, maxLength: 4 }).filter((q) => Math.hypot(...q) > 0.1), fc.double({ min: 0.3, max: 2.8, noNaN: true }), fc.array(fc.double({ min: -5, max: 5, noNaN: true }), { minLength: 3, maxLength: 3 }))
  .map(([q0, s, t]) => {
    const n = Math.hypot(...q0);
    const [w, x, y, z] = q0.map((c) => c / n);
    const R = [
      1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y),
      2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x),
      2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y),
    ];
    return { s, R, t };
  });

function similarity3(p: ArrayLike<number>, { s, R, t }: Similarity): Float64Array {
  const out = new Float64Array(p.length);
  for (let i = 0; i < p.length; i += 3) {
    for (let k = 0; k < 3; k++) out[i + k] = s * (R[k] * p[i] + R[3 + k] * p[i + 1] + R[6 + k] * p[i + 2]) + t[k];
  }
  return out;
}

/** One mutation of a 3D input, as the old hand-written loop applied them. */
type Mutation =
  | { kind: 'coord'; at: number; value: number }
  | { kind: 'index'; at: number; value: number }
  | { kind: 'duplicate-face' | 'drop-face' | 'flip-face'; at: number }
  | { kind: 'flip-all' | 'duplicate-vertex' | 'unused-vertex' | 'pop-position' | 'pop-face' };

const mutation: fc.Arbitrary<Mutation> = fc.oneof(
  fc.record({ kind: fc.constant('coord' as const), at: fc.nat(), value: fc.constantFrom(...WEIRD) }),
  fc.record({ kind: fc.constant('index' as const), at: fc.nat(), value: fc.oneof(fc.nat(40), fc.constantFrom(...HUGE_INDEX)) }),
  fc.record({ kind: fc.constantFrom('duplicate-face' as const, 'drop-face' as const, 'flip-face' as const), at: fc.nat() }),
  fc.record({ kind: fc.constantFrom('flip-all' as const, 'duplicate-vertex' as const, 'unused-vertex' as const, 'pop-position' as const, 'pop-face' as const) }),
);

function mutate(p: number[], f: number[], m: Mutation): void {
  const nf = Math.floor(f.length / 3);
  switch (m.kind) {
    case 'coord':
      if (p.length) p[m.at % p.length] = m.value;
      break;
    case 'index':
      if (f.length) f[m.at % f.length] = m.value;
      break;
    case 'duplicate-face':
      if (nf) f.push(...f.slice(3 * (m.at % nf), 3 * (m.at % nf) + 3));
      break;
    case 'drop-face':
      if (nf) f.splice(3 * (m.at % nf), 3);
      break;
    case 'flip-face':
      if (nf) {
        const k = m.at % nf;
        [f[3 * k + 1], f[3 * k + 2]] = [f[3 * k + 2], f[3 * k + 1]];
      }
      break;
    case 'flip-all':
      f.splice(0, f.length, ...flipAll(f));
      break;
    case 'duplicate-vertex':
      if (p.length >= 6) p.splice(3, 3, p[0], p[1], p[2]);
      break;
    case 'unused-vertex':
      p.push(9, 9, 9);
      break;
    case 'pop-position':
      p.pop();
      break;
    case 'pop-face':
      f.pop();
      break;
  }
}

/** 3D use: a valid base cage under a similarity (sometimes jittered hard), or a random one, then mutations. */
const ICO = icosphere(0);
const BASES = [
  { p: CUBE, f: CUBE_FACES },
  { p: TET, f: TET_FACES },
  { p: OCT, f: OCT_FACES },
  { p: ICO.positions, f: ICO.faces },
];
const mesh3: fc.Arbitrary<{ p: number[]; f: number[] }> = fc.oneof(
  {
    weight: 2,
    arbitrary: fc.integer({ min: 0, max: 9 }).chain((nv) =>
      fc.record({ p: fc.array(fc.double({ min: -2, max: 2, noNaN: true }), { minLength: 3 * nv, maxLength: 3 * nv }), f: fc.array(fc.nat(nv + 1), { minLength: 0, maxLength: 40 }).map((f) => f.slice(0, f.length - (f.length % 3))) }),
    ),
  },
  {
    weight: 11,
    arbitrary: fc
      .tuple(fc.constantFrom(...BASES), similarity, fc.constantFrom(0.05, 0.05, 0.05, 0.8), fc.array(fc.double({ min: -0.5, max: 0.5, noNaN: true }), { minLength: 18, maxLength: 36 }))
      .map(([b, S, jitter, d]) => ({ p: Array.from(similarity3(b.p, S), (x, i) => x + S.s * jitter * d[i % d.length]), f: b.f.slice() })),
  },
);
const use3d: fc.Arbitrary<Use> = fc.tuple(mesh3, fc.array(mutation, { maxLength: 3 })).chain(([{ p, f }, ms]) => {
  const pos = [...p];
  const faces = [...f];
  for (const m of ms) mutate(pos, faces, m);
  return fc.record({
    positions: fc.constant(pos),
    faces: fc.constant(faces),
    points: pointsNear(pos, 3),
    options,
    deformed: deformedOf(pos),
    params: deformParams,
    f64: fc.boolean(),
  });
});

// ---------------------------------------------------------------------------------------
// Malformed input

/** A typed error of the library, or a result of the right length that is finite where it must be. */
function expectTypedOrFinite(o: Outcome, u: Use, seen: Set<string>): void {
  if (o.kind === 'threw') {
    const typed = o.chain.includes('SomiglianaError');
    expect(typed, seeded(`untyped ${o.ctor}: ${o.message}`)).toBe(true);
    expect(o.message).not.toMatch(/unreachable|RuntimeError|out of bounds|panicked|memory access/);
    expect(o.message).toMatch(/^(Cage\.(polygon|mesh|inside)|CageDeformer\.(create|deform|deformF64|frame)): \S/);
    seen.add(String(o.code));
    return;
  }
  const r = o.value as Result;
  const dim = u.faces === undefined ? 2 : 3;
  const n = Math.floor(u.points.length / dim);
  const [start, end] = u.options.range ?? [0, n];
  expect(r.out.length, seeded('output length')).toBe(dim * (end - start));
  if (u.options.method !== 'mvc') expect(r.out.every(Number.isFinite), seeded(`non-finite ${u.options.method} output`)).toBe(true);
  seen.add('ok');
}

describe('malformed input through the wasm API (fast-check, bounded)', () => {
  it('2D: every failure is a typed error, every success is finite, nothing hangs', async () => {
    const seen = new Set<string>();
    await fc.assert(
      fc.asyncProperty(use2d, async (u) => expectTypedOrFinite(await api.call('use', u), u, seen)),
      params(400),
    );
    for (const code of ['ok', 'bad-length', 'too-few-vertices', 'non-finite', 'self-intersection', 'points-outside', 'bad-points', 'invalid-parameter', 'bad-argument', 'vertex-count-mismatch']) {
      expect(seen, seeded(code)).toContain(code);
    }
    expect((await api.call('healthy')) as Outcome).toMatchObject({ kind: 'value' });
    const h = (await api.call('healthy')) as { value: number };
    expect(h.value).toBeLessThan(1e-6);
  });

  it('3D: every failure is a typed error, every success is finite, nothing hangs', async () => {
    const seen = new Set<string>();
    await fc.assert(
      fc.asyncProperty(use3d, async (u) => expectTypedOrFinite(await api.call('use', u), u, seen)),
      params(1000),
    );
    for (const code of ['ok', 'bad-length', 'non-finite', 'index-out-of-range', 'degenerate-face', 'open-edges', 'non-manifold-edge', 'inconsistent-orientation', 'duplicate-vertex', 'unused-vertex', 'too-few-vertices', 'points-outside', 'bad-points', 'invalid-parameter', 'vertex-count-mismatch']) {
      expect(seen, seeded(code)).toContain(code);
    }
    const h = (await api.call('healthy')) as { kind: string; value: number };
    expect(h.kind).toBe('value');
    expect(h.value).toBeLessThan(1e-9);
  });
});

// ---------------------------------------------------------------------------------------
// Exact properties (docs/math.md#guarantees)

/** `count` points strictly inside `cage`, from unit-box samples mapped into its bounding box. */
function insideOf(cage: Cage, samples: number[][]): Float64Array {
  const p = cage.positions;
  const dim = cage.dim;
  const lo = Array.from({ length: dim }, (_, k) => Math.min(...Array.from(p).filter((_, i) => i % dim === k)));
  const hi = Array.from({ length: dim }, (_, k) => Math.max(...Array.from(p).filter((_, i) => i % dim === k)));
  const cand = samples.flatMap((u) => u.slice(0, dim).map((x, k) => lo[k] + (hi[k] - lo[k]) * x));
  const inside = cage.inside(cand);
  const out: number[] = [];
  for (let i = 0; i < inside.length; i++) if (inside[i]) out.push(...cand.slice(dim * i, dim * i + dim));
  return Float64Array.from(out);
}

const unitSamples = (count: number) => fc.array(fc.array(fc.double({ min: 0.001, max: 0.999, noNaN: true }), { minLength: 3, maxLength: 3 }), { minLength: count, maxLength: count });

function diameter(p: ArrayLike<number>, dim: number): number {
  let s = 0;
  for (let k = 0; k < dim; k++) {
    const c = Array.from(p).filter((_, i) => i % dim === k);
    s += (Math.max(...c) - Math.min(...c)) ** 2;
  }
  return Math.sqrt(s);
}

function loadBar(): { cage: Float64Array; faces: number[]; pose: Float64Array } {
  const dir = join(ROOT, 'public', 'models');
  const read = (file: string) => parseObj(readFileSync(join(dir, file), 'utf8'), file);
  const cage = read('bar.cage.obj');
  const faces: number[] = [];
  for (const f of cage.faces) for (let k = 1; k + 1 < f.length; k++) faces.push(f[0], f[k], f[k + 1]);
  return { cage: cage.positions, faces, pose: read('bar.pose-bend.obj').positions };
}

describe('exact properties through the wasm API (fast-check)', () => {
  it('2D: the rest pose reproduces the points and a similarity maps them, for every method', () => {
    const polys = [SQUARE, L_SHAPE, star()];
    const angle = fc.double({ min: -3, max: 3, noNaN: true });
    fc.assert(
      fc.property(fc.constantFrom(...polys), unitSamples(60), fc.double({ min: 0.5, max: 2.5, noNaN: true }), angle, fc.double({ min: -5, max: 5, noNaN: true }), fc.double({ min: -5, max: 5, noNaN: true }), (poly, samples, s, a, tx, ty) => {
        const cage = Cage.polygon(poly);
        const pts = insideOf(cage, samples);
        for (const method of METHODS) {
          const d = CageDeformer.create(cage, pts, { method, precision: 'f64' });
          expect(maxAbsDiff(d.deformF64(poly, { blend: 0.5, sigma: 1 }), pts), seeded(`${method} rest`)).toBeLessThan(1e-9);
          const moved = d.deformF64(similarity2(poly, s, a, tx, ty), { blend: 1, sigma: 2, bulging: 'solid-angle' });
          // Somigliana and Green are similarity invariant; MVC affine invariant.
          expect(maxAbsDiff(moved, similarity2(pts, s, a, tx, ty)), seeded(`${method} similarity`)).toBeLessThan(1e-8 * s);
          d.dispose();
        }
        cage.dispose();
      }),
      params(30),
    );
  });

  const cages3 = () => {
    const bar = loadBar();
    const ico = icosphere(1, 1.5);
    return [
      { name: 'cube', positions: CUBE, faces: CUBE_FACES },
      { name: 'icosphere', positions: ico.positions, faces: ico.faces },
      { name: 'bar', positions: Array.from(bar.cage), faces: bar.faces },
    ];
  };

  it('3D: a similarity of the rest cage maps the points by that similarity, for every method and parameter combination', () => {
    const cages = cages3();
    fc.assert(
      fc.property(fc.constantFrom(...cages), unitSamples(40), fc.array(similarity, { minLength: COMBOS.length + 2, maxLength: COMBOS.length + 2 }), (c, samples, sims) => {
        const cage = Cage.mesh(c.positions, c.faces);
        const pts = insideOf(cage, samples);
        const diam = diameter(c.positions, 3);
        let k = 0;
        for (const method of METHODS) {
          const d = CageDeformer.create(cage, pts, { method, precision: 'f64' });
          for (const p of method === 'somigliana' ? COMBOS : [{}]) {
            const S = sims[k++];
            const err = maxAbsDiff(d.deformF64(similarity3(c.positions, S), p), similarity3(pts, S));
            expect(err, seeded(`${c.name} ${method} s=${S.s} ${JSON.stringify(p)}`)).toBeLessThan(1e-8 * diam * Math.max(1, S.s));
          }
          d.dispose();
        }
        cage.dispose();
      }),
      params(9),
    );
  });

  it('3D: deform(S(V)) = S(deform(V)) for a generic pose: Somigliana for every parameter combination, Green and MVC', () => {
    const cages = cages3();
    const bar = loadBar();
    const pose = fc.array(fc.double({ min: -0.3, max: 0.3, noNaN: true }), { minLength: 8 * 3, maxLength: 42 * 3 });
    fc.assert(
      fc.property(fc.constantFrom(...cages), unitSamples(40), pose, fc.array(similarity, { minLength: COMBOS.length + 2, maxLength: COMBOS.length + 2 }), (c, samples, jitter, sims) => {
        const cage = Cage.mesh(c.positions, c.faces);
        const pts = insideOf(cage, samples);
        // The bar's bent pose; the others moved vertex by vertex (a generic, non-similar pose).
        const def = c.name === 'bar' ? bar.pose : Float64Array.from(c.positions, (x, i) => 1.3 * x + jitter[i % jitter.length]);
        const diam = diameter(def, 3);
        let k = 0;
        for (const method of METHODS) {
          const d = CageDeformer.create(cage, pts, { method, precision: 'f64' });
          for (const p of method === 'somigliana' ? COMBOS : [{}]) {
            const S = sims[k++];
            const base = d.deformF64(def, p);
            // The bent bar really deforms the points, so the check is not vacuous.
            if (c.name === 'bar') expect(maxAbsDiff(base, pts), c.name).toBeGreaterThan(1e-3 * diam);
            const err = maxAbsDiff(d.deformF64(similarity3(def, S), p), similarity3(base, S));
            expect(err, seeded(`${c.name} ${method} s=${S.s} ${JSON.stringify(p)}`)).toBeLessThan(1e-8 * diam * Math.max(1, S.s));
          }
          d.dispose();
        }
        cage.dispose();
      }),
      params(9),
    );
  });
});
