/**
 * Step 7 of the deformation on the GPU with WebGPU (docs/math.md#step-7-per-point): the stored
 * coordinates are uploaded once to storage buffers, and every frame uploads only the pose's
 * coefficients (a few kB) and runs a compute pass that writes the deformed positions (and the
 * vertex normals of the deformed mesh) into GPU buffers. Every method and mode of the CPU
 * deformer: Somigliana at blend 0 and blend > 0 (the per-point `M(x)` and its solve on the GPU),
 * every bulging mode and both rotation modes, Green and MVC, in 2D and 3D. The GPU computes in
 * f32.
 *
 * ```ts
 * await init();
 * using d = CageDeformer.create(cage, points);
 * const gpu = await GPUDeformer.create(d, { cage });
 * const moved = await gpu.deform(deformedCage, { blend: 0.5 });
 * ```
 *
 * `createDeformer` picks the GPU when WebGPU and an adapter exist, else the CPU worker pool,
 * and says which and why.
 * @module somigliana/gpu
 */
import { RawCoordinates, gpuFrame, type RawGpuFrame } from '../pkg/somigliana_core.js';
import { Cage } from './cage.js';
import { BULGING_CODE, METHOD_CODE, ROTATIONS_CODE, type Method } from './codes.generated.js';
import { CageDeformer, DEFAULT_PARAMS, type DeformParams, type PrecomputeOptions } from './deformer.js';
import { SomiglianaError, guard } from './errors.js';
import { DeformerPool, type PoolOptions } from './pool.js';
import { BLOCK, CHUNK_BYTES, FRAME_BYTES, NORMALS_SHADER, deformShader } from './gpu-shaders.js';

export type { DeformParams, Method };

// The WebGPU flag values (fixed by the WebGPU specification), so that this module also loads
// where the globals GPUBufferUsage and GPUMapMode are missing.
const USAGE = { MAP_READ: 0x1, COPY_SRC: 0x4, COPY_DST: 0x8, VERTEX: 0x20, UNIFORM: 0x40, STORAGE: 0x80, QUERY_RESOLVE: 0x200 } as const;
const MAP_MODE_READ = 0x1;

/** Stored rows given directly (for example rows computed elsewhere): logical order (the order
 * of `CageDeformer.row`), row after row, `count × rowLength` numbers. */
export interface GPURows {
  /** The cage the rows were computed for (it builds each frame's coefficients). */
  cage: Cage;
  /** @default 'somigliana' */
  method?: Method;
  /** Points. */
  count: number;
  /** `count × rowLength` numbers, point after point, each row in logical order. */
  rows: ArrayLike<number>;
}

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

/** What one frame took on the GPU (`GPUDeformer.timeFrame`). */
export interface GPUFrameTime {
  /** Milliseconds of the compute pass. */
  gpuMs: number;
  /** How it was measured: GPU timestamps around the pass, or from submit to the queue's done. */
  timer: 'timestamp-query' | 'submit-to-done';
}

/** A contiguous range of the points and where its rows come from. */
interface Part {
  /** Index of the first point. */
  first: number;
  count: number;
  /** A shard's wasm coordinates, or rows in logical order (point `first` at 0). */
  rows: RawCoordinates | ArrayLike<number>;
}

interface Chunk {
  rows: GPUBuffer;
  uniform: GPUBuffer;
  bind: GPUBindGroup;
  blocks: number;
}

/** The adapter's name: its description, else vendor, architecture and device. */
export function adapterName(adapter: GPUAdapter): string {
  const info = adapter.info;
  if (!info) return 'unknown adapter';
  return info.description || [info.vendor, info.architecture, info.device].filter(Boolean).join(' ') || 'unknown adapter';
}

/** Requests a WebGPU device with the adapter's largest buffer limits; rejects with a
 * `SomiglianaError` `gpu-unavailable` saying why when there is none. */
