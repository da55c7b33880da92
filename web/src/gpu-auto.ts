// The choice between the GPU and the CPU (somigliana/gpu): `createDeformer` deforms on the GPU
// where WebGPU and an adapter exist, else on the CPU worker pool, and says which and why;
// `withCpuFallback` moves a GPU deformer's work to a CPU deformer once its device is lost.
import { Cage } from './cage.js';
import { CageDeformer, type DeformParams, type PrecomputeOptions } from './deformer.js';
import { SomiglianaError } from './errors.js';
import { requestGPUDevice } from './gpu-device.js';
import { GPUDeformer, type GPUDeformerOptions } from './gpu-deformer.js';
import { DeformerPool, type PoolOptions } from './pool.js';

/** Options of `createDeformer`. */
export interface AutoDeformerOptions extends PoolOptions {
  /** `false` uses the CPU whatever is available. @default true */
  gpu?: boolean;
  /** Passed to `GPUDeformer.create` (`device`, `indices`, …). */
  gpuOptions?: Omit<GPUDeformerOptions, 'cage'>;
  /**
   * Keep the CPU deformer while the GPU deforms, so that a lost GPU device moves the work to
   * it at once (the coordinates then take memory on the CPU too). With `false` it is freed once
   * the GPU has the coordinates, and `deform` rejects with `gpu-lost` after a loss. @default true
   */
  cpuFallback?: boolean;
}

/** A deformer on the GPU or the CPU, whichever `createDeformer` found. */
export interface AutoDeformer {
  /** 'cpu' from the start, or once the GPU's device was lost (with `cpuFallback`). */
  readonly backend: 'gpu' | 'cpu';
  /** "GPU (adapter name)" or "CPU, N workers: why not the GPU" (e.g. "GPU device lost (…)"). */
  readonly reason: string;
  readonly count: number;
  /** The GPU deformer, while `backend` is 'gpu'. */
  readonly gpu: GPUDeformer | null;
  deform(deformedCage: ArrayLike<number>, params?: DeformParams, out?: Float32Array): Promise<Float32Array>;
  dispose(): void;
}

/** What `withCpuFallback` deforms with once the GPU is lost (a `DeformerPool`, a `CageDeformer`). */
export interface CPUDeform {
  deform(deformedCage: ArrayLike<number>, params?: DeformParams, out?: Float32Array): Promise<Float32Array> | Float32Array;
}

/**
 * Deforms with `gpu` while its device works, then with `cpu`: a frame in flight when the device
 * is lost is deformed again by `cpu`, so no frame is dropped. `onLost(reason)` runs once, when
 * the loss is seen (the device's `lost` promise or a frame's `gpu-lost`, whichever comes
 * first). Disposes neither deformer.
 */
export function withCpuFallback(gpu: GPUDeformer, cpu: CPUDeform, onLost?: (reason: string) => void): { deform(deformedCage: ArrayLike<number>, params?: DeformParams, out?: Float32Array): Promise<Float32Array>; readonly lostReason: string | null } {
  let lostReason: string | null = null;
  const lose = (why: string): void => {
    if (lostReason !== null) return;
    lostReason = why;
    onLost?.(why);
  };
  void gpu.lost.then(lose);
  return {
    get lostReason() {
      return lostReason;
    },
    async deform(deformedCage, params, out) {
      if (lostReason === null && gpu.lostReason !== null) lose(gpu.lostReason);
      if (lostReason === null) {
        try {
          return await gpu.deform(deformedCage, params, out);
        } catch (e) {
          if (!(e instanceof SomiglianaError) || e.code !== 'gpu-lost') throw e;
          lose(gpu.lostReason ?? e.message.replace(/^.*?the GPU device was lost \((.*)\)$/, '$1'));
        }
      }
      return cpu.deform(deformedCage, params, out);
    },
  };
}

function precomputeOptions(o: AutoDeformerOptions): PrecomputeOptions {
  return { method: o.method, precision: o.precision, memoryLimit: o.memoryLimit, onProgress: o.onProgress, signal: o.signal, chunk: o.chunk };
}

/** A CPU deformer for `createDeformer`: what it deforms with, its description and its count. */
interface Cpu {
  deformer: CPUDeform;
  /** "CPU, this thread" or "CPU, N workers". */
  label: string;
  count: number;
  dispose(): void;
}

