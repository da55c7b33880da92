// `somigliana cage`, run as a user runs it (node bin/somigliana.js …) on a temporary copy of the
// torus model: the written OBJ is a valid cage for `Cage.mesh` with the requested face count
// ± 20 % and every mesh vertex inside, `deform` accepts it, and bad arguments or files give one
// line naming what is wrong.
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { Cage, init, objTriangles, parseObj } from '../web/src/index.ts';
import { runCli, writeIn } from './helpers.ts';

const MODELS = join(import.meta.dirname, '..', 'public', 'models');
let dir: string;
const cli = (...args: string[]) => runCli(dir, ...args);

beforeAll(async () => {
  await init();
  dir = mkdtempSync(join(tmpdir(), 'somigliana-cli-cage-'));
  writeIn(dir, 'torus.obj', readFileSync(join(MODELS, 'torus.obj'), 'utf8'));
});

describe('somigliana cage', () => {
  it('writes a valid cage around the mesh that deform accepts', () => {
    const r = cli('cage', '--mesh', 'torus.obj', '--faces', '120', '--out', 'cage.obj', '--json');
    expect(r.err).toBe('');
    expect(r.code).toBe(0);
    const figures = JSON.parse(r.out) as { faces: number; vertices: number };
    const cage = parseObj(readFileSync(join(dir, 'cage.obj'), 'utf8'), 'cage.obj');
    const faces = objTriangles(cage);
    expect(faces.length / 3).toBe(figures.faces);
    expect(figures.faces).toBeGreaterThanOrEqual(96);
    expect(figures.faces).toBeLessThanOrEqual(144);
    const mesh = parseObj(readFileSync(join(dir, 'torus.obj'), 'utf8'), 'torus.obj');
    const c = Cage.mesh(cage.positions, faces);
    expect(c.reoriented).toBe(false);
    expect(Array.from(c.inside(mesh.positions)).every((x) => x === 1)).toBe(true);
    c.free();
    const d = cli('deform', '--mesh', 'torus.obj', '--cage', 'cage.obj', '--deformed-cage', 'cage.obj', '--out', 'rest.obj', '--quiet');
    expect(d.err).toBe('');
    expect(d.code).toBe(0);
  });

  it('the offset moves the cage out', () => {
    expect(cli('cage', '--mesh', 'torus.obj', '--faces', '60', '--out', 'a.obj').code).toBe(0);
    expect(cli('cage', '--mesh', 'torus.obj', '--faces', '60', '--offset', '0.1', '--out', 'b.obj').code).toBe(0);
    const extent = (name: string) => {
      const p = parseObj(readFileSync(join(dir, name), 'utf8'), name).positions;
      let m = 0;
      for (let i = 0; i < p.length; i += 3) m = Math.max(m, Math.hypot(p[i], p[i + 1]));
      return m;
    };
    expect(extent('b.obj')).toBeGreaterThan(extent('a.obj'));
  });

  it('rejects bad arguments and files with one line', () => {
    const cases: [string[], number, RegExp][] = [
      [['cage', '--faces', '100', '--out', 'x.obj'], 2, /missing --mesh/],
      [['cage', '--mesh', 'torus.obj'], 2, /missing --out/],
      [['cage', '--mesh', 'torus.obj', '--out', 'x.obj', '--faces', '10'], 2, /--faces must be a whole number/],
      [['cage', '--mesh', 'torus.obj', '--out', 'x.obj', '--faces', '9000'], 2, /--faces must be a whole number from 20 to 5000/],
      [['cage', '--mesh', 'torus.obj', '--out', 'x.obj', '--offset', '-1'], 2, /--offset must be a number from 0 to 0.25/],
      [['cage', '--mesh', 'torus.obj', '--out', 'x.obj', '--bogus'], 2, /unknown option '--bogus'/],
      [['cage', '--mesh', 'missing.obj', '--out', 'x.obj'], 1, /missing\.obj: cannot read/],
    ];
    writeIn(dir, 'points.obj', 'v 0 0 0\nv 1 0 0\n');
    cases.push([['cage', '--mesh', 'points.obj', '--out', 'x.obj'], 1, /points\.obj: the mesh has no faces/]);
    for (const [args, code, text] of cases) {
      const r = cli(...args);
      expect(r.code, args.join(' ')).toBe(code);
      expect(r.err, args.join(' ')).toMatch(text);
      expect(r.err.trim().split('\n')).toHaveLength(1);
    }
  });
});
