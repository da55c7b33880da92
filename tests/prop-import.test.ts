// Property tests of the editor's import path (readMeshFile in web/demo/editor/io.ts: OBJ
// through the library's reader, PLY, STL and glTF/GLB through three's loaders), run in a
// worker thread with a bound on each call:
// - random valid meshes written as OBJ, ASCII and binary PLY, ASCII and binary STL, and GLB
//   read back to the same triangles (same corner positions; same indices where the format
//   keeps them);
// - random bytes, and valid files with bytes changed or cut off, never hang and never throw
//   anything but the editor's ImportError or the library's ObjError; whatever is read has
//   finite positions and face indices in range.
import fc from 'fast-check';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { BoundedModule, params, seeded } from './prop-support.ts';
import type { Outcome } from './prop-support.ts';

const io = new BoundedModule(join(import.meta.dirname, 'prop-import-entry.ts'), [/^three($|\/)/]);
beforeAll(() => io.load());
afterAll(() => io.close());

interface Tri {
  positions: number[]; // float32 values, xyz per vertex, all distinct
  faces: number[]; // triangles
}

/** A random triangle soup on distinct grid vertices (float32-exact, so every format keeps them). */
const triMesh: fc.Arbitrary<Tri> = fc
  .uniqueArray(fc.tuple(fc.integer({ min: -500, max: 500 }), fc.integer({ min: -500, max: 500 }), fc.integer({ min: -500, max: 500 })), {
    minLength: 3,
    maxLength: 24,
    selector: (p) => p.join(','),
  })
  .chain((pts) =>
    fc.record({
      positions: fc.constant(pts.flat().map((k) => Math.fround(k / 64))),
      faces: fc.array(fc.uniqueArray(fc.nat(pts.length - 1), { minLength: 3, maxLength: 3 }), { minLength: 1, maxLength: 30 }).map((f) => f.flat()),
    }),
  )
  // Every vertex used (STL and the editor's merge keep only used corners).
  .filter((m) => new Set(m.faces).size === m.positions.length / 3);

const text = (s: string) => new TextEncoder().encode(s);

function objBytes(m: Tri): Uint8Array {
  const lines = [];
  for (let i = 0; i < m.positions.length; i += 3) lines.push(`v ${m.positions[i]} ${m.positions[i + 1]} ${m.positions[i + 2]}`);
  for (let k = 0; k < m.faces.length; k += 3) lines.push(`f ${m.faces[k] + 1} ${m.faces[k + 1] + 1} ${m.faces[k + 2] + 1}`);
  return text(lines.join('\n'));
}

function plyAscii(m: Tri): Uint8Array {
  const nv = m.positions.length / 3;
  const nf = m.faces.length / 3;
  const head = ['ply', 'format ascii 1.0', `element vertex ${nv}`, 'property float x', 'property float y', 'property float z', `element face ${nf}`, 'property list uchar int vertex_indices', 'end_header'];
  const body = [];
  for (let i = 0; i < nv; i++) body.push(m.positions.slice(3 * i, 3 * i + 3).join(' '));
  for (let k = 0; k < nf; k++) body.push(`3 ${m.faces.slice(3 * k, 3 * k + 3).join(' ')}`);
  return text([...head, ...body, ''].join('\n'));
}

function plyBinary(m: Tri): Uint8Array {
  const nv = m.positions.length / 3;
  const nf = m.faces.length / 3;
  const head = text(['ply', 'format binary_little_endian 1.0', `element vertex ${nv}`, 'property float x', 'property float y', 'property float z', `element face ${nf}`, 'property list uchar int vertex_indices', 'end_header', ''].join('\n'));
  const out = new Uint8Array(head.length + 12 * nv + 13 * nf);
  out.set(head);
  const dv = new DataView(out.buffer);
  let o = head.length;
  for (const x of m.positions) (dv.setFloat32(o, x, true), (o += 4));
  for (let k = 0; k < nf; k++) {
    dv.setUint8(o++, 3);
    for (let j = 0; j < 3; j++) (dv.setInt32(o, m.faces[3 * k + j], true), (o += 4));
  }
  return out;
}

