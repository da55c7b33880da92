/**
 * `DeformerPool`: the precompute and the deformation off the main thread. The points are cut
 * into contiguous shards, one per Web Worker; each worker loads its own wasm instance and holds
 * the `CageDeformer` of its shard (see worker.ts for the message protocol).
 *
 * ```ts
 * const pool = await DeformerPool.create({ positions, faces }, meshPositions, {
 *   method: 'somigliana', onProgress: (done, total) => bar.value = done / total, signal,
 * });
 * const moved = await pool.deform(deformedCage, { nu: 0.3, blend: 0.5 }); // all points, in order
 * pool.dispose();
 * ```
 *
 * Who frees what: every worker owns its wasm instance, cage and coordinates; `dispose()`
 * terminates the workers, which releases the instances and all they hold whatever state they are
 * in (a worker also frees its objects on a `{ type: 'dispose' }` message, for hosts that keep it).
 * A cancelled or failed `create` terminates its workers itself. The arrays that `deform` returns
 * are ordinary JavaScript memory, owned by the caller. Nothing here needs `Cage.dispose`
 * from the caller: a `Cage` passed in is only read (its positions and oriented faces).
 * @module somigliana/worker
 */
import { Cage } from './cage.js';
import { CageError, SomiglianaError } from './errors.js';
import type { DeformParams, Method } from './deformer.js';
import { compileWasm } from './wasm.js';
import type { WorkerError, WorkerReply, WorkerRequest, WorkerStart } from './worker.js';

/** Options of `DeformerPool.create`. */
export interface PoolOptions {
  /** @default 'somigliana' */
  method?: Method;
  /** Number of workers. @default min(navigator.hardwareConcurrency, 8), and at most one per 64 points */
  workers?: number;
  /** Called with (done, total) points over all shards as the precompute advances. */
  onProgress?: (done: number, total: number) => void;
  /** Aborting it terminates the workers and rejects with a `SomiglianaError` of code `cancelled`. */
  signal?: AbortSignal;
  /** Storage of the coordinates. @default 'f32' */
  precision?: 'f32' | 'f64';
  /** Per worker (each holds one shard). @default 1.5e9 */
  memoryLimit?: number;
  /** Points per step between progress reports. @default 256 */
  chunk?: number;
  /**
   * The wasm core for the workers: a compiled module (shared by all workers, compiled once), its
   * bytes or its URL. @default the library's `.wasm`, compiled once per page and cached
   */
  wasm?: WebAssembly.Module | ArrayBuffer | URL | string;
  /**
   * Stored coordinates to read instead of computing them: the `toBytes()` of a pool for the same
   * cage and points, one buffer per shard (the pool then has one worker per buffer). A buffer
   * that `CageDeformer.fromBytes` refuses rejects with its typed error (`bad-bytes`,
   * `version-mismatch`, `cage-mismatch`), as do shards that do not cover the points in order
   * (`bad-bytes`).
   */
  stored?: readonly Uint8Array[];
}

/** A cage as flat arrays: xyz per vertex, 3 indices per triangle. */
export interface CageArrays {
  positions: ArrayLike<number>;
  faces: ArrayLike<number>;
}

function revive(e: WorkerError): Error {
  if (e.name === 'CageError' && e.code) return new CageError(e.code, e.message);
  if (e.code) return new SomiglianaError(e.code, e.message);
  const err = new Error(e.message);
  err.name = e.name;
  return err;
}

interface Pending {
  out: Float32Array;
  left: number;
  resolve: (out: Float32Array) => void;
  reject: (e: Error) => void;
  failed: boolean;
}

interface Serializing {
  parts: Uint8Array[];
  left: number;
  resolve: (parts: Uint8Array[]) => void;
  reject: (e: Error) => void;
  failed: boolean;
}

interface Shard {
  worker: Worker;
  start: number;
  end: number;
}

