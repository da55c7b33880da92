// Keyframe interpolation of cage positions (web/src/animate.ts): linear and smooth pass through
// the keys exactly; the similarity-aware mode (docs/math.md#step-1-similarity-fit) fits each key
// as the engine does, keeps keys that differ by a similarity similar all the way and does not
// shrink a turning cage; bad keys are typed errors that name the key.
import { beforeAll, describe, expect, it } from 'vitest';
import {
  Cage,
  CageAnimation,
  CageError,
  SomiglianaError,
  applySimilarity,
  fitSimilarity,
  frameTimes,
  init,
  pose2D,
  type Interpolation,
  type Similarity,
} from '../web/src/index.ts';
import { CUBE, expectError, icosphere, maxAbsDiff, rng, similarity2, star } from './helpers.ts';

beforeAll(async () => {
  await init();
});

/** The unit quaternion of a turn by `angle` about `axis`. */
function quat(axis: number[], angle: number): [number, number, number, number] {
  const n = Math.hypot(...axis);
  const s = Math.sin(angle / 2) / n;
  return [axis[0] * s, axis[1] * s, axis[2] * s, Math.cos(angle / 2)];
}

function sim3(scale: number, axis: number[], angle: number, t: number[]): Similarity {
  return { scale, rotation: quat(axis, angle), translation: t };
}

function diameter(p: ArrayLike<number>, dim: number): number {
  let d = 0;
  for (let c = 0; c < dim; c++) {
    let lo = Infinity;
    let hi = -Infinity;
    for (let i = c; i < p.length; i += dim) {
      lo = Math.min(lo, p[i]);
      hi = Math.max(hi, p[i]);
    }
    d += (hi - lo) ** 2;
  }
  return Math.sqrt(d);
}

/** The largest distance between `target` and the best similarity image of `source`. */
function similarityResidual(source: ArrayLike<number>, target: ArrayLike<number>, dim: 2 | 3): number {
  const fit = applySimilarity(fitSimilarity(source, target, dim), source, dim);
  return maxAbsDiff(fit, target);
}

/** A pose of `rest` that is no similarity: each coordinate moved by up to `amount`. */
function jitter(rest: ArrayLike<number>, seed: number, amount: number): Float64Array {
  const r = rng(seed);
  return Float64Array.from(rest, (x) => x + amount * (2 * r() - 1));
}

const SPHERE = icosphere(1);
const MODES: Interpolation[] = ['linear', 'smooth', 'similarity'];

describe('fitSimilarity', () => {
  it('is the engine step-1 fit in 2D (pose2D) for poses that are no similarity', () => {
    const rest = star(5);
    const cage = Cage.polygon(rest);
    try {
      for (let seed = 1; seed <= 8; seed++) {
        const pose = jitter(similarity2(rest, 0.5 + seed / 4, seed - 3.5, seed, -seed), seed, 0.3);
        const ours = fitSimilarity(rest, pose, 2);
        const engine = pose2D(cage, pose);
        expect(Math.abs(ours.scale - engine.scale), `seed ${seed}`).toBeLessThan(1e-12);
        expect(Math.abs(ours.angle! - engine.angle), `seed ${seed}`).toBeLessThan(1e-12);
        expect(maxAbsDiff(ours.translation, engine.translation), `seed ${seed}`).toBeLessThan(1e-11);
        expect(maxAbsDiff(applySimilarity(ours, rest, 2), engine.registered), `seed ${seed}`).toBeLessThan(1e-11);
      }
    } finally {
      cage.dispose();
    }
  });

  it('gives back a 3D similarity and is a least-squares minimum for other poses', () => {
    const rest = SPHERE.positions;
    const s = sim3(1.7, [0.3, -1, 0.5], 2.5, [1, 2, -3]);
    const f = fitSimilarity(rest, applySimilarity(s, rest, 3), 3);
    expect(Math.abs(f.scale - 1.7)).toBeLessThan(1e-12);
    const sign = Math.sign(f.rotation[3] * s.rotation[3]);
    expect(maxAbsDiff(f.rotation.map((x) => sign * x), s.rotation)).toBeLessThan(1e-12);
    expect(maxAbsDiff(f.translation, [1, 2, -3])).toBeLessThan(1e-12);
    const noisy = jitter(applySimilarity(s, rest, 3), 7, 0.2);
    const g = fitSimilarity(rest, noisy, 3);
    const err = (x: Similarity) => {
      const p = applySimilarity(x, rest, 3);
      let e = 0;
      for (let i = 0; i < p.length; i++) e += (p[i] - noisy[i]) ** 2;
      return e;
    };
    const base = err(g);
    for (const [k, d] of [[0, 1e-3], [1, -1e-3], [2, 1e-3]] as const) {
      const axis = [0, 0, 0];
      axis[k] = 1;
      const dq = quat(axis, d);
      const [x, y, z, w] = g.rotation;
      const [a, b, c, e] = dq;
      const turned: Similarity = { ...g, rotation: [e * x + a * w + b * z - c * y, e * y - a * z + b * w + c * x, e * z + a * y - b * x + c * w, e * w - a * x - b * y - c * z] };
      expect(err(turned)).toBeGreaterThan(base);
      expect(err({ ...g, scale: g.scale * (1 + d) })).toBeGreaterThan(base);
      const moved = [...g.translation];
      moved[k] += d;
      expect(err({ ...g, translation: moved })).toBeGreaterThan(base);
    }
  });
});

