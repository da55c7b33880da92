/**
 * three.js adapters: deform a `BufferGeometry` from a `CageDeformer` or a `DeformerPool`, and
 * draw a cage (wireframe plus vertex handles).
 *
 * ```ts
 * const target = new CageMeshDeformer(geometry);            // indexes the geometry if needed
 * const deformer = CageDeformer.create(cage, target.restPositions);
 * target.deform(deformer, deformedCage, params);           // or target.apply(await pool.deform(...))
 * await target.deformGPU(gpu, deformedCage, params);       // a GPUDeformer (somigliana/gpu): positions read back
 * const helper = createCageHelper(cage); scene.add(helper); helper.setPositions(deformedCage);
 * ```
 * @module somigliana/three
 */
import {
  BufferAttribute,
  Box3,
  BufferGeometry,
  DataTexture,
  Float32BufferAttribute,
  Group,
  LineBasicMaterial,
  LineSegments,
  Points,
  PointsMaterial,
  RGBAFormat,
  Sphere,
} from 'three';
import { mergeVertices } from 'three/examples/jsm/utils/BufferGeometryUtils.js';
import type { CageDeformer, DeformParams } from './deformer.js';
import type { GPUDeformer } from './gpu.js';
import type { CageArrays } from './pool.js';
import { SomiglianaError } from './errors.js';

/**
 * Deforms a geometry's `position` attribute in place (the attribute keeps its buffer; only it
 * and the normals are re-uploaded). A geometry without an index is replaced by an indexed copy
 * with merged vertices (the given one is disposed); use `.geometry` afterwards.
 */
export class CageMeshDeformer {
  /** The deformed geometry (indexed). */
  readonly geometry: BufferGeometry;
  /** Rest positions of its vertices (flat xyz): the points to compute coordinates for. */
  readonly restPositions: Float64Array;
  /** Recompute vertex normals after each update. @default true */
  computeNormals = true;

  constructor(geometry: BufferGeometry) {
    let g = geometry;
    if (!g.getAttribute('position')) throw new SomiglianaError('bad-argument', 'CageMeshDeformer: the geometry has no position attribute');
    if (!g.index) {
      const bare = new BufferGeometry();
      bare.setAttribute('position', g.getAttribute('position').clone());
      g.dispose();
      g = mergeVertices(bare);
      bare.dispose();
    }
    if (!g.getAttribute('normal')) g.computeVertexNormals();
    this.geometry = g;
    const pos = g.getAttribute('position');
    this.restPositions = new Float64Array(pos.count * 3);
    for (let i = 0; i < pos.count; i++) {
      this.restPositions[3 * i] = pos.getX(i);
      this.restPositions[3 * i + 1] = pos.getY(i);
      this.restPositions[3 * i + 2] = pos.getZ(i);
    }
  }

  /** Vertex count. */
  get count(): number {
    return this.restPositions.length / 3;
  }

  /** Writes deformed positions (flat xyz, vertex order) into the geometry. */
  apply(positions: ArrayLike<number>): void {
    const attr = this.geometry.getAttribute('position') as BufferAttribute;
    if (positions.length !== attr.count * 3) {
      throw new SomiglianaError('bad-argument', `CageMeshDeformer.apply: ${positions.length} numbers for ${attr.count} vertices`);
    }
    (attr.array as Float32Array).set(positions);
    attr.needsUpdate = true;
    if (this.computeNormals) this.geometry.computeVertexNormals();
    this.geometry.computeBoundingSphere();
    this.geometry.computeBoundingBox();
  }

  /** Deforms synchronously with a `CageDeformer` computed for `restPositions`. */
  deform(deformer: CageDeformer, deformedCage: ArrayLike<number>, params: DeformParams = {}): void {
    const attr = this.geometry.getAttribute('position') as BufferAttribute;
    const out = attr.array instanceof Float32Array ? attr.array : new Float32Array(attr.count * 3);
    deformer.deform(deformedCage, params, out);
    this.apply(out);
  }