/** The workers a pool uses when not told: one per core, at most 8 (4 where the core count is unknown). */
function defaultWorkers(): number {
  const hw = typeof navigator !== 'undefined' && navigator.hardwareConcurrency ? navigator.hardwareConcurrency : 4;
  return Math.min(hw, 8);
}

function newWorker(): Worker {
  return new Worker(new URL('./worker.ts', import.meta.url), { type: 'module' });
}

/**
 * Workers started by `DeformerPool.prestart`, their wasm core loaded or loading, not yet in a
 * pool; `taken` settles the prestart's wait for a worker that a pool takes before it is ready.
 */
const idle: { worker: Worker; taken: () => void }[] = [];

/** The wasm core as the workers take it: the given module, bytes or URL, else the library's, compiled once. */
async function workerWasm(given: PoolOptions['wasm']): Promise<WebAssembly.Module | ArrayBuffer | string> {
  if (given === undefined) return compileWasm();
  if (given instanceof URL) return given.href;
  return given;
}

/** Coordinates of a point set sharded over Web Workers. Call `dispose()` when done. */
export class DeformerPool {
  readonly method: Method;
  /** Number of points. */
  readonly count: number;
  /** Bytes of stored coordinates over all workers. */
  readonly bytes: number;
  private shards: Shard[];
  private pending = new Map<number, Pending>();
  private serializing = new Map<number, Serializing>();
  private nextId = 1;

  private constructor(shards: Shard[], method: Method, count: number, bytes: number) {
    this.shards = shards;
    this.method = method;
    this.count = count;
    this.bytes = bytes;
    for (const s of shards) s.worker.onmessage = (ev: MessageEvent<WorkerReply>) => this.onReply(s, ev.data);
    for (const s of shards) s.worker.onerror = (ev) => this.failAll(new Error(`DeformerPool: a worker failed: ${ev.message}`));
  }

  /** Number of workers. */
  get workers(): number {
    return this.shards.length;
  }

