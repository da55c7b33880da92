import { RawCoordinates, RawFrame, RawPrecompute, coordinatesFormat, coordinatesFromBytes } from '../pkg/somigliana_core.js';
import { Cage } from './cage.js';
import { BULGING_CODE, METHOD_CODE, ROTATIONS_CODE, type Bulging, type Method, type Rotations } from './codes.generated.js';
import { SomiglianaError, guard } from './errors.js';

// The method and bulging names are generated with their codes from the Rust definitions.
export type { Bulging, Method, Rotations } from './codes.generated.js';

/** Somigliana parameters; Green and MVC ignore them. */
export interface DeformParams {
  /** Poisson ratio ν in [0, 0.5). @default 0.3 */
  nu?: number;
  /** 0 = one global rotation, 1 = fully local rotations. @default 0 */
  blend?: number;
  /** @default 'swept-volume' */
  bulging?: Bulging;
  /** Bulging strength σ ≥ 0 (0 = none whatever the mode). @default 0 */
  sigma?: number;
  /**
   * Where the blended rotations act: `'vertex'`, the paper's scheme (each vertex term in its
   * vertex's rotation), or `'point'`, one rotation per point averaged from the vertex
   * rotations, which keeps strong bends inside the cage (docs/math.md#point-rotations).
   * No effect at blend 0. @default 'vertex'
   */
  rotations?: Rotations;
}

/** The defaults of docs/math.md#deformation-pipeline (the plain global variant). */
export const DEFAULT_PARAMS: Readonly<Required<DeformParams>> = Object.freeze({
  nu: 0.3,
  blend: 0,
  bulging: 'swept-volume',
  sigma: 0,
  rotations: 'vertex',
});

/** Options of a precompute. */
export interface PrecomputeOptions {
  /** @default 'somigliana' */
  method?: Method;
  /** Storage of the coordinates (computed in f64 either way). @default 'f32' */
  precision?: 'f32' | 'f64';
  /** Refuse to store more than this many bytes. @default 1.5e9 */
  memoryLimit?: number;
  /** Compute only points `[start, end)` (a shard); point indices in errors stay global. */
  range?: [number, number];
  /** Called with (done, total) points as the precompute advances, after each chunk. */
  onProgress?: (done: number, total: number) => void;
  /** Aborting it cancels the precompute (`compute` only) with a `SomiglianaError` of code `cancelled`. */
  signal?: AbortSignal;
  /** Points per step between progress reports. @default 512 (`compute`), 1024 (`create`) */
  chunk?: number;
}

/**
 * Lets the event loop run (input, rendering, messages) between two chunks of a precompute.
 * Not `setTimeout(0)`: browsers clamp nested timeouts to 4 ms (Chromium, in pages and workers
 * alike), which between chunks of a few milliseconds leaves the core idle half of the time.
 * A message to oneself is a task without that delay; Node has `setImmediate`.
 */
function yieldTask(): Promise<void> {
  const g = globalThis as { setImmediate?: (f: () => void) => void };
  if (typeof g.setImmediate === 'function') return new Promise((r) => g.setImmediate!(r));
  if (typeof MessageChannel !== 'function') return new Promise((r) => setTimeout(r, 0));
  yieldChannel ??= new MessageChannel();
  const ch = yieldChannel;
  return new Promise((r) => {
    yieldQueue.push(r);
    ch.port1.onmessage = () => yieldQueue.shift()?.();
    ch.port2.postMessage(0);
  });
}
let yieldChannel: MessageChannel | undefined;
const yieldQueue: (() => void)[] = [];

function methodCode(m: Method | undefined, component: string): number {
  const name = m ?? 'somigliana';
  const code = Object.hasOwn(METHOD_CODE, name) ? METHOD_CODE[name] : undefined;
  if (code === undefined) throw new SomiglianaError('bad-argument', `${component}: unknown method '${m}'; expected somigliana, green or mvc`);
  return code;
}

