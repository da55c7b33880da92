// The CLI's streamed OBJ reading and writing (bin/cli-obj.js) against the library's parseObj and
// writeObj on random files: the same positions, line count and error messages from the scan,
// and the same bytes from MeshWriter (the other lines copied from the file) as writeObj of the
// whole text, whatever the block sizes, line ends, spacing, comments and encoding faults.
import { appendFileSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { ObjError, parseObj, parseObjLine, writeObj } from '../web/src/index.ts';
import { rng } from './helpers.ts';

// bin/cli-obj.js is plain JavaScript (the package ships no types for the CLI): what the test uses of it.
interface MeshLayout {
  runs: Float64Array;
  bytes: number;
}
interface Writer {
  write(s: string | Uint8Array): void;
  close(): void;
  abandon(): void;
}
interface CliObj {
  scanMesh(path: string, lib: unknown, options?: { block?: number }): { positions: Float64Array; dim: 2 | 3; lines: number; layout: MeshLayout };
  vertexBytes(points: Float64Array, dim: 2 | 3): Uint8Array;
  BufferedWriter: new (path: string) => Writer;
  MeshWriter: new (path: string, layout: MeshLayout, writers: Writer[], block?: number) => { feed(blocks: Uint8Array[], count: number): void; finish(): void };
}
const { BufferedWriter, MeshWriter, scanMesh, vertexBytes } = (await import(new URL('../bin/cli-obj.js', import.meta.url).href)) as CliObj;

const lib = { parseObjLine, ObjError };
let dir: string;
beforeAll(() => {
  dir = mkdtempSync(join(tmpdir(), 'somigliana-cli-obj-'));
});

/** A random OBJ file as bytes: mostly valid records of every kind, some malformed ones. */
function randomObj(next: () => number, faults: boolean): Buffer {
  const pick = <T>(xs: T[]): T => xs[Math.floor(next() * xs.length)];
  const num = () =>
    pick([
      () => String(Math.floor(next() * 200) - 100),
      () => (next() * 10 - 5).toFixed(Math.floor(next() * 7)),
      () => (next() * 4 - 2).toExponential(3),
      () => `+${(next() * 3).toFixed(2)}`,
      () => `-.${Math.floor(next() * 999)}`,
      () => `${Math.floor(next() * 9)}.`,
      () => pick(['0', '-0', '007', '1E2']),
      () => String(next() * 8 - 4),
    ])();
  const eolStyle = pick(['\n', '\r\n', 'mixed']);
  const eol = () => (eolStyle === 'mixed' ? pick(['\n', '\r\n']) : eolStyle);
  const lines: (string | Buffer)[] = [];
  let n = 0;
  const count = Math.floor(next() * 60);
  for (let k = 0; k < count; k++) {
    const r = next();
    if (r < 0.4) {
      lines.push(`v ${num()} ${num()} ${num()}`);
      n++;
    } else if (r < 0.5) {
      lines.push(
        pick([
          `  v ${num()} ${num()} ${num()}`,
          `v\t${num()}\t${num()} ${num()}`,
          `v  ${num()} ${num()}  ${num()} `,
          `v ${num()} ${num()} ${num()} # a comment`,
          `v ${num()} ${num()} ${num()} 1`,
          `\u00a0v ${num()} ${num()} ${num()}`,
        ]),
      );
      n++;
    } else if (r < 0.65 && n > 0) {
      const idx = () => {
        const i = 1 + Math.floor(next() * n);
        const s = next() < 0.2 ? String(i - n - 1) : String(i);
        return s + pick(['', '', '/1', '//2', '/3/4']);
      };
      const m = 3 + Math.floor(next() * 3);
      lines.push(`${pick(['f ', 'f ', 'f  ', ' f '])}${Array.from({ length: m }, idx).join(' ')}`);
    } else if (r < 0.7 && n > 1) {
      lines.push(`l ${1 + Math.floor(next() * n)} ${1 + Math.floor(next() * n)}`);
    } else if (r < 0.96 || !faults) {
      lines.push(
        pick([
          'vt 0.5 0.25',
          'vn 0 0 1',
          '# a comment',
          '#',
          '',
          '   ',
          'o thing',
          'g group',
          's off',
          'usemtl stone',
          '# café',
          'vp 1',
          Buffer.from([0x23, 0x20, 0xff, 0xfe, 0x41]), // a comment that is not UTF-8
          Buffer.from([0x6f, 0x20, 0xc3]), // a name cut inside a UTF-8 sequence
        ]),
      );
    } else {
      lines.push(
        pick([
          'v 1 2',
          'v 1 x 2',
          `v 1e999 0 0`,
          'v',
          'v#',
          'f 1 2',
          `f 1 2 ${n + 1}`,
          'f 0 1 2',
          'f 1 a 2',
          'l 1',
          `v\u2003${num()} ${num()} ${num()}`,
        ]),
      );
    }
  }
  const parts: Buffer[] = [];
  if (next() < 0.1) parts.push(Buffer.from('\ufeff'));
  lines.forEach((l, i) => {
    parts.push(typeof l === 'string' ? Buffer.from(l) : l);
    if (i < lines.length - 1 || next() < 0.6) parts.push(Buffer.from(eol()));
  });
  return Buffer.concat(parts);
}

type Outcome = { error: string } | { positions: Float64Array; dim: number; lines: number };

function reference(text: string, path: string): Outcome {
  try {
    const d = parseObj(text, path);
    return { positions: d.positions, dim: d.dim, lines: d.text.length };
  } catch (e) {
    return { error: (e as Error).message };
  }
}

function scanned(path: string, block: number): Outcome & { layout?: MeshLayout } {
  try {
    const s = scanMesh(path, lib, { block });
    return { positions: s.positions, dim: s.dim, lines: s.lines, layout: s.layout };
  } catch (e) {
    return { error: (e as Error).message };
  }
}

/** Writes `poses` (xyz per vertex each) through MeshWriter in chunks of random sizes; the bytes written per pose. */
function written(path: string, layout: MeshLayout, poses: Float64Array[], next: () => number, block: number): Buffer[] {
  const outs = poses.map((_, i) => join(dir, `out-${i}.obj`));
  const writers = outs.map((p) => new BufferedWriter(p));
  const mw = new MeshWriter(path, layout, writers, block);
  const n = poses[0].length / 3;
  for (let a = 0; a < n; ) {
    const b = Math.min(n, a + 1 + Math.floor(next() * 7));
    mw.feed(poses.map((p) => vertexBytes(p.subarray(3 * a, 3 * b), 3)), b - a);
    a = b;
  }
  mw.finish();
  for (const w of writers) w.close();
  return outs.map((p) => readFileSync(p));
}

describe('scanMesh and MeshWriter agree with parseObj and writeObj', () => {
  it('random files (faults included): the same positions, dimension, line count and messages; the same bytes written', () => {
    const next = rng(18);
    let ok = 0;
    let failed = 0;
    for (let k = 0; k < 600; k++) {
      const bytes = randomObj(next, k % 3 === 0);
      const path = join(dir, `m${k}.obj`);
      writeFileSync(path, bytes);
      const block = [8, 33, 1 << 20][k % 3];
      const want = reference(bytes.toString('utf8'), path);
      const got = scanned(path, block);
      if ('error' in want) {
        expect(got, `file ${k}`).toEqual({ error: want.error });
        failed++;
        continue;
      }
      expect('error' in got ? got.error : null, `file ${k}`).toBe(null);
      if ('error' in got) continue;
      expect(Buffer.from(got.positions.buffer).equals(Buffer.from(want.positions.buffer)), `file ${k} positions`).toBe(true);
      expect([got.dim, got.lines], `file ${k}`).toEqual([want.dim, want.lines]);
      // Two poses, so that each block is split where the file's other lines fall.
      const data = parseObj(bytes.toString('utf8'), path);
      const poses = [1.25, -0.5].map((s) => Float64Array.from(data.positions, (x, i) => s * x + i / 7));
      const out = written(path, got.layout!, poses, next, block);
      for (let p = 0; p < poses.length; p++) {
        expect(out[p].equals(Buffer.from(writeObj(data, poses[p], 3))), `file ${k} pose ${p}`).toBe(true);
      }
      ok++;
    }
    // Both kinds were tried in numbers.
    expect(ok).toBeGreaterThan(300);
    expect(failed).toBeGreaterThan(60);
  });

  it('a mesh that changes between the scan and the writing is an error, not a wrong file', () => {
    const path = join(dir, 'changing.obj');
    writeFileSync(path, 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n');
    const s = scanMesh(path, lib);
    appendFileSync(path, 'v 5 5 5\n');
    const w = new BufferedWriter(join(dir, 'changing-out.obj'));
    expect(() => new MeshWriter(path, s.layout, [w])).toThrow(/changing\.obj: the mesh changed while it was being deformed/);
    w.abandon();
  });
});
