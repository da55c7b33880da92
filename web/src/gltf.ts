/**
 * An animated mesh as glTF 2.0 binary (GLB), written here without a dependency (the package has
 * none; the GLB layout is a 12-byte header, a JSON chunk and a binary chunk, each padded to 4
 * bytes): the rest mesh, one morph target per baked frame (the frame's positions minus the rest
 * positions, float32) and an animation of the morph weights.
 *
 * Sampling: frame `k`'s weights are 1 for target `k` and 0 for the others at its time `tₖ`;
 * the sampler is `LINEAR`, so at `tₖ` a player shows frame `k` exactly (up to float32) and between
 * two frames the linear blend of them. The mesh's default weights show the first frame, so a
 * viewer that does not play animations shows it too.
 */
import { SomiglianaError } from './errors.js';

/** What `writeGlb` writes. Positions are flat, `dim` numbers per vertex (2D gets z = 0). */
export interface GlbAnimation {
  /** The rest mesh's positions. */
  positions: ArrayLike<number>;
  /** Triangles, 3 vertex indices (0-based) each; empty or absent: the vertices as points. */
  triangles?: ArrayLike<number> | null;
  /** Every frame's positions, in the rest mesh's vertex order. */
  frames: readonly ArrayLike<number>[];
  /** Each frame's time in seconds, increasing. */
  times: ArrayLike<number>;
  /** @default 3 */
  dim?: 2 | 3;
  /** The node, mesh and animation name. @default 'somigliana' */
  name?: string;
}

const C = 'writeGlb';
const FLOAT = 5126;
const UNSIGNED_INT = 5125;
const ARRAY_BUFFER = 34962;
const ELEMENT_ARRAY_BUFFER = 34963;

/** xyz float32 of flat `dim`-positions; `minus` (same layout) subtracted first. */
function xyz(p: ArrayLike<number>, dim: number, minus: ArrayLike<number> | null, what: string): Float32Array {
  const n = p.length / dim;
  const out = new Float32Array(3 * n);
  for (let i = 0; i < n; i++) {
    for (let c = 0; c < dim; c++) {
      const x = p[dim * i + c] - (minus ? minus[dim * i + c] : 0);
      if (!Number.isFinite(x)) throw new SomiglianaError('bad-argument', `${C}: ${what} has a non-finite coordinate at vertex ${i}`);
      out[3 * i + c] = x;
    }
  }
  return out;
}

function bounds(v: Float32Array): { min: number[]; max: number[] } {
  const min = [Infinity, Infinity, Infinity];
  const max = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < v.length; i++) {
    const c = i % 3;
    if (v[i] < min[c]) min[c] = v[i];
    if (v[i] > max[c]) max[c] = v[i];
  }
  return { min, max };
}