function rotationsCode(r: Rotations, component: string): number {
  const code = Object.hasOwn(ROTATIONS_CODE, r) ? ROTATIONS_CODE[r] : undefined;
  if (code === undefined) throw new SomiglianaError('bad-argument', `${component}: unknown rotations mode '${r}'; expected vertex or point`);
  return code;
}

function bulgingCode(b: Bulging, component: string): number {
  const code = Object.hasOwn(BULGING_CODE, b) ? BULGING_CODE[b] : undefined;
  if (code === undefined) {
    throw new SomiglianaError('bad-argument', `${component}: unknown bulging mode '${b}'; expected none, solid-angle or swept-volume`);
  }
  return code;
}

function startJob(cage: Cage, points: ArrayLike<number>, o: PrecomputeOptions, component: string): RawPrecompute {
  const raw = cage.live(component);
  const p = Float64Array.from(points);
  const n = Math.floor(p.length / cage.dim);
  const [start, end] = o.range ?? [0, n];
  const precision = (o.precision ?? 'f32') === 'f64' ? 8 : 4;
  if (o.precision !== undefined && o.precision !== 'f32' && o.precision !== 'f64') {
    throw new SomiglianaError('bad-argument', `${component}: precision must be 'f32' or 'f64', not '${o.precision}'`);
  }
  if (!Number.isInteger(start) || !Number.isInteger(end) || start < 0 || end < start || end > n) {
    throw new SomiglianaError('bad-argument', `${component}: range [${start}, ${end}) is not within the ${n} points`);
  }
  const m = methodCode(o.method, component);
  return guard(component, () => new RawPrecompute(raw, m, p, start, end, precision, o.memoryLimit ?? 1.5e9));
}

/**
 * The coefficients of one pose of the deformed cage (one animation frame; the Rust core calls
 * them `PoseCoefficients`); build once with `CageDeformer.frame` and apply to several
 * deformers of the same cage and method (e.g. shards). Call `dispose()`.
 */
export class DeformFrame {
  /** @internal */
  raw: RawFrame | null;
  /** @internal */
  constructor(raw: RawFrame) {
    this.raw = raw;
  }
  dispose(): void {
    this.raw?.free();
    this.raw = null;
  }
  /** Same as `dispose()`. */
  free(): void {
    this.dispose();
  }
  [Symbol.dispose](): void {
    this.dispose();
  }
}

type DeformerCtor = new (raw: RawCoordinates, method: Method, cage: Cage) => CageDeformer;

/** The class a static factory was called on (a subclass builds instances of itself). */
function ctor(self: unknown): DeformerCtor {
  const ok = self === CageDeformer || (typeof self === 'function' && self.prototype instanceof CageDeformer);
  return (ok ? self : CageDeformer) as unknown as DeformerCtor;
}

/**
 * Coordinates of a set of points with respect to a cage, and the deformation of those
 * points when the cage moves. Owns wasm memory (the stored coordinates): call `dispose()`.
 *
 * ```ts
 * await init();
 * using cage = Cage.polygon([0, 0, 1, 0, 1, 1, 0, 1]);
 * using d = CageDeformer.create(cage, points, { method: 'somigliana' });
 * const moved = d.deform(deformedCage, { nu: 0.3, blend: 0.5 });
 * ```
 */
export class CageDeformer {
  readonly method: Method;
  readonly dim: 2 | 3;
  /** The cage's vertex count (a deformed cage must have it). */
  readonly cageVertices: number;
  private raw: RawCoordinates | null;

  /** @internal Use `create` or `compute` (or a named subclass such as `SomiglianaDeformer3D`). */
  protected constructor(raw: RawCoordinates, method: Method, cage: Cage) {
    this.raw = raw;
    this.method = method;
    this.dim = cage.dim;
    this.cageVertices = cage.vertexCount;
  }

