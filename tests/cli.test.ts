// The command line tool, run as a user runs it (node bin/somigliana.js …) on temporary files.
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { Cage, CageDeformer, init, parseObj } from '../web/src/index.ts';
import { expectCliError, runCli, writeIn } from './helpers.ts';

let dir: string;

const cli = (...args: string[]) => runCli(dir, ...args);
const write = (name: string, text: string): string => writeIn(dir, name, text);


const CAGE = 'v 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nf 1 2 3 4\n';
const DEFORMED = 'v 0 0 0\nv 2.4 0.3 0\nv 2.3 1.4 0\nv 0 1 0\nf 1 2 3 4\n';
const MESH = '# a small triangulated strip\nv 0.5 0.5 0\nv 1 0.4 0\nv 1.5 0.6 0\nv 1 0.8 0\nvt 0 0\nf 1/1 2/1 4/1\nf 2 3 4\n';

beforeAll(async () => {
  await init();
  dir = mkdtempSync(join(tmpdir(), 'somigliana-cli-'));
  write('cage.obj', CAGE);
  write('def.obj', DEFORMED);
  write('mesh.obj', MESH);
});

describe('somigliana deform (2D)', () => {
  it('writes the moved vertices in order, ≥ 9 significant digits, faces unchanged, matching the library', () => {
    const r = cli('deform', '--mesh', 'mesh.obj', '--cage', 'cage.obj', '--deformed-cage', 'def.obj', '--out', 'out.obj', '--blend', '0.5', '--sigma', '1');
    expect(r.err).toBe('');
    expect(r.code).toBe(0);
    const text = readFileSync(join(dir, 'out.obj'), 'utf8');
    const vLines = text.split('\n').filter((l) => l.startsWith('v '));
    expect(vLines).toHaveLength(4);
    for (const l of vLines) for (const x of l.split(' ').slice(1).filter((t) => Number(t) !== 0)) expect(x.replace(/^-|e.*$|\./g, '').replace(/^0+/, '').length).toBeGreaterThanOrEqual(9);
    // Everything but the v records is unchanged, in order.
    expect(text.split('\n').filter((l) => !l.startsWith('v '))).toEqual(MESH.split('\n').filter((l) => !l.startsWith('v ')));
    // Independent path: the library, in f64.
    const cage = Cage.polygon([0, 0, 2, 0, 2, 1, 0, 1]);
    const d = CageDeformer.create(cage, [0.5, 0.5, 1, 0.4, 1.5, 0.6, 1, 0.8], { precision: 'f64' });
    const want = d.deformF64([0, 0, 2.4, 0.3, 2.3, 1.4, 0, 1], { blend: 0.5, sigma: 1 });
    const got = parseObj(text).positions;
    for (let i = 0; i < 4; i++) {
      expect(Math.abs(got[3 * i] - want[2 * i])).toBeLessThan(1e-10);
      expect(Math.abs(got[3 * i + 1] - want[2 * i + 1])).toBeLessThan(1e-10);
      expect(got[3 * i + 2]).toBe(0);
    }
    // The points did move.
    expect(Math.abs(got[3] - 1)).toBeGreaterThan(0.05);
  });

  it('--json prints timings and the partition-of-unity error, for every method', () => {
    for (const method of ['somigliana', 'green', 'mvc']) {
      const r = cli('deform', '--mesh', 'mesh.obj', '--cage', 'cage.obj', '--deformed-cage', 'def.obj', '--out', `o-${method}.obj`, '--method', method, '--json');
      expect(r.code, r.err).toBe(0);
      const j = JSON.parse(r.out);
      expect(j.method).toBe(method);
      expect(j.dim).toBe(2);
      expect(j.points).toBe(4);
      expect(j.precomputeMs).toBeGreaterThanOrEqual(0);
      expect(j.deformMs).toBeGreaterThanOrEqual(0);
      expect(j.partitionOfUnityError).toBeLessThan(1e-12);
      expect(j.storedBytes).toBe(method === 'somigliana' ? 4 * 8 * (4 * 4 + 3 * 4) : method === 'green' ? 4 * 8 * 8 : 4 * 8 * 4);
    }
  });

  it('reads negative indices and v/vt/vn forms in cage faces', () => {
    write('negcage.obj', 'v 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf -4/1/1 -3/1/1 -2//1 -1/1\n');
    const r = cli('deform', '--mesh', 'mesh.obj', '--cage', 'negcage.obj', '--deformed-cage', 'def.obj', '--out', 'n.obj');
    expect(r.code, r.err).toBe(0);
    cli('deform', '--mesh', 'mesh.obj', '--cage', 'cage.obj', '--deformed-cage', 'def.obj', '--out', 'p0.obj');
    expect(readFileSync(join(dir, 'n.obj'), 'utf8')).toBe(readFileSync(join(dir, 'p0.obj'), 'utf8'));
  });

  it('accepts a closed l polyline as the 2D cage, and a clockwise one with a warning', () => {
    write('lcage.obj', 'v 0 0 0\nv 0 1 0\nv 2 1 0\nv 2 0 0\nl 1 2 3 4 1\n');
    write('ldef.obj', 'v 0 0 0\nv 0 1 0\nv 2.3 1.4 0\nv 2.4 0.3 0\nl 1 2 3 4 1\n');
    const r = cli('deform', '--mesh', 'mesh.obj', '--cage', 'lcage.obj', '--deformed-cage', 'ldef.obj', '--out', 'l.obj');
    expect(r.code).toBe(0);
    expect(r.err).toMatch(/warning: lcage\.obj: .*clockwise/);
    const a = parseObj(readFileSync(join(dir, 'l.obj'), 'utf8')).positions;
    cli('deform', '--mesh', 'mesh.obj', '--cage', 'cage.obj', '--deformed-cage', 'def.obj', '--out', 'p.obj');
    const b = parseObj(readFileSync(join(dir, 'p.obj'), 'utf8')).positions;
    for (let i = 0; i < a.length; i++) expect(Math.abs(a[i] - b[i])).toBeLessThan(1e-9);
  });
});

