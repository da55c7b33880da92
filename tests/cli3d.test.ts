// The command line tool on 3D inputs, run as a user runs it (node bin/somigliana.js …) on
// temporary copies of the `bar` sample model and on broken variants of its cage.
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { Cage, CageDeformer, init, objTriangles, parseObj } from '../web/src/index.ts';
import { expectCliError, runCli, writeIn } from './helpers.ts';
import type { DeformParams, Method } from '../web/src/index.ts';

const MODELS = join(import.meta.dirname, '..', 'public', 'models');
let dir: string;

const cli = (...args: string[]) => runCli(dir, ...args);
const write = (name: string, text: string): string => writeIn(dir, name, text);


function read(name: string): string {
  return readFileSync(join(dir, name), 'utf8');
}

const model = (file: string) => readFileSync(join(MODELS, file), 'utf8');
const MESH = model('bar.obj');
const CAGE = model('bar.cage.obj');
const POSE = model('bar.pose-bend.obj');
const INFO = (JSON.parse(model('index.json')) as { name: string; meshVertices: number; cageVertices: number; cageFaces: number }[]).find((m) => m.name === 'bar')!;
const [N, V, F] = [INFO.meshVertices, INFO.cageVertices, INFO.cageFaces];

/** The cage OBJ with its `k`-th face (0-based) changed by `edit` (null: removed). */
function editFace(text: string, k: number, edit: (idx: string[]) => string[] | null): string {
  let f = 0;
  const out: string[] = [];
  for (const line of text.split('\n')) {
    if (line.startsWith('f ')) {
      const e = f++ === k ? edit(line.split(/\s+/).slice(1)) : line.split(/\s+/).slice(1);
      if (e) out.push(`f ${e.join(' ')}`);
    } else out.push(line);
  }
  return out.join('\n');
}

/** Positions and triangles of an OBJ, as the CLI reads them. */
function cageOf(text: string): { positions: Float64Array; faces: number[] } {
  const o = parseObj(text);
  return { positions: o.positions, faces: Array.from(objTriangles(o)) };
}

/** The `v` records of a small mesh: every `stride`-th vertex of the bar, `count` of them. */
function smallMesh(count: number, stride: number, moved: Record<number, string> = {}): string {
  const v = MESH.split('\n').filter((l) => l.startsWith('v '));
  return `# ${count} vertices of bar.obj\n${Array.from({ length: count }, (_, i) => moved[i] ?? v[i * stride]).join('\n')}\n`;
}

function significantDigits(tok: string): number {
  return tok.replace(/^[-+]/, '').replace(/e.*$/i, '').replace('.', '').replace(/^0+/, '').length;
}