  /**
   * Computes the coordinates of `points` (flat, `dim` per point) at once, synchronously
   * (`onProgress` is called between chunks; nothing else runs in between: in a worker, whose
   * thread has nothing else to do, this spares the precompute a task switch per chunk).
   */
  static create(cage: Cage, points: ArrayLike<number>, options: PrecomputeOptions = {}): CageDeformer {
    const C = 'CageDeformer.create';
    const job = startJob(cage, points, options, C);
    const chunk = Math.max(1, options.chunk ?? 1024);
    try {
      // In chunks: V8 runs a wasm function in its baseline tier until it returns, so one
      // long call would never use the optimized code of the step loop.
      for (;;) {
        const left = guard(C, () => job.step(chunk));
        options.onProgress?.(job.done, job.total);
        if (left === 0) break;
      }
      return new (ctor(this))(guard(C, () => job.finish()), options.method ?? 'somigliana', cage);
    } finally {
      job.free();
    }
  }

  /**
   * Computes the coordinates in chunks, yielding to the event loop in between so that the
   * page stays responsive, reporting progress and honouring `signal`.
   */
  static async compute(cage: Cage, points: ArrayLike<number>, options: PrecomputeOptions = {}): Promise<CageDeformer> {
    const C = 'CageDeformer.compute';
    const job = startJob(cage, points, options, C);
    const chunk = Math.max(1, options.chunk ?? 512);
    try {
      for (;;) {
        if (options.signal?.aborted) throw new SomiglianaError('cancelled', `${C}: computation cancelled`);
        const left = guard(C, () => job.step(chunk));
        options.onProgress?.(job.done, job.total);
        if (left === 0) break;
        await yieldTask();
      }
      return new (ctor(this))(guard(C, () => job.finish()), options.method ?? 'somigliana', cage);
    } finally {
      job.free();
    }
  }

  /**
   * Coordinates read back from `toBytes()` for `cage`, without recomputing: the deformer
   * deforms exactly as the one that wrote them. Refused with a `SomiglianaError` of code
   * `bad-bytes` (not such bytes, truncated, corrupted: a checksum covers them),
   * `version-mismatch` (written by another version of the library) or `cage-mismatch`
   * (written for another cage: a hash of its positions and faces is stored).
   */
  static fromBytes(cage: Cage, bytes: Uint8Array | ArrayBuffer): CageDeformer {
    const C = 'CageDeformer.fromBytes';
    const raw = cage.live(C);
    const view = bytes instanceof Uint8Array ? bytes : bytes instanceof ArrayBuffer ? new Uint8Array(bytes) : null;
    if (!view) throw new SomiglianaError('bad-argument', `${C}: bytes must be a Uint8Array or an ArrayBuffer`);
    const coords = guard(C, () => coordinatesFromBytes(raw, view));
    const code = coords.method;
    const method = (Object.keys(METHOD_CODE) as Method[]).find((m) => METHOD_CODE[m] === code);
    if (method === undefined) {
      coords.free();
      throw new SomiglianaError('bad-bytes', `${C}: unknown method code ${code}`);
    }
    return new CageDeformer(coords, method, cage);
  }

  /**
   * The byte format version and library version that `toBytes` writes and `fromBytes`
   * requires, as `"<format>/<library>"` (e.g. part of a cache key).
   */
  static bytesFormat(): string {
    return guard('CageDeformer.bytesFormat', () => coordinatesFormat());
  }

  /**
   * The coordinates as bytes, to store (a file, IndexedDB) and read back with
   * `CageDeformer.fromBytes(cage, bytes)`: a header (format and library version, method,
   * dimension, cage size, precision, point range, a hash of the cage), the rows as stored,
   * and a checksum. Their size is `bytes` plus 88.
   */
  toBytes(): Uint8Array {
    const C = 'CageDeformer.toBytes';
    const raw = this.live(C);
    return guard(C, () => raw.toBytes());
  }

  private live(component: string): RawCoordinates {
    if (!this.raw) throw new SomiglianaError('disposed', `${component}: this CageDeformer was disposed`);
    return this.raw;
  }