function stlAscii(m: Tri): Uint8Array {
  const out = ['solid random'];
  for (let k = 0; k < m.faces.length; k += 3) {
    out.push('facet normal 0 0 0', 'outer loop');
    for (let j = 0; j < 3; j++) out.push(`vertex ${m.positions.slice(3 * m.faces[k + j], 3 * m.faces[k + j] + 3).join(' ')}`);
    out.push('endloop', 'endfacet');
  }
  out.push('endsolid random');
  return text(out.join('\n'));
}

function stlBinary(m: Tri): Uint8Array {
  const nf = m.faces.length / 3;
  const out = new Uint8Array(84 + 50 * nf);
  const dv = new DataView(out.buffer);
  dv.setUint32(80, nf, true);
  for (let k = 0; k < nf; k++) {
    const o = 84 + 50 * k;
    for (let j = 0; j < 3; j++) for (let c = 0; c < 3; c++) dv.setFloat32(o + 12 + 12 * j + 4 * c, m.positions[3 * m.faces[3 * k + j] + c], true);
  }
  return out;
}

/** A GLB with one mesh: float32 positions and uint32 indices in one buffer. */
function glb(m: Tri): Uint8Array {
  const pos = Float32Array.from(m.positions);
  const idx = Uint32Array.from(m.faces);
  const lo = [0, 1, 2].map((c) => Math.min(...m.positions.filter((_, i) => i % 3 === c)));
  const hi = [0, 1, 2].map((c) => Math.max(...m.positions.filter((_, i) => i % 3 === c)));
  const json = {
    asset: { version: '2.0' },
    scene: 0,
    scenes: [{ nodes: [0] }],
    nodes: [{ mesh: 0 }],
    meshes: [{ primitives: [{ attributes: { POSITION: 0 }, indices: 1 }] }],
    buffers: [{ byteLength: pos.byteLength + idx.byteLength }],
    bufferViews: [
      { buffer: 0, byteOffset: 0, byteLength: pos.byteLength, target: 34962 },
      { buffer: 0, byteOffset: pos.byteLength, byteLength: idx.byteLength, target: 34963 },
    ],
    accessors: [
      { bufferView: 0, componentType: 5126, count: pos.length / 3, type: 'VEC3', min: lo, max: hi },
      { bufferView: 1, componentType: 5125, count: idx.length, type: 'SCALAR' },
    ],
  };
  let js = text(JSON.stringify(json));
  const pad = (4 - (js.length % 4)) % 4;
  js = Uint8Array.from([...js, ...Array(pad).fill(0x20)]);
  const bin = new Uint8Array(pos.byteLength + idx.byteLength);
  bin.set(new Uint8Array(pos.buffer), 0);
  bin.set(new Uint8Array(idx.buffer), pos.byteLength);
  const out = new Uint8Array(12 + 8 + js.length + 8 + bin.length);
  const dv = new DataView(out.buffer);
  dv.setUint32(0, 0x46546c67, true); // 'glTF'
  dv.setUint32(4, 2, true);
  dv.setUint32(8, out.length, true);
  dv.setUint32(12, js.length, true);
  dv.setUint32(16, 0x4e4f534a, true); // 'JSON'
  out.set(js, 20);
  dv.setUint32(20 + js.length, bin.length, true);
  dv.setUint32(24 + js.length, 0x004e4942, true); // 'BIN\0'
  out.set(bin, 28 + js.length);
  return out;
}

const FORMATS: { name: string; file: string; write: (m: Tri) => Uint8Array; keepsIndices: boolean }[] = [
  { name: 'OBJ', file: 'mesh.obj', write: objBytes, keepsIndices: true },
  { name: 'ASCII PLY', file: 'mesh.ply', write: plyAscii, keepsIndices: true },
  { name: 'binary PLY', file: 'mesh.ply', write: plyBinary, keepsIndices: true },
  { name: 'ASCII STL', file: 'mesh.stl', write: stlAscii, keepsIndices: false },
  { name: 'binary STL', file: 'mesh.stl', write: stlBinary, keepsIndices: false },
  { name: 'GLB', file: 'mesh.glb', write: glb, keepsIndices: true },
];

/** The corner positions of every triangle, as strings, in face order. */
function corners(positions: ArrayLike<number>, faces: ArrayLike<number>): string[] {
  const out: string[] = [];
  for (let k = 0; k < faces.length; k++) out.push(`${positions[3 * faces[k]]},${positions[3 * faces[k] + 1]},${positions[3 * faces[k] + 2]}`);
  return out;
}