  /**
   * Starts the workers and computes the coordinates of `points` (flat xyz) for `cage`.
   * Rejects with the typed error of the first shard that fails (e.g. `CageError`, or
   * `SomiglianaError` `points-outside` naming the global point index), or `cancelled`.
   */
  static async create(cage: Cage | CageArrays, points: ArrayLike<number>, options: PoolOptions = {}): Promise<DeformerPool> {
    const C = 'DeformerPool.create';
    const method = options.method ?? 'somigliana';
    const cagePositions = Float64Array.from(cage.positions);
    const cageFaces = Uint32Array.from(cage.faces);
    const pts = Float64Array.from(points);
    if (pts.length % 3 !== 0) throw new SomiglianaError('bad-argument', `${C}: ${pts.length} numbers is not xyz per point`);
    const n = pts.length / 3;
    const want = options.workers ?? defaultWorkers();
    const stored = options.stored;
    if (stored && (stored.length === 0 || !stored.every((b) => b instanceof Uint8Array))) {
      throw new SomiglianaError('bad-argument', `${C}: stored must be one Uint8Array per shard`);
    }
    const count = stored ? stored.length : Math.max(1, Math.min(Math.floor(want), Math.ceil(n / 64)));
    if (options.signal?.aborted) throw new SomiglianaError('cancelled', `${C}: computation cancelled`);

    const wasm = await workerWasm(options.wasm);

    // Prestarted workers first (their module loaded and wasm instantiated already), new ones for the rest.
    const taken = idle.splice(0, count).map((w) => {
      w.taken();
      return w.worker;
    });
    const shards: Shard[] = [];
    for (let k = 0; k < count; k++) {
      const start = Math.floor((k * n) / count);
      const end = Math.floor(((k + 1) * n) / count);
      shards.push({ worker: taken[k] ?? newWorker(), start, end });
    }
    const done = new Array<number>(count).fill(0);
    const terminate = (): void => shards.forEach((s) => s.worker.terminate());

    try {
      const bytes = await new Promise<number>((resolve, reject) => {
        let ready = 0;
        let total = 0;
        const onAbort = (): void => reject(new SomiglianaError('cancelled', `${C}: computation cancelled`));
        options.signal?.addEventListener('abort', onAbort, { once: true });
        const finish = (f: () => void): void => {
          options.signal?.removeEventListener('abort', onAbort);
          f();
        };
        shards.forEach((s, k) => {
          s.worker.onerror = (ev) => {
            ev.preventDefault();
            finish(() => reject(new SomiglianaError('worker-failed', `${C}: worker ${k} failed to start: ${ev.message || 'script error'}`)));
          };
          s.worker.onmessage = (ev: MessageEvent<WorkerReply>) => {
            const m = ev.data;
            if (m.type === 'progress') {
              done[k] = m.done;
              options.onProgress?.(
                done.reduce((a, b) => a + b, 0),
                n,
              );
            } else if (m.type === 'ready') {
              total += m.bytes;
              if (stored) {
                s.start = m.start;
                s.end = m.start + m.count;
              }
              if (++ready === count) {
                const gap = shards.findIndex((x, j) => x.start !== (j === 0 ? 0 : shards[j - 1].end));
                if (stored && (gap >= 0 || shards[count - 1].end !== n)) {
                  const at = gap >= 0 ? gap : count - 1;
                  const r = shards[at];
                  finish(() => reject(new SomiglianaError('bad-bytes', `${C}: stored shard ${at} holds points ${r.start}…${r.end - 1}, which do not continue the shards before it over the ${n} points`)));
                } else finish(() => resolve(total));
              }
            } else if (m.type === 'error') {
              finish(() => reject(revive(m.error)));
            }
          };
          const msg: WorkerStart = {
            type: 'start',
            wasm,
            cagePositions,
            cageFaces,
            points: stored ? new Float64Array(0) : pts,
            stored: stored?.[k],
            range: [s.start, s.end],
            method,
            precision: options.precision,
            memoryLimit: options.memoryLimit,
            chunk: options.chunk ?? 256,
          };
          s.worker.postMessage(msg satisfies WorkerRequest);
        });
      });
      return new DeformerPool(shards, method, n, bytes);
    } catch (e) {
      terminate();
      throw e;
    }
  }

  /**
   * Starts `workers` workers ahead of the next `create` (default: as many as `create` would
   * use, less those already waiting) and instantiates the wasm core in each, so that the next
   * pool begins computing at once instead of after each worker's start-up (loading its module
   * and instantiating the core: tens of milliseconds, while the others wait for the slowest).
   * Resolves when they are ready. They wait idle (a few MB each) until a `create` takes them;
   * `DeformerPool.releasePrestarted()` terminates those still waiting.
   */
  static async prestart(workers?: number, options: { wasm?: PoolOptions['wasm'] } = {}): Promise<void> {
    const want = Math.max(0, Math.floor(workers ?? defaultWorkers()) - idle.length);
    const wasm = await workerWasm(options.wasm);
    await Promise.all(
      Array.from({ length: want }, () => {
        const w = newWorker();
        return new Promise<void>((resolve, reject) => {
          idle.push({ worker: w, taken: resolve });
          const drop = (why: string): void => {
            const at = idle.findIndex((x) => x.worker === w);
            if (at >= 0) {
              idle.splice(at, 1);
              w.terminate();
            }
            reject(new SomiglianaError('worker-failed', `DeformerPool.prestart: a worker failed to start: ${why}`));
          };
          w.onerror = (ev) => {
            ev.preventDefault();
            drop(ev.message || 'script error');
          };
          w.onmessage = (ev: MessageEvent<WorkerReply>) => {
            if (ev.data.type === 'loaded') resolve();
            else if (ev.data.type === 'error') drop(ev.data.error.message);
          };
          w.postMessage({ type: 'load', wasm } satisfies WorkerRequest);
        });
      }),
    );
  }

