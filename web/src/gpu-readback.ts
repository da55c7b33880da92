// Reading results back from the GPU deformer (somigliana/gpu): a GPU buffer copied into a
// staging buffer (kept for the next frame), mapped and copied into a Float32Array; and the time
// of one compute pass, from timestamp queries where the device has them, else from submit to
// the queue's done. A read that fails because the device was lost rejects with `gpu-lost`.
import { MAP_MODE_READ, USAGE, lossOf } from './gpu-device.js';
import { SomiglianaError } from './errors.js';
import type { BufferSet } from './gpu-upload.js';

/** What one frame took on the GPU (`GPUDeformer.timeFrame`). */
export interface GPUFrameTime {
  /** Milliseconds of the compute pass. */
  gpuMs: number;
  /** How it was measured: GPU timestamps around the pass, or from submit to the queue's done. */
  timer: 'timestamp-query' | 'submit-to-done';
}

export class Readback {
  private staging: GPUBuffer[] = [];

  /** `gone(component)` is the error to give once the owner was disposed, else null. */
  constructor(
    private readonly device: GPUDevice,
    private readonly buffers: BufferSet,
    private readonly gone: (component: string) => SomiglianaError | null,
  ) {}

  /** Submits `enc` with a copy of the first `floats` numbers of `src`, and resolves to them
   * (in `out` when given). */
  async read(enc: GPUCommandEncoder, src: GPUBuffer, floats: number, out: Float32Array | undefined, component: string): Promise<Float32Array> {
    if (out && out.length !== floats) throw new SomiglianaError('bad-argument', `${component}: out has ${out.length} numbers, expected ${floats}`);
    const bytes = floats * 4;
    const i = this.staging.findIndex((b) => b.size >= bytes);
    const stage = i >= 0 ? this.staging.splice(i, 1)[0] : this.buffers.make(bytes, USAGE.MAP_READ | USAGE.COPY_DST, 'read back');
    enc.copyBufferToBuffer(src, 0, stage, 0, bytes);
    this.device.queue.submit([enc.finish()]);
    try {
      await stage.mapAsync(MAP_MODE_READ, 0, bytes);
    } catch (e) {
      this.buffers.destroy(stage);
      throw this.gone(component) ?? (await lossOf(this.device, component)) ?? e;
    }
    const result = out ?? new Float32Array(floats);
    result.set(new Float32Array(stage.getMappedRange(0, bytes)));
    stage.unmap();
    if (this.gone(component)) this.buffers.destroy(stage);
    else this.staging.push(stage);
    return result;
  }

  /** Submits `enc` (one timed pass) and measures it: between the timestamps of `querySet`, or
   * from submit to the queue's done without one. */
  async time(enc: GPUCommandEncoder, querySet: GPUQuerySet | null, component: string): Promise<GPUFrameTime> {
    const q = this.device.queue;
    if (!querySet) {
      const t0 = performance.now();
      q.submit([enc.finish()]);
      await q.onSubmittedWorkDone();
      const gpuMs = performance.now() - t0;
      const lost = await lossOf(this.device, component);
      if (lost) throw lost;
      return { gpuMs, timer: 'submit-to-done' };
    }
    const resolve = this.buffers.make(16, USAGE.QUERY_RESOLVE | USAGE.COPY_SRC, 'timestamps');
    const read = this.buffers.make(16, USAGE.MAP_READ | USAGE.COPY_DST, 'timestamps read back');
    try {
      enc.resolveQuerySet(querySet, 0, 2, resolve, 0);
      enc.copyBufferToBuffer(resolve, 0, read, 0, 16);
      q.submit([enc.finish()]);
      try {
        await read.mapAsync(MAP_MODE_READ);
      } catch (e) {
        throw this.gone(component) ?? (await lossOf(this.device, component)) ?? e;
      }
      const [t0, t1] = new BigUint64Array(read.getMappedRange());
      read.unmap();
      return { gpuMs: Number(t1 - t0) / 1e6, timer: 'timestamp-query' };
    } finally {
      this.buffers.destroy(resolve);
      this.buffers.destroy(read);
    }
  }

  /** Forgets the staging buffers (their `BufferSet` frees them). */
  clear(): void {
    this.staging = [];
  }
}
