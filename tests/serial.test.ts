// CageDeformer.toBytes / CageDeformer.fromBytes through the real wasm core, in Node: coordinates
// read back (also from a file) deform bit for bit as the computed ones for every method, both
// precisions, 2D and 3D, shards included; corrupted, truncated, other-version and other-cage
// bytes are refused with typed errors (random flips and cuts: tests/prop-serial.test.ts).
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { Cage, CageDeformer, SomiglianaError, init } from '../web/src/index.ts';
import type { Method } from '../web/src/index.ts';
import { CUBE, CUBE_FACES, L_SHAPE, expectError } from './helpers.ts';

beforeAll(async () => {
  await init();
});

const METHODS: Method[] = ['somigliana', 'green', 'mvc'];

/** Points strictly inside the L (2D) or the cube [0, 2]³ (3D). */
function inner(dim: 2 | 3, n: number): number[] {
  const p: number[] = [];
  for (let i = 0; i < n; i++) {
    const t = (i + 0.5) / n;
    if (dim === 2) p.push(0.2 + 0.6 * t, 0.3 + 2.4 * ((i * 7) % n) / n);
    else p.push(0.1 + 1.8 * t, 0.1 + 1.8 * (((i * 7) % n) / n), 0.1 + 1.8 * (((i * 3) % n) / n));
  }
  return p;
}

function cageOf(dim: 2 | 3): Cage {
  return dim === 2 ? Cage.polygon(L_SHAPE) : Cage.mesh(CUBE, CUBE_FACES);
}

function moved(rest: number[]): number[] {
  return rest.map((x, i) => x * 1.2 + 0.1 * Math.sin(i) + (i % 3 === 0 ? 0.2 : 0));
}

const bits = (a: Float64Array): string => Buffer.from(a.buffer).toString('hex');

describe('toBytes / fromBytes', () => {
  for (const dim of [2, 3] as const) {
    for (const method of METHODS) {
      for (const precision of ['f32', 'f64'] as const) {
        it(`${dim}D ${method} ${precision}: read back, it deforms bit-identically`, () => {
          using cage = cageOf(dim);
          const pts = inner(dim, 40);
          using d = CageDeformer.create(cage, pts, { method, precision, range: [5, 37] });
          const bytes = d.toBytes();
          expect(bytes.length).toBe(d.bytes + 88);
          using back = CageDeformer.fromBytes(cage, bytes);
          expect([back.method, back.dim, back.start, back.count, back.rowLength, back.bytes]).toEqual([method, dim, 5, 32, d.rowLength, d.bytes]);
          const rest = dim === 2 ? L_SHAPE : CUBE;
          for (const params of [{}, { blend: 0.7, sigma: 1, nu: 0.2 }]) {
            expect(bits(back.deformF64(moved(rest), params))).toBe(bits(d.deformF64(moved(rest), params)));
            expect(Buffer.from(back.deform(moved(rest), params).buffer)).toEqual(Buffer.from(d.deform(moved(rest), params).buffer));
          }
          expect(bits(back.row(7))).toBe(bits(d.row(7)));
        });
      }
    }
  }

  it('a file written in one process state is read back (Node users store the bytes on disk)', () => {
    using cage = cageOf(3);
    using d = CageDeformer.create(cage, inner(3, 20));
    const file = join(mkdtempSync(join(tmpdir(), 'somigliana-serial-')), 'coords.bin');
    writeFileSync(file, d.toBytes());
    const buf = readFileSync(file);
    // An ArrayBuffer works as well as a Uint8Array.
    using back = CageDeformer.fromBytes(cage, buf.buffer.slice(buf.byteOffset, buf.byteOffset + buf.byteLength));
    expect(bits(back.deformF64(moved(CUBE)))).toBe(bits(d.deformF64(moved(CUBE))));
  });

  it('refuses corrupted, truncated, foreign, other-version and other-cage bytes with typed errors', () => {
    using cage = cageOf(3);
    using d = CageDeformer.create(cage, inner(3, 10), { method: 'green' });
    const b = d.toBytes();
    const flipped = b.slice();
    flipped[200] ^= 0x10;
    expectError(() => CageDeformer.fromBytes(cage, flipped), SomiglianaError, 'bad-bytes', /^CageDeformer\.fromBytes: the buffer is corrupted: its checksum does not match/);
    expectError(() => CageDeformer.fromBytes(cage, b.subarray(0, b.length - 1)), SomiglianaError, 'bad-bytes', /truncated or has extra bytes/);
    expectError(() => CageDeformer.fromBytes(cage, b.subarray(0, 40)), SomiglianaError, 'bad-bytes', /truncated: 40 bytes/);
    expectError(() => CageDeformer.fromBytes(cage, new TextEncoder().encode('v 0 0 0\n')), SomiglianaError, 'bad-bytes', /not stored coordinates/);
    const otherFormat = b.slice();
    otherFormat[8] = 9;
    expectError(() => CageDeformer.fromBytes(cage, otherFormat), SomiglianaError, 'version-mismatch', /byte format version 9; this library reads version 1/);
    const otherLibrary = b.slice();
    otherLibrary.set(new TextEncoder().encode('9.9.9'), 12);
    expectError(() => CageDeformer.fromBytes(cage, otherLibrary), SomiglianaError, 'version-mismatch', /library version 9\.9\.9; this is version \d+\.\d+\.\d+/);
    using bigger = Cage.mesh(CUBE.map((x) => x * 1.5), CUBE_FACES);
    expectError(() => CageDeformer.fromBytes(bigger, b), SomiglianaError, 'cage-mismatch', /for another cage/);
    using square = Cage.polygon([0, 0, 1, 0, 1, 1, 0, 1]);
    expectError(() => CageDeformer.fromBytes(square, b), SomiglianaError, 'cage-mismatch', /3D cage of 8 vertices and 12 faces; this cage is 2D/);
    expectError(() => CageDeformer.fromBytes(cage, [1, 2, 3] as unknown as Uint8Array), SomiglianaError, 'bad-argument', /Uint8Array or an ArrayBuffer/);
    // A disposed deformer or cage is said as such.
    const gone = CageDeformer.create(cage, inner(3, 4));
    gone.dispose();
    expectError(() => gone.toBytes(), SomiglianaError, 'disposed', /CageDeformer\.toBytes/);
  });
});
