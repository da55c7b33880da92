/**
 * Automatic cages: a coarse, closed, outward triangle cage around any triangle mesh (holes,
 * several components and soups included) with about the requested number of faces, every
 * mesh vertex strictly inside, and no self-intersection, computed by the wasm core
 * (occupancy grid, marching tetrahedra, quadric-error simplification under the cage's
 * constraints; after Sacht et al., *Nested Cages*, 2015, and Xian et al., *Automatic
 * generation of coarse bounding cages from dense meshes*, 2012).
 */
import { RawCageJob } from '../pkg/somigliana_core.js';
import { assertReady } from './wasm.js';
import { SomiglianaError } from './errors.js';

const C = 'generateCage';

/** Options of {@link generateCage}. */
export interface GenerateCageOptions {
  /** Target face count, an integer 20 … 5000; the result is within ±20 % of it. @default 200 */
  faces?: number;
  /** Extra distance between mesh and cage, as a fraction of the mesh's bounding-box diagonal, 0 … 0.25. @default 0 */
  offset?: number;
  /** Called between slices with the fraction done (0 … 1, never decreasing) and the stage name. */
  onProgress?: (fraction: number, stage: string) => void;
  /** Aborting rejects with a `CageGenerationError` of code `cancelled`. */
  signal?: AbortSignal;
}

/** A generated cage: flat xyz positions and flat outward triangles (0-based, counter-clockwise seen from outside). */
export interface GeneratedCage {
  positions: Float64Array;
  faces: Uint32Array;
}

/**
 * Why no cage was made. `code`: `bad-length`, `non-finite`, `index-out-of-range` (the
 * message names the triangle and the vertex), `empty-mesh`, `degenerate-mesh`,
 * `invalid-parameter`, `cancelled`, `generation-failed`.
 */
export class CageGenerationError extends SomiglianaError {
  constructor(code: string, message: string) {
    super(code, message);
    this.name = 'CageGenerationError';
  }
}

function translate(e: unknown): Error {
  const msg = e instanceof Error ? e.message : String(e);
  const m = /^\[([a-z-]+)\] ([\s\S]*)$/.exec(msg);
  return m ? new CageGenerationError(m[1], `${C}: ${m[2]}`) : e instanceof Error ? e : new Error(`${C}: ${msg}`);
}

function call<T>(f: () => T): T {
  try {
    return f();
  } catch (e) {
    throw translate(e);
  }
}

function start(positions: ArrayLike<number>, indices: ArrayLike<number>, o: GenerateCageOptions): RawCageJob {
  assertReady(C);
  const faces = o.faces ?? 200;
  const offset = o.offset ?? 0;
  if (!Number.isInteger(faces) || faces < 20 || faces > 5000) {
    throw new CageGenerationError('invalid-parameter', `${C}: option faces = ${faces} is out of range; expected an integer 20 … 5000`);
  }
  if (typeof offset !== 'number' || !Number.isFinite(offset)) {
    throw new CageGenerationError('invalid-parameter', `${C}: option offset = ${offset} is out of range; expected 0 … 0.25`);
  }
  const idx = new Uint32Array(indices.length);
  for (let i = 0; i < indices.length; i++) {
    const v = indices[i];
    if (!Number.isInteger(v) || v < 0 || v > 0xffffffff) {
      throw new CageGenerationError(
        'index-out-of-range',
        `${C}: mesh triangle ${Math.floor(i / 3)} refers to vertex ${v}, which is not a vertex index`,
      );
    }
    idx[i] = v;
  }
  const pos = positions instanceof Float64Array ? positions : Float64Array.from(positions);
  return call(() => new RawCageJob(pos, idx, faces, offset));
}

function finish(job: RawCageJob): GeneratedCage {
  call(() => job.finish());
  return { positions: new Float64Array(job.positions()), faces: new Uint32Array(job.faces()) };
}

/**
 * Generates a cage for the triangle mesh `positions` (flat xyz) / `indices` (flat triangles),
 * in slices that yield to the event loop, reporting progress and honouring `signal`.
 *
 * ```ts
 * await init();
 * const cage = await generateCage(mesh.positions, mesh.indices, { faces: 200 });
 * const deformer = new CageDeformer(Cage.mesh(cage.positions, cage.faces), mesh.positions);
 * ```
 */
export async function generateCage(
  positions: ArrayLike<number>,
  indices: ArrayLike<number>,
  options: GenerateCageOptions = {},
): Promise<GeneratedCage> {
  const cancelled = () => new CageGenerationError('cancelled', `${C}: cage generation cancelled`);
  if (options.signal?.aborted) throw cancelled();
  const job = start(positions, indices, options);
  try {
    for (;;) {
      // Slices of about 20 ms, then a report and a turn of the event loop.
      const t0 = performance.now();
      let done = false;
      while (!done && performance.now() - t0 < 20) done = call(() => job.step(256));
      options.onProgress?.(job.progress, job.stage);
      if (done) return finish(job);
      await yieldTask();
      if (options.signal?.aborted) throw cancelled();
    }
  } finally {
    job.free();
  }
}

/**
 * Lets the event loop run between slices: `setImmediate` in Node, else a message to oneself
 * (browsers clamp nested `setTimeout(0)` to 4 ms).
 */
function yieldTask(): Promise<void> {
  const g = globalThis as { setImmediate?: (f: () => void) => void };
  if (typeof g.setImmediate === 'function') return new Promise((r) => g.setImmediate!(r));
  if (typeof MessageChannel !== 'function') return new Promise((r) => setTimeout(r, 0));
  return new Promise((r) => {
    const ch = new MessageChannel();
    ch.port1.onmessage = () => {
      ch.port1.close();
      r();
    };
    ch.port2.postMessage(0);
  });
}

/** The same as {@link generateCage} in one synchronous call (blocks; for workers, Node and tests). */
export function generateCageSync(
  positions: ArrayLike<number>,
  indices: ArrayLike<number>,
  options: Omit<GenerateCageOptions, 'signal' | 'onProgress'> = {},
): GeneratedCage {
  const job = start(positions, indices, options);
  try {
    while (!call(() => job.step(1 << 20)));
    return finish(job);
  } finally {
    job.free();
  }
}
