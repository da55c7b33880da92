// The page scripts/bench-browser.mjs drives: nothing is drawn; `window.__bench` loads a case
// (OBJ files the script serves under /bench-data/) and times the precompute in the page's own
// thread and in a `DeformerPool` of any number of workers, with the library a user would load.
import { Cage, CageDeformer, compileWasm, init, objTriangles, parseObj } from '../../src/index.ts';
import type { Method } from '../../src/index.ts';
import { DeformerPool } from '../../src/pool.ts';
import type { WorkerReply, WorkerRequest } from '../../src/worker.ts';

interface Case {
  cage: Cage;
  cagePositions: Float64Array;
  cageFaces: Uint32Array;
  points: Float64Array;
}

const cases = new Map<string, Case>();

async function text(url: string): Promise<string> {
  const res = await fetch(url);
  if (!res.ok) throw new Error(`bench page: ${url}: HTTP ${res.status}`);
  return res.text();
}

const bench = {
  /** Loads a case: the mesh's vertices strictly inside the cage are its points (as in scripts/bench.mjs). */
  async load(id: string, meshUrl: string, cageUrl: string): Promise<{ points: number; vertices: number; faces: number }> {
    await init();
    const mesh = parseObj(await text(meshUrl), meshUrl);
    const cageObj = parseObj(await text(cageUrl), cageUrl);
    const cagePositions = Float64Array.from(cageObj.positions);
    const cageFaces = Uint32Array.from(objTriangles(cageObj));
    const cage = Cage.mesh(cagePositions, cageFaces);
    const inside = cage.inside(mesh.positions);
    const keep: number[] = [];
    for (let i = 0; i < inside.length; i++) if (inside[i]) keep.push(mesh.positions[3 * i], mesh.positions[3 * i + 1], mesh.positions[3 * i + 2]);
    cases.get(id)?.cage.dispose();
    cases.set(id, { cage, cagePositions, cageFaces, points: Float64Array.from(keep) });
    return { points: keep.length / 3, vertices: cage.vertexCount, faces: cage.faceCount };
  },

  /** The points of a case (so that Node computes exactly the same ones). */
  points(id: string): number[] {
    return Array.from(get(id).points);
  },

  /** Keeps the first `n` points of a case (--quick). */
  truncate(id: string, n: number): void {
    const c = get(id);
    c.points = c.points.slice(0, 3 * n);
  },

  /** Precompute in this page's thread (`CageDeformer.create`, the same call as Node's). */
  main(id: string, method: Method = 'somigliana'): { ms: number; bytes: number } {
    const c = get(id);
    const t0 = performance.now();
    const d = CageDeformer.create(c.cage, c.points, { method });
    const ms = performance.now() - t0;
    const bytes = d.bytes;
    d.dispose();
    return { ms, bytes };
  },

  /**
   * Precompute in a pool of `workers` workers, from the call to the resolved pool (worker start,
   * instantiation, compute, messages; with `prestart`, workers started before the clock starts).
   * `firstProgressMs`: when the first progress message came.
   */
  async pool(id: string, workers: number, options: { method?: Method; chunk?: number; prestart?: boolean } = {}): Promise<{ ms: number; bytes: number; workers: number; firstProgressMs: number }> {
    const c = get(id);
    let first = -1;
    // As a page that starts its workers ahead (DeformerPool.prestart, e.g. the editor at load).
    if (options.prestart) await DeformerPool.prestart(workers);
    const t0 = performance.now();
    const pool = await DeformerPool.create({ positions: c.cagePositions, faces: c.cageFaces }, c.points, {
      method: options.method ?? 'somigliana',
      workers,
      chunk: options.chunk,
      onProgress: () => {
        if (first < 0) first = performance.now() - t0;
      },
    });
    const ms = performance.now() - t0;
    const out = { ms, bytes: pool.bytes, workers: pool.workers, firstProgressMs: first };
    pool.dispose();
    return out;
  },

  /**
   * The start-up of `workers` of the pool's workers at once, without points: from `new Worker`
   * to their `ready` (module load, wasm instantiation from the compiled module, the cage), ms each.
   */
  async startup(id: string, workers: number): Promise<number[]> {
    const c = get(id);
    const wasm = await compileWasm();
    const t0 = performance.now();
    return Promise.all(
      Array.from({ length: workers }, () => {
        const w = new Worker(new URL('../../src/worker.ts', import.meta.url), { type: 'module' });
        return new Promise<number>((resolve, reject) => {
          w.onmessage = (ev: MessageEvent<WorkerReply>) => {
            if (ev.data.type === 'ready') resolve(performance.now() - t0);
            else if (ev.data.type === 'error') reject(new Error(ev.data.error.message));
            if (ev.data.type !== 'progress') w.terminate();
          };
          const msg: WorkerRequest = { type: 'start', wasm, cagePositions: c.cagePositions, cageFaces: c.cageFaces, points: new Float64Array(0), range: [0, 0], method: 'somigliana' };
          w.postMessage(msg);
        });
      }),
    );
  },
};

function get(id: string): Case {
  const c = cases.get(id);
  if (!c) throw new Error(`bench page: case '${id}' is not loaded`);
  return c;
}

declare global {
  interface Window {
    __bench?: typeof bench;
  }
}
window.__bench = bench;
document.getElementById('status')!.textContent = 'ready';
