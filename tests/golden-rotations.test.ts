// Golden cases of the point rotations (tests/golden-rotations, provenance in its README)
// through the wasm API, with f64 and f32 storage; the native engine runs the same cases in
// wasm-core/tests/golden_rotations.rs.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { Cage, CageDeformer, init, type Bulging } from '../web/src/index.ts';

interface Case {
  name: string;
  dim: 2 | 3;
  nu: number;
  blend: number;
  bulging: Bulging;
  sigma: number;
  cage: number[];
  faces: number[];
  deformed: number[];
  points: number[];
  expected: number[];
}

function readCases(): Case[] {
  const text = readFileSync(join(import.meta.dirname, 'golden-rotations', 'cases.txt'), 'utf8');
  const cases: Case[] = [];
  for (const line of text.split('\n')) {
    const t = line.trim().split(/\s+/);
    if (!t[0] || t[0].startsWith('#')) continue;
    if (t[0] === 'case') {
      cases.push({ name: t[1], dim: Number(t[2]) as 2 | 3, nu: Number(t[3]), blend: Number(t[4]), bulging: t[5] as Bulging, sigma: Number(t[6]), cage: [], faces: [], deformed: [], points: [], expected: [] });
    } else {
      const c = cases[cases.length - 1] as unknown as Record<string, number[]>;
      c[t[0]] = t.slice(1).map(Number);
    }
  }
  return cases;
}

const diagonal = (dim: number, v: number[]) => {
  let d2 = 0;
  for (let k = 0; k < dim; k++) {
    const xs = v.filter((_, i) => i % dim === k);
    d2 += (Math.max(...xs) - Math.min(...xs)) ** 2;
  }
  return Math.sqrt(d2);
};

const worst = (a: ArrayLike<number>, b: number[]) => b.reduce((m, x, i) => Math.max(m, Math.abs(a[i] - x)), 0);

beforeAll(async () => {
  await init();
});

describe('golden point-rotation cases through the wasm API', () => {
  const cases = readCases();
  it('reads every case', () => {
    expect(cases).toHaveLength(7);
    for (const c of cases) expect(c.expected).toHaveLength(c.points.length);
  });
  for (const c of cases) {
    it(`${c.name}: f64 within 1e-9 and f32 within 2e-6 of the diagonal; vertex rotations differ`, () => {
      const cage = c.dim === 2 ? Cage.polygon(c.cage) : Cage.mesh(c.cage, c.faces);
      const d = diagonal(c.dim, c.cage);
      const params = { nu: c.nu, blend: c.blend, bulging: c.bulging, sigma: c.sigma, rotations: 'point' as const };
      const d64 = CageDeformer.create(cage, c.points, { precision: 'f64' });
      expect(worst(d64.deformF64(c.deformed, params), c.expected)).toBeLessThanOrEqual(1e-9 * d);
      expect(worst(d64.deformF64(c.deformed, { ...params, rotations: 'vertex' }), c.expected)).toBeGreaterThan(1e-3 * d);
      d64.dispose();
      const d32 = CageDeformer.create(cage, c.points);
      expect(worst(d32.deform(c.deformed, params), c.expected)).toBeLessThanOrEqual(2e-6 * d);
      d32.dispose();
      cage.dispose();
    });
  }
});
