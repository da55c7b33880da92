// `GPUDeformer` (somigliana/gpu): the stored rows uploaded once (gpu-upload.ts), each frame's
// coefficients (gpu-source.ts) written and dispatched (gpu-pipeline.ts), the results read back
// (gpu-readback.ts), and the device's loss (gpu-device.ts) turned into `gpu-lost` errors.
import { Cage } from './cage.js';
import type { Method } from './codes.generated.js';
import { CageDeformer, type DeformParams } from './deformer.js';
import { SomiglianaError } from './errors.js';
import { deviceLost, lostError, lostReasonOf, requestGPUDevice } from './gpu-device.js';
import { FramePasses } from './gpu-pipeline.js';
import { Readback, type GPUFrameTime } from './gpu-readback.js';
import { resolveSource, poseFrame, type GPURows, type Source } from './gpu-source.js';
import { BufferSet, planRows, refusal, uploadAdjacency, uploadRows } from './gpu-upload.js';
import type { DeformerPool } from './pool.js';

/** Options of `GPUDeformer.create`. */
export interface GPUDeformerOptions {
  /** The device to use. @default one requested from `navigator.gpu` with the adapter's largest buffer limits (destroyed by `dispose()`) */
  device?: GPUDevice;
  /** The adapter's name when `device` is given (shown by `adapterName`). */
  adapterName?: string;
  /** Destroy the device on `dispose()`. @default true when `create` requested the device, else false */
  destroyDevice?: boolean;
  /**
   * The cage of a `CageDeformer` source: the frames' coefficients are then built from it, and
   * the deformer may be disposed once `create` resolves. Without it the deformer builds them
   * and must outlive this object.
   */
  cage?: Cage;
  /** Triangles of the mesh whose vertices are the points (3D, 3 indices each): the vertex normals of the deformed mesh are computed too. */
  indices?: ArrayLike<number>;
  /** Largest storage buffer for the rows, in bytes (the rows are split across several when they need more). @default the device's `maxStorageBufferBindingSize` and `maxBufferSize` */
  maxBufferBytes?: number;
  /** Request the `timestamp-query` feature (when this call requests the device), for `timeFrame`. @default true */
  timestamps?: boolean;
}

/**
 * Deformed points on the GPU: the stored coordinates of a `CageDeformer` (or given rows) in
 * GPU storage buffers, deformed by a compute pass per frame. Owns GPU buffers (and the device
 * when it requested it): call `dispose()`. Once its device is lost (`lost` resolves), every
 * call but `dispose()` throws or rejects with a `SomiglianaError` `gpu-lost` that gives the
 * reason.
 */
export class GPUDeformer {
  readonly device: GPUDevice;
  /** The adapter's name (e.g. "google swiftshader"). */
  readonly adapterName: string;
  readonly method: Method;
  readonly dim: 2 | 3;
  /** Number of points. */
  readonly count: number;
  /** Stored numbers per point. */
  readonly rowLength: number;
  /** Bytes of the rows on the GPU (f32, padded to whole blocks of 64 points). */
  readonly bytes: number;
  /** Milliseconds the upload of the rows took (to the queue's done). */
  readonly uploadMs: number = 0;
  /** Number of storage buffers the rows were split into. */
  readonly rowBuffers: number;
  /** Resolves with the reason when the device is lost while this object is live (never after
   * `dispose()`, which may destroy the device itself). */
  readonly lost: Promise<string>;
  private source: Source | null;
  private readonly ownsDevice: boolean;
  private readonly buffers: BufferSet;
  private readonly passes: FramePasses;
  private readonly readback: Readback;
  private disposed = false;

  private constructor(device: GPUDevice, name: string, ownsDevice: boolean, source: Source, method: Method, dim: 2 | 3, count: number, rowLength: number, plan: { bytes: number; rowBuffers: number }) {
    this.device = device;
    this.adapterName = name;
    this.ownsDevice = ownsDevice;
    this.source = source;
    this.method = method;
    this.dim = dim;
    this.count = count;
    this.rowLength = rowLength;
    this.bytes = plan.bytes;
    this.rowBuffers = plan.rowBuffers;
    this.buffers = new BufferSet(device);
    this.passes = new FramePasses(device, this.buffers, dim, count, rowLength);
    this.readback = new Readback(device, this.buffers, (c) => (this.disposed ? new SomiglianaError('disposed', `${c}: the GPUDeformer was disposed while reading back`) : null));
    this.lost = new Promise((resolve) => void deviceLost(device).then((why) => !this.disposed && resolve(why)));
  }

