// The `rotations` option (docs/math.md#point-rotations) through the library and the CLI.
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { Cage, CageDeformer, DEFAULT_PARAMS, SomiglianaError, init, parseObj } from '../web/src/index.ts';
import * as Q from '../scripts/quality-cases.mjs';
import { expectCliError, runCli, writeIn } from './helpers.ts';

let dir: string;

beforeAll(async () => {
  await init();
  dir = mkdtempSync(join(tmpdir(), 'somigliana-rotations-'));
});

/** The 2D bar of the quality benchmark bent 90° along an arc, with its sample lattice. */
function bentBar() {
  const poly = Q.barPolygon();
  const f = Q.arcBend(Math.PI / 2);
  return { rest: poly.flat(), bent: poly.map(f).flat(), points: Q.lattice2(40, 10).pts.flat() };
}

const outsideFraction = (cage: Cage, pts: ArrayLike<number>) => {
  const inside = cage.inside(pts);
  return inside.reduce((a, x) => a + (x ? 0 : 1), 0) / inside.length;
};

describe('rotations option', () => {
  it("defaults to the paper's vertex rotations, and an unknown mode is a typed error naming the modes", () => {
    expect(DEFAULT_PARAMS.rotations).toBe('vertex');
    const { rest, bent, points } = bentBar();
    const cage = Cage.polygon(rest);
    const d = CageDeformer.create(cage, points, { precision: 'f64' });
    expect(d.deformF64(bent, { blend: 1 })).toEqual(d.deformF64(bent, { blend: 1, rotations: 'vertex' }));
    const bad = () => d.deformF64(bent, { blend: 1, rotations: 'corner' as never });
    expect(bad).toThrow(SomiglianaError);
    expect(bad).toThrow(/unknown rotations mode 'corner'; expected vertex or point/);
    d.dispose();
    cage.dispose();
  });

  it('at blend 0 both modes are the global variant bit for bit; at blend 1 point rotations keep the bent bar inside its cage', () => {
    const { rest, bent, points } = bentBar();
    const cage = Cage.polygon(rest);
    const deformed = Cage.polygon(bent);
    for (const precision of ['f32', 'f64'] as const) {
      const d = CageDeformer.create(cage, points, { precision });
      expect(d.deform(bent, { blend: 0, rotations: 'point', sigma: 1 })).toEqual(d.deform(bent, { blend: 0, rotations: 'vertex', sigma: 1 }));
      const vertex = d.deformF64(bent, { blend: 1, rotations: 'vertex' });
      const point = d.deformF64(bent, { blend: 1, rotations: 'point' });
      // The paper's scheme pulls more than half of the lattice out of the bent cage; point
      // rotations leave only a few samples of the lattice's first and last columns (0.05 from
      // the end caps, where the global variant at blend 0 leaves some too) outside.
      expect(outsideFraction(deformed, vertex)).toBeGreaterThan(0.5);
      expect(outsideFraction(deformed, point)).toBeLessThanOrEqual(0.02);
      const inside = deformed.inside(point);
      const strays = [...inside.keys()].filter((i) => !inside[i]).map((i) => points[2 * i]);
      expect(strays.every((x) => x < 0.1 || x > 3.9)).toBe(true);
      // A frame built for one mode applies that mode.
      const frame = d.frame(bent, { blend: 1, rotations: 'point' });
      expect(d.deformF64(frame)).toEqual(point);
      frame.dispose();
      d.dispose();
    }
    deformed.dispose();
    cage.dispose();
  });
});

describe('somigliana deform --rotations', () => {
  const obj = (p: number[]) => {
    let s = '';
    for (let i = 0; i < p.length; i += 2) s += `v ${p[i]} ${p[i + 1]} 0\n`;
    return `${s}f ${Array.from({ length: p.length / 2 }, (_, i) => i + 1).join(' ')}\n`;
  };

  it('--rotations point gives what the library gives; a bad value is a usage error', () => {
    const { rest, bent, points } = bentBar();
    writeIn(dir, 'cage.obj', obj(rest));
    writeIn(dir, 'bent.obj', obj(bent));
    let mesh = '';
    for (let i = 0; i < points.length; i += 2) mesh += `v ${points[i]} ${points[i + 1]} 0\n`;
    writeIn(dir, 'mesh.obj', mesh);
    const base = ['deform', '--mesh', 'mesh.obj', '--cage', 'cage.obj', '--deformed-cage', 'bent.obj', '--blend', '1', '--quiet'];
    const r = runCli(dir, ...base, '--rotations', 'point', '--out', 'point.obj');
    expect(r.err).toBe('');
    expect(r.code).toBe(0);
    const got = parseObj(readFileSync(join(dir, 'point.obj'), 'utf8')).positions;
    const cage = Cage.polygon(rest);
    const d = CageDeformer.create(cage, points, { precision: 'f64' });
    const want = d.deformF64(bent, { blend: 1, rotations: 'point' });
    for (let i = 0; i < want.length / 2; i++) {
      expect(got[3 * i]).toBeCloseTo(want[2 * i], 8);
      expect(got[3 * i + 1]).toBeCloseTo(want[2 * i + 1], 8);
    }
    const vertex = d.deformF64(bent, { blend: 1 });
    expect(Math.abs(got[0] - vertex[0]) + Math.abs(got[1] - vertex[1])).toBeGreaterThan(1e-3);
    d.dispose();
    cage.dispose();
    expectCliError(runCli(dir, ...base, '--rotations', 'edge', '--out', 'x.obj'), 2, /--rotations must be vertex or point, got 'edge'/);
  });
});