/**
 * A deformer for `points` (flat, `dim` per point) in `cage`: on the GPU when `navigator.gpu`
 * and an adapter exist, else on the CPU; `reason` says which and why. In 3D the coordinates are
 * computed by a `DeformerPool` of workers (off this thread) and, for the GPU, uploaded from it
 * (`GPUDeformer.fromPool`); in 2D by `CageDeformer.compute` on this thread. When the GPU's
 * device is lost later, the CPU deformer takes over (see `cpuFallback`) and `backend` and
 * `reason` say so.
 */
export async function createDeformer(cage: Cage, points: ArrayLike<number>, options: AutoDeformerOptions = {}): Promise<AutoDeformer> {
  let why = '';
  let device: { device: GPUDevice; adapterName: string } | null = null;
  if (options.gpu === false) why = 'the GPU was not requested';
  else if (typeof navigator === 'undefined' || !navigator.gpu) why = 'WebGPU is not available (no navigator.gpu)';
  else if (!options.gpuOptions?.device) {
    try {
      device = await requestGPUDevice(options.gpuOptions?.timestamps ?? true);
    } catch (e) {
      why = e instanceof Error ? e.message.replace(/^requestGPUDevice: /, '') : String(e);
    }
  }
  const gpuOptions = { ...options.gpuOptions, ...(device ?? {}), destroyDevice: device !== null || options.gpuOptions?.destroyDevice };
  let cpu: Cpu | null = null;
  try {
    if (cage.dim === 2) {
      const d = await CageDeformer.compute(cage, points, precomputeOptions(options));
      cpu = { deformer: d, label: 'CPU, this thread', count: d.count, dispose: () => d.dispose() };
    } else {
      const pool = await DeformerPool.create(cage, points, options);
      cpu = { deformer: pool, label: `CPU, ${pool.workers} worker${pool.workers === 1 ? '' : 's'}`, count: pool.count, dispose: () => pool.dispose() };
    }
    let g: GPUDeformer | null = null;
    if (!why) {
      try {
        g = cpu.deformer instanceof CageDeformer ? await GPUDeformer.create(cpu.deformer, { ...gpuOptions, cage }) : await GPUDeformer.fromPool(cpu.deformer as DeformerPool, cage, gpuOptions);
      } catch (e) {
        // A refusal by the device (memory, errors, loss) becomes the reason of the CPU path.
        if (!(e instanceof SomiglianaError) || !['gpu-memory', 'gpu-error', 'gpu-lost'].includes(e.code)) throw e;
        why = e.message.replace(/^GPUDeformer\.create: /, '');
      }
    }
    return g ? onGpu(g, cpu, options.cpuFallback ?? true) : onCpu(cpu, why);
  } catch (e) {
    cpu?.dispose();
    if (device && !why) device.device.destroy();
    throw e;
  }
}

function onCpu(cpu: Cpu, why: string): AutoDeformer {
  return {
    backend: 'cpu',
    reason: `${cpu.label}: ${why}`,
    count: cpu.count,
    gpu: null,
    deform: async (c, p, out) => cpu.deformer.deform(c, p, out),
    dispose: () => cpu.dispose(),
  };
}

/** On the GPU, with the CPU deformer kept for a lost device (`keep`) or freed now. */
function onGpu(g: GPUDeformer, cpu: Cpu, keep: boolean): AutoDeformer {
  if (!keep) {
    cpu.dispose();
    return { backend: 'gpu', reason: `GPU (${g.adapterName})`, count: g.count, gpu: g, deform: (c, p, out) => g.deform(c, p, out), dispose: () => g.dispose() };
  }
  let lost: string | null = null;
  const both = withCpuFallback(g, cpu.deformer, (why) => (lost = why));
  return {
    get backend() {
      return lost === null ? 'gpu' : 'cpu';
    },
    get reason() {
      return lost === null ? `GPU (${g.adapterName})` : `${cpu.label}: GPU device lost (${lost})`;
    },
    count: g.count,
    get gpu() {
      return lost === null ? g : null;
    },
    deform: (c, p, out) => both.deform(c, p, out),
    dispose: () => {
      g.dispose();
      cpu.dispose();
    },
  };
}