  /** Live GPU buffers this object owns (0 after `dispose()`). */
  get liveBuffers(): number {
    return this.buffers.size;
  }

  /** Why the device was lost, or null while it works (and after `dispose()`). */
  get lostReason(): string | null {
    return this.disposed ? null : lostReasonOf(this.device);
  }

  /** The deformed positions on the GPU (`dim` f32 per point; usable as vertex or storage data). */
  get positions(): GPUBuffer {
    this.live('GPUDeformer.positions');
    return this.passes.positions;
  }

  /** The deformed mesh's vertex normals on the GPU (3 f32 per point), with `indices` only. */
  get normals(): GPUBuffer | null {
    this.live('GPUDeformer.normals');
    return this.passes.normals;
  }

  /**
   * Uploads the stored coordinates of `source` to the GPU: a `CageDeformer`, its shards in
   * point order (e.g. `CageDeformer.fromBytes` of each buffer of `DeformerPool.toBytes()`, as
   * `fromPool` does), or rows with their cage. Rejects with a `SomiglianaError`: `gpu-unavailable` (no WebGPU or adapter),
   * `gpu-memory` (naming the bytes and the limit that refuses them), `gpu-lost` (the device
   * was lost), `gpu-error` (the device refused a call), `bad-argument`.
   */
  static async create(source: CageDeformer | readonly CageDeformer[] | GPURows, options: GPUDeformerOptions = {}): Promise<GPUDeformer> {
    const C = 'GPUDeformer.create';
    const { src, method, dim, count, rowLength, parts } = resolveSource(source, options.cage, C);
    if (count < 1) throw new SomiglianaError('bad-argument', `${C}: there are no points`);
    if (options.indices && dim !== 3) throw new SomiglianaError('bad-argument', `${C}: indices (vertex normals) need 3D points`);

    let device = options.device;
    let name = options.adapterName ?? 'device given';
    const owns = options.destroyDevice ?? !device;
    if (!device) ({ device, adapterName: name } = await requestGPUDevice(options.timestamps ?? true));
    void deviceLost(device);
    const limit = Math.min(device.limits.maxStorageBufferBindingSize, device.limits.maxBufferSize);
    const maxBytes = Math.min(limit, options.maxBufferBytes ?? Infinity);
    const plan = planRows(parts, rowLength, maxBytes, device.limits.maxComputeWorkgroupsPerDimension);
    const refuse = (message: string): never => {
      if (owns) device.destroy();
      throw new SomiglianaError('gpu-memory', `${C}: ${message}`);
    };
    const no = refusal(plan, rowLength, count, dim, limit, maxBytes);
    if (no) refuse(no);

    device.pushErrorScope('out-of-memory');
    device.pushErrorScope('validation');
    let g: GPUDeformer | null = null;
    try {
      const t0 = performance.now();
      let failed: unknown = null;
      try {
        g = new GPUDeformer(device, name, owns, src, method, dim, count, rowLength, plan);
        g.passes.bindRows(uploadRows(device, g.buffers, parts, rowLength, plan, C));
        if (options.indices) g.passes.addNormals(g.buffers, uploadAdjacency(g.buffers, options.indices, count, C));
        await device.queue.onSubmittedWorkDone();
      } catch (e) {
        failed = e;
      }
      if (g) (g as { uploadMs: number }).uploadMs = performance.now() - t0;
      // The scopes are popped whatever happened (a shared device keeps no scope of ours).
      const invalid = await device.popErrorScope();
      const oom = await device.popErrorScope();
      if (failed) throw failed;
      // A lost device takes every call silently: the upload above did nothing.
      const why = lostReasonOf(device);
      if (why !== null) throw lostError(C, why);
      if (oom) refuse(`the device could not allocate the ${plan.bytes} bytes of rows (${plan.rowBuffers} buffers of at most ${maxBytes} bytes): ${oom.message}`);
      if (invalid) throw new SomiglianaError('gpu-error', `${C}: ${invalid.message}`);
    } catch (e) {
      if (g) g.dispose();
      else if (owns) device.destroy();
      throw e;
    }
    return g!;
  }