describe('CLI errors: non-zero exit and one line naming the file, the line and what is wrong', () => {
  const base = ['deform', '--mesh', 'mesh.obj', '--cage', 'cage.obj', '--deformed-cage', 'def.obj', '--out', 'x.obj'];
  const cases: [string, string[], RegExp][] = [
    ['ν out of range', [...base, '--nu', '0.5'], /--nu must be a number in \[0, 0\.5\), got '0\.5'/],
    ['ν not a number', [...base, '--nu', 'abc'], /--nu must be/],
    ['blend out of range', [...base, '--blend', '1.2'], /--blend must be a number in \[0, 1\]/],
    ['negative σ', [...base, '--sigma', '-1'], /--sigma must be a number ≥ 0/],
    ['unknown method', [...base, '--method', 'harmonic'], /--method must be somigliana, green or mvc/],
    ['unknown bulging', [...base, '--bulging', 'puffy'], /--bulging must be none, solid-angle or swept-volume/],
    ['unknown option', [...base, '--frobnicate', '1'], /unknown option '--frobnicate'/],
    ['missing value', [...base, '--nu'], /option --nu needs a value/],
    ['missing --out', base.slice(0, -2), /missing --out/],
    ['unknown command', ['bend'], /unknown command 'bend'/],
  ];
  for (const [name, args, msg] of cases) {
    it(name, () => {
      const r = cli(...args);
      expect(r.code).not.toBe(0);
      expect(r.err.trim().split('\n')).toHaveLength(1);
      expect(r.err).toMatch(msg);
    });
  }

  const files: [string, string, RegExp][] = [
    ['a bad coordinate', 'v 0 0 0\nv 2 zero 0\nv 2 1 0\nf 1 2 3\n', /bad\.obj:2: bad vertex coordinate 'zero'/],
    ['a face index out of range', 'v 0 0 0\nv 2 0 0\nv 2 1 0\nf 1 2 7\n', /bad\.obj:4: vertex index 7 refers to a vertex not defined/],
    ['index 0', 'v 0 0 0\nv 2 0 0\nv 2 1 0\nf 0 1 2\n', /bad\.obj:4: vertex index 0 is not valid/],
    ['a short vertex', 'v 0 0\n', /bad\.obj:1: vertex needs 3 coordinates, found 2/],
  ];
  for (const [name, text, msg] of files) {
    it(`mesh with ${name}`, () => {
      write('bad.obj', text);
      const r = cli('deform', '--mesh', 'bad.obj', '--cage', 'cage.obj', '--deformed-cage', 'def.obj', '--out', 'x.obj');
      expectCliError(r, 1, msg);
    });
  }

  it('a missing file', () => {
    const r = cli('deform', '--mesh', 'nope.obj', '--cage', 'cage.obj', '--deformed-cage', 'def.obj', '--out', 'x.obj');
    expect(r.code).toBe(1);
    expect(r.err).toMatch(/nope\.obj: cannot read \(ENOENT\)/);
  });

  const cages: [string, string, RegExp][] = [
    ['self-intersecting', 'v 0 0 0\nv 1 1 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 4\n', /edges 1–2 and 3–4 intersect .*\(numbered from 1 as in the OBJ file\)/],
    ['with a zero-length edge', 'v 0 0 0\nv 2 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3 4\n', /edge 2–3 has zero length .*\(numbered from 1 as in the OBJ file\)/],
    ['with two vertices', 'v 0 0 0\nv 2 0 0\nl 1 2 1\n', /2 vertices; at least 3/],
    ['an open polyline', 'v 0 0 0\nv 2 0 0\nv 2 1 0\nl 1 2 3\n', /polyline of a 2D cage must be closed/],
    ['two faces', 'v 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n', /one polygon face or one closed 'l' polyline; found 2 faces/],
  ];
  for (const [name, text, msg] of cages) {
    it(`a cage ${name}`, () => {
      write('badcage.obj', text);
      write('baddef.obj', text);
      const r = cli('deform', '--mesh', 'mesh.obj', '--cage', 'badcage.obj', '--deformed-cage', 'baddef.obj', '--out', 'x.obj');
      expectCliError(r, 1, msg);
    });
  }

  it('mesh points outside the cage (Somigliana), with the count and first indices', () => {
    write('far.obj', 'v 0.5 0.5 0\nv 3 3 0\nv 1 0.5 0\nv -1 0 0\n');
    const r = cli('deform', '--mesh', 'far.obj', '--cage', 'cage.obj', '--deformed-cage', 'def.obj', '--out', 'x.obj');
    expect(r.code).toBe(1);
    expect(r.err).toMatch(/2 of 4 points lie outside or on the cage \(first: 1, 3\)/);
    const m = cli('deform', '--mesh', 'far.obj', '--cage', 'cage.obj', '--deformed-cage', 'def.obj', '--out', 'x.obj', '--method', 'mvc');
    expect(m.code).toBe(0);
  });

  it('a deformed cage with another vertex count', () => {
    write('def3.obj', 'v 0 0 0\nv 2 0 0\nv 2 1 0\nf 1 2 3\n');
    const r = cli('deform', '--mesh', 'mesh.obj', '--cage', 'cage.obj', '--deformed-cage', 'def3.obj', '--out', 'x.obj');
    expect(r.code).toBe(1);
    expect(r.err).toMatch(/def3\.obj: the deformed cage has 3 vertices; the rest cage cage\.obj has 4/);
  });

  it('--help and --version', () => {
    expect(cli('--help').out).toMatch(/usage: somigliana deform/);
    expect(cli('--version').out.trim()).toMatch(/^\d+\.\d+\.\d+$/);
  });
});
