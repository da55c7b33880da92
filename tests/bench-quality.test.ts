// The quality benchmark's ideal maps (scripts/quality-cases.mjs) against their closed forms,
// its measures against exact areas and volumes, and its oracle (scripts/quality-oracle.mjs)
// against the engine: a wrong ideal would make every figure of `npm run bench:quality`
// meaningless, a wrong oracle its "unreachable" evidence.
import { describe, expect, it } from 'vitest';
import { Cage, CageDeformer, init } from '../web/src/index.ts';
import * as Q from '../scripts/quality-cases.mjs';
import * as O from '../scripts/quality-oracle.mjs';
import { rng } from './helpers.ts';

type Map2 = (p: Q.P2) => Q.P2;

/** Jacobian determinant of a 2D map by central differences. */
function det2(f: Map2, [x, y]: Q.P2, h = 1e-5): number {
  const [ax, ay] = f([x + h, y]);
  const [bx, by] = f([x - h, y]);
  const [cx, cy] = f([x, y + h]);
  const [dx, dy] = f([x, y - h]);
  return (((ax - bx) / (2 * h)) * ((cy - dy) / (2 * h)) - ((ay - by) / (2 * h)) * ((cx - dx) / (2 * h)));
}

describe('ideal maps', () => {
  const rand = rng(19);
  const samples2 = Array.from({ length: 50 }, () => [Q.BAR2.length * rand(), Q.BAR2.height * (rand() - 0.5)] as Q.P2);

  it('the arc bend: centre line to the arc of radius L/θ with its length, sections straight and normal, ρ − y from the centre, det = (ρ − y)/ρ', () => {
    for (const angle of [Math.PI / 2, 1, 2.5]) {
      const f = Q.arcBend(angle);
      const rho = Q.BAR2.length / angle;
      expect(f([0, 0])).toEqual([0, 0]);
      const end = f([Q.BAR2.length, 0]);
      expect(end[0]).toBeCloseTo(rho * Math.sin(angle), 12);
      expect(end[1]).toBeCloseTo(rho * (1 - Math.cos(angle)), 12);
      for (const [x, y] of samples2) {
        const p = f([x, y]);
        expect(Math.hypot(p[0], p[1] - rho)).toBeCloseTo(rho - y, 12);
        // The polar angle about the centre is x/ρ: arc length preserved on the centre line.
        expect(Math.atan2(p[0], rho - p[1])).toBeCloseTo(x / rho, 12);
        expect(det2(f, [x, y])).toBeCloseTo((rho - y) / rho, 8);
      }
      // The bar's area is preserved: ∫∫ (ρ − y)/ρ over a section symmetric in y.
      const lat = Q.lattice2(200, 50);
      const mapped = lat.pts.map(f).flat();
      const rest = Q.latticeArea(lat.pts.flat(), lat.nx, lat.ny);
      expect(Q.latticeArea(mapped, lat.nx, lat.ny) / rest).toBeCloseTo(1, 4);
    }
  });

  it('the 2D twist: sections turn by θ = angle·x/L about their midpoints, keep their length, det = cos θ − y θ′', () => {
    const angle = Math.PI / 3;
    const f = Q.twist2(angle);
    for (const [x, y] of samples2) {
      const t = (angle * x) / Q.BAR2.length;
      const [mx, my] = f([x, 0]);
      expect([mx, my]).toEqual([x, 0]);
      const p = f([x, y]);
      expect(Math.hypot(p[0] - x, p[1])).toBeCloseTo(Math.abs(y), 12);
      expect(Math.atan2(-(p[0] - x) * Math.sign(y), p[1] * Math.sign(y))).toBeCloseTo(t, 12);
      expect(det2(f, [x, y])).toBeCloseTo(Math.cos(t) - (y * angle) / Q.BAR2.length, 8);
    }
  });

  it('the 3D twist: x kept, (y, z) turned by θ = angle·x/L, volume preserved', () => {
    const angle = Math.PI / 2;
    const f = Q.twist3(angle);
    for (let i = 0; i < 50; i++) {
      const p: Q.P3 = [Q.BAR3.length * rand(), rand() - 0.5, rand() - 0.5];
      const q = f(p);
      const t = (angle * p[0]) / Q.BAR3.length;
      expect(q[0]).toBe(p[0]);
      expect(Math.hypot(q[1], q[2])).toBeCloseTo(Math.hypot(p[1], p[2]), 12);
      expect(Math.atan2(q[2], q[1]) - Math.atan2(p[2], p[1])).toSatisfy((d: number) => Math.abs(Math.atan2(Math.sin(d - t), Math.cos(d - t))) < 1e-12);
    }
    const lat = Q.lattice3(30, 8, 8);
    const rest = Q.latticeVolume(lat.pts.flat(), lat.nx, lat.ny, lat.nz);
    expect(Q.latticeVolume(lat.pts.map(f).flat(), lat.nx, lat.ny, lat.nz) / rest).toBeCloseTo(1, 3);
  });
});