  /**
   * The coordinates of a `DeformerPool` (3D) on the GPU: its shards are read back
   * (`toBytes`), uploaded, and freed here; the pool is left as it was. `cage` is the pool's.
   */
  static async fromPool(pool: DeformerPool, cage: Cage, options: Omit<GPUDeformerOptions, 'cage'> = {}): Promise<GPUDeformer> {
    const bytes = await pool.toBytes();
    const shards: CageDeformer[] = [];
    try {
      for (const b of bytes) shards.push(CageDeformer.fromBytes(cage, b));
      return await GPUDeformer.create(shards, { ...options, cage });
    } finally {
      for (const d of shards) d.dispose();
    }
  }

  /** Throws `disposed` after `dispose()`, `gpu-lost` once the device is lost. */
  private live(component: string): void {
    if (this.disposed) throw new SomiglianaError('disposed', `${component}: this GPUDeformer was disposed`);
    const why = lostReasonOf(this.device);
    if (why !== null) throw lostError(component, why);
  }

  /** Writes the frame's coefficients and encodes its compute pass (not yet submitted). */
  private encode(deformedCage: ArrayLike<number>, params: DeformParams, component: string, timed: boolean): GPUCommandEncoder {
    this.live(component);
    return this.passes.encode(poseFrame(this.source!, this.dim, deformedCage, params, component), timed);
  }

  /** Deforms the points for a deformed cage (flat, rest vertex order) into `positions` (and
   * `normals`) on the GPU, without reading them back. Throws as `CageDeformer.frame` does. */
  update(deformedCage: ArrayLike<number>, params: DeformParams = {}): void {
    this.device.queue.submit([this.encode(deformedCage, params, 'GPUDeformer.update', false).finish()]);
  }

  /** Deforms the points and resolves to their positions (flat, `dim` per point), written into `out` if given. */
  async deform(deformedCage: ArrayLike<number>, params: DeformParams = {}, out?: Float32Array): Promise<Float32Array> {
    const C = 'GPUDeformer.deform';
    const enc = this.encode(deformedCage, params, C, false);
    return this.readback.read(enc, this.passes.positions, this.count * this.dim, out, C);
  }

  /** Reads back the positions of the last frame. */
  async readPositions(out?: Float32Array): Promise<Float32Array> {
    const C = 'GPUDeformer.readPositions';
    this.live(C);
    return this.readback.read(this.device.createCommandEncoder(), this.passes.positions, this.count * this.dim, out, C);
  }

  /** Reads back the vertex normals of the last frame (with `indices` only). */
  async readNormals(out?: Float32Array): Promise<Float32Array> {
    const C = 'GPUDeformer.readNormals';
    this.live(C);
    const normals = this.passes.normals;
    if (!normals) throw new SomiglianaError('bad-argument', `${C}: created without indices, there are no normals`);
    return this.readback.read(this.device.createCommandEncoder(), normals, this.count * 3, out, C);
  }

  /** Deforms the points once and measures the compute pass: with timestamp queries where the
   * device has them, else from submit to the queue's done. */
  async timeFrame(deformedCage: ArrayLike<number>, params: DeformParams = {}): Promise<GPUFrameTime> {
    const C = 'GPUDeformer.timeFrame';
    return this.readback.time(this.encode(deformedCage, params, C, true), this.passes.querySet, C);
  }

  /** Frees every GPU buffer (and the device when `create` requested it). Safe to call twice,
   * and after the device was lost. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    this.buffers.destroyAll();
    this.readback.clear();
    this.passes.destroy();
    this.source = null;
    if (this.ownsDevice) this.device.destroy();
  }

  [Symbol.dispose](): void {
    this.dispose();
  }
}