/** A value with finite positions and indices in range, or the editor's / library's typed error. */
function expectMeshOrTypedError(o: Outcome, file: string, seen: Set<string>): void {
  seen.add(o.kind === 'value' ? 'mesh' : String(o.code));
  if (o.kind === 'threw') {
    const typed = (o.ctor === 'ImportError' && o.chain.includes('SomiglianaError')) || (o.ctor === 'ObjError' && o.code === 'bad-obj');
    expect(typed, seeded(`reading ${file} threw ${o.ctor} (${String(o.code)}): ${o.message}`)).toBe(true);
    expect(typeof o.code).toBe('string');
    expect(o.message).toContain(file);
    return;
  }
  const m = o.value as { positions: number[]; faces: number[] };
  const n = m.positions.length / 3;
  expect(m.positions.every(Number.isFinite), seeded(`${file}: non-finite position accepted`)).toBe(true);
  expect(m.faces.length % 3, seeded(`${file}: ${m.faces.length} face indices`)).toBe(0);
  expect(m.faces.every((i) => Number.isInteger(i) && i >= 0 && i < n), seeded(`${file}: face index out of range accepted`)).toBe(true);
}

describe('editor import path (fast-check, bounded)', () => {
  it('random meshes round-trip through OBJ, PLY, STL and GLB', async () => {
    await fc.assert(
      fc.asyncProperty(triMesh, fc.constantFrom(...FORMATS), async (m, fmt) => {
        const o = await io.call('readBytes', fmt.file, fmt.write(m));
        expect(o.kind, seeded(`${fmt.name}: ${o.kind === 'threw' ? o.message : ''}`)).toBe('value');
        const got = (o as { value: { positions: number[]; faces: number[] } }).value;
        expect(corners(got.positions, got.faces), fmt.name).toEqual(corners(m.positions, m.faces));
        if (fmt.keepsIndices) {
          expect(got.positions, fmt.name).toEqual(m.positions);
          expect(got.faces, fmt.name).toEqual(m.faces);
        }
      }),
      params(300),
    );
  });

  it('random bytes under every extension: a mesh or a typed error, never a hang', async () => {
    const ext = fc.constantFrom('obj', 'ply', 'stl', 'gltf', 'glb', 'OBJ', 'txt', '');
    const seen = new Set<string>();
    const head = fc.constantFrom('', 'ply\n', 'ply\nformat ascii 1.0\n', 'solid x\n', 'glTF', '{"asset":{"version":"2.0"}', 'v 1 2 3\n', '\u0000');
    await fc.assert(
      fc.asyncProperty(ext, head, fc.uint8Array({ maxLength: 600 }), async (e, h, bytes) => {
        const file = `fuzz.${e}`;
        const all = new Uint8Array([...text(h), ...bytes]);
        expectMeshOrTypedError(await io.call('readBytes', file, all), file, seen);
      }),
      params(600),
    );
    // The generator reaches the readers' failures, not only the unsupported extensions.
    for (const code of ['unsupported-format', 'unreadable-file', 'bad-obj']) expect(seen, code).toContain(code);
  });

  it('valid files with bytes changed, inserted or cut off: a mesh or a typed error, never a hang', async () => {
    const seen = new Set<string>();
    const edit = fc.record({ at: fc.nat(), kind: fc.constantFrom('set', 'insert', 'cut'), bytes: fc.uint8Array({ minLength: 1, maxLength: 8 }) });
    await fc.assert(
      fc.asyncProperty(triMesh, fc.constantFrom(...FORMATS), fc.array(edit, { minLength: 1, maxLength: 4 }), async (m, fmt, edits) => {
        let b = Array.from(fmt.write(m));
        for (const { at, kind, bytes } of edits) {
          const i = at % (b.length + 1);
          if (kind === 'set') b.splice(i, bytes.length, ...bytes);
          else if (kind === 'insert') b.splice(i, 0, ...bytes);
          else b = b.slice(0, i);
        }
        const file = fmt.file;
        expectMeshOrTypedError(await io.call('readBytes', file, Uint8Array.from(b)), file, seen);
      }),
      params(600),
    );
    for (const code of ['mesh', 'unreadable-file', 'bad-obj']) expect(seen, code).toContain(code);
  });
});
