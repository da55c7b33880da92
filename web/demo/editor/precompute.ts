// The precompute queue: one `DeformerPool` per deformer for the current model, computed off the
// main thread one at a time, with the progress panel and its cancel button.
import { SomiglianaError } from '../../src/index.ts';
import type { Method } from '../../src/index.ts';
import { DeformerPool } from '../../src/pool.ts';
import { GPUDeformer, requestGPUDevice, withCpuFallback } from '../../src/gpu.ts';
import type { DeformParams } from '../../src/index.ts';
import type { Model } from './models.ts';
import { ui } from './page.ts';
import { CoordCache, cachedPool } from './coordcache.ts';

/** The store of computed coordinates, shared by every model of the page. */
const coordCache = new CoordCache();

export const METHOD_NAMES: Record<Method, string> = { somigliana: 'Somigliana', green: 'Green', mvc: 'mean value' };

/** Resolves after two animation frames (the one asked for drawn), or after 200 ms in a hidden page. */
function nextFrames(): Promise<void> {
  return new Promise((resolve) => {
    const timer = setTimeout(resolve, 200);
    requestAnimationFrame(() =>
      requestAnimationFrame(() => {
        clearTimeout(timer);
        resolve();
      }),
    );
  });
}

export class Precompute {
  /** Counts the models: a job or a deformation started for an earlier one is dropped. */
  generation = 0;
  /** Wall time of the last finished precompute. */
  ms = 0;
  /** Wall time of each deformer's precompute, for the status line. */
  readonly times = new Map<Method, number>();
  /** The precompute in progress (points done of `n`), for the status line. */
  current: { method: Method; done: number; n: number } | null = null;
  private pools = new Map<Method, DeformerPool>();
  /** Each pool's coordinates on the GPU (somigliana/gpu), when WebGPU has an adapter. */
  private gpus = new Map<Method, GPUDeformer>();
  /** What deforms each GPU'd method: its GPU deformer, then its pool once the device is lost. */
  private onGpu = new Map<Method, { deform(cage: ArrayLike<number>, params: DeformParams): Promise<Float32Array> }>();
  private device: Promise<{ device: GPUDevice; adapterName: string } | string> | null = null;
  /** Where the deformations run, for the status line: "GPU (adapter)" or "CPU, N workers: reason". */
  backend = '';
  private jobs = new Map<Method, Promise<DeformerPool>>();
  private queue: Promise<unknown> = Promise.resolve();
  private abort: AbortController | null = null;
  private running = 0;

  /** `changed` runs when a job ends (the page redraws). */
  constructor(private readonly changed: () => void) {
    ui.progressCancel.addEventListener('click', () => this.abort?.abort());
    this.prestart();
  }

  /** Workers started ahead, so that the next precompute computes from its first millisecond. */
  private prestart(): void {
    DeformerPool.prestart().catch(() => undefined);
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
    for (const g of this.gpus.values()) g.dispose();
    this.gpus.clear();
    this.onGpu.clear();
    this.times.clear();
    this.jobs.clear();
  }

  /** What deforms for `method`: its GPU deformer when there is one, else its pool. */
  deformer(method: Method, pool: DeformerPool): { deform(cage: ArrayLike<number>, params: DeformParams): Promise<Float32Array> } {
    return this.onGpu.get(method) ?? pool;
  }

  /** Uploads a finished pool's coordinates to the GPU where WebGPU has an adapter (one device
   * for the page); else says why the CPU deforms. */
  private async toGpu(model: Model, method: Method, pool: DeformerPool, gen: number): Promise<void> {
    const cpu = (why: string): string => (this.backend = `CPU, ${pool.workers} worker${pool.workers === 1 ? '' : 's'}: ${why}`);
    if (!navigator.gpu) return void cpu('WebGPU is not available (no navigator.gpu)');
    this.device ??= requestGPUDevice().catch((e: Error) => e.message.replace(/^requestGPUDevice: /, ''));
    const dev = await this.device;
    if (typeof dev === 'string') return void cpu(dev);
    try {
      const g = await GPUDeformer.fromPool(pool, model.cage, { ...dev, destroyDevice: false });
      if (gen !== this.generation || this.pools.get(method) !== pool) return g.dispose();
      this.gpus.set(method, g);
      // A lost device: the pool deforms (the frame in flight too), the status line says why,
      // and the next model asks for a new device.
      const lost = (why: string): void => {
        if (this.gpus.get(method) !== g) return;
        cpu(`GPU device lost (${why})`);
        this.device = null;
        this.changed();
      };
      this.onGpu.set(method, withCpuFallback(g, pool, lost));
      this.backend = `GPU (${g.adapterName})`;
    } catch (e) {
      cpu((e as Error).message);
    }
    this.changed();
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
      const n = model.mesh.positions.length / 3;
      // Light while the workers compute: a progress message updates the bar (at most every
      // 200 ms: each update is a frame of the page, composited on the workers' cores) and the
      // status line's figure, and asks for no frame; the scene is drawn again when the job ends
      // (`changed` in the finally below).
      let shownAt = -Infinity;
      const show = (done: number): void => {
        this.current = { method, done, n };
        const now = performance.now();
        if (now - shownAt < 200 && done < n) return;
        shownAt = now;
        ui.progressBar.value = done / n;
        ui.progressText.textContent = `${METHOD_NAMES[method]} coordinates: ${done.toLocaleString('en')} / ${n.toLocaleString('en')} points`;
      };
      show(0);
      this.changed();
      ui.progress.hidden = false;
      try {
        // The frame that shows a new model (its first draw uploads and compiles: in software
        // WebGL a long task) is drawn before the workers take the cores, not while they compute.
        await nextFrames();
        const t0 = performance.now();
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
        this.times.set(method, this.ms);
        this.pools.set(method, pool);
        void this.toGpu(model, method, pool, gen);
        return pool;
      } finally {
        this.running--;
        this.current = null;
        if (this.abort === abort) this.abort = null;
        if (this.running === 0) ui.progress.hidden = true;
        this.jobs.delete(method);
        this.changed();
        this.prestart();
      }
    };
    const p = this.queue.then(run, run);
    this.jobs.set(method, p);
    this.queue = p.catch(() => undefined);
    return p;
  }
}
