/**
 * Keyframe animation of a cage: the deformed cage's vertex positions at any time, interpolated
 * between poses (keys) given at times. Three interpolations:
 *
 * - `linear`: each vertex moves on the straight segment between consecutive keys.
 * - `smooth`: each vertex follows a cubic Hermite spline through the keys with Catmull-Rom
 *   tangents for uneven times, `mᵢ = (pᵢ₊₁ − pᵢ₋₁) / (tᵢ₊₁ − tᵢ₋₁)` (one-sided at the first and
 *   last key): C¹, local (a key moves the curve over its two neighbouring intervals only) and
 *   exactly through the keys.
 * - `similarity`: each key `Vᵢ` is split into its least-squares similarity from the rest cage
 *   `V⁰` (the fit of the pipeline's step 1, docs/math.md#step-1-similarity-fit) and a residual in
 *   the rest frame: `Vᵢ = sᵢ Rᵢ (V⁰ − c⁰ + Dᵢ) + mᵢ`, with `c⁰` the rest centroid and `mᵢ` the
 *   key's. Between keys `log s` and the centroid `m` are interpolated linearly, `R` by slerp
 *   (the shorter arc) and the residual `D` linearly. Keys that differ by a similarity therefore
 *   give similar copies all the way (a cage turning 120° keeps its size halfway, where linear
 *   interpolation shrinks it to half). Consecutive keys should turn by less than 180°: slerp
 *   takes the shorter way round.
 *
 * Positions are flat (`dim` numbers per vertex, the rest cage's vertex order); times are in
 * seconds and increase strictly from key to key; before the first key and after the last the
 * animation holds the end pose.
 */
import { CageError, SomiglianaError } from './errors.js';

/** How the cage moves between keys (see the module comment). */
export type Interpolation = 'linear' | 'smooth' | 'similarity';

/** Every interpolation, in the order the CLI and the editor list them. */
export const INTERPOLATIONS: readonly Interpolation[] = ['linear', 'smooth', 'similarity'];

/** A pose at a time: the deformed cage's positions, flat, in the rest cage's vertex order. */
export interface CageKey {
  time: number;
  positions: ArrayLike<number>;
}

/**
 * A similarity `x ↦ s R x + t`: `rotation` is the unit quaternion `[x, y, z, w]` of `R` (in 2D a
 * turn about z, `angle` its angle), `translation` has `dim` components.
 */
export interface Similarity {
  scale: number;
  rotation: [number, number, number, number];
  angle?: number;
  translation: number[];
}

const C = 'CageAnimation';

