// The compute passes of the GPU deformer (somigliana/gpu): the deform pipeline with one bind
// group per storage buffer of rows, the vertex-normals pipeline, the per-frame buffers (frame
// uniform, coefficients, positions, normals), and the encoding of one frame's dispatches.
import { USAGE } from './gpu-device.js';
import { BLOCK, FRAME_BYTES, NORMALS_SHADER, deformShader } from './gpu-shaders.js';
import type { PoseFrame } from './gpu-source.js';
import type { BufferSet, RowChunk } from './gpu-upload.js';

/** The pipelines and per-frame buffers of one deformer. */
export class FramePasses {
  readonly positions: GPUBuffer;
  normals: GPUBuffer | null = null;
  /** Two timestamps around the pass, where the device has `timestamp-query`. */
  querySet: GPUQuerySet | null = null;
  private readonly frame: GPUBuffer;
  private readonly coef: GPUBuffer;
  private readonly deform: GPUComputePipeline;
  private binds: { bind: GPUBindGroup; blocks: number }[] = [];
  private normalsPipeline: GPUComputePipeline | null = null;
  private normalsBind: GPUBindGroup | null = null;

  constructor(
    private readonly device: GPUDevice,
    buffers: BufferSet,
    dim: 2 | 3,
    private readonly count: number,
    rowLength: number,
  ) {
    const S = USAGE.STORAGE;
    const D = USAGE.COPY_DST;
    // The widest coefficients: point rotations, d + (1 or 3) + d³ per stored number.
    const width = dim === 3 ? 33 : 11;
    this.frame = buffers.make(FRAME_BYTES, USAGE.UNIFORM | D, 'frame');
    this.coef = buffers.make(rowLength * width * 4, S | D, 'coefficients');
    this.positions = buffers.make(count * dim * 4, S | D | USAGE.COPY_SRC | USAGE.VERTEX, 'positions');
    const module = device.createShaderModule({ code: deformShader(dim), label: `deform${dim}` });
    this.deform = device.createComputePipeline({ layout: 'auto', compute: { module, entryPoint: 'deform' }, label: 'deform' });
    if (device.features.has('timestamp-query')) this.querySet = device.createQuerySet({ type: 'timestamp', count: 2 });
  }

  /** Binds each storage buffer of rows (with its chunk uniform) to the deform pipeline. */
  bindRows(chunks: readonly RowChunk[]): void {
    const layout = this.deform.getBindGroupLayout(0);
    for (const ch of chunks) {
      const bind = this.device.createBindGroup({
        layout,
        entries: [this.frame, ch.uniform, this.coef, ch.rows, this.positions].map((buffer, binding) => ({ binding, resource: { buffer } })),
      });
      this.binds.push({ bind, blocks: ch.blocks });
    }
  }

  /** The vertex normals of the deformed mesh, from the triangles around each vertex. */
  addNormals(buffers: BufferSet, adjacency: { start: GPUBuffer; adjacent: GPUBuffer; triangles: GPUBuffer }): void {
    const dev = this.device;
    this.normals = buffers.make(this.count * 12, USAGE.STORAGE | USAGE.COPY_DST | USAGE.COPY_SRC | USAGE.VERTEX, 'normals');
    const mesh = buffers.upload(new Uint32Array([this.count, 0, 0, 0]), USAGE.UNIFORM, 'mesh');
    const module = dev.createShaderModule({ code: NORMALS_SHADER, label: 'normals' });
    this.normalsPipeline = dev.createComputePipeline({ layout: 'auto', compute: { module, entryPoint: 'vertexNormals' }, label: 'normals' });
    const entries = [mesh, this.positions, adjacency.start, adjacency.adjacent, adjacency.triangles, this.normals];
    this.normalsBind = dev.createBindGroup({
      layout: this.normalsPipeline.getBindGroupLayout(0),
      entries: entries.map((buffer, binding) => ({ binding, resource: { buffer } })),
    });
  }

  /** Writes the pose's frame and coefficients and encodes its compute pass (not yet
   * submitted), with timestamps around it when `timed` and the device has them. */
  encode(pose: PoseFrame, timed: boolean): GPUCommandEncoder {
    const q = this.device.queue;
    q.writeBuffer(this.frame, 0, pose.frame);
    q.writeBuffer(this.coef, 0, pose.coef);
    const enc = this.device.createCommandEncoder();
    const ts = timed && this.querySet ? { querySet: this.querySet, beginningOfPassWriteIndex: 0, endOfPassWriteIndex: 1 } : undefined;
    const pass = enc.beginComputePass(ts ? { timestampWrites: ts } : {});
    pass.setPipeline(this.deform);
    for (const b of this.binds) {
      pass.setBindGroup(0, b.bind);
      pass.dispatchWorkgroups(b.blocks);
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

  /** Frees what buffers do not cover (the query set); the buffers go with their `BufferSet`. */
  destroy(): void {
    this.querySet?.destroy();
    this.querySet = null;
    this.binds = [];
  }
}