/** The GLB file of an animation baked as one morph target per frame (see the module comment). */
export function writeGlb(a: GlbAnimation): Uint8Array {
  const dim = a.dim ?? 3;
  if (dim !== 2 && dim !== 3) throw new SomiglianaError('bad-argument', `${C}: dim must be 2 or 3, got ${String(dim)}`);
  const n = a.positions.length / dim;
  if (!Number.isInteger(n) || n === 0) throw new SomiglianaError('bad-argument', `${C}: positions has ${a.positions.length} numbers, not a positive multiple of ${dim}`);
  const frames = a.frames;
  if (frames.length === 0) throw new SomiglianaError('bad-argument', `${C}: no frames`);
  if (a.times.length !== frames.length) throw new SomiglianaError('bad-argument', `${C}: ${frames.length} frames but ${a.times.length} times`);
  for (let k = 0; k < a.times.length; k++) {
    if (!Number.isFinite(a.times[k]) || (k > 0 && !(a.times[k] > a.times[k - 1]))) {
      throw new SomiglianaError('bad-argument', `${C}: frame ${k}'s time ${a.times[k]} is not finite and after the previous frame's`);
    }
    if (Math.fround(a.times[k]) <= (k > 0 ? Math.fround(a.times[k - 1]) : -Infinity)) {
      throw new SomiglianaError('bad-argument', `${C}: frames ${k - 1} and ${k} have the same time in float32 (${a.times[k]})`);
    }
  }
  const tri = a.triangles ?? [];
  if (tri.length % 3 !== 0) throw new SomiglianaError('bad-argument', `${C}: triangles has ${tri.length} indices, not a multiple of 3`);
  for (let i = 0; i < tri.length; i++) {
    if (!Number.isInteger(tri[i]) || tri[i] < 0 || tri[i] >= n) {
      throw new SomiglianaError('bad-argument', `${C}: triangle ${Math.floor(i / 3)} uses vertex ${tri[i]}; the mesh has ${n} vertices (0-based)`);
    }
  }
  const name = a.name ?? 'somigliana';

  // Binary chunk: each block at a 4-byte aligned offset.
  const blocks: Uint8Array[] = [];
  let length = 0;
  const bufferViews: object[] = [];
  const accessors: object[] = [];
  const add = (data: ArrayBufferView, target?: number): number => {
    const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
    bufferViews.push({ buffer: 0, byteOffset: length, byteLength: bytes.byteLength, ...(target ? { target } : {}) });
    blocks.push(bytes);
    length += bytes.byteLength;
    const pad = (4 - (length % 4)) % 4;
    if (pad) {
      blocks.push(new Uint8Array(pad));
      length += pad;
    }
    return bufferViews.length - 1;
  };
  const vec3 = (v: Float32Array): number => {
    accessors.push({ bufferView: add(v, ARRAY_BUFFER), componentType: FLOAT, count: v.length / 3, type: 'VEC3', ...bounds(v) });
    return accessors.length - 1;
  };

  const rest = xyz(a.positions, dim, null, 'the rest mesh');
  const position = vec3(rest);
  let indices: number | undefined;
  if (tri.length > 0) {
    accessors.push({ bufferView: add(Uint32Array.from(tri), ELEMENT_ARRAY_BUFFER), componentType: UNSIGNED_INT, count: tri.length, type: 'SCALAR' });
    indices = accessors.length - 1;
  }
  const targets = frames.map((f, k) => {
    if (f.length !== a.positions.length) {
      throw new SomiglianaError('bad-argument', `${C}: frame ${k} has ${f.length / dim} vertices; the mesh has ${n}`);
    }
    return { POSITION: vec3(xyz(f, dim, a.positions, `frame ${k}`)) };
  });
  const times = Float32Array.from(a.times);
  accessors.push({ bufferView: add(times), componentType: FLOAT, count: times.length, type: 'SCALAR', min: [times[0]], max: [times[times.length - 1]] });
  const input = accessors.length - 1;
  const m = frames.length;
  const weights = new Float32Array(m * m);
  for (let k = 0; k < m; k++) weights[k * m + k] = 1;
  accessors.push({ bufferView: add(weights), componentType: FLOAT, count: weights.length, type: 'SCALAR' });
  const output = accessors.length - 1;

  const json = {
    asset: { version: '2.0', generator: 'somigliana writeGlb' },
    scene: 0,
    scenes: [{ nodes: [0] }],
    nodes: [{ name, mesh: 0 }],
    meshes: [
      {
        name,
        primitives: [{ attributes: { POSITION: position }, ...(indices !== undefined ? { indices } : {}), mode: tri.length > 0 ? 4 : 0, targets }],
        weights: Array.from(weights.subarray(0, m)),
        extras: { targetNames: frames.map((_, k) => `frame_${String(k).padStart(4, '0')}`) },
      },
    ],
    animations: [
      {
        name,
        channels: [{ sampler: 0, target: { node: 0, path: 'weights' } }],
        samplers: [{ input, output, interpolation: 'LINEAR' }],
      },
    ],
    buffers: [{ byteLength: length }],
    bufferViews,
    accessors,
  };
  let text = JSON.stringify(json);
  text += ' '.repeat((4 - (new TextEncoder().encode(text).length % 4)) % 4);
  const jsonBytes = new TextEncoder().encode(text);
  const total = 12 + 8 + jsonBytes.length + 8 + length;
  const out = new Uint8Array(total);
  const view = new DataView(out.buffer);
  view.setUint32(0, 0x46546c67, true); // 'glTF'
  view.setUint32(4, 2, true);
  view.setUint32(8, total, true);
  view.setUint32(12, jsonBytes.length, true);
  view.setUint32(16, 0x4e4f534a, true); // 'JSON'
  out.set(jsonBytes, 20);
  let at = 20 + jsonBytes.length;
  view.setUint32(at, length, true);
  view.setUint32(at + 4, 0x004e4942, true); // 'BIN\0'
  at += 8;
  for (const b of blocks) {
    out.set(b, at);
    at += b.byteLength;
  }
  return out;
}