  /** Number of points. */
  get count(): number {
    return this.live('CageDeformer.count').count;
  }
  /** Index of the first point (for shards). */
  get start(): number {
    return this.live('CageDeformer.start').start;
  }
  /** Bytes of stored coordinates. */
  get bytes(): number {
    return this.live('CageDeformer.bytes').bytes;
  }
  /** Stored numbers per point. */
  get rowLength(): number {
    return this.live('CageDeformer.rowLength').rowLength;
  }

  /** The coefficients of one pose of the deformed cage (flat, rest vertex order), to apply to several deformers. Dispose it. */
  frame(deformedCage: ArrayLike<number>, params: DeformParams = {}): DeformFrame {
    return this.frameFor('CageDeformer.frame', deformedCage, params);
  }

  /** `frame`, with errors naming `C`, the method the caller called. */
  private frameFor(C: string, deformedCage: ArrayLike<number>, params: DeformParams): DeformFrame {
    const raw = this.live(C);
    const p = { ...DEFAULT_PARAMS, ...params };
    const b = bulgingCode(p.bulging, C);
    const r = rotationsCode(p.rotations, C);
    return new DeformFrame(guard(C, () => raw.frame(Float64Array.from(deformedCage), p.nu, p.blend, b, p.sigma, r)));
  }

  /** Deformed points (flat, `dim` per point) for a deformed cage, written into `out` if given. */
  deform(deformedCage: ArrayLike<number> | DeformFrame, params: DeformParams = {}, out?: Float32Array): Float32Array {
    const C = 'CageDeformer.deform';
    const raw = this.live(C);
    const result = out ?? new Float32Array(this.count * this.dim);
    this.withFrame(C, deformedCage, params, (f) => guard(C, () => raw.apply(f, result)));
    return result;
  }

  /** Same as `deform`, in f64 (full precision with `precision: 'f64'` storage). */
  deformF64(deformedCage: ArrayLike<number> | DeformFrame, params: DeformParams = {}, out?: Float64Array): Float64Array {
    const C = 'CageDeformer.deformF64';
    const raw = this.live(C);
    const result = out ?? new Float64Array(this.count * this.dim);
    this.withFrame(C, deformedCage, params, (f) => guard(C, () => raw.applyF64(f, result)));
    return result;
  }

  private withFrame(C: string, cage: ArrayLike<number> | DeformFrame, params: DeformParams, f: (frame: RawFrame) => void): void {
    if (cage instanceof DeformFrame) {
      if (!cage.raw) throw new SomiglianaError('disposed', `${C}: the DeformFrame was disposed`);
      f(cage.raw);
      return;
    }
    const frame = this.frameFor(C, cage, params);
    try {
      f(frame.raw!);
    } finally {
      frame.dispose();
    }
  }

  /** The stored (ν-free) coordinates of point `i` of this shard; layout in the docs of the crate's `layout` module. */
  row(i: number): Float64Array {
    const C = 'CageDeformer.row';
    const raw = this.live(C);
    const out = new Float64Array(raw.rowLength);
    guard(C, () => raw.readRow(i, out));
    return out;
  }

  /** Largest partition-of-unity error over the points (`|Σ T_i − I|` for Somigliana at `nu`, `|Σ φ_i − 1|` otherwise). */
  partitionOfUnityError(nu = DEFAULT_PARAMS.nu): number {
    const C = 'CageDeformer.partitionOfUnityError';
    const raw = this.live(C);
    return guard(C, () => raw.partitionOfUnityError(nu));
  }

  /**
   * Reads every stored number once and returns their sum: the memory-streaming floor of
   * a deformation, for benchmarks.
   */
  streamChecksum(): number {
    return this.live('CageDeformer.streamChecksum').streamChecksum();
  }

  /** Frees the stored coordinates. Safe to call twice. */
  dispose(): void {
    this.raw?.free();
    this.raw = null;
  }

  /** Same as `dispose()`. */
  free(): void {
    this.dispose();
  }

  [Symbol.dispose](): void {
    this.dispose();
  }
}
