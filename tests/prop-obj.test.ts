// Property tests of the library's OBJ reader and writer (web/src/obj.ts):
// - random meshes written as OBJ (every index form, negative indices, comments, records the
//   reader keeps verbatim) read back to the same positions, polygons and polylines;
// - writeObj puts moved vertices back (12 significant digits) and keeps every other line;
// - objTriangles fans every polygon, keeping its first vertex, order and orientation;
// - no text, arbitrary or OBJ-like, makes parseObj hang or throw anything but an ObjError
//   (code 'bad-obj') that names the file and a line of it.
import fc from 'fast-check';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { objTriangles, parseObj, writeObj } from '../web/src/index.ts';
import { BoundedModule, params, seeded } from './prop-support.ts';
import type { Outcome } from './prop-support.ts';

const reader = new BoundedModule(join(import.meta.dirname, '..', 'web', 'src', 'obj.ts'));
beforeAll(() => reader.load());
afterAll(() => reader.close());

interface RandomMesh {
  positions: number[][];
  faces: number[][];
  lines: number[][];
}

const coordinate = fc.oneof(
  fc.double({ noNaN: true, noDefaultInfinity: true, min: -1e6, max: 1e6 }),
  fc.integer({ min: -1000, max: 1000 }),
  fc.constantFrom(0, -0, 1e-300, -1e300, Number.MAX_VALUE, Number.MIN_VALUE),
);

/** A mesh with 1–30 vertices, polygons of 3–6 of them and polylines of 2–4. */
const mesh: fc.Arbitrary<RandomMesh> = fc.integer({ min: 1, max: 30 }).chain((n) =>
  fc.record({
    positions: fc.array(fc.tuple(coordinate, coordinate, coordinate), { minLength: n, maxLength: n }),
    faces: fc.array(fc.array(fc.nat(n - 1), { minLength: 3, maxLength: 6 }), { maxLength: 40 }),
    lines: fc.array(fc.array(fc.nat(n - 1), { minLength: 2, maxLength: 4 }), { maxLength: 5 }),
  }),
);

/** How one index is written: 1-based or negative, with or without texture/normal parts. */
const indexForm = fc.record({ negative: fc.boolean(), suffix: fc.constantFrom('', '/1', '//1', '/1/1') });

/** OBJ text of `m`: records after the vertices they use, with noise the reader ignores. */
function writeRandomObj(m: RandomMesh, forms: { negative: boolean; suffix: string }[], noise: string[], crlf: boolean): string {
  const out: string[] = ['# random mesh', 'o thing', 'vt 0 0', 'vn 0 0 1'];
  let f = 0;
  const ref = (i: number, count: number) => {
    const form = forms[f++ % forms.length];
    return `${form.negative ? i - count : i + 1}${form.suffix}`;
  };
  m.positions.forEach((p, i) => {
    out.push(`v ${p.map(String).join(' ')}${i % 3 === 0 ? ' 1' : ''}`);
    if (noise.length) out.push(noise[i % noise.length]);
  });
  const count = m.positions.length;
  for (const face of m.faces) out.push(`f ${face.map((i) => ref(i, count)).join(' ')}`);
  for (const line of m.lines) out.push(`l ${line.map((i) => ref(i, count)).join('  ')}   # polyline`);
  return out.join(crlf ? '\r\n' : '\n');
}

/** Lines the reader must skip: comments, blank lines, records it does not interpret. */
const noiseLine = fc.constantFrom('', '   ', '# f 1 2 3', 'g group', 's off', 'usemtl red', 'mtllib a.mtl', 'vt 0.5 0.5', 'vn 1 0 0', 'vp 0.1');

describe('OBJ round trip (fast-check)', () => {
  it('random meshes written as OBJ read back to the same positions, polygons and polylines', () => {
    fc.assert(
      fc.property(mesh, fc.array(indexForm, { minLength: 1, maxLength: 4 }), fc.array(noiseLine, { maxLength: 3 }), fc.boolean(), (m, forms, noise, crlf) => {
        const d = parseObj(writeRandomObj(m, forms, noise, crlf), 'random.obj');
        expect(Array.from(d.positions)).toEqual(m.positions.flat().map((x) => (x === 0 ? 0 : x))); // String(-0) is "0"
        expect(d.faces).toEqual(m.faces);
        expect(d.lines).toEqual(m.lines);
        expect(d.dim).toBe(m.positions.every((p) => p[2] === 0) ? 2 : 3);
      }),
      params(300),
    );
  });

  it('writeObj puts moved vertices back and keeps every other line', () => {
    fc.assert(
      fc.property(
        mesh.chain((m) => fc.tuple(fc.constant(m), fc.array(fc.double({ noNaN: true, noDefaultInfinity: true, min: -1e6, max: 1e6 }), { minLength: 3 * m.positions.length, maxLength: 3 * m.positions.length }))),
        fc.array(noiseLine, { maxLength: 3 }),
        ([m, moved], noise) => {
          const text = writeRandomObj(m, [{ negative: false, suffix: '' }], noise, false);
          const d = parseObj(text, 'a.obj');
          const again = parseObj(writeObj(d, moved), 'b.obj');
          expect(again.faces).toEqual(d.faces);
          expect(again.lines).toEqual(d.lines);
          const bad = moved.findIndex((x, i) => !(Math.abs(again.positions[i] - x) <= 1e-11 * Math.abs(x)));
          expect(bad, seeded(`coordinate ${bad}: ${again.positions[bad]} written for ${moved[bad]}`)).toBe(-1);
          const keep = (t: string) => t.split('\n').filter((l) => !/^\s*v\s/.test(l));
          expect(keep(writeObj(d, moved))).toEqual(keep(text));
          // The wrong number of coordinates is refused, naming both counts.
          expect(() => writeObj(d, moved.slice(1))).toThrow(new RegExp(`${moved.length - 1} numbers given for ${m.positions.length} vertices`));
        },
      ),
      params(200),
    );
  });
});