describe('CageAnimation', () => {
  const times = [0, 0.4, 1.5, 1.7, 3];
  const keys3 = times.map((time, i) => ({ time, positions: jitter(SPHERE.positions, 100 + i, 0.3) }));
  const keys2 = times.map((time, i) => ({ time, positions: jitter(star(6), 200 + i, 0.3) }));

  it('linear, smooth and similarity pass through every key exactly (2D and 3D)', () => {
    for (const interpolation of MODES) {
      for (const [rest, keys, dim] of [[SPHERE.positions, keys3, 3], [star(6), keys2, 2]] as const) {
        const a = new CageAnimation(rest, keys, { dim, interpolation });
        keys.forEach((k, i) => expect(a.at(k.time), `${interpolation} ${dim}D key ${i}`).toEqual(Float64Array.from(k.positions)));
        expect(a.at(-1)).toEqual(Float64Array.from(keys[0].positions));
        expect(a.at(9)).toEqual(Float64Array.from(keys[keys.length - 1].positions));
      }
    }
  });

  it('linear is the segment between keys; smooth is C¹ at the keys and follows a motion at constant speed', () => {
    const lin = new CageAnimation(SPHERE.positions, keys3, { interpolation: 'linear' });
    const mid = lin.at(0.95);
    const u = (0.95 - 0.4) / 1.1;
    expect(maxAbsDiff(mid, keys3[1].positions.map((x, j) => (1 - u) * x + u * keys3[2].positions[j]))).toBeLessThan(1e-14);
    const smooth = new CageAnimation(SPHERE.positions, keys3, { interpolation: 'smooth' });
    expect(maxAbsDiff(smooth.at(0.95), mid)).toBeGreaterThan(1e-3);
    for (const t of times.slice(1, -1)) {
      const h = 1e-6;
      const left = smooth.at(t).map((x, j) => (x - smooth.at(t - h)[j]) / h);
      const right = smooth.at(t + h).map((x, j) => (x - smooth.at(t)[j]) / h);
      expect(maxAbsDiff(left, right), `t = ${t}`).toBeLessThan(1e-4);
    }
    // Keys on a straight path at constant speed: the spline is that path.
    const v = jitter(SPHERE.positions, 5, 1);
    const path = (t: number) => SPHERE.positions.map((x, j) => x + t * v[j]);
    const straight = new CageAnimation(SPHERE.positions, times.map((time) => ({ time, positions: path(time) })), { interpolation: 'smooth' });
    for (const t of [0.1, 0.77, 1.6, 2.9]) expect(maxAbsDiff(straight.at(t), path(t)), `t = ${t}`).toBeLessThan(1e-12);
  });

  it('similarity: keys that differ by a similarity give similar copies of the first key at every time', () => {
    for (const [rest, dim] of [[SPHERE.positions, 3], [star(6), 2]] as const) {
      const first = jitter(rest, 11, 0.3);
      const sims: Similarity[] = [
        sim3(1, [0, 0, 1], 0, [0, 0, 0]),
        sim3(2.5, dim === 3 ? [1, 1, 0] : [0, 0, 1], 2.0, [3, -1, 2]),
        sim3(0.4, dim === 3 ? [0, 1, 0.2] : [0, 0, 1], -1.2, [-2, 5, 0]),
        sim3(1.3, dim === 3 ? [-1, 0.3, 1] : [0, 0, 1], 0.3, [0, 0, 1]),
      ];
      const keys = sims.map((s, i) => ({ time: [0, 1, 1.25, 3][i], positions: applySimilarity({ ...s, translation: s.translation.slice(0, dim) }, first, dim) }));
      const a = new CageAnimation(rest, keys, { dim, interpolation: 'similarity' });
      const diam = diameter(first, dim);
      for (const t of frameTimes(0, 3, 24)) {
        expect(similarityResidual(first, a.at(t), dim), `${dim}D t = ${t}`).toBeLessThanOrEqual(1e-9 * diam);
      }
      // Halfway between the first two keys the size is the geometric mean of theirs; linear
      // interpolation (a similar copy too in 2D) is smaller there, as the keys turn by 2 radians.
      expect(Math.abs(fitSimilarity(first, a.at(0.5), dim).scale - Math.sqrt(2.5))).toBeLessThan(1e-12);
      const lin = new CageAnimation(rest, keys, { dim, interpolation: 'linear' });
      expect(fitSimilarity(first, lin.at(0.5), dim).scale).toBeLessThan(1.45);
    }
  });

  it('a cage that turns 120° keeps its size halfway under similarity (linear halves it)', () => {
    const rest = CUBE.map((x) => x - 1);
    const axis = [1, 2, 0.5];
    const turned = applySimilarity(sim3(1, axis, (2 * Math.PI) / 3, [4, 0, 0]), rest, 3);
    const keys = [{ time: 0, positions: rest }, { time: 2, positions: turned }];
    const half = new CageAnimation(rest, keys, { interpolation: 'similarity' }).at(1);
    const f = fitSimilarity(rest, half, 3);
    expect(Math.abs(f.scale - 1)).toBeLessThan(1e-12);
    expect(similarityResidual(rest, half, 3)).toBeLessThan(1e-12);
    // The halfway rotation is the 60° turn about the same axis; the centroid is halfway.
    const q = quat(axis, Math.PI / 3);
    expect(maxAbsDiff(f.rotation.map((x) => Math.sign(f.rotation[3]) * x), q)).toBeLessThan(1e-12);
    expect(maxAbsDiff(f.translation, [2, 0, 0])).toBeLessThan(1e-12);
    // Linear: (I + R) / 2 keeps the axis and halves the plane across it; the cube's fit shrinks.
    const linear = fitSimilarity(rest, new CageAnimation(rest, keys).at(1), 3);
    expect(linear.scale).toBeLessThan(0.7);
  });

  it('frame times run from the first key to the last inclusive at k / fps', () => {
    const t = frameTimes(0, 1.5, 30);
    expect(t.length).toBe(46);
    expect(t[45]).toBe(1.5);
    expect(t[7]).toBe(7 / 30);
    expect(Array.from(frameTimes(0.05, 0.3, 10))).toEqual([0.1, 0.2, 0.3]);
    expect(Array.from(frameTimes(0, 0.25, 10))).toEqual([0, 0.1, 0.2]);
  });

  it('bad keys are typed errors that name the key', () => {
    const rest = SPHERE.positions;
    const k = (time: number, positions: ArrayLike<number> = rest) => ({ time, positions });
    expectError(() => new CageAnimation(rest, []), SomiglianaError, 'bad-argument', /no keys/);
    expectError(() => new CageAnimation(rest, [k(0), k(1), k(1)]), SomiglianaError, 'bad-argument', /key 2 has time 1, not after key 1's/);
    expectError(() => new CageAnimation(rest, [k(0), k(Number.NaN)]), SomiglianaError, 'bad-argument', /key 1 has time NaN/);
    expectError(() => new CageAnimation(rest, [k(0), k(1, rest.slice(3))]), CageError, 'vertex-count-mismatch', /key 1 has 41 vertices; the rest cage has 42/);
    const bad = Float64Array.from(rest);
    bad[10] = Infinity;
    expectError(() => new CageAnimation(rest, [k(0), k(1, bad)]), CageError, 'non-finite', /key 1 has a non-finite coordinate at vertex 3/);
    expectError(() => new CageAnimation(rest, [k(0)], { interpolation: 'cubic' as Interpolation }), SomiglianaError, 'bad-argument', /unknown interpolation 'cubic'/);
    expectError(() => new CageAnimation(rest, [k(0), k(1, new Float64Array(rest.length))], { interpolation: 'similarity' }), SomiglianaError, 'bad-argument', /key 1 has no similarity fit/);
  });
});