describe('benchmark geometry and measures', () => {
  it('the bar polygon and the box cage are valid cages of the exact area and volume, and contain the sample lattices', async () => {
    await init();
    const poly = Q.barPolygon();
    expect(poly).toHaveLength(2 * (Q.BAR2.segmentsX + Q.BAR2.segmentsY));
    const c2 = Cage.polygon(poly.flat());
    expect(c2.inside(Q.lattice2(40, 10).pts.flat()).every((x) => x === 1)).toBe(true);
    c2.dispose();
    const box = Q.boxCage();
    const [nx, ny, nz] = Q.BAR3.cells;
    expect(box.verts).toHaveLength((nx + 1) * (ny + 1) * (nz + 1) - (nx - 1) * (ny - 1) * (nz - 1));
    expect(Q.meshVolume(box.verts.flat(), box.faces.flat())).toBeCloseTo(Q.BAR3.length * Q.BAR3.size * Q.BAR3.size, 12);
    const c3 = Cage.mesh(box.verts.flat(), box.faces.flat());
    expect(c3.warnings).toEqual([]);
    expect(c3.inside(Q.lattice3(24, 6, 6).pts.flat()).every((x) => x === 1)).toBe(true);
    c3.dispose();
  });

  it('lattice area and volume scale by the determinant of a linear map', () => {
    const l2 = Q.lattice2(5, 4);
    const a2 = (p: Q.P2): Q.P2 => [1.3 * p[0] + 0.4 * p[1], -0.2 * p[0] + 0.9 * p[1]];
    expect(Q.latticeArea(l2.pts.map(a2).flat(), 5, 4) / Q.latticeArea(l2.pts.flat(), 5, 4)).toBeCloseTo(1.3 * 0.9 + 0.4 * 0.2, 12);
    const l3 = Q.lattice3(4, 3, 3);
    const a3 = (p: Q.P3): Q.P3 => [1.2 * p[0] + 0.3 * p[1], 0.1 * p[0] + 0.9 * p[1] + 0.2 * p[2], 0.4 * p[1] + 1.1 * p[2]];
    const det = 1.2 * (0.9 * 1.1 - 0.2 * 0.4) - 0.3 * (0.1 * 1.1);
    expect(Q.latticeVolume(l3.pts.map(a3).flat(), 4, 3, 3) / Q.latticeVolume(l3.pts.flat(), 4, 3, 3)).toBeCloseTo(det, 12);
  });
});

describe('benchmark oracle', () => {
  it('the point formula from the stored rows, with the global rotation and the global magnitudes, is the engine\'s global variant', async () => {
    await init();
    const poly = Q.barPolygon();
    const rest = poly.flat();
    const pts = Q.lattice2(8, 3).pts;
    const cage = Cage.polygon(rest);
    const d = CageDeformer.create(cage, pts.flat(), { precision: 'f64' });
    const rows = pts.map((_, i) => d.row(i));
    for (const [map, nu] of [[Q.arcBend(Math.PI / 2), 0.3], [Q.twist2(Math.PI / 3), 0.1]] as const) {
      const def = poly.map(map).flat();
      // Step 1 in closed form; without bulging η = λ = s, step 5 gives 2s(1 + 2ν/(1 − 2ν))
      // on every edge, whose net force on a closed polygon is zero, so step 6 keeps it.
      const mean = (p: number[], k: number) => p.filter((_, i) => i % 2 === k).reduce((a, x) => a + x, 0) / poly.length;
      let [dot, cross, aa] = [0, 0, 0];
      for (let i = 0; i < poly.length; i++) {
        const [ax, ay, bx, by] = [rest[2 * i] - mean(rest, 0), rest[2 * i + 1] - mean(rest, 1), def[2 * i] - mean(def, 0), def[2 * i + 1] - mean(def, 1)];
        dot += ax * bx + ay * by;
        cross += ax * by - ay * bx;
        aa += ax * ax + ay * ay;
      }
      const s = Math.hypot(dot, cross) / aa;
      const f = O.pointFormula2(rows, rest, def, nu);
      const got = O.withMagnitudes(f, pts.map(() => Math.atan2(cross, dot)), new Array(poly.length).fill(2 * s * (1 + (2 * nu) / (1 - 2 * nu))));
      const want = d.deformF64(def, { nu, blend: 0, bulging: 'none' });
      expect(got.reduce((m, x, i) => Math.max(m, Math.abs(x - want[i])), 0)).toBeLessThan(1e-12);
    }
    d.dispose();
    cage.dispose();
  });

  it('least squares recovers the solution of a consistent system and the best fit of an inconsistent one', () => {
    const rand = rng(7);
    const cols = Array.from({ length: 5 }, () => Array.from({ length: 30 }, () => rand() - 0.5));
    const x = [0.3, -1.2, 2, 0.7, -0.4];
    const b = cols[0].map((_, i) => cols.reduce((a, c, k) => a + x[k] * c[i], 0));
    O.leastSquares(cols, b).forEach((v, k) => expect(v).toBeCloseTo(x[k], 12));
    // The residual of the best fit is orthogonal to every column.
    const noisy = b.map((v) => v + rand() - 0.5);
    const y = O.leastSquares(cols, noisy);
    const res = noisy.map((v, i) => v - cols.reduce((a, c, k) => a + y[k] * c[i], 0));
    for (const c of cols) expect(c.reduce((a, v, i) => a + v * res[i], 0)).toBeCloseTo(0, 10);
  });

  it('the polar rotation of the twist and the ideal stretches of a similarity', () => {
    const angle = Math.PI / 3;
    const tp = angle / Q.BAR2.length;
    for (const [x, y] of [[0.5, 0.3], [3.2, -0.4], [2, 0]] as Q.P2[]) {
      const t = tp * x;
      expect(O.polarAngle(Q.twist2(angle), [x, y])).toBeCloseTo(Math.atan2(Math.sin(t) * (1 - y * tp), 1 - y * tp * Math.cos(t) + Math.cos(t)), 8);
    }
    const [s, a, nu] = [1.7, 0.6, 0.25];
    const sim = ([x, y]: Q.P2): Q.P2 => [s * (Math.cos(a) * x - Math.sin(a) * y) + 0.3, s * (Math.sin(a) * x + Math.cos(a) * y) - 2];
    for (const m of O.idealStretchMagnitudes(sim, Q.barPolygon().flat(), nu, a)) expect(m).toBeCloseTo(2 * s * (1 + (2 * nu) / (1 - 2 * nu)), 7);
  });
});