describe('OBJ polygons as triangles (fast-check)', () => {
  it('objTriangles fans each polygon a b c d … into a b c, a c d, …, in file order', () => {
    fc.assert(
      fc.property(mesh, (m) => {
        const t = objTriangles(parseObj(writeRandomObj(m, [{ negative: false, suffix: '' }], [], false), 'fan.obj'));
        const want: number[] = [];
        for (const f of m.faces) for (let k = 1; k + 1 < f.length; k++) want.push(f[0], f[k], f[k + 1]);
        expect(t).toBeInstanceOf(Uint32Array);
        expect(Array.from(t)).toEqual(want);
        expect(t.length).toBe(3 * m.faces.reduce((n, f) => n + f.length - 2, 0));
      }),
      params(200),
    );
  });
});

/** The outcome of parseObj on `text` is a value or an ObjError naming the file and a line. */
function expectValueOrObjError(o: Outcome, text: string): void {
  if (o.kind === 'value') return;
  const lines = text.split(/\r?\n/).length;
  expect(o.ctor, seeded(`parseObj threw ${o.ctor}: ${o.message}`)).toBe('ObjError');
  expect(o.code).toBe('bad-obj');
  const m = /^fuzz\.obj:(\d+): \S/.exec(o.message);
  expect(m, seeded(`message does not name the file and line: ${o.message}`)).not.toBeNull();
  const line = Number(m![1]);
  expect(line >= 1 && line <= lines, seeded(`line ${line} of ${lines}`)).toBe(true);
}

/** OBJ-like text: record keywords, numbers, indices in every form, junk, in random lines. */
const objToken = fc.oneof(
  fc.constantFrom('v', 'f', 'l', 'vt', 'vn', '#', 'g', 'o', 'V', 'F', '\t', '/', '//', '-', '+', '.', 'e', 'nan', 'inf', 'Infinity', '1e999', '0x10'),
  fc.integer({ min: -12, max: 12 }).map(String),
  fc.double().map(String),
  fc.tuple(fc.integer({ min: -5, max: 9 }), fc.constantFrom('/', '//', '/2/', '/x')).map(([i, s]) => `${i}${s}${i}`),
  fc.string({ maxLength: 4 }),
);
const objLike = fc.array(fc.array(objToken, { maxLength: 7 }).map((t) => t.join(' ')), { maxLength: 25 }).map((lines) => lines.join('\n'));

describe('OBJ reader on arbitrary input (fast-check, bounded)', () => {
  it('arbitrary strings: a value or an ObjError naming the line, never a hang or another error', async () => {
    await fc.assert(
      fc.asyncProperty(fc.string({ unit: 'binary', maxLength: 400 }), async (text) => {
        expectValueOrObjError(await reader.call('parseObj', text, 'fuzz.obj'), text);
      }),
      params(800),
    );
  });

  it('OBJ-like text: a value or an ObjError naming the line, never a hang or another error', async () => {
    await fc.assert(
      fc.asyncProperty(objLike, async (text) => {
        const o = await reader.call('parseObj', text, 'fuzz.obj');
        expectValueOrObjError(o, text);
        if (o.kind === 'value') {
          // Whatever was read is consistent: finite positions, indices of existing vertices.
          const d = o.value as { positions: Float64Array; faces: number[][]; lines: number[][] };
          const n = d.positions.length / 3;
          expect(d.positions.every(Number.isFinite)).toBe(true);
          for (const poly of [...d.faces, ...d.lines]) for (const i of poly) expect(Number.isInteger(i) && i >= 0 && i < n).toBe(true);
        }
      }),
      params(800),
    );
  });

  it('bytes decoded as text (UTF-8, invalid sequences included): the same', async () => {
    await fc.assert(
      fc.asyncProperty(fc.uint8Array({ maxLength: 400 }), async (bytes) => {
        const text = new TextDecoder().decode(bytes);
        expectValueOrObjError(await reader.call('parseObj', text, 'fuzz.obj'), text);
      }),
      params(400),
    );
  });

  it('very long lines and many records stay bounded', async () => {
    await fc.assert(
      fc.asyncProperty(fc.constantFrom('1', '9', '.', 'e', '-', ' '), fc.integer({ min: 1000, max: 50_000 }), fc.constantFrom('v ', 'f ', 'v 1 1 ', ''), async (ch, n, head) => {
        const text = `${head}${ch.repeat(n)}x`;
        expectValueOrObjError(await reader.call('parseObj', text, 'fuzz.obj'), text);
      }),
      params(40),
    );
  });
});
