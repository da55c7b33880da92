/**
 * The Web Worker behind `DeformerPool` (pool.ts): one wasm instance, one shard of the points.
 *
 * Protocol (all messages are plain objects; typed arrays are copied or transferred):
 * - `{ type: 'load', wasm }` (optional, before `start`: `DeformerPool.prestart`) instantiates
 *   the wasm core ahead and answers `{ type: 'loaded' }`.
 * - `{ type: 'start', wasm, cagePositions, cageFaces, points, range, method, precision, memoryLimit, chunk }`
 *   loads the wasm core (`wasm`: a compiled `WebAssembly.Module`, bytes or a URL string),
 *   validates the cage and computes the coordinates of points `range` (global indices),
 *   posting `{ type: 'progress', done, total }` between chunks and finally
 *   `{ type: 'ready', bytes, start, count }`. With `stored` (bytes of `CageDeformer.toBytes`)
 *   it reads those instead of computing (`points` and `range` are then unused).
 * - `{ type: 'deform', id, cage, params }` answers `{ type: 'result', id, positions }`
 *   (the shard's deformed points, xyz, its buffer transferred).
 * - `{ type: 'serialize', id }` answers `{ type: 'stored', id, stored }` (the shard's
 *   `CageDeformer.toBytes()`, its buffer transferred).
 * - `{ type: 'dispose' }` frees the wasm objects; the pool then terminates the worker.
 * Any failure answers `{ type: 'error', id?, error: { name, code, message } }`.
 *
 * Memory: the worker owns its `Cage` and `CageDeformer` and frees them on `dispose` (or when the
 * pool terminates it, which frees the whole wasm instance).
 * @module
 */
import { init } from './wasm.js';
import { Cage } from './cage.js';
import { CageDeformer } from './deformer.js';
import type { DeformParams, Method } from './deformer.js';

/** The start message. */
export interface WorkerStart {
  type: 'start';
  wasm: WebAssembly.Module | ArrayBuffer | string;
  cagePositions: Float64Array;
  cageFaces: Uint32Array;
  points: Float64Array;
  range: [number, number];
  method: Method;
  precision?: 'f32' | 'f64';
  memoryLimit?: number;
  chunk?: number;
  /** The shard's stored coordinates, read instead of computed. */
  stored?: Uint8Array;
}

/** A deform request. */
export interface WorkerDeform {
  type: 'deform';
  id: number;
  cage: Float64Array;
  params: DeformParams;
}

export type WorkerRequest =
  | WorkerStart
  | WorkerDeform
  | { type: 'load'; wasm: WebAssembly.Module | ArrayBuffer | string }
  | { type: 'serialize'; id: number }
  | { type: 'dispose' };

/** An error as it crosses the worker boundary. */
export interface WorkerError {
  name: string;
  code?: string;
  message: string;
}

export type WorkerReply =
  | { type: 'loaded' }
  | { type: 'progress'; done: number; total: number }
  | { type: 'ready'; bytes: number; start: number; count: number }
  | { type: 'stored'; id: number; stored: Uint8Array }
  | { type: 'result'; id: number; positions: Float32Array }
  | { type: 'error'; id?: number; error: WorkerError };

interface WorkerScope {
  postMessage(message: WorkerReply, transfer?: Transferable[]): void;
  addEventListener(type: 'message', listener: (ev: MessageEvent<WorkerRequest>) => void): void;
}
const scope = globalThis as unknown as WorkerScope;

let cage: Cage | null = null;
let deformer: CageDeformer | null = null;

function describe(e: unknown): WorkerError {
  if (e instanceof Error) {
    const code = (e as { code?: unknown }).code;
    return { name: e.name, code: typeof code === 'string' ? code : undefined, message: e.message };
  }
  return { name: 'Error', message: String(e) };
}

let loading: Promise<void> | null = null;

/** Instantiates the wasm core once (a `load` and the `start` after it share the one instance). */
function load(wasm: WorkerStart['wasm']): Promise<void> {
  loading ??= init(wasm instanceof ArrayBuffer ? new Uint8Array(wasm) : wasm);
  return loading;
}

async function start(m: WorkerStart): Promise<void> {
  await load(m.wasm);
  cage = Cage.mesh(m.cagePositions, m.cageFaces);
  if (m.stored) {
    deformer = CageDeformer.fromBytes(cage, m.stored);
    scope.postMessage({ type: 'ready', bytes: deformer.bytes, start: deformer.start, count: deformer.count });
    return;
  }
  // Synchronously: the pool cancels by terminating the worker, and nothing else reaches a
  // worker before its `ready`, so yielding between chunks would only cost time.
  deformer = CageDeformer.create(cage, m.points, {
    method: m.method,
    range: m.range,
    precision: m.precision,
    memoryLimit: m.memoryLimit,
    chunk: m.chunk,
    onProgress: (done, total) => scope.postMessage({ type: 'progress', done, total }),
  });
  scope.postMessage({ type: 'ready', bytes: deformer.bytes, start: deformer.start, count: deformer.count });
}

function deform(m: WorkerDeform): void {
  if (!deformer) throw new Error('DeformerPool worker: deform before the coordinates are ready');
  const positions = deformer.deform(m.cage, m.params);
  scope.postMessage({ type: 'result', id: m.id, positions }, [positions.buffer]);
}

scope.addEventListener('message', (ev) => {
  const m = ev.data;
  if (m.type === 'load') {
    load(m.wasm).then(
      () => scope.postMessage({ type: 'loaded' }),
      (e) => scope.postMessage({ type: 'error', error: describe(e) }),
    );
  } else if (m.type === 'start') {
    start(m).catch((e) => scope.postMessage({ type: 'error', error: describe(e) }));
  } else if (m.type === 'deform') {
    try {
      deform(m);
    } catch (e) {
      scope.postMessage({ type: 'error', id: m.id, error: describe(e) });
    }
  } else if (m.type === 'serialize') {
    try {
      if (!deformer) throw new Error('DeformerPool worker: serialize before the coordinates are ready');
      const stored = deformer.toBytes();
      scope.postMessage({ type: 'stored', id: m.id, stored }, [stored.buffer]);
    } catch (e) {
      scope.postMessage({ type: 'error', id: m.id, error: describe(e) });
    }
  } else if (m.type === 'dispose') {
    deformer?.dispose();
    cage?.dispose();
    deformer = null;
    cage = null;
  }
});
