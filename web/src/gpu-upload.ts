// The buffers of the GPU deformer (somigliana/gpu): every buffer it owns counted in one set
// (so that `dispose()` frees them all), the rows laid out in blocks of 64 points and split
// across storage buffers no larger than the device binds, the refusal of rows the device cannot
// hold, and the triangle adjacency for the vertex normals.
import { RawCoordinates } from '../pkg/somigliana_core.js';
import { SomiglianaError, guard } from './errors.js';
import { USAGE } from './gpu-device.js';
import { BLOCK, CHUNK_BYTES } from './gpu-shaders.js';
import type { Part } from './gpu-source.js';

/** The GPU buffers of one deformer: made here, freed together. */
export class BufferSet {
  private readonly live = new Set<GPUBuffer>();
  constructor(private readonly device: GPUDevice) {}

  get size(): number {
    return this.live.size;
  }

  /** A buffer of at least `size` bytes (a multiple of 4, at least 16). */
  make(size: number, usage: number, label: string): GPUBuffer {
    const b = this.device.createBuffer({ size: Math.max(16, Math.ceil(size / 4) * 4), usage, label });
    this.live.add(b);
    return b;
  }

  /** A buffer holding `data`. */
  upload(data: Uint32Array, usage: number, label: string): GPUBuffer {
    const b = this.make(data.byteLength, usage | USAGE.COPY_DST, label);
    this.device.queue.writeBuffer(b, 0, data);
    return b;
  }

  destroy(b: GPUBuffer): void {
    this.live.delete(b);
    b.destroy();
  }

  destroyAll(): void {
    for (const b of this.live) b.destroy();
    this.live.clear();
  }
}

/** How the rows are laid out on the device. */
export interface RowPlan {
  /** Bytes of one block of 64 rows. */
  blockBytes: number;
  /** Blocks per storage buffer. */
  perChunk: number;
  /** Bytes of every row buffer together. */
  bytes: number;
  /** Number of row buffers. */
  rowBuffers: number;
}

/** The row layout of `parts` in buffers of at most `maxBytes`. */
export function planRows(parts: readonly Part[], rowLength: number, maxBytes: number, maxWorkgroups: number): RowPlan {
  const blockBytes = BLOCK * rowLength * 4;
  const perChunk = Math.min(Math.floor(maxBytes / blockBytes), maxWorkgroups);
  const blocks = parts.map((p) => Math.ceil(p.count / BLOCK));
  return {
    blockBytes,
    perChunk,
    bytes: blocks.reduce((n, b) => n + b * blockBytes, 0),
    rowBuffers: blocks.reduce((n, b) => n + Math.ceil(b / perChunk), 0),
  };
}

/** Why the device cannot take the rows and the positions (naming the bytes and the limit), or
 * null when it can: a block larger than a storage buffer, or positions larger than the limit. */
export function refusal(plan: RowPlan, rowLength: number, count: number, dim: number, limit: number, maxBytes: number): string | null {
  if (plan.blockBytes > maxBytes) {
    return `one block of ${BLOCK} rows takes ${plan.blockBytes} bytes (${rowLength} numbers per point), more than the ${maxBytes}-byte storage buffer limit`;
  }
  const outBytes = count * dim * 4;
  if (outBytes > limit) return `the ${count} deformed points take ${outBytes} bytes, more than the ${limit}-byte storage buffer limit`;
  return null;
}

/** One storage buffer of rows: a range of blocks of one part. */
export interface RowChunk {
  rows: GPUBuffer;
  /** base (first point), count, blocks, spare (CHUNK_BYTES). */
  uniform: GPUBuffer;
  blocks: number;
}

/** Uploads the rows of every part, blocked by 64 points, in buffers of `plan.perChunk` blocks
 * (written at most 16 MiB at a time). */
export function uploadRows(device: GPUDevice, buffers: BufferSet, parts: readonly Part[], rowLength: number, plan: RowPlan, component: string): RowChunk[] {
  const n = rowLength;
  const S = USAGE.STORAGE;
  const D = USAGE.COPY_DST;
  const chunks: RowChunk[] = [];
  const batchBlocks = Math.max(1, Math.floor((16 << 20) / (BLOCK * n * 4)));
  for (const part of parts) {
    const blocks = Math.ceil(part.count / BLOCK);
    for (let b0 = 0; b0 < blocks; b0 += plan.perChunk) {
      const nb = Math.min(plan.perChunk, blocks - b0);
      const rowsBuf = buffers.make(nb * BLOCK * n * 4, S | D, `rows ${chunks.length}`);
      for (let b = 0; b < nb; b += batchBlocks) {
        const k = Math.min(batchBlocks, nb - b);
        const first = (b0 + b) * BLOCK;
        const pts = Math.min(k * BLOCK, part.count - first);
        const data = new Float32Array(k * BLOCK * n);
        const rows = part.rows;
        if (rows instanceof RawCoordinates) guard(component, () => rows.gpuRows(first, pts, data));
        else blockRows(rows, n, first, pts, data);
        device.queue.writeBuffer(rowsBuf, b * BLOCK * n * 4, data);
      }
      const uniform = buffers.make(CHUNK_BYTES, USAGE.UNIFORM | D, `chunk ${chunks.length}`);
      device.queue.writeBuffer(uniform, 0, new Uint32Array([part.first + b0 * BLOCK, Math.min(nb * BLOCK, part.count - b0 * BLOCK), nb, 0]));
      chunks.push({ rows: rowsBuf, uniform, blocks: nb });
    }
  }
  return chunks;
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

/** The triangles around each vertex, on the device: `start` (count + 1 offsets), `adjacent`
 * (triangle numbers) and `triangles` (3 indices each). Checks every index (1-based triangle in
 * the message). */
export function uploadAdjacency(buffers: BufferSet, indices: ArrayLike<number>, count: number, component: string): { start: GPUBuffer; adjacent: GPUBuffer; triangles: GPUBuffer } {
  const C = component;
  if (indices.length % 3 !== 0) throw new SomiglianaError('bad-argument', `${C}: indices has ${indices.length} numbers, not 3 per triangle`);
  const tris = new Uint32Array(indices.length);
  const start = new Uint32Array(count + 1);
  for (let i = 0; i < indices.length; i++) {
    const v = indices[i];
    if (!Number.isInteger(v) || v < 0 || v >= count) {
      throw new SomiglianaError('bad-argument', `${C}: triangle ${Math.floor(i / 3) + 1} has index ${v}, which is not one of the ${count} points`);
    }
    tris[i] = v;
    start[v + 1]++;
  }
  for (let v = 0; v < count; v++) start[v + 1] += start[v];
  const fill = start.slice(0, count);
  const adj = new Uint32Array(tris.length);
  for (let i = 0; i < tris.length; i++) adj[fill[tris[i]]++] = Math.floor(i / 3);
  const S = USAGE.STORAGE;
  return { start: buffers.upload(start, S, 'adjacency start'), adjacent: buffers.upload(adj, S, 'adjacency'), triangles: buffers.upload(tris, S, 'triangles') };
}