/** Eigenvalues and eigenvectors (columns of `v`) of a symmetric 4×4 matrix by cyclic Jacobi sweeps, as the engine's step 1. */
function jacobiEigen4(a: number[][]): { vals: number[]; vecs: number[][] } {
  const N = 4;
  const v: number[][] = [0, 1, 2, 3].map((i) => [0, 1, 2, 3].map((j) => (i === j ? 1 : 0)));
  for (let sweep = 0; sweep < 64; sweep++) {
    let off = 0;
    let diag = 0;
    for (let i = 0; i < N; i++) {
      diag += a[i][i] * a[i][i];
      for (let j = i + 1; j < N; j++) off += a[i][j] * a[i][j];
    }
    if (off <= 1e-30 * Math.max(diag, Number.MIN_VALUE) || off === 0) break;
    for (let p = 0; p < N; p++) {
      for (let q = p + 1; q < N; q++) {
        if (a[p][q] === 0) continue;
        const theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const t = theta === 0 ? 1 : Math.sign(theta) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
        const c = 1 / Math.sqrt(t * t + 1);
        const s = t * c;
        for (let k = 0; k < N; k++) {
          const akp = a[k][p];
          const akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (let k = 0; k < N; k++) {
          const apk = a[p][k];
          const aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (const row of v) {
          const vkp = row[p];
          const vkq = row[q];
          row[p] = c * vkp - s * vkq;
          row[q] = s * vkp + c * vkq;
        }
      }
    }
  }
  return { vals: [0, 1, 2, 3].map((i) => a[i][i]), vecs: v };
}

function centroid(p: ArrayLike<number>, dim: number): number[] {
  const n = p.length / dim;
  const c = new Array<number>(dim).fill(0);
  for (let i = 0; i < p.length; i++) c[i % dim] += p[i];
  return c.map((x) => x / n);
}

/** Rotates `v` (3 components) by the unit quaternion `q` = [x, y, z, w]. */
function rotate(q: readonly number[], v: readonly number[]): [number, number, number] {
  const [x, y, z, w] = q;
  // v + 2w (u × v) + 2 u × (u × v), u = (x, y, z).
  const tx = 2 * (y * v[2] - z * v[1]);
  const ty = 2 * (z * v[0] - x * v[2]);
  const tz = 2 * (x * v[1] - y * v[0]);
  return [v[0] + w * tx + (y * tz - z * ty), v[1] + w * ty + (z * tx - x * tz), v[2] + w * tz + (x * ty - y * tx)];
}

function checkPositions(p: ArrayLike<number>, dim: number, what: string): void {
  if (p.length === 0 || p.length % dim !== 0) throw new SomiglianaError('bad-argument', `${C}: ${what} has ${p.length} numbers, not a positive multiple of ${dim}`);
  for (let i = 0; i < p.length; i++) {
    if (!Number.isFinite(p[i])) throw new CageError('non-finite', `${C}: ${what} has a non-finite coordinate at vertex ${Math.floor(i / dim)}`);
  }
}

/**
 * The least-squares similarity `target ≈ s R rest + t` (Umeyama), computed as the engine's step 1
 * does (docs/math.md#step-1-similarity-fit): in 2D in closed form, in 3D with `R` from Horn's
 * quaternion (the largest eigenvector of his 4×4 matrix, the same maximizer of `tr(Rᵀ C)` as
 * Umeyama's SVD), `s = tr(Rᵀ C) / var(rest)` and `t = mean(target) − s R mean(rest)`.
 * Computed here rather than in the wasm core: it is a few hundred flops per key, and in
 * TypeScript it needs no `init()` and no wasm memory (it serves the editor's timeline every frame).
 */
export function fitSimilarity(rest: ArrayLike<number>, target: ArrayLike<number>, dim: 2 | 3): Similarity {
  if (rest.length !== target.length) throw new CageError('vertex-count-mismatch', `fitSimilarity: the target has ${target.length / dim} vertices, the rest ${rest.length / dim}`);
  const n = rest.length / dim;
  const c0 = centroid(rest, dim);
  const c1 = centroid(target, dim);
  if (dim === 2) {
    let dot = 0;
    let cross = 0;
    let v = 0;
    for (let i = 0; i < n; i++) {
      const ax = rest[2 * i] - c0[0];
      const ay = rest[2 * i + 1] - c0[1];
      const bx = target[2 * i] - c1[0];
      const by = target[2 * i + 1] - c1[1];
      dot += ax * bx + ay * by;
      cross += ax * by - ay * bx;
      v += ax * ax + ay * ay;
    }
    const angle = Math.atan2(cross, dot);
    const scale = Math.sqrt(dot * dot + cross * cross) / v;
    const co = Math.cos(angle);
    const si = Math.sin(angle);
    return {
      scale,
      angle,
      rotation: [0, 0, Math.sin(angle / 2), Math.cos(angle / 2)],
      translation: [c1[0] - scale * (co * c0[0] - si * c0[1]), c1[1] - scale * (si * c0[0] + co * c0[1])],
    };
  }
  const s = [
    [0, 0, 0],
    [0, 0, 0],
    [0, 0, 0],
  ];
  let v = 0;
  for (let k = 0; k < n; k++) {
    const a = [0, 1, 2].map((j) => rest[3 * k + j] - c0[j]);
    const b = [0, 1, 2].map((j) => target[3 * k + j] - c1[j]);
    for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) s[i][j] += a[i] * b[j];
    v += a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
  }
  const [[sxx, sxy, sxz], [syx, syy, syz], [szx, szy, szz]] = s;
  const { vals, vecs } = jacobiEigen4([
    [sxx + syy + szz, syz - szy, szx - sxz, sxy - syx],
    [syz - szy, sxx - syy - szz, sxy + syx, szx + sxz],
    [szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy],
    [sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz],
  ]);
  let best = 0;
  for (let k = 1; k < 4; k++) if (vals[k] > vals[best]) best = k;
  const q = [vecs[1][best], vecs[2][best], vecs[3][best], vecs[0][best]];
  const len = Math.hypot(q[0], q[1], q[2], q[3]);
  const rotation: [number, number, number, number] = [q[0] / len, q[1] / len, q[2] / len, q[3] / len];
  const scale = vals[best] / v;
  const rc = rotate(rotation, c0);
  return { scale, rotation, translation: [0, 1, 2].map((j) => c1[j] - scale * rc[j]) };
}

/** The similarity applied to flat points (`dim` per point). */
export function applySimilarity(sim: Similarity, points: ArrayLike<number>, dim: 2 | 3): Float64Array {
  const out = new Float64Array(points.length);
  for (let i = 0; i < points.length; i += dim) {
    const r = rotate(sim.rotation, [points[i], points[i + 1], dim === 3 ? points[i + 2] : 0]);
    for (let j = 0; j < dim; j++) out[i + j] = sim.scale * r[j] + sim.translation[j];
  }
  return out;
}

/** Spherical interpolation of unit quaternions along the shorter arc. */
function slerp(a: readonly number[], b: readonly number[], u: number): number[] {
  let d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  const sign = d < 0 ? -1 : 1;
  d = Math.min(1, Math.abs(d));
  const th = Math.acos(d);
  let wa: number;
  let wb: number;
  if (th < 1e-8) {
    wa = 1 - u;
    wb = u;
  } else {
    wa = Math.sin((1 - u) * th) / Math.sin(th);
    wb = Math.sin(u * th) / Math.sin(th);
  }
  const q = [0, 1, 2, 3].map((i) => wa * a[i] + sign * wb * b[i]);
  const len = Math.hypot(q[0], q[1], q[2], q[3]);
  return q.map((x) => x / len);
}

/**
 * The sample times of an animation from `start` to `end` at `fps` frames a second: every
 * `k / fps` with `start ≤ k / fps ≤ end` (a time within 1e-9 s of the range counts as inside),
 * so with `start = 0` frame `k` is at `k / fps` and the last key's time is a frame when it falls
 * on the grid.
 */
export function frameTimes(start: number, end: number, fps: number): Float64Array {
  if (!(fps > 0) || !Number.isFinite(fps)) throw new SomiglianaError('bad-argument', `frameTimes: fps must be a positive number, got ${fps}`);
  if (!(Number.isFinite(start) && Number.isFinite(end) && end >= start)) throw new SomiglianaError('bad-argument', `frameTimes: the range ${start}…${end} is not finite and increasing`);
  const eps = 1e-9 * fps;
  const k0 = Math.ceil(start * fps - eps) || 0;
  const k1 = Math.floor(end * fps + eps);
  const out = new Float64Array(Math.max(0, k1 - k0 + 1));
  for (let k = k0; k <= k1; k++) out[k - k0] = k / fps;
  return out;
}

/** Options of a `CageAnimation`. */
export interface CageAnimationOptions {
  /** 2 or 3 numbers per vertex. @default 3 */
  dim?: 2 | 3;
  /** @default 'linear' */
  interpolation?: Interpolation;
}

/**
 * The cage's positions over time from keys (see the module comment). Plain TypeScript: no wasm,
 * nothing to free. Throws a `SomiglianaError` naming the key (0-based) for times that are not
 * finite or not strictly increasing, and a `CageError` for positions of the wrong length or non-finite.
 */
export class CageAnimation {
  readonly dim: 2 | 3;
  readonly interpolation: Interpolation;
  /** The key times, increasing. */
  readonly times: Float64Array;
  private readonly keys: Float64Array[];
  private readonly rest: Float64Array;
  private tangents: Float64Array[] | null = null;
  private parts: { scale: number; rotation: number[]; centre: number[]; residual: Float64Array }[] | null = null;
  private restCentred: Float64Array | null = null;

  /** `rest` is the rest cage (used by `similarity`; the others only check its length). */
  constructor(rest: ArrayLike<number>, keys: readonly CageKey[], options: CageAnimationOptions = {}) {
    this.dim = options.dim ?? 3;
    this.interpolation = options.interpolation ?? 'linear';
    if (this.dim !== 2 && this.dim !== 3) throw new SomiglianaError('bad-argument', `${C}: dim must be 2 or 3, got ${String(this.dim)}`);
    if (!INTERPOLATIONS.includes(this.interpolation)) {
      throw new SomiglianaError('bad-argument', `${C}: unknown interpolation '${String(this.interpolation)}'; expected linear, smooth or similarity`);
    }
    if (keys.length === 0) throw new SomiglianaError('bad-argument', `${C}: no keys`);
    checkPositions(rest, this.dim, 'the rest cage');
    this.rest = Float64Array.from(rest);
    this.times = new Float64Array(keys.length);
    this.keys = keys.map((k, i) => {
      if (!Number.isFinite(k.time)) throw new SomiglianaError('bad-argument', `${C}: key ${i} has time ${k.time}, not a finite number`);
      if (i > 0 && !(k.time > keys[i - 1].time)) {
        throw new SomiglianaError('bad-argument', `${C}: key ${i} has time ${k.time}, not after key ${i - 1}'s (${keys[i - 1].time}); times must increase`);
      }
      if (k.positions.length !== rest.length) {
        throw new CageError('vertex-count-mismatch', `${C}: key ${i} has ${k.positions.length / this.dim} vertices; the rest cage has ${rest.length / this.dim}`);
      }
      checkPositions(k.positions, this.dim, `key ${i}`);
      this.times[i] = k.time;
      return Float64Array.from(k.positions);
    });
    if (this.interpolation === 'smooth') this.tangents = this.catmullRom();
    if (this.interpolation === 'similarity') this.split();
  }

  /** The first key's time. */
  get start(): number {
    return this.times[0];
  }

  /** The last key's time. */
  get end(): number {
    return this.times[this.times.length - 1];
  }

  /** The sample times at `fps` frames a second (see `frameTimes`). */
  frameTimes(fps: number): Float64Array {
    return frameTimes(this.start, this.end, fps);
  }

  /** The cage at `time` (clamped to the keys' range), written into `out` when given. */
  at(time: number, out: Float64Array = new Float64Array(this.rest.length)): Float64Array {
    if (Number.isNaN(time)) throw new SomiglianaError('bad-argument', `${C}.at: time is NaN`);
    if (out.length !== this.rest.length) throw new SomiglianaError('bad-argument', `${C}.at: out has ${out.length} numbers; the cage has ${this.rest.length}`);
    const t = this.times;
    const last = t.length - 1;
    if (last === 0 || time <= t[0]) {
      out.set(this.keys[0]);
      return out;
    }
    if (time >= t[last]) {
      out.set(this.keys[last]);
      return out;
    }
    // The interval [t[i], t[i + 1]) that holds `time`.
    let lo = 0;
    let hi = last;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (t[mid] <= time) lo = mid;
      else hi = mid;
    }
    const i = lo;
    const h = t[i + 1] - t[i];
    const u = Math.max(0, (time - t[i]) / h);
    const a = this.keys[i];
    const b = this.keys[i + 1];
    if (u === 0) {
      out.set(a);
      return out;
    }
    if (this.interpolation === 'linear') {
      for (let j = 0; j < out.length; j++) out[j] = (1 - u) * a[j] + u * b[j];
    } else if (this.interpolation === 'smooth') {
      const ma = this.tangents![i];
      const mb = this.tangents![i + 1];
      const u2 = u * u;
      const u3 = u2 * u;
      const h00 = 2 * u3 - 3 * u2 + 1;
      const h10 = (u3 - 2 * u2 + u) * h;
      const h01 = -2 * u3 + 3 * u2;
      const h11 = (u3 - u2) * h;
      for (let j = 0; j < out.length; j++) out[j] = h00 * a[j] + h10 * ma[j] + h01 * b[j] + h11 * mb[j];
    } else this.similarityAt(i, u, out);
    return out;
  }

  /** Catmull-Rom tangents for uneven times, one-sided at the ends. */
  private catmullRom(): Float64Array[] {
    const k = this.keys;
    const t = this.times;
    const n = k.length;
    return k.map((_, i) => {
      const m = new Float64Array(this.rest.length);
      if (n === 1) return m;
      const a = Math.max(0, i - 1);
      const b = Math.min(n - 1, i + 1);
      const dt = t[b] - t[a];
      for (let j = 0; j < m.length; j++) m[j] = (k[b][j] - k[a][j]) / dt;
      return m;
    });
  }

  /** Each key's similarity (scale, rotation, centroid) and residual in the rest frame. */
  private split(): void {
    const d = this.dim;
    const c0 = centroid(this.rest, d);
    const rc = new Float64Array(this.rest.length);
    for (let j = 0; j < rc.length; j++) rc[j] = this.rest[j] - c0[j % d];
    this.restCentred = rc;
    this.parts = this.keys.map((key, i) => {
      const sim = fitSimilarity(this.rest, key, d);
      if (!(sim.scale > 0) || !Number.isFinite(sim.scale)) {
        throw new SomiglianaError('bad-argument', `${C}: key ${i} has no similarity fit (scale ${sim.scale}); a collapsed cage cannot be interpolated by similarity`);
      }
      const centre = centroid(key, d);
      const inv = [-sim.rotation[0], -sim.rotation[1], -sim.rotation[2], sim.rotation[3]];
      const residual = new Float64Array(key.length);
      for (let j = 0; j < key.length; j += d) {
        const r = rotate(inv, [key[j] - centre[0], key[j + 1] - centre[1], d === 3 ? key[j + 2] - centre[2] : 0]);
        for (let c = 0; c < d; c++) residual[j + c] = r[c] / sim.scale - rc[j + c];
      }
      return { scale: sim.scale, rotation: sim.rotation, centre, residual };
    });
  }

  private similarityAt(i: number, u: number, out: Float64Array): void {
    const d = this.dim;
    const p = this.parts!;
    const a = p[i];
    const b = p[i + 1];
    const s = Math.exp((1 - u) * Math.log(a.scale) + u * Math.log(b.scale));
    const q = slerp(a.rotation, b.rotation, u);
    const m = a.centre.map((x, c) => (1 - u) * x + u * b.centre[c]);
    const rc = this.restCentred!;
    for (let j = 0; j < out.length; j += d) {
      const x = [0, 0, 0];
      for (let c = 0; c < d; c++) x[c] = rc[j + c] + (1 - u) * a.residual[j + c] + u * b.residual[j + c];
      const r = rotate(q, x);
      for (let c = 0; c < d; c++) out[j + c] = s * r[c] + m[c];
    }
  }
}