export async function requestGPUDevice(timestamps = true): Promise<{ device: GPUDevice; adapterName: string }> {
  const C = 'requestGPUDevice';
  const gpu = typeof navigator === 'undefined' ? undefined : navigator.gpu;
  if (!gpu) throw new SomiglianaError('gpu-unavailable', `${C}: WebGPU is not available here (no navigator.gpu)`);
  const adapter = await gpu.requestAdapter();
  if (!adapter) throw new SomiglianaError('gpu-unavailable', `${C}: navigator.gpu gave no adapter`);
  const features: GPUFeatureName[] = timestamps && adapter.features.has('timestamp-query') ? ['timestamp-query'] : [];
  const device = await adapter.requestDevice({
    requiredFeatures: features,
    requiredLimits: {
      maxStorageBufferBindingSize: adapter.limits.maxStorageBufferBindingSize,
      maxBufferSize: adapter.limits.maxBufferSize,
    },
  });
  return { device, adapterName: adapterName(adapter) };
}

type Source = { kind: 'coords'; raw: RawCoordinates } | { kind: 'cage'; cage: Cage; method: number };

/** The wasm coordinates inside a `CageDeformer` (a private field of its class). */
function rawOf(d: CageDeformer, component: string): RawCoordinates {
  const raw = (d as unknown as { raw: RawCoordinates | null }).raw;
  if (!raw) throw new SomiglianaError('disposed', `${component}: the CageDeformer was disposed`);
  return raw;
}

function methodCode(m: Method | undefined, component: string): number {
  const name = m ?? 'somigliana';
  if (!Object.hasOwn(METHOD_CODE, name)) throw new SomiglianaError('bad-argument', `${component}: unknown method '${m}'; expected somigliana, green or mvc`);
  return METHOD_CODE[name];
}

const METHOD_NAME = Object.fromEntries(Object.entries(METHOD_CODE).map(([k, v]) => [v, k])) as Record<number, Method>;

/** Rows (and bytes) that a cage's layout stores per point: the wasm's estimate for one point. */
function rowLengthOf(cage: Cage, method: number, component: string): number {
  return guard(component, () => cage.live(component).estimateBytes(method, 1, 4)) / 4;
}