  /**
   * Deforms on the GPU (`somigliana/gpu`, a `GPUDeformer` of `restPositions`): reads back only
   * the positions each frame, asynchronously, never the coordinates, and the normals too when
   * the GPU deformer was created with this geometry's index as `indices` (else they are
   * computed here). A call while a frame is in flight replaces any waiting one (the latest pose
   * wins); resolves `true` when this call's pose was drawn, `false` when a later one replaced it.
   */
  deformGPU(gpu: GPUDeformer, deformedCage: ArrayLike<number>, params: DeformParams = {}): Promise<boolean> {
    const next = { cage: Float64Array.from(deformedCage), params: { ...params }, done: (_: boolean) => {}, fail: (_: unknown) => {} };
    const p = new Promise<boolean>((resolve, reject) => {
      next.done = resolve;
      next.fail = reject;
    });
    this.gpuWaiting?.done(false);
    this.gpuWaiting = next;
    if (!this.gpuBusy) void this.gpuLoop(gpu);
    return p;
  }

  /**
   * Deforms on the GPU and draws from there, with no round trip through JavaScript, when
   * `renderer` is a three.js `WebGPURenderer` on the GPU deformer's device (pass the device as
   * `new WebGPURenderer({ device: gpu.device })`) that has drawn this geometry once: the deformed
   * positions (and normals, with `indices`) are copied GPU to GPU into the geometry's vertex
   * buffers. The bounding sphere becomes that of the deformed cage, grown by half (the CPU never
   * sees the points). Returns `false`, having changed nothing, when the renderer cannot take
   * the copy (another renderer or device, or nothing drawn yet): call `deformGPU` then.
   */
  deformOnGPU(gpu: GPUDeformer, renderer: unknown, deformedCage: ArrayLike<number>, params: DeformParams = {}): boolean {
    const backend = (renderer as { backend?: { device?: GPUDevice; get?: (o: object) => { buffer?: GPUBuffer } } } | null)?.backend;
    if (!backend?.get || backend.device !== gpu.device) return false;
    const pos = this.geometry.getAttribute('position') as BufferAttribute;
    const nrm = this.geometry.getAttribute('normal') as BufferAttribute | undefined;
    const target = backend.get(pos).buffer;
    const bytes = pos.count * 12;
    if (!target || target.size < bytes || pos.itemSize !== 3 || gpu.count !== pos.count || gpu.dim !== 3) return false;
    const normals = gpu.normals && nrm ? backend.get(nrm).buffer : undefined;
    gpu.update(deformedCage, params);
    const enc = gpu.device.createCommandEncoder();
    enc.copyBufferToBuffer(gpu.positions, 0, target, 0, bytes);
    if (normals && gpu.normals && normals.size >= bytes) enc.copyBufferToBuffer(gpu.normals, 0, normals, 0, bytes);
    gpu.device.queue.submit([enc.finish()]);
    const box = new Box3().setFromArray(Array.from(deformedCage));
    const sphere = box.getBoundingSphere(new Sphere());
    sphere.radius *= 1.5;
    this.geometry.boundingSphere = sphere;
    return true;
  }

  private gpuBusy = false;
  private gpuWaiting: { cage: Float64Array; params: DeformParams; done: (drawn: boolean) => void; fail: (e: unknown) => void } | null = null;

  private async gpuLoop(gpu: GPUDeformer): Promise<void> {
    this.gpuBusy = true;
    try {
      while (this.gpuWaiting) {
        const job = this.gpuWaiting;
        this.gpuWaiting = null;
        try {
          const pos = this.geometry.getAttribute('position') as BufferAttribute;
          await gpu.deform(job.cage, job.params, pos.array as Float32Array);
          pos.needsUpdate = true;
          const nrm = this.geometry.getAttribute('normal') as BufferAttribute | undefined;
          if (gpu.normals && nrm && nrm.array instanceof Float32Array && nrm.array.length === pos.array.length) {
            await gpu.readNormals(nrm.array);
            nrm.needsUpdate = true;
          } else if (this.computeNormals) {
            this.geometry.computeVertexNormals();
          }
          this.geometry.computeBoundingSphere();
          this.geometry.computeBoundingBox();
          job.done(true);
        } catch (e) {
          job.fail(e);
        }
      }
    } finally {
      this.gpuBusy = false;
    }
  }

  /** Puts the rest positions back. */
  reset(): void {
    this.apply(this.restPositions);
  }

  /** Disposes the geometry. */
  dispose(): void {
    this.geometry.dispose();
  }
}

/** Colours of a cage helper. */
export interface CageHelperColours {
  /** @default 0x2f6fdf */
  line: number;
  /** @default 0xffffff */
  handle: number;
  /** @default 0xff8a1e */
  selected: number;
}

/** A cage drawn as a wireframe (`lines`) with a round handle per vertex (`handles`), drawn on top. */
export class CageHelper extends Group {
  readonly lines: LineSegments;
  readonly handles: Points;
  readonly colours: CageHelperColours;
  private readonly positions: Float32BufferAttribute;
  private readonly colour: Float32BufferAttribute;

