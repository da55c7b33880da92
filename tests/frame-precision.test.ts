// A DeformFrame is built by one deformer and may be applied to another of the same cage and
// method whatever its storage precision: the core keeps the coefficients of the kernel the
// frame's own coordinates use (for 3D Somigliana with f32 storage the structured kernels, with
// f64 the dense one) and rebuilds them from the frame's pose for the other precision.
import { beforeAll, describe, expect, it } from 'vitest';
import { Cage, CageDeformer, init } from '../web/src/index.ts';
import { maxAbsDiff } from './helpers.ts';

// A unit cube (8 vertices, 12 triangles, counter-clockwise seen from outside).
const CUBE_POSITIONS = [0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1, 1, 1, 1];
const CUBE_FACES = [0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5];

describe('a DeformFrame across storage precisions', () => {
  beforeAll(async () => {
    await init();
  });

  for (const method of ['somigliana', 'green', 'mvc'] as const) {
    for (const blend of [0, 0.6]) {
      it(`${method}, blend ${blend}: a frame of the f32 deformer moves the f64 deformer's points as its own frame does, and back`, () => {
        const cage = Cage.mesh(CUBE_POSITIONS, CUBE_FACES);
        const points = [0.5, 0.5, 0.5, 0.2, 0.7, 0.3, 0.9, 0.1, 0.6];
        const d32 = CageDeformer.create(cage, points, { method });
        const d64 = CageDeformer.create(cage, points, { method, precision: 'f64' });
        // Twist the top face and stretch it: the rotations differ from vertex to vertex.
        const posed = CUBE_POSITIONS.map((x, i) => {
          const v = Math.floor(i / 3);
          const top = CUBE_POSITIONS[3 * v + 2] > 0.5;
          if (!top) return x;
          const [px, py] = [CUBE_POSITIONS[3 * v] - 0.5, CUBE_POSITIONS[3 * v + 1] - 0.5];
          const a = 0.7;
          return i % 3 === 0 ? 0.5 + Math.cos(a) * px - Math.sin(a) * py : i % 3 === 1 ? 0.5 + Math.sin(a) * px + Math.cos(a) * py : 1.4;
        });
        const params = { blend, sigma: 0.5 };
        const f32 = d32.frame(posed, params);
        const f64 = d64.frame(posed, params);
        const own64 = d64.deformF64(f64);
        const own32 = d32.deformF64(f32);
        const rest = d64.deformF64(CUBE_POSITIONS, params);
        expect(maxAbsDiff(own64, rest), 'the pose moves the points').toBeGreaterThan(0.05);
        expect(maxAbsDiff(d64.deformF64(f32), own64)).toBeLessThan(1e-12);
        expect(maxAbsDiff(d32.deformF64(f64), own32)).toBeLessThan(1e-12);
        expect(maxAbsDiff(own32, own64), 'f32 storage stays close to f64').toBeLessThan(1e-5);
        for (const x of [f32, f64, d32, d64, cage]) x.dispose();
      });
    }
  }
});
