// The precompute queue: one `DeformerPool` per deformer for the current model, computed off the
// main thread one at a time, with the progress panel and its cancel button.
import { SomiglianaError } from '../../src/index.ts';
import type { Method } from '../../src/index.ts';
import { DeformerPool } from '../../src/pool.ts';
import type { Model } from './models.ts';
import { ui } from './page.ts';
import { CoordCache, cachedPool } from './coordcache.ts';

/** The store of computed coordinates, shared by every model of the page. */
const coordCache = new CoordCache();

export const METHOD_NAMES: Record<Method, string> = { somigliana: 'Somigliana', green: 'Green', mvc: 'mean value' };

export class Precompute {
  /** Counts the models: a job or a deformation started for an earlier one is dropped. */
  generation = 0;
  /** Wall time of the last finished precompute. */
  ms = 0;
  private pools = new Map<Method, DeformerPool>();
  private jobs = new Map<Method, Promise<DeformerPool>>();
  private queue: Promise<unknown> = Promise.resolve();
  private abort: AbortController | null = null;
  private running = 0;

  /** `changed` runs when a job ends (the page redraws). */
  constructor(private readonly changed: () => void) {
    ui.progressCancel.addEventListener('click', () => this.abort?.abort());
  }

  /** True while a precompute runs. */
  get busy(): boolean {
    return this.running > 0;
  }

  /** The finished pool of `method`, if any. */
  get(method: Method): DeformerPool | undefined {
    return this.pools.get(method);
  }

  /** A new model: cancels the running job and frees every pool. */
  reset(): void {
    this.generation++;
    this.abort?.abort();
    for (const p of this.pools.values()) p.dispose();
    this.pools.clear();
    this.jobs.clear();
  }

  /** The pool of `method` for `model`, computing it (one precompute at a time) if needed. */
  pool(model: Model, method: Method): Promise<DeformerPool> {
    const have = this.pools.get(method);
    if (have) return Promise.resolve(have);
    const job = this.jobs.get(method);
    if (job) return job;
    const gen = this.generation;
    const run = async (): Promise<DeformerPool> => {
      if (gen !== this.generation) throw new SomiglianaError('cancelled', 'the model was replaced');
      const abort = new AbortController();
      this.abort = abort;
      this.running++;
      const t0 = performance.now();
      const n = model.mesh.positions.length / 3;
      const show = (done: number): void => {
        ui.progressBar.value = done / n;
        ui.progressText.textContent = `${METHOD_NAMES[method]} coordinates: ${done.toLocaleString('en')} / ${n.toLocaleString('en')} points`;
      };
      show(0);
      ui.progress.hidden = false;
      try {
        // Through the IndexedDB store (coordcache.ts): a reload reads what was computed.
        const pool = await cachedPool(coordCache, { positions: model.rest, faces: model.cage.faces }, model.mesh.positions, {
          method,
          signal: abort.signal,
          onProgress: (done) => show(done),
        });
        if (gen !== this.generation) {
          pool.dispose();
          throw new SomiglianaError('cancelled', 'the model was replaced');
        }
        this.ms = performance.now() - t0;
        this.pools.set(method, pool);
        return pool;
      } finally {
        this.running--;
        if (this.abort === abort) this.abort = null;
        if (this.running === 0) ui.progress.hidden = true;
        this.jobs.delete(method);
        this.changed();
      }
    };
    const p = this.queue.then(run, run);
    this.jobs.set(method, p);
    this.queue = p.catch(() => undefined);
    return p;
  }
}
