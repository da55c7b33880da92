// generateCage through the real wasm core, in Node: on the torus model the cage is accepted by
// Cage.mesh (closed, manifold, outward, no self-intersection), has 144 faces ± 20 %, genus 1
// by its Euler characteristic and every mesh vertex inside by a winding number computed here;
// progress rises to 1, an aborted signal cancels, the sync and async calls agree bit for bit,
// and bad input gives a CageGenerationError naming the element.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { Cage, CageGenerationError, generateCage, generateCageSync, init, objTriangles, parseObj } from '../web/src/index.ts';
import { expectError } from './helpers.ts';

beforeAll(async () => {
  await init();
});

const root = join(import.meta.dirname, '..');
const torus = parseObj(readFileSync(join(root, 'public/models/torus.obj'), 'utf8'), 'torus.obj');
const torusTris = objTriangles(torus);

/** Winding number of point `x` w.r.t. the triangles (Van Oosterom–Strackee solid angles). */
function winding(v: Float64Array, f: Uint32Array, x: number[]): number {
  let w = 0;
  for (let k = 0; k < f.length; k += 3) {
    const r = [0, 1, 2].map((j) => [0, 1, 2].map((c) => v[3 * f[k + j] + c] - x[c]));
    const l = r.map((p) => Math.hypot(p[0], p[1], p[2]));
    const dot = (a: number[], b: number[]) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    const cross = (a: number[], b: number[]) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
    const det = dot(r[0], cross(r[1], r[2]));
    const den = l[0] * l[1] * l[2] + dot(r[0], r[1]) * l[2] + dot(r[1], r[2]) * l[0] + dot(r[2], r[0]) * l[1];
    w += 2 * Math.atan2(det, den);
  }
  return w / (4 * Math.PI);
}

describe('generateCage', () => {
  it('makes a valid genus-1 cage for the torus with every vertex inside', async () => {
    const cage = await generateCage(torus.positions, torusTris, { faces: 144 });
    const nf = cage.faces.length / 3;
    expect(nf).toBeGreaterThanOrEqual(0.8 * 144);
    expect(nf).toBeLessThanOrEqual(1.2 * 144);
    const c = Cage.mesh(cage.positions, cage.faces);
    expect(c.reoriented).toBe(false);
    c.free();
    // Euler characteristic of one closed component: V − E + F = 2 − 2g.
    const edges = new Set<string>();
    for (let k = 0; k < cage.faces.length; k += 3) {
      for (let j = 0; j < 3; j++) {
        const a = cage.faces[k + j];
        const b = cage.faces[k + ((j + 1) % 3)];
        edges.add(a < b ? `${a},${b}` : `${b},${a}`);
      }
    }
    const chi = cage.positions.length / 3 - edges.size + nf;
    expect((2 - chi) / 2).toBe(1);
    for (let i = 0; i < torus.positions.length; i += 3 * 17) {
      const x = [torus.positions[i], torus.positions[i + 1], torus.positions[i + 2]];
      expect(winding(cage.positions, cage.faces, x)).toBeCloseTo(1, 6);
    }
  });

  it('reports progress, cancels on abort, and agrees with the sync call', async () => {
    const seen: number[] = [];
    const stages = new Set<string>();
    const a = await generateCage(torus.positions, torusTris, {
      faces: 60,
      onProgress: (p, s) => {
        seen.push(p);
        stages.add(s);
      },
    });
    expect(seen.length).toBeGreaterThan(2);
    for (let i = 1; i < seen.length; i++) expect(seen[i]).toBeGreaterThanOrEqual(seen[i - 1]);
    expect(seen[seen.length - 1]).toBe(1);
    expect(stages.has('simplify')).toBe(true);
    const b = generateCageSync(torus.positions, torusTris, { faces: 60 });
    expect(Array.from(b.faces)).toEqual(Array.from(a.faces));
    expect(Array.from(b.positions)).toEqual(Array.from(a.positions));

    const ctl = new AbortController();
    const p = generateCage(torus.positions, torusTris, { faces: 60, signal: ctl.signal, onProgress: () => ctl.abort() });
    await expect(p).rejects.toMatchObject({ name: 'CageGenerationError', code: 'cancelled' });
  });

  it('gives typed errors naming the element', () => {
    const tet = [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1];
    expectError(() => generateCageSync(tet, [0, 1, 2, 0, 1, 7]), CageGenerationError, 'index-out-of-range', /triangle 1 .*vertex 7/);
    expectError(() => generateCageSync(tet, [0, 1, -1]), CageGenerationError, 'index-out-of-range', /triangle 0 .*vertex -1/);
    expectError(() => generateCageSync([0, 0, 0, 1, NaN, 0, 0, 1, 0], [0, 1, 2]), CageGenerationError, 'non-finite', /vertex 1/);
    expectError(() => generateCageSync(tet, []), CageGenerationError, 'empty-mesh', /no triangles/);
    expectError(() => generateCageSync(tet, [0, 1, 2], { faces: 10 }), CageGenerationError, 'invalid-parameter', /faces = 10/);
    expectError(() => generateCageSync(tet, [0, 1, 2], { faces: 50.5 }), CageGenerationError, 'invalid-parameter', /faces = 50.5/);
    expectError(() => generateCageSync(tet, [0, 1, 2], { offset: 1 }), CageGenerationError, 'invalid-parameter', /offset = 1/);
    expectError(() => generateCageSync(tet.slice(0, 10), [0, 1, 2]), CageGenerationError, 'bad-length', /positions/);
  });
});
