// pose2D, the engine's steps 1–6 of the 2D Somigliana deformation through the wasm API
// (docs/math.md#deformation-pipeline), in Node: a similarity pose gives back its s, R and t with
// every rotation equal to R, every stretch s and balanced tractions; a general pose follows the
// blend (β = 0: one rotation, β = 1: the local ones) and the equilibrium (docs/math.md#step-6-equilibrium)
// leaves no net force; bad input gives typed errors.
import { beforeAll, describe, expect, it } from 'vitest';
import { Cage, CageError, SomiglianaError, init, pose2D } from '../web/src/index.ts';
import { L_SHAPE, expectError, maxAbsDiff, similarity2, star } from './helpers.ts';

beforeAll(async () => {
  await init();
});

const wrap = (a: number): number => Math.atan2(Math.sin(a), Math.cos(a));

/** Σ A⁰ₖ mₖ tₖ for magnitudes `m`, with the rest edge lengths of `rest`. */
function netForce(rest: ArrayLike<number>, m: ArrayLike<number>, t: ArrayLike<number>): [number, number] {
  const n = rest.length / 2;
  const f: [number, number] = [0, 0];
  for (let k = 0; k < n; k++) {
    const b = (k + 1) % n;
    const l = Math.hypot(rest[2 * b] - rest[2 * k], rest[2 * b + 1] - rest[2 * k + 1]);
    f[0] += l * m[k] * t[2 * k];
    f[1] += l * m[k] * t[2 * k + 1];
  }
  return f;
}

describe('pose2D', () => {
  it('gives back a similarity: s, R, t, every rotation R, every stretch s, tractions already balanced', () => {
    const rest = star(6, 1.5, 0.7);
    const cage = Cage.polygon(rest);
    const [s, angle, tx, ty] = [1.7, 0.6, 0.3, -0.2];
    const p = pose2D(cage, similarity2(rest, s, angle, tx, ty), { nu: 0.3, blend: 0.5, bulging: 'swept-volume', sigma: 1 });
    expect(p.scale).toBeCloseTo(s, 12);
    expect(p.angle).toBeCloseTo(angle, 12);
    expect(maxAbsDiff(p.translation, [tx, ty])).toBeLessThan(1e-12);
    expect(maxAbsDiff(p.registered, similarity2(rest, s, angle, tx, ty))).toBeLessThan(1e-12);
    const n = rest.length / 2;
    for (const a of [p.edgeAngle, p.edgeLocal, p.vertexAngle, p.vertexLocal]) {
      expect(a.length).toBe(n);
      for (const x of a) expect(Math.abs(wrap(x - angle))).toBeLessThan(1e-12);
    }
    for (const x of [...p.lambda, ...p.eta]) expect(x).toBeCloseTo(s, 12);
    const nu = 0.3;
    for (const m of p.magnitude) expect(m).toBeCloseTo(2 * (s + (nu / (1 - 2 * nu)) * 2 * s), 11);
    expect(maxAbsDiff(p.balanced, p.magnitude)).toBeLessThan(1e-10);
    expect(Math.hypot(...p.netForce)).toBeLessThan(1e-10);
    // tₖ is the rest outward normal turned by R.
    for (let k = 0; k < n; k++) {
      const b = (k + 1) % n;
      const [ex, ey] = [rest[2 * b] - rest[2 * k], rest[2 * b + 1] - rest[2 * k + 1]];
      const l = Math.hypot(ex, ey);
      const a = Math.atan2(-ex / l, ey / l) + angle;
      expect(maxAbsDiff([p.direction[2 * k], p.direction[2 * k + 1]], [Math.cos(a), Math.sin(a)])).toBeLessThan(1e-12);
    }
    cage.dispose();
  });

  it('follows the blend on a general pose, and the equilibrium leaves no net force', () => {
    const rest = Float64Array.from(L_SHAPE);
    const cage = Cage.polygon(rest);
    const def = Float64Array.from(rest);
    def[4] += 0.8;
    def[5] += 0.5;
    def[9] -= 0.3;
    const global = pose2D(cage, def, { blend: 0 });
    const local = pose2D(cage, def, { blend: 1 });
    for (const x of global.edgeAngle) expect(Math.abs(wrap(x - global.angle))).toBeLessThan(1e-12);
    expect(maxAbsDiff(local.edgeAngle, local.edgeLocal)).toBeLessThan(1e-12);
    expect(maxAbsDiff(global.edgeLocal, local.edgeLocal)).toBeLessThan(1e-12);
    expect(Math.max(...global.edgeLocal.map((x) => Math.abs(wrap(x - global.angle))))).toBeGreaterThan(0.05);
    // β = 1: λₖ = Lₖ/L⁰ₖ.
    const n = rest.length / 2;
    for (let k = 0; k < n; k++) {
      const b = (k + 1) % n;
      const L = Math.hypot(def[2 * b] - def[2 * k], def[2 * b + 1] - def[2 * k + 1]);
      const L0 = Math.hypot(rest[2 * b] - rest[2 * k], rest[2 * b + 1] - rest[2 * k + 1]);
      expect(local.lambda[k]).toBeCloseTo(L / L0, 12);
    }
    // Bulging: σ > 0 makes η differ from λ where edges swept area; σ = 0 does not.
    const bulged = pose2D(cage, def, { blend: 1, sigma: 1.5, bulging: 'swept-volume' });
    expect(maxAbsDiff(bulged.eta, bulged.lambda)).toBeGreaterThan(1e-3);
    expect(maxAbsDiff(local.eta, local.lambda)).toBe(0);
    // Without bulging the tractions are already in equilibrium: at β = 0 one magnitude and one
    // rotation (Σ L⁰ₖ n⁰ₖ = 0), at β = 1 mₖ ∝ Lₖ/L⁰ₖ along the deformed normals (Σ Lₖ nₖ = 0).
    // Bulging unbalances them; step 6 balances them again.
    for (const [p, unbalanced] of [[global, false], [local, false], [bulged, true]] as const) {
      const before = netForce(rest, p.magnitude, p.direction);
      expect(maxAbsDiff(before, p.netForce)).toBeLessThan(1e-12);
      if (unbalanced) expect(Math.hypot(...before)).toBeGreaterThan(1e-3);
      else expect(Math.hypot(...before)).toBeLessThan(1e-12);
      expect(Math.hypot(...netForce(rest, p.balanced, p.direction))).toBeLessThan(1e-10);
    }
    cage.dispose();
  });

  it('refuses bad input with typed errors', () => {
    const cage = Cage.polygon(L_SHAPE);
    expectError(() => pose2D(cage, [0, 0, 1, 0, 1, 1]), CageError, 'vertex-count-mismatch', /pose2D/);
    expectError(() => pose2D(cage, L_SHAPE, { nu: 0.5 }), SomiglianaError, 'invalid-parameter', /nu/);
    expectError(() => pose2D(cage, L_SHAPE, { bulging: 'puffy' as never }), SomiglianaError, 'bad-argument', /puffy/);
    const bad = Array.from(L_SHAPE);
    bad[3] = NaN;
    expect(() => pose2D(cage, bad)).toThrow(SomiglianaError);
    cage.dispose();
    const cube = Cage.mesh([0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1], [0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3]);
    expectError(() => pose2D(cube, [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1]), SomiglianaError, 'bad-argument', /2D cage/);
    cube.dispose();
  });
});
