// Golden cases from an independent implementation (tests/golden; its README is the provenance
// note): every case through the wasm API in Node and through the CLI, as users run them. The
// native engine runs the same cases in wasm-core/tests/golden.rs. Expected files are never
// edited by hand.
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { Cage, CageDeformer, init, objPositions, parseObj } from '../web/src/index.ts';
import type { Bulging, DeformParams, Method } from '../web/src/index.ts';
import { runCli } from './helpers.ts';

const GOLDEN = join(import.meta.dirname, 'golden');
/** f64 storage: ≤ 1e-9 × the cage's bounding-box diagonal (tests/golden/README.md). */
const TOL_F64 = 1e-9;
/** f32 storage: its rounding only (the cases stay below 4e-7 of the diagonal natively). */
const TOL_F32 = 2e-6;

interface Case {
  name: string;
  dim: 2 | 3;
  points: string;
  cage: string;
  deformed: string;
  expected: string;
  flags: string[];
  method: Method;
  params: DeformParams;
}

function cases(): Case[] {
  const [header, ...rows] = readFileSync(join(GOLDEN, 'cases.tsv'), 'utf8').trim().split('\n');
  expect(header.split('\t')).toEqual(['name', 'dim', 'points', 'cage', 'deformed_cage', 'expected', 'flags']);
  return rows.map((row) => {
    const [name, dim, points, cage, deformed, expected, flagText] = row.split('\t');
    const flags = flagText.trim().split(/\s+/);
    let method: Method = 'somigliana';
    const params: DeformParams = {};
    for (let k = 0; k < flags.length; k += 2) {
      const [flag, value] = [flags[k], flags[k + 1]];
      if (flag === '--method') method = value as Method;
      else if (flag === '--nu') params.nu = Number(value);
      else if (flag === '--blend') params.blend = Number(value);
      else if (flag === '--sigma') params.sigma = Number(value);
      else if (flag === '--bulging') params.bulging = value as Bulging;
      else throw new Error(`${name}: unknown flag ${flag}`);
    }
    return { name, dim: Number(dim) as 2 | 3, points, cage, deformed, expected, flags, method, params };
  });
}

const CASES = cases();
const read = (file: string) => parseObj(readFileSync(join(GOLDEN, file), 'utf8'), file);

/** Bounding-box diagonal of flat xyz positions. */
function diagonal(p: Float64Array): number {
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < p.length; i++) {
    lo[i % 3] = Math.min(lo[i % 3], p[i]);
    hi[i % 3] = Math.max(hi[i % 3], p[i]);
  }
  return Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
}

/** Largest distance between `got` (dim numbers per point) and the expected xyz points, over the diagonal. */
function deviation(got: ArrayLike<number>, dim: 2 | 3, expected: Float64Array, diag: number): number {
  expect(got.length / dim).toBe(expected.length / 3);
  let worst = 0;
  for (let i = 0; i < expected.length / 3; i++) {
    let d2 = 0;
    for (let k = 0; k < dim; k++) d2 += (got[dim * i + k] - expected[3 * i + k]) ** 2;
    expect(Number.isFinite(d2), `point ${i + 1} is not finite`).toBe(true);
    worst = Math.max(worst, Math.sqrt(d2) / diag);
  }
  return worst;
}

function makeCage(c: Case): Cage {
  const o = read(c.cage);
  const pos = objPositions(o, c.dim);
  if (c.dim === 2) {
    // A 2D cage is one polygon in vertex order.
    expect(o.faces).toEqual([Array.from({ length: pos.length / 2 }, (_, i) => i)]);
    return Cage.polygon(pos);
  }
  return Cage.mesh(pos, o.faces.flat());
}

beforeAll(async () => {
  await init();
});

it('tests/golden holds the 24 cases of its README, 2D and 3D, every method and blend', () => {
  expect(CASES.length).toBe(24);
  for (const dim of [2, 3]) {
    for (const m of ['green', 'mvc']) expect(CASES.some((c) => c.dim === dim && c.method === m)).toBe(true);
    for (const [blend, bulging] of [[0, 'swept-volume'], [0.3, 'solid-angle'], [0.7, 'swept-volume'], [1, 'none']]) {
      expect(CASES.some((c) => c.dim === dim && c.method === 'somigliana' && c.params.blend === blend && c.params.bulging === bulging)).toBe(true);
    }
  }
});

describe('golden cases through the wasm API', () => {
  for (const c of CASES) {
    for (const [precision, tol] of [['f64', TOL_F64], ['f32', TOL_F32]] as const) {
      it(`${c.name} (${precision} storage)`, () => {
        const cage = makeCage(c);
        const points = objPositions(read(c.points), c.dim);
        const deformer = CageDeformer.create(cage, points, { method: c.method, precision });
        try {
          const out = deformer.deformF64(objPositions(read(c.deformed), c.dim), c.params);
          const dev = deviation(out, c.dim, read(c.expected).positions, diagonal(read(c.cage).positions));
          expect(dev, `${c.name}: max |x − expected| / diagonal`).toBeLessThanOrEqual(tol);
        } finally {
          deformer.free();
          cage.free();
        }
      });
    }
  }
});

describe('golden cases through the CLI', () => {
  let out: string;
  beforeAll(() => {
    out = mkdtempSync(join(tmpdir(), 'somigliana-golden-'));
  });
  for (const c of CASES) {
    for (const [precision, tol] of [['f64', TOL_F64], ['f32', TOL_F32]] as const) {
      it(`${c.name} (--precision ${precision})`, () => {
        const file = join(out, `${c.name}-${precision}.obj`);
        const r = runCli(GOLDEN, 'deform', '--mesh', c.points, '--cage', c.cage, '--deformed-cage', c.deformed, '--out', file, '--precision', precision, ...c.flags);
        expect(r.err).toBe('');
        expect(r.code).toBe(0);
        const written = parseObj(readFileSync(file, 'utf8'), file);
        // The CLI keeps the points file's faces and writes xyz (z = 0 in 2D).
        expect(written.faces).toEqual(read(c.points).faces);
        const dev = deviation(objPositions(written, c.dim), c.dim, read(c.expected).positions, diagonal(read(c.cage).positions));
        expect(dev, `${c.name}: max |x − expected| / diagonal`).toBeLessThanOrEqual(tol);
      });
    }
  }
});
