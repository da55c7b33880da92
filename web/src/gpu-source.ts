// What the GPU deformer (somigliana/gpu) deforms: the stored rows of one `CageDeformer`, of its
// shards in point order, or rows given with their cage, checked and cut into parts; and each
// pose's coefficients from the wasm core (docs/math.md#step-7-per-point), packed for the
// shaders' frame uniform.
import { RawCoordinates, gpuFrame } from '../pkg/somigliana_core.js';
import { Cage } from './cage.js';
import { BULGING_CODE, METHOD_CODE, ROTATIONS_CODE, type Method } from './codes.generated.js';
import { CageDeformer, DEFAULT_PARAMS, type DeformParams } from './deformer.js';
import { SomiglianaError, guard } from './errors.js';
import { FRAME_BYTES } from './gpu-shaders.js';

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

/** Where each frame's coefficients come from: a deformer's coordinates, or a cage. */
export type Source = { kind: 'coords'; raw: RawCoordinates } | { kind: 'cage'; cage: Cage; method: number };

/** A contiguous range of the points and where its rows come from. */
export interface Part {
  /** Index of the first point. */
  first: number;
  count: number;
  /** A shard's wasm coordinates, or rows in logical order (point `first` at 0). */
  rows: RawCoordinates | ArrayLike<number>;
}

/** A source, checked: its coefficients' origin, method, dimension, points, row length and parts. */
export interface Resolved {
  src: Source;
  method: Method;
  dim: 2 | 3;
  count: number;
  rowLength: number;
  parts: Part[];
}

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

function isRows(s: CageDeformer | readonly CageDeformer[] | GPURows): s is GPURows {
  return !(s instanceof CageDeformer) && !Array.isArray(s);
}

/** Checks a source of `GPUDeformer.create` (shards continue each other, `cage` is theirs, rows
 * have the layout's length) and cuts it into parts. */
export function resolveSource(source: CageDeformer | readonly CageDeformer[] | GPURows, cage: Cage | undefined, component: string): Resolved {
  const C = component;
  if (isRows(source)) {
    const code = methodCode(source.method, C);
    const method = METHOD_NAME[code];
    const count = source.count;
    const rowLength = rowLengthOf(source.cage, code, C);
    if (!Number.isInteger(count) || count < 1) throw new SomiglianaError('bad-argument', `${C}: count must be a whole number ≥ 1, not ${count}`);
    if (source.rows.length !== count * rowLength) {
      throw new SomiglianaError('bad-argument', `${C}: rows has ${source.rows.length} numbers; ${count} points × ${rowLength} (${method}, this cage) need ${count * rowLength}`);
    }
    return { src: { kind: 'cage', cage: source.cage, method: code }, method, dim: source.cage.dim, count, rowLength, parts: [{ first: 0, count, rows: source.rows }] };
  }
  const shards: readonly CageDeformer[] = source instanceof CageDeformer ? [source] : source;
  if (shards.length === 0 || !shards.every((d) => d instanceof CageDeformer)) throw new SomiglianaError('bad-argument', `${C}: give a CageDeformer or a non-empty array of them (shards in point order)`);
  const first = shards[0];
  const raws = shards.map((d) => rawOf(d, C));
  const { method, dim } = first;
  const rowLength = raws[0].rowLength;
  const parts: Part[] = [];
  let at = raws[0].start;
  for (const [k, d] of shards.entries()) {
    const r = raws[k];
    if (d.method !== method || d.dim !== dim || r.rowLength !== rowLength || r.start !== at) {
      throw new SomiglianaError('bad-argument', `${C}: shard ${k} (points ${r.start}…${r.start + r.count - 1}, ${d.method}) does not continue shard ${k - 1} (up to point ${at - 1}, ${method}) of the same cage`);
    }
    parts.push({ first: r.start - raws[0].start, count: r.count, rows: r });
    at += r.count;
  }
  const count = at - raws[0].start;
  if (cage && (cage.dim !== dim || cage.vertexCount !== first.cageVertices)) {
    throw new SomiglianaError('bad-argument', `${C}: options.cage (${cage.dim}D, ${cage.vertexCount} vertices) is not the deformer's cage (${dim}D, ${first.cageVertices} vertices)`);
  }
  const src: Source = cage ? { kind: 'cage', cage, method: raws[0].methodCode } : { kind: 'coords', raw: raws[0] };
  return { src, method, dim, count, rowLength, parts };
}

/** One pose, ready to upload: the frame uniform (`FRAME_BYTES`) and the coefficients. */
export interface PoseFrame {
  frame: ArrayBuffer;
  coef: Float32Array;
}

/** The coefficients of one pose from the wasm core, packed as the shaders read them
 * (gpu-shaders.ts). Throws as `CageDeformer.frame` does. */
export function poseFrame(src: Source, dim: 2 | 3, deformedCage: ArrayLike<number>, params: DeformParams, component: string): PoseFrame {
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
  const f =
    src.kind === 'coords'
      ? guard(component, () => src.raw.gpuFrame(def, p.nu, p.blend, b, p.sigma, r))
      : guard(component, () => gpuFrame(src.cage.live(component), src.method, def, p.nu, p.blend, b, p.sigma, r));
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
  const frame = new ArrayBuffer(FRAME_BYTES);
  const fl = new Float32Array(frame, 0, 16);
  for (let c = 0; c < dim; c++) for (let r = 0; r < dim; r++) fl[4 * c + r] = post[c * dim + r];
  for (let k = 0; k < 3; k++) fl[12 + k] = center[k];
  new Uint32Array(frame, 64, 4).set(info);
  return { frame, coef };
}
