// The named deformers (method fixed, dimension checked) and the free() aliases.
import { beforeAll, describe, expect, it } from 'vitest';
import {
  Cage,
  CageDeformer,
  GreenDeformer2D,
  GreenDeformer3D,
  MVCDeformer2D,
  MVCDeformer3D,
  SomiglianaDeformer2D,
  SomiglianaDeformer3D,
  SomiglianaError,
  init,
} from '../web/src/index.ts';
import type { Method } from '../web/src/index.ts';
import { CUBE, CUBE_FACES, SQUARE, maxAbsDiff } from './helpers.ts';

beforeAll(async () => {
  await init();
});

const named2 = [
  ['somigliana', SomiglianaDeformer2D],
  ['green', GreenDeformer2D],
  ['mvc', MVCDeformer2D],
] as const;
const named3 = [
  ['somigliana', SomiglianaDeformer3D],
  ['green', GreenDeformer3D],
  ['mvc', MVCDeformer3D],
] as const;

describe('named deformers', () => {
  it.each(named2)('2D %s: same points as CageDeformer with that method, and an instance of its class', async (method: Method, Named) => {
    const cage = Cage.polygon(SQUARE);
    const points = [0.5, 0.5, 1, 1.5, 1.7, 0.2];
    const moved = [0, 0, 2.5, 0, 2.2, 2.4, -0.3, 2];
    const a = Named.create(cage, points);
    const b = CageDeformer.create(cage, points, { method });
    const c = await Named.compute(cage, points, { chunk: 1 });
    expect(a).toBeInstanceOf(Named);
    expect(a).toBeInstanceOf(CageDeformer);
    expect(c).toBeInstanceOf(Named);
    expect(a.method).toBe(method);
    expect(a.dim).toBe(2);
    expect(maxAbsDiff(a.deformF64(moved), b.deformF64(moved))).toBe(0);
    expect(maxAbsDiff(c.deformF64(moved), b.deformF64(moved))).toBe(0);
    for (const d of [a, b, c]) {
      d.free();
      d.free(); // safe twice
      expect(() => d.deform(moved)).toThrow(/disposed/);
    }
    cage.free();
    expect(() => cage.inside([1, 1])).toThrow(/disposed/);
  });

  it.each(named3)('3D %s: same points as CageDeformer with that method', (method: Method, Named) => {
    const cage = Cage.mesh(CUBE, CUBE_FACES);
    const points = [1, 1, 1, 0.5, 1.5, 0.3, 1.8, 0.2, 1.1];
    const moved = CUBE.map((v, k) => (k % 3 === 0 && CUBE[k + 2] > 0 ? v + 0.4 : v));
    using a = Named.create(cage, points);
    using b = CageDeformer.create(cage, points, { method });
    expect(a).toBeInstanceOf(Named);
    expect(a.method).toBe(method);
    expect(a.dim).toBe(3);
    expect(maxAbsDiff(a.deformF64(moved), b.deformF64(moved))).toBe(0);
    cage[Symbol.dispose]();
  });

  it('refuse a cage of the other dimension with a SomiglianaError naming the right class', async () => {
    using square = Cage.polygon(SQUARE);
    using cube = Cage.mesh(CUBE, CUBE_FACES);
    const err = (f: () => unknown): SomiglianaError => {
      try {
        f();
      } catch (e) {
        return e as SomiglianaError;
      }
      throw new Error('no error');
    };
    const e2 = err(() => SomiglianaDeformer3D.create(square, [1, 1]));
    expect(e2).toBeInstanceOf(SomiglianaError);
    expect(e2.code).toBe('dimension-mismatch');
    expect(e2.message).toMatch(/^SomiglianaDeformer3D\.create: the cage is 2D .*use SomiglianaDeformer2D/);
    const e3 = err(() => MVCDeformer2D.create(cube, [1, 1, 1]));
    expect(e3.code).toBe('dimension-mismatch');
    expect(e3.message).toMatch(/^MVCDeformer2D\.create: the cage is 3D .*use MVCDeformer3D/);
    await expect(GreenDeformer3D.compute(square, [1, 1])).rejects.toMatchObject({ code: 'dimension-mismatch' });
  });

  it('the method cannot be overridden through the options', () => {
    using cage = Cage.polygon(SQUARE);
    // A JavaScript caller can pass it anyway: the class's method wins.
    using d = MVCDeformer2D.create(cage, [1, 1], { method: 'green' } as never);
    expect(d.method).toBe('mvc');
  });
});
