/**
 * Named deformers: `CageDeformer` with the method fixed and the cage's dimension checked.
 *
 * ```ts
 * using d = SomiglianaDeformer3D.create(cage, points);   // cage must be a 3D Cage.mesh
 * const moved = d.deform(deformedCage, { nu: 0.3, blend: 0.5 });
 * ```
 * @module
 */
import type { Cage } from './cage.js';
import { CageDeformer } from './deformer.js';
import type { PrecomputeOptions } from './deformer.js';
import { SomiglianaError } from './errors.js';

/** Options of a named deformer: those of `CageDeformer` without `method`. */
export type NamedDeformerOptions = Omit<PrecomputeOptions, 'method'>;

function expectDim(cage: Cage, dim: 2 | 3, component: string): void {
  if (cage.dim === dim) return;
  const other = component.split('.')[0].replace(/[23]D$/, `${cage.dim}D`);
  throw new SomiglianaError(
    'dimension-mismatch',
    `${component}: the cage is ${cage.dim}D but this deformer is ${dim}D; use ${other}, or a ${dim}D cage (${dim === 2 ? 'Cage.polygon' : 'Cage.mesh'})`,
  );
}

/** Somigliana coordinates (Chen, de Goes, Desbrun 2023) of points inside a 2D polygon cage. */
export class SomiglianaDeformer2D extends CageDeformer {
  static override create(cage: Cage, points: ArrayLike<number>, options: NamedDeformerOptions = {}): SomiglianaDeformer2D {
    expectDim(cage, 2, 'SomiglianaDeformer2D.create');
    return super.create(cage, points, { ...options, method: 'somigliana' }) as SomiglianaDeformer2D;
  }
  static override async compute(cage: Cage, points: ArrayLike<number>, options: NamedDeformerOptions = {}): Promise<SomiglianaDeformer2D> {
    expectDim(cage, 2, 'SomiglianaDeformer2D.compute');
    return (await super.compute(cage, points, { ...options, method: 'somigliana' })) as SomiglianaDeformer2D;
  }
}

/** Somigliana coordinates (Chen, de Goes, Desbrun 2023) of points inside a closed 3D triangle cage. */
export class SomiglianaDeformer3D extends CageDeformer {
  static override create(cage: Cage, points: ArrayLike<number>, options: NamedDeformerOptions = {}): SomiglianaDeformer3D {
    expectDim(cage, 3, 'SomiglianaDeformer3D.create');
    return super.create(cage, points, { ...options, method: 'somigliana' }) as SomiglianaDeformer3D;
  }
  static override async compute(cage: Cage, points: ArrayLike<number>, options: NamedDeformerOptions = {}): Promise<SomiglianaDeformer3D> {
    expectDim(cage, 3, 'SomiglianaDeformer3D.compute');
    return (await super.compute(cage, points, { ...options, method: 'somigliana' })) as SomiglianaDeformer3D;
  }
}

/** Green coordinates (Lipman, Levin, Cohen-Or 2008) in a 2D polygon cage; the Somigliana parameters are ignored. */
export class GreenDeformer2D extends CageDeformer {
  static override create(cage: Cage, points: ArrayLike<number>, options: NamedDeformerOptions = {}): GreenDeformer2D {
    expectDim(cage, 2, 'GreenDeformer2D.create');
    return super.create(cage, points, { ...options, method: 'green' }) as GreenDeformer2D;
  }
  static override async compute(cage: Cage, points: ArrayLike<number>, options: NamedDeformerOptions = {}): Promise<GreenDeformer2D> {
    expectDim(cage, 2, 'GreenDeformer2D.compute');
    return (await super.compute(cage, points, { ...options, method: 'green' })) as GreenDeformer2D;
  }
}

/** Green coordinates (Lipman, Levin, Cohen-Or 2008) in a closed 3D triangle cage; the Somigliana parameters are ignored. */
export class GreenDeformer3D extends CageDeformer {
  static override create(cage: Cage, points: ArrayLike<number>, options: NamedDeformerOptions = {}): GreenDeformer3D {
    expectDim(cage, 3, 'GreenDeformer3D.create');
    return super.create(cage, points, { ...options, method: 'green' }) as GreenDeformer3D;
  }
  static override async compute(cage: Cage, points: ArrayLike<number>, options: NamedDeformerOptions = {}): Promise<GreenDeformer3D> {
    expectDim(cage, 3, 'GreenDeformer3D.compute');
    return (await super.compute(cage, points, { ...options, method: 'green' })) as GreenDeformer3D;
  }
}

/** Mean value coordinates (Floater 2003) in a 2D polygon cage; the Somigliana parameters are ignored. */
export class MVCDeformer2D extends CageDeformer {
  static override create(cage: Cage, points: ArrayLike<number>, options: NamedDeformerOptions = {}): MVCDeformer2D {
    expectDim(cage, 2, 'MVCDeformer2D.create');
    return super.create(cage, points, { ...options, method: 'mvc' }) as MVCDeformer2D;
  }
  static override async compute(cage: Cage, points: ArrayLike<number>, options: NamedDeformerOptions = {}): Promise<MVCDeformer2D> {
    expectDim(cage, 2, 'MVCDeformer2D.compute');
    return (await super.compute(cage, points, { ...options, method: 'mvc' })) as MVCDeformer2D;
  }
}

/** Mean value coordinates (Ju, Schaefer, Warren 2005) in a closed 3D triangle cage; the Somigliana parameters are ignored. */
export class MVCDeformer3D extends CageDeformer {
  static override create(cage: Cage, points: ArrayLike<number>, options: NamedDeformerOptions = {}): MVCDeformer3D {
    expectDim(cage, 3, 'MVCDeformer3D.create');
    return super.create(cage, points, { ...options, method: 'mvc' }) as MVCDeformer3D;
  }
  static override async compute(cage: Cage, points: ArrayLike<number>, options: NamedDeformerOptions = {}): Promise<MVCDeformer3D> {
    expectDim(cage, 3, 'MVCDeformer3D.compute');
    return (await super.compute(cage, points, { ...options, method: 'mvc' })) as MVCDeformer3D;
  }
}