  constructor(cage: CageArrays, colours: Partial<CageHelperColours> = {}, handleSize = 11) {
    super();
    this.name = 'CageHelper';
    this.colours = { line: 0x2f6fdf, handle: 0xffffff, selected: 0xff8a1e, ...colours };
    const n = cage.positions.length / 3;
    this.positions = new Float32BufferAttribute(Float32Array.from(cage.positions), 3);
    this.colour = new Float32BufferAttribute(new Float32Array(n * 3), 3);

    // Unique edges of the triangles.
    const seen = new Set<number>();
    const edges: number[] = [];
    for (let f = 0; f < cage.faces.length; f += 3) {
      for (let k = 0; k < 3; k++) {
        const a = cage.faces[f + k];
        const b = cage.faces[f + ((k + 1) % 3)];
        const key = Math.min(a, b) * n + Math.max(a, b);
        if (!seen.has(key)) {
          seen.add(key);
          edges.push(a, b);
        }
      }
    }
    const lineGeometry = new BufferGeometry();
    lineGeometry.setAttribute('position', this.positions);
    lineGeometry.setIndex(edges);
    this.lines = new LineSegments(
      lineGeometry,
      new LineBasicMaterial({ color: this.colours.line, transparent: true, opacity: 0.75, depthTest: false }),
    );
    this.lines.renderOrder = 10;

    const pointGeometry = new BufferGeometry();
    pointGeometry.setAttribute('position', this.positions);
    pointGeometry.setAttribute('color', this.colour);
    this.handles = new Points(
      pointGeometry,
      new PointsMaterial({
        size: handleSize,
        sizeAttenuation: false,
        vertexColors: true,
        map: discTexture(this.colours.line),
        transparent: true,
        alphaTest: 0.5,
        depthTest: false,
      }),
    );
    this.handles.renderOrder = 11;
    this.add(this.lines, this.handles);
    this.setSelected([]);
    this.frustumCulled = false;
    this.lines.frustumCulled = false;
    this.handles.frustumCulled = false;
  }

  /** Moves the cage's vertices (flat xyz, rest vertex order). */
  setPositions(positions: ArrayLike<number>): void {
    (this.positions.array as Float32Array).set(positions);
    this.positions.needsUpdate = true;
    this.lines.geometry.computeBoundingSphere();
  }

  /** Highlights the handles of `indices`. */
  setSelected(indices: Iterable<number>): void {
    const on = new Set(indices);
    const a = this.colour.array as Float32Array;
    const rgb = (hex: number): number[] => [((hex >> 16) & 255) / 255, ((hex >> 8) & 255) / 255, (hex & 255) / 255];
    const base = rgb(this.colours.handle);
    const sel = rgb(this.colours.selected);
    for (let i = 0; i < a.length / 3; i++) a.set(on.has(i) ? sel : base, 3 * i);
    this.colour.needsUpdate = true;
  }

  dispose(): void {
    this.lines.geometry.dispose();
    (this.lines.material as LineBasicMaterial).dispose();
    this.handles.geometry.dispose();
    const m = this.handles.material as PointsMaterial;
    m.map?.dispose();
    m.dispose();
  }
}

/** A white disc with a coloured ring, as an RGBA texture (multiplied by the vertex colour). */
function discTexture(ring: number): DataTexture {
  const size = 32;
  const data = new Uint8Array(size * size * 4);
  const r = (ring >> 16) & 255;
  const g = (ring >> 8) & 255;
  const b = ring & 255;
  for (let y = 0; y < size; y++) {
    for (let x = 0; x < size; x++) {
      const d = Math.hypot(x + 0.5 - size / 2, y + 0.5 - size / 2) / (size / 2);
      const i = 4 * (y * size + x);
      const edge = d > 0.62;
      data[i] = edge ? r : 255;
      data[i + 1] = edge ? g : 255;
      data[i + 2] = edge ? b : 255;
      data[i + 3] = d <= 1 ? 255 : 0;
    }
  }
  const t = new DataTexture(data, size, size, RGBAFormat);
  t.needsUpdate = true;
  return t;
}

/** A wireframe + handles object for a cage (flat xyz positions, 3 indices per face). */
export function createCageHelper(cage: CageArrays, colours: Partial<CageHelperColours> = {}): CageHelper {
  return new CageHelper(cage, colours);
}