  /** Terminates the workers that `prestart` started and no pool has taken. */
  static releasePrestarted(): void {
    for (const w of idle.splice(0)) {
      w.worker.terminate();
      w.taken();
    }
  }

  /**
   * The deformed points (flat xyz, all shards joined in point order) for a deformed cage
   * (flat xyz, rest vertex order). Written into `out` when given (length 3·count).
   */
  deform(deformedCage: ArrayLike<number>, params: DeformParams = {}, out?: Float32Array): Promise<Float32Array> {
    const C = 'DeformerPool.deform';
    if (this.shards.length === 0) return Promise.reject(new SomiglianaError('disposed', `${C}: this DeformerPool was disposed`));
    const result = out ?? new Float32Array(3 * this.count);
    if (result.length !== 3 * this.count) {
      return Promise.reject(new SomiglianaError('bad-argument', `${C}: out has ${result.length} numbers, expected ${3 * this.count}`));
    }
    const id = this.nextId++;
    const cage = Float64Array.from(deformedCage);
    return new Promise((resolve, reject) => {
      this.pending.set(id, { out: result, left: this.shards.length, resolve, reject, failed: false });
      for (const s of this.shards) s.worker.postMessage({ type: 'deform', id, cage, params: { ...params } } satisfies WorkerRequest);
    });
  }

  /**
   * The stored coordinates of every shard, in point order (`CageDeformer.toBytes()` of each
   * worker's shard): keep them (e.g. in IndexedDB) and pass them back as `stored` to
   * `DeformerPool.create` for the same cage and points.
   */
  toBytes(): Promise<Uint8Array[]> {
    const C = 'DeformerPool.toBytes';
    if (this.shards.length === 0) return Promise.reject(new SomiglianaError('disposed', `${C}: this DeformerPool was disposed`));
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.serializing.set(id, { parts: new Array<Uint8Array>(this.shards.length), left: this.shards.length, resolve, reject, failed: false });
      for (const s of this.shards) s.worker.postMessage({ type: 'serialize', id } satisfies WorkerRequest);
    });
  }

  private onReply(shard: Shard, m: WorkerReply): void {
    if (m.type !== 'result' && m.type !== 'error' && m.type !== 'stored') return;
    const id = m.id;
    if (id === undefined) {
      if (m.type === 'error') this.failAll(revive(m.error));
      return;
    }
    const ser = this.serializing.get(id);
    if (ser) {
      if (m.type === 'error') {
        if (!ser.failed) ser.reject(revive(m.error));
        ser.failed = true;
      } else if (m.type === 'stored') ser.parts[this.shards.indexOf(shard)] = m.stored;
      if (--ser.left === 0) {
        this.serializing.delete(id);
        if (!ser.failed) ser.resolve(ser.parts);
      }
      return;
    }
    if (m.type === 'stored') return;
    const p = this.pending.get(id);
    if (!p) return;
    if (m.type === 'error') {
      if (!p.failed) p.reject(revive(m.error));
      p.failed = true;
    } else if (!p.failed) {
      p.out.set(m.positions, 3 * shard.start);
    }
    if (--p.left === 0) {
      this.pending.delete(id);
      if (!p.failed) p.resolve(p.out);
    }
  }

  private failAll(e: Error): void {
    for (const p of this.pending.values()) if (!p.failed) p.reject(e);
    this.pending.clear();
    for (const p of this.serializing.values()) if (!p.failed) p.reject(e);
    this.serializing.clear();
  }

  /** Frees every worker's wasm memory and terminates the workers. Safe to call twice. */
  dispose(): void {
    // Terminating a worker releases its wasm instance with everything in it.
    for (const s of this.shards) s.worker.terminate();
    this.shards = [];
    this.failAll(new SomiglianaError('disposed', 'DeformerPool.deform: the pool was disposed'));
  }

  [Symbol.dispose](): void {
    this.dispose();
  }
}