beforeAll(async () => {
  await init();
  dir = mkdtempSync(join(tmpdir(), 'somigliana-cli3d-'));
  write('bar.obj', MESH);
  write('bar.cage.obj', CAGE);
  write('bend.obj', POSE);
  write('small.obj', smallMesh(60, 131));
  // Face 4 (the 5th `f` record) removed: its three edges become open.
  write('open.cage.obj', editFace(CAGE, 4, () => null));
  // Face 4 reversed: inconsistent with its neighbours.
  write('flip.cage.obj', editFace(CAGE, 4, ([a, b, c]) => [a, c, b]));
  // Every face reversed: an inside-out cage, accepted with a warning.
  let inv = CAGE;
  for (let k = 0; k < F; k++) inv = editFace(inv, k, ([a, b, c]) => [a, c, b]);
  write('inv.cage.obj', inv);
  write('square.obj', 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n');
  // The bend pose with one vertex too many (appended after the faces, which stay valid).
  write('big.pose.obj', `${POSE.trimEnd()}\nv 0 0 0\n`);
  // Vertices 1 and 3 of the small mesh moved outside the cage.
  write('far.obj', smallMesh(60, 131, { 1: 'v 5 0 0', 3: 'v 0 0 -3' }));
});

describe('somigliana deform (3D, the bar and its bend pose)', () => {
  const cases: [Method, number][] = [
    ['somigliana', 9 * V + 4 * F],
    ['green', V + F],
    ['mvc', V],
  ];
  for (const [method, rowLength] of cases) {
    it(`${method}: every vertex in order, ≥ 9 significant digits, faces unchanged, matching the library, --json`, () => {
      const r = cli('deform', '--mesh', 'bar.obj', '--cage', 'bar.cage.obj', '--deformed-cage', 'bend.obj', '--out', `out-${method}.obj`, '--method', method, '--json');
      expect(r.err).toBe('');
      expect(r.code).toBe(0);
      const text = read(`out-${method}.obj`);
      const vLines = text.split('\n').filter((l) => l.startsWith('v '));
      expect(vLines).toHaveLength(N);
      for (const l of vLines) {
        const tok = l.split(' ').slice(1);
        expect(tok).toHaveLength(3);
        for (const x of tok.filter((t) => Number(t) !== 0)) expect(significantDigits(x), l).toBeGreaterThanOrEqual(9);
      }
      // Every other line (comments, faces) is unchanged, in order.
      expect(text.split('\n').filter((l) => !l.startsWith('v '))).toEqual(MESH.split('\n').filter((l) => !l.startsWith('v ')));
      // Independent path: the library in f64, on every 16th vertex (each point is independent).
      const got = parseObj(text).positions;
      const mesh = parseObj(MESH).positions;
      const idx = Array.from({ length: Math.ceil(N / 16) }, (_, i) => 16 * i);
      const c = cageOf(CAGE);
      const d = CageDeformer.create(Cage.mesh(c.positions, c.faces), idx.flatMap((i) => [mesh[3 * i], mesh[3 * i + 1], mesh[3 * i + 2]]), { method, precision: 'f64' });
      const want = d.deformF64(parseObj(POSE).positions);
      let worst = 0;
      idx.forEach((i, j) => {
        for (let k = 0; k < 3; k++) worst = Math.max(worst, Math.abs(got[3 * i + k] - want[3 * j + k]));
      });
      expect(worst).toBeLessThan(1e-9);
      // The mesh did bend: the far end moved a lot.
      let moved = 0;
      for (let i = 0; i < got.length; i++) moved = Math.max(moved, Math.abs(got[i] - mesh[i]));
      expect(moved).toBeGreaterThan(0.5);
      // --json
      const j = JSON.parse(r.out);
      expect(j).toMatchObject({ method, dim: 3, points: N, cageVertices: V, cageFaces: F, out: `out-${method}.obj` });
      expect(j.params).toEqual({ nu: 0.3, blend: 0, bulging: 'swept-volume', sigma: 0, rotations: 'vertex' });
      expect(typeof j.precomputeMs).toBe('number');
      expect(j.precomputeMs).toBeGreaterThan(0);
      expect(typeof j.deformMs).toBe('number');
      expect(j.deformMs).toBeGreaterThanOrEqual(0);
      expect(j.storedBytes).toBe(8 * N * rowLength);
      expect(j.partitionOfUnityError).toBeGreaterThanOrEqual(0);
      expect(j.partitionOfUnityError).toBeLessThan(1e-6);
    });
  }

  it('--precision f32 stores 4·N·(9V+4F) bytes and gives nearly the same points', () => {
    const args = ['deform', '--mesh', 'small.obj', '--cage', 'bar.cage.obj', '--deformed-cage', 'bend.obj', '--json'];
    const a = cli(...args, '--out', 's32.obj', '--precision', 'f32');
    const b = cli(...args, '--out', 's64.obj');
    expect(a.code, a.err).toBe(0);
    expect(b.code, b.err).toBe(0);
    expect(JSON.parse(a.out).storedBytes).toBe(4 * 60 * (9 * V + 4 * F));
    expect(JSON.parse(b.out).storedBytes).toBe(8 * 60 * (9 * V + 4 * F));
    expect(JSON.parse(a.out).partitionOfUnityError).toBeLessThan(1e-6);
    const p = parseObj(read('s32.obj')).positions;
    const q = parseObj(read('s64.obj')).positions;
    expect(p.length).toBe(180);
    let worst = 0;
    for (let i = 0; i < p.length; i++) worst = Math.max(worst, Math.abs(p[i] - q[i]));
    expect(worst).toBeLessThan(1e-4);
  });

  it('passes ν, blend, bulging, σ and the rotation mode through to the library', () => {
    const params: DeformParams = { nu: 0.2, blend: 0.5, bulging: 'solid-angle', sigma: 1.5, rotations: 'point' };
    const r = cli('deform', '--mesh', 'small.obj', '--cage', 'bar.cage.obj', '--deformed-cage', 'bend.obj', '--out', 'p.obj', '--nu', '0.2', '--blend', '0.5', '--bulging', 'solid-angle', '--sigma', '1.5', '--rotations', 'point', '--json');
    expect(r.code, r.err).toBe(0);
    expect(JSON.parse(r.out).params).toEqual(params);
    const c = cageOf(CAGE);
    const d = CageDeformer.create(Cage.mesh(c.positions, c.faces), parseObj(read('small.obj')).positions, { precision: 'f64' });
    const want = d.deformF64(parseObj(POSE).positions, params);
    const got = parseObj(read('p.obj')).positions;
    let worst = 0;
    for (let i = 0; i < got.length; i++) worst = Math.max(worst, Math.abs(got[i] - want[i]));
    expect(worst).toBeLessThan(1e-9);
    // And they matter: the default parameters give other points.
    const plain = d.deformF64(parseObj(POSE).positions);
    let diff = 0;
    for (let i = 0; i < got.length; i++) diff = Math.max(diff, Math.abs(got[i] - plain[i]));
    expect(diff).toBeGreaterThan(1e-3);
  });

  it('an inside-out cage is used flipped, with one warning naming the file, and gives the same points', () => {
    const args = ['deform', '--mesh', 'small.obj', '--deformed-cage', 'bend.obj'];
    const a = cli(...args, '--cage', 'inv.cage.obj', '--out', 'inv.obj');
    const b = cli(...args, '--cage', 'bar.cage.obj', '--out', 'ok.obj');
    expect(a.code).toBe(0);
    expect(a.err.trim().split('\n')).toHaveLength(1);
    expect(a.err).toMatch(/^somigliana: warning: inv\.cage\.obj: the cage faces pointed inward; every face was flipped/);
    expect(b.err).toBe('');
    expect(read('inv.obj')).toBe(read('ok.obj'));
  });
});

describe('CLI errors on 3D inputs: non-zero exit and one stderr line naming the problem', () => {
  function expectOneLine(r: { code: number | null; err: string }, msg: RegExp) {
    expectCliError(r, 1, /^somigliana: /);
    expect(r.err).toMatch(msg);
  }

  it('a 3D mesh with a 2D cage', () => {
    const r = cli('deform', '--mesh', 'bar.obj', '--cage', 'square.obj', '--deformed-cage', 'square.obj', '--out', 'x.obj');
    expectOneLine(r, /bar\.obj: the mesh is 3D \(non-zero z\) but the cage square\.obj is 2D \(all z = 0\)/);
  });

  it('a cage with a face removed (open edges listed)', () => {
    const r = cli('deform', '--mesh', 'small.obj', '--cage', 'open.cage.obj', '--deformed-cage', 'bend.obj', '--out', 'x.obj');
    // The removed face was `f 4 5 7`: its neighbours keep the edges, named by the file's v records.
    expectOneLine(r, /open\.cage\.obj: cage is not closed: 3 edge\(s\) belong to a single face \(5–4, 4–7, 7–5\) \(numbered from 1 as in the OBJ file\)/);
  });

  it('a cage of two overlapping parts (faces named 1-based, as the library names them 0-based)', () => {
    // The bar's cage and a copy shifted by a third of its size: one OBJ with both parts.
    const c = cageOf(CAGE);
    const n = c.positions.length / 3;
    const shifted = Array.from(c.positions, (x, i) => (i % 3 === 1 ? x + 0.1 : x + 0.3));
    const text = [...Array.from({ length: 2 * n }, (_, i) => `v ${(i < n ? Array.from(c.positions.subarray(3 * i, 3 * i + 3)) : shifted.slice(3 * (i - n), 3 * (i - n) + 3)).join(' ')}`),
      ...Array.from({ length: (2 * c.faces.length) / 3 }, (_, k) => `f ${[0, 1, 2].map((j) => (k < c.faces.length / 3 ? c.faces[3 * k + j] : c.faces[3 * (k - c.faces.length / 3) + j] + n) + 1).join(' ')}`)].join('\n');
    write('two.cage.obj', text);
    const r = cli('deform', '--mesh', 'small.obj', '--cage', 'two.cage.obj', '--deformed-cage', 'two.cage.obj', '--out', 'x.obj');
    expectOneLine(r, /two\.cage\.obj: cage faces intersect: \d+ pair\(s\) of faces .*\(numbered from 1 as in the OBJ file\)/);
    let libMessage = '';
    try {
      Cage.mesh([...c.positions, ...shifted], [...c.faces, ...c.faces.map((i) => i + n)]);
    } catch (e) {
      libMessage = (e as Error).message;
    }
    const pairs = (m: string) => [...m.matchAll(/(\d+) and (\d+)/g)].map((x) => [Number(x[1]), Number(x[2])]);
    expect(pairs(libMessage).length).toBeGreaterThan(0);
    expect(pairs(r.err)).toEqual(pairs(libMessage).map(([a, b]) => [a + 1, b + 1]));
  });

  it('a cage with one face flipped', () => {
    const r = cli('deform', '--mesh', 'small.obj', '--cage', 'flip.cage.obj', '--deformed-cage', 'bend.obj', '--out', 'x.obj');
    expectOneLine(r, /flip\.cage\.obj: cage faces 1 and 5 have inconsistent orientation across their shared edge \(numbered from 1 as in the OBJ file\)/);
  });

  it('a deformed cage with another vertex count', () => {
    const r = cli('deform', '--mesh', 'small.obj', '--cage', 'bar.cage.obj', '--deformed-cage', 'big.pose.obj', '--out', 'x.obj');
    expectOneLine(r, /big\.pose\.obj: the deformed cage has 75 vertices; the rest cage bar\.cage\.obj has 74/);
  });

  it('mesh points outside the cage: Somigliana and Green refuse with the count and first indices, MVC deforms them', () => {
    for (const method of ['somigliana', 'green']) {
      const r = cli('deform', '--mesh', 'far.obj', '--cage', 'bar.cage.obj', '--deformed-cage', 'bend.obj', '--out', 'x.obj', '--method', method);
      expectOneLine(r, /2 of 60 points lie outside or on the cage \(first: 1, 3\)/);
    }
    const m = cli('deform', '--mesh', 'far.obj', '--cage', 'bar.cage.obj', '--deformed-cage', 'bend.obj', '--out', 'far-mvc.obj', '--method', 'mvc');
    expect(m.code, m.err).toBe(0);
    const out = parseObj(read('far-mvc.obj')).positions;
    expect(out.length).toBe(180);
    expect(out.every(Number.isFinite)).toBe(true);
  });

  it('a memory limit below one point refuses with the estimate; a larger one is met by smaller chunks', () => {
    const r = cli('deform', '--mesh', 'small.obj', '--cage', 'bar.cage.obj', '--deformed-cage', 'bend.obj', '--out', 'x.obj', '--memory-limit', '9000');
    // One point: (9·74 + 4·144) numbers × 8 bytes = 9 936 bytes.
    expectOneLine(r, /the coordinates would need about 9\.9 kB even one point at a time but the memory limit is 9\.0 kB/);
    // 60 points would need 596 160 bytes at once: 100 000 bytes hold chunks of 10 (one thread).
    const ok = cli('deform', '--mesh', 'small.obj', '--cage', 'bar.cage.obj', '--deformed-cage', 'bend.obj', '--out', 'lim.obj', '--memory-limit', '100000', '--threads', '1', '--json');
    expect(ok.code, ok.err).toBe(0);
    expect(JSON.parse(ok.out)).toMatchObject({ chunkPoints: 10, chunks: 6, chunkBytes: 99360, storedBytes: 596160 });
    cli('deform', '--mesh', 'small.obj', '--cage', 'bar.cage.obj', '--deformed-cage', 'bend.obj', '--out', 'nolim.obj');
    expect(read('lim.obj')).toBe(read('nolim.obj'));
  });
});

// Cage validation errors name the cage file, like every other file error.
describe('3D cage validation errors name the cage file', () => {
  for (const file of ['open.cage.obj', 'flip.cage.obj']) {
    it(file, () => {
      const r = cli('deform', '--mesh', 'small.obj', '--cage', file, '--deformed-cage', 'bend.obj', '--out', 'x.obj');
      expect(r.code).toBe(1);
      expect(r.err).toMatch(new RegExp(file.replace(/\./g, '\\.')));
    });
  }
});