/**
 * Deformed points on the GPU: the stored coordinates of a `CageDeformer` (or given rows) in
 * GPU storage buffers, deformed by a compute pass per frame. Owns GPU buffers (and the device
 * when it requested it): call `dispose()`.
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
  readonly uploadMs: number;
  /** Number of storage buffers the rows were split into. */
  readonly rowBuffers: number;
  private source: Source | null;
  private readonly ownsDevice: boolean;
  private readonly buffers = new Set<GPUBuffer>();
  private readonly staging: GPUBuffer[] = [];
  private chunks: Chunk[] = [];
  private frameBuffer!: GPUBuffer;
  private coefBuffer!: GPUBuffer;
  private positionBuffer!: GPUBuffer;
  private normalBuffer: GPUBuffer | null = null;
  private deformPipeline!: GPUComputePipeline;
  private normalsPipeline: GPUComputePipeline | null = null;
  private normalsBind: GPUBindGroup | null = null;
  private querySet: GPUQuerySet | null = null;
  private disposed = false;
  private readonly perChunk: number;

  private constructor(device: GPUDevice, name: string, ownsDevice: boolean, source: Source, method: Method, dim: 2 | 3, parts: Part[], rowLength: number, maxBytes: number) {
    this.device = device;
    this.adapterName = name;
    this.ownsDevice = ownsDevice;
    this.source = source;
    this.method = method;
    this.dim = dim;
    this.count = parts.reduce((n, p) => n + p.count, 0);
    this.rowLength = rowLength;
    const blockBytes = BLOCK * rowLength * 4;
    this.perChunk = Math.min(Math.floor(maxBytes / blockBytes), device.limits.maxComputeWorkgroupsPerDimension);
    const blocks = parts.map((p) => Math.ceil(p.count / BLOCK));
    this.bytes = blocks.reduce((n, b) => n + b * blockBytes, 0);
    this.rowBuffers = blocks.reduce((n, b) => n + Math.ceil(b / this.perChunk), 0);
    this.uploadMs = 0;
  }

  /** Live GPU buffers this object owns (0 after `dispose()`). */
  get liveBuffers(): number {
    return this.buffers.size;
  }

  /** The deformed positions on the GPU (`dim` f32 per point; usable as vertex or storage data). */
  get positions(): GPUBuffer {
    this.live('GPUDeformer.positions');
    return this.positionBuffer;
  }

  /** The deformed mesh's vertex normals on the GPU (3 f32 per point), with `indices` only. */
  get normals(): GPUBuffer | null {
    this.live('GPUDeformer.normals');
    return this.normalBuffer;
  }

  /**
   * Uploads the stored coordinates of `source` to the GPU: a `CageDeformer`, its shards in
   * point order (e.g. `CageDeformer.fromBytes` of each buffer of `DeformerPool.toBytes()`, as
   * `fromPool` does), or rows with their cage. Rejects with a `SomiglianaError`: `gpu-unavailable` (no WebGPU or adapter),
   * `gpu-memory` (naming the bytes and the limit that refuses them), `bad-argument`.
   */
  static async create(source: CageDeformer | readonly CageDeformer[] | GPURows, options: GPUDeformerOptions = {}): Promise<GPUDeformer> {
    const C = 'GPUDeformer.create';
    let src: Source;
    let method: Method;
    let dim: 2 | 3;
    let count: number;
    let rowLength: number;
    let parts: Part[];
    if (!isRows(source)) {
      const shards: readonly CageDeformer[] = source instanceof CageDeformer ? [source] : source;
      if (shards.length === 0 || !shards.every((d) => d instanceof CageDeformer)) throw new SomiglianaError('bad-argument', `${C}: give a CageDeformer or a non-empty array of them (shards in point order)`);
      const first = shards[0];
      const raws = shards.map((d) => rawOf(d, C));
      method = first.method;
      dim = first.dim;
      rowLength = raws[0].rowLength;
      parts = [];
      let at = raws[0].start;
      for (const [k, d] of shards.entries()) {
        const r = raws[k];
        if (d.method !== method || d.dim !== dim || r.rowLength !== rowLength || r.start !== at) {
          throw new SomiglianaError('bad-argument', `${C}: shard ${k} (points ${r.start}…${r.start + r.count - 1}, ${d.method}) does not continue shard ${k - 1} (up to point ${at - 1}, ${method}) of the same cage`);
        }
        parts.push({ first: r.start - raws[0].start, count: r.count, rows: r });
        at += r.count;
      }
      count = at - raws[0].start;
      if (options.cage) {
        const cage = options.cage;
        if (cage.dim !== dim || cage.vertexCount !== first.cageVertices) {
          throw new SomiglianaError('bad-argument', `${C}: options.cage (${cage.dim}D, ${cage.vertexCount} vertices) is not the deformer's cage (${dim}D, ${first.cageVertices} vertices)`);
        }
        src = { kind: 'cage', cage, method: raws[0].methodCode };
      } else {
        src = { kind: 'coords', raw: raws[0] };
      }
    } else {
      const code = methodCode(source.method, C);
      method = METHOD_NAME[code];
      dim = source.cage.dim;
      count = source.count;
      rowLength = rowLengthOf(source.cage, code, C);
      if (!Number.isInteger(count) || count < 1) throw new SomiglianaError('bad-argument', `${C}: count must be a whole number ≥ 1, not ${count}`);
      if (source.rows.length !== count * rowLength) {
        throw new SomiglianaError('bad-argument', `${C}: rows has ${source.rows.length} numbers; ${count} points × ${rowLength} (${method}, this cage) need ${count * rowLength}`);
      }
      src = { kind: 'cage', cage: source.cage, method: code };
      parts = [{ first: 0, count, rows: source.rows }];
    }
    if (count < 1) throw new SomiglianaError('bad-argument', `${C}: there are no points`);
    if (options.indices && dim !== 3) throw new SomiglianaError('bad-argument', `${C}: indices (vertex normals) need 3D points`);

    let device = options.device;
    let name = options.adapterName ?? 'device given';
    const owns = options.destroyDevice ?? !device;
    if (!device) ({ device, adapterName: name } = await requestGPUDevice(options.timestamps ?? true));
    const limit = Math.min(device.limits.maxStorageBufferBindingSize, device.limits.maxBufferSize);
    const maxBytes = Math.min(limit, options.maxBufferBytes ?? Infinity);
    const blockBytes = BLOCK * rowLength * 4;
    const refuse = (message: string): never => {
      if (owns) device.destroy();
      throw new SomiglianaError('gpu-memory', `${C}: ${message}`);
    };
    if (blockBytes > maxBytes) {
      refuse(`one block of ${BLOCK} rows takes ${blockBytes} bytes (${rowLength} numbers per point), more than the ${maxBytes}-byte storage buffer limit`);
    }
    const outBytes = count * dim * 4;
    if (outBytes > limit) refuse(`the ${count} deformed points take ${outBytes} bytes, more than the ${limit}-byte storage buffer limit`);

    const g = new GPUDeformer(device, name, owns, src, method, dim, parts, rowLength, maxBytes);
    try {
      device.pushErrorScope('out-of-memory');
      device.pushErrorScope('validation');
      const t0 = performance.now();
      let failed: unknown = null;
      try {
        g.build(parts, options.indices);
        await device.queue.onSubmittedWorkDone();
      } catch (e) {
        failed = e;
      }
      (g as { uploadMs: number }).uploadMs = performance.now() - t0;
      // The scopes are popped whatever happened (a shared device keeps no scope of ours).
      const invalid = await device.popErrorScope();
      const oom = await device.popErrorScope();
      if (failed) throw failed;
      if (oom) refuse(`the device could not allocate the ${g.bytes} bytes of rows (${g.rowBuffers} buffers of at most ${maxBytes} bytes): ${oom.message}`);
      if (invalid) throw new SomiglianaError('gpu-error', `${C}: ${invalid.message}`);
    } catch (e) {
      g.dispose();
      throw e;
    }
    return g;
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

  private buffer(size: number, usage: number, label: string): GPUBuffer {
    const b = this.device.createBuffer({ size: Math.max(16, Math.ceil(size / 4) * 4), usage, label });
    this.buffers.add(b);
    return b;
  }

  private build(parts: Part[], indices: ArrayLike<number> | undefined): void {
    const dev = this.device;
    const S = USAGE.STORAGE;
    const D = USAGE.COPY_DST;
    const n = this.rowLength;
    // The widest coefficients: point rotations, d + (1 or 3) + d³ per stored number.
    const width = this.dim === 3 ? 33 : 11;
    this.frameBuffer = this.buffer(FRAME_BYTES, USAGE.UNIFORM | D, 'frame');
    this.coefBuffer = this.buffer(n * width * 4, S | D, 'coefficients');
    this.positionBuffer = this.buffer(this.count * this.dim * 4, S | D | USAGE.COPY_SRC | USAGE.VERTEX, 'positions');
    const module = dev.createShaderModule({ code: deformShader(this.dim), label: `deform${this.dim}` });
    this.deformPipeline = dev.createComputePipeline({ layout: 'auto', compute: { module, entryPoint: 'deform' }, label: 'deform' });
    const layout = this.deformPipeline.getBindGroupLayout(0);
    // Uploads in batches of whole blocks, at most 16 MiB at a time.
    const batchBlocks = Math.max(1, Math.floor((16 << 20) / (BLOCK * n * 4)));
    for (const part of parts) {
      const blocks = Math.ceil(part.count / BLOCK);
      for (let b0 = 0; b0 < blocks; b0 += this.perChunk) {
        const nb = Math.min(this.perChunk, blocks - b0);
        const rowsBuf = this.buffer(nb * BLOCK * n * 4, S | D, `rows ${this.chunks.length}`);
        for (let b = 0; b < nb; b += batchBlocks) {
          const k = Math.min(batchBlocks, nb - b);
          const first = (b0 + b) * BLOCK;
          const pts = Math.min(k * BLOCK, part.count - first);
          const data = new Float32Array(k * BLOCK * n);
          const rows = part.rows;
          if (rows instanceof RawCoordinates) guard('GPUDeformer.create', () => rows.gpuRows(first, pts, data));
          else blockRows(rows, n, first, pts, data);
          dev.queue.writeBuffer(rowsBuf, b * BLOCK * n * 4, data);
        }
        const uniform = this.buffer(CHUNK_BYTES, USAGE.UNIFORM | D, `chunk ${this.chunks.length}`);
        dev.queue.writeBuffer(uniform, 0, new Uint32Array([part.first + b0 * BLOCK, Math.min(nb * BLOCK, part.count - b0 * BLOCK), nb, 0]));
        const bind = dev.createBindGroup({
          layout,
          entries: [this.frameBuffer, uniform, this.coefBuffer, rowsBuf, this.positionBuffer].map((buffer, binding) => ({ binding, resource: { buffer } })),
        });
        this.chunks.push({ rows: rowsBuf, uniform, bind, blocks: nb });
      }
    }
    if (indices) this.buildNormals(indices);
    if (dev.features.has('timestamp-query')) this.querySet = dev.createQuerySet({ type: 'timestamp', count: 2 });
  }

  private buildNormals(indices: ArrayLike<number>): void {
    const C = 'GPUDeformer.create';
    const dev = this.device;
    const S = USAGE.STORAGE;
    const D = USAGE.COPY_DST;
    if (indices.length % 3 !== 0) throw new SomiglianaError('bad-argument', `${C}: indices has ${indices.length} numbers, not 3 per triangle`);
    const tris = new Uint32Array(indices.length);
    const start = new Uint32Array(this.count + 1);
    for (let i = 0; i < indices.length; i++) {
      const v = indices[i];
      if (!Number.isInteger(v) || v < 0 || v >= this.count) {
        throw new SomiglianaError('bad-argument', `${C}: triangle ${Math.floor(i / 3) + 1} has index ${v}, which is not one of the ${this.count} points`);
      }
      tris[i] = v;
      start[v + 1]++;
    }
    for (let v = 0; v < this.count; v++) start[v + 1] += start[v];
    const fill = start.slice(0, this.count);
    const adj = new Uint32Array(tris.length);
    for (let i = 0; i < tris.length; i++) adj[fill[tris[i]]++] = Math.floor(i / 3);
    const upload = (data: Uint32Array, label: string): GPUBuffer => {
      const b = this.buffer(data.byteLength, S | D, label);
      dev.queue.writeBuffer(b, 0, data);
      return b;
    };
    this.normalBuffer = this.buffer(this.count * 12, S | D | USAGE.COPY_SRC | USAGE.VERTEX, 'normals');
    const mesh = this.buffer(16, USAGE.UNIFORM | D, 'mesh');
    dev.queue.writeBuffer(mesh, 0, new Uint32Array([this.count, 0, 0, 0]));
    const module = dev.createShaderModule({ code: NORMALS_SHADER, label: 'normals' });
    this.normalsPipeline = dev.createComputePipeline({ layout: 'auto', compute: { module, entryPoint: 'vertexNormals' }, label: 'normals' });
    const buffers = [mesh, this.positionBuffer, upload(start, 'adjacency start'), upload(adj, 'adjacency'), upload(tris, 'triangles'), this.normalBuffer];
    this.normalsBind = dev.createBindGroup({
      layout: this.normalsPipeline.getBindGroupLayout(0),
      entries: buffers.map((buffer, binding) => ({ binding, resource: { buffer } })),
    });
  }

  private live(component: string): void {
    if (this.disposed) throw new SomiglianaError('disposed', `${component}: this GPUDeformer was disposed`);
  }

  /** The coefficients of one pose, from the wasm core. */
  private coefficients(deformedCage: ArrayLike<number>, params: DeformParams, component: string): RawGpuFrame {
    const src = this.source!;
    const p = { ...DEFAULT_PARAMS, ...params };
    if (!Object.hasOwn(BULGING_CODE, p.bulging)) {
      throw new SomiglianaError('bad-argument', `${component}: unknown bulging mode '${p.bulging}'; expected none, solid-angle or swept-volume`);
    }
    const b = BULGING_CODE[p.bulging];
    if (!Object.hasOwn(ROTATIONS_CODE, p.rotations)) {
      throw new SomiglianaError('bad-argument', `${component}: unknown rotations mode '${p.rotations}'; expected vertex or point`);
    }
    const r = ROTATIONS_CODE[p.rotations];
    const def = Float64Array.from(deformedCage);
    if (src.kind === 'coords') return guard(component, () => src.raw.gpuFrame(def, p.nu, p.blend, b, p.sigma, r));
    const cage = src.cage.live(component);
    return guard(component, () => gpuFrame(cage, src.method, def, p.nu, p.blend, b, p.sigma, r));
  }

  /** Writes the frame's coefficients and encodes its compute pass (not yet submitted). */
  private encode(deformedCage: ArrayLike<number>, params: DeformParams, component: string, timed: boolean): GPUCommandEncoder {
    this.live(component);
    const f = this.coefficients(deformedCage, params, component);
    let coef: Float32Array;
    let info: Uint32Array;
    let center: Float64Array;
    let post: Float64Array;
    try {
      coef = f.coefficients();
      info = new Uint32Array([f.rowLength, f.mLength, f.mode, f.width]);
      center = Float64Array.from(f.center());
      post = Float64Array.from(f.post());
    } finally {
      f.free();
    }
    const d = this.dim;
    const frame = new ArrayBuffer(FRAME_BYTES);
    const fl = new Float32Array(frame, 0, 16);
    for (let c = 0; c < d; c++) for (let r = 0; r < d; r++) fl[4 * c + r] = post[c * d + r];
    for (let k = 0; k < 3; k++) fl[12 + k] = center[k];
    new Uint32Array(frame, 64, 4).set(info);
    const q = this.device.queue;
    q.writeBuffer(this.frameBuffer, 0, frame);
    q.writeBuffer(this.coefBuffer, 0, coef);
    const enc = this.device.createCommandEncoder();
    const ts = timed && this.querySet ? { querySet: this.querySet, beginningOfPassWriteIndex: 0, endOfPassWriteIndex: 1 } : undefined;
    const pass = enc.beginComputePass(ts ? { timestampWrites: ts } : {});
    pass.setPipeline(this.deformPipeline);
    for (const ch of this.chunks) {
      pass.setBindGroup(0, ch.bind);
      pass.dispatchWorkgroups(ch.blocks);
    }
    if (this.normalsPipeline && this.normalsBind) {
      pass.setPipeline(this.normalsPipeline);
      pass.setBindGroup(0, this.normalsBind);
      const groups = Math.ceil(this.count / BLOCK);
      const x = Math.min(groups, this.device.limits.maxComputeWorkgroupsPerDimension);
      pass.dispatchWorkgroups(x, Math.ceil(groups / x));
    }
    pass.end();
    return enc;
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
    return this.readInto(enc, this.positionBuffer, this.count * this.dim, out, C);
  }

  /** Reads back the positions of the last frame. */
  readPositions(out?: Float32Array): Promise<Float32Array> {
    const C = 'GPUDeformer.readPositions';
    this.live(C);
    return this.readInto(this.device.createCommandEncoder(), this.positionBuffer, this.count * this.dim, out, C);
  }

  /** Reads back the vertex normals of the last frame (with `indices` only). */
  readNormals(out?: Float32Array): Promise<Float32Array> {
    const C = 'GPUDeformer.readNormals';
    this.live(C);
    if (!this.normalBuffer) return Promise.reject(new SomiglianaError('bad-argument', `${C}: created without indices, there are no normals`));
    return this.readInto(this.device.createCommandEncoder(), this.normalBuffer, this.count * 3, out, C);
  }

  private async readInto(enc: GPUCommandEncoder, src: GPUBuffer, floats: number, out: Float32Array | undefined, component: string): Promise<Float32Array> {
    if (out && out.length !== floats) throw new SomiglianaError('bad-argument', `${component}: out has ${out.length} numbers, expected ${floats}`);
    const bytes = floats * 4;
    const i = this.staging.findIndex((b) => b.size >= bytes);
    const stage = i >= 0 ? this.staging.splice(i, 1)[0] : this.buffer(bytes, USAGE.MAP_READ | USAGE.COPY_DST, 'read back');
    enc.copyBufferToBuffer(src, 0, stage, 0, bytes);
    this.device.queue.submit([enc.finish()]);
    try {
      await stage.mapAsync(MAP_MODE_READ, 0, bytes);
    } catch (e) {
      this.buffers.delete(stage);
      stage.destroy();
      if (this.disposed) throw new SomiglianaError('disposed', `${component}: the GPUDeformer was disposed while reading back`);
      throw e;
    }
    const result = out ?? new Float32Array(floats);
    result.set(new Float32Array(stage.getMappedRange(0, bytes)));
    stage.unmap();
    if (this.disposed) {
      stage.destroy();
    } else {
      this.staging.push(stage);
    }
    return result;
  }

  /** Deforms the points once and measures the compute pass: with timestamp queries where the
   * device has them, else from submit to the queue's done. */
  async timeFrame(deformedCage: ArrayLike<number>, params: DeformParams = {}): Promise<GPUFrameTime> {
    const C = 'GPUDeformer.timeFrame';
    const enc = this.encode(deformedCage, params, C, true);
    if (!this.querySet) {
      const t0 = performance.now();
      this.device.queue.submit([enc.finish()]);
      await this.device.queue.onSubmittedWorkDone();
      return { gpuMs: performance.now() - t0, timer: 'submit-to-done' };
    }
    const resolve = this.buffer(16, USAGE.QUERY_RESOLVE | USAGE.COPY_SRC, 'timestamps');
    const read = this.buffer(16, USAGE.MAP_READ | USAGE.COPY_DST, 'timestamps read back');
    try {
      enc.resolveQuerySet(this.querySet, 0, 2, resolve, 0);
      enc.copyBufferToBuffer(resolve, 0, read, 0, 16);
      this.device.queue.submit([enc.finish()]);
      await read.mapAsync(MAP_MODE_READ);
      const [t0, t1] = new BigUint64Array(read.getMappedRange());
      read.unmap();
      return { gpuMs: Number(t1 - t0) / 1e6, timer: 'timestamp-query' };
    } finally {
      for (const b of [resolve, read]) {
        this.buffers.delete(b);
        b.destroy();
      }
    }
  }

  /** Frees every GPU buffer (and the device when `create` requested it). Safe to call twice. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    for (const b of this.buffers) b.destroy();
    this.buffers.clear();
    this.staging.length = 0;
    this.chunks = [];
    this.querySet?.destroy();
    this.querySet = null;
    this.source = null;
    if (this.ownsDevice) this.device.destroy();
  }

  [Symbol.dispose](): void {
    this.dispose();
  }
}

function isRows(s: CageDeformer | readonly CageDeformer[] | GPURows): s is GPURows {
  return !(s instanceof CageDeformer) && !Array.isArray(s);
}

/** Rows in logical order, point after point, into blocks of 64 (see `RawCoordinates.gpuRows`). */
function blockRows(rows: ArrayLike<number>, n: number, first: number, count: number, out: Float32Array): void {
  out.fill(0);
  for (let i = 0; i < count; i++) {
    const src = (first + i) * n;
    const dst = Math.floor(i / BLOCK) * n * BLOCK + (i % BLOCK);
    for (let j = 0; j < n; j++) out[dst + j * BLOCK] = rows[src + j];
  }
}

function precomputeOptions(o: AutoDeformerOptions): PrecomputeOptions {
  return { method: o.method, precision: o.precision, memoryLimit: o.memoryLimit, onProgress: o.onProgress, signal: o.signal, chunk: o.chunk };
}

/** Options of `createDeformer`. */
export interface AutoDeformerOptions extends PoolOptions {
  /** `false` uses the CPU whatever is available. @default true */
  gpu?: boolean;
  /** Passed to `GPUDeformer.create` (`device`, `indices`, …). */
  gpuOptions?: Omit<GPUDeformerOptions, 'cage'>;
}

/** A deformer on the GPU or the CPU, whichever `createDeformer` found. */
export interface AutoDeformer {
  readonly backend: 'gpu' | 'cpu';
  /** "GPU (adapter name)" or "CPU, N workers: why not the GPU". */
  readonly reason: string;
  readonly count: number;
  /** The GPU deformer, when `backend` is 'gpu'. */
  readonly gpu: GPUDeformer | null;
  deform(deformedCage: ArrayLike<number>, params?: DeformParams, out?: Float32Array): Promise<Float32Array>;
  dispose(): void;
}

/**
 * A deformer for `points` (flat, `dim` per point) in `cage`: on the GPU when `navigator.gpu`
 * and an adapter exist, else on the CPU; `reason` says which and why. In 3D the coordinates are
 * computed by a `DeformerPool` of workers (off this thread) and, for the GPU, uploaded from it
 * (`GPUDeformer.fromPool`); in 2D by `CageDeformer.compute` on this thread.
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
  const onGpu = (g: GPUDeformer): AutoDeformer => ({
    backend: 'gpu',
    reason: `GPU (${g.adapterName})`,
    count: g.count,
    gpu: g,
    deform: (c, p, out) => g.deform(c, p, out),
    dispose: () => g.dispose(),
  });
  /** Tries the GPU; a refusal of the device (memory, errors) becomes the reason of the CPU path. */
  const tryGpu = async (make: () => Promise<GPUDeformer>): Promise<GPUDeformer | null> => {
    try {
      return await make();
    } catch (e) {
      if (!(e instanceof SomiglianaError) || (e.code !== 'gpu-memory' && e.code !== 'gpu-error')) throw e;
      why = e.message.replace(/^GPUDeformer\.create: /, '');
      return null;
    }
  };
  try {
    if (cage.dim === 2) {
      const d = await CageDeformer.compute(cage, points, precomputeOptions(options));
      if (!why) {
        try {
          const g = await tryGpu(() => GPUDeformer.create(d, { ...gpuOptions, cage }));
          if (g) {
            d.dispose();
            return onGpu(g);
          }
        } catch (e) {
          d.dispose();
          throw e;
        }
      }
      return {
        backend: 'cpu',
        reason: `CPU, this thread: ${why}`,
        count: d.count,
        gpu: null,
        deform: async (c, p, out) => d.deform(c, p, out),
        dispose: () => d.dispose(),
      };
    }
    const pool = await DeformerPool.create(cage, points, options);
    if (!why) {
      try {
        const g = await tryGpu(() => GPUDeformer.fromPool(pool, cage, gpuOptions));
        if (g) {
          pool.dispose();
          return onGpu(g);
        }
      } catch (e) {
        pool.dispose();
        throw e;
      }
    }
    return {
      backend: 'cpu',
      reason: `CPU, ${pool.workers} worker${pool.workers === 1 ? '' : 's'}: ${why}`,
      count: pool.count,
      gpu: null,
      deform: (c, p, out) => pool.deform(c, p, out),
      dispose: () => pool.dispose(),
    };
  } catch (e) {
    if (device && !why) device.device.destroy();
    throw e;
  }
}
