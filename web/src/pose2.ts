import { pose2 as rawPose2 } from '../pkg/somigliana_core.js';
import type { Cage } from './cage.js';
import { BULGING_CODE } from './codes.generated.js';
import { DEFAULT_PARAMS, type DeformParams } from './deformer.js';
import { SomiglianaError, guard } from './errors.js';

/**
 * Steps 1–6 of the 2D Somigliana deformation (docs/math.md#deformation-pipeline) for one pose
 * of the deformed cage, exactly as the engine computes them before solving any point. Edge `k`
 * is the cage's `k`-th oriented edge (`cage.faces`); vectors are flat xy; angles in radians.
 */
export interface Pose2D {
  /** Step 1 (docs/math.md#step-1-similarity-fit): V ≈ s R V⁰ + t. */
  scale: number;
  /** The angle of R. */
  angle: number;
  translation: [number, number];
  /** The registered rest cage s R V⁰ + t. */
  registered: Float64Array;
  /** Step 2 (docs/math.md#step-2-face-rotations): the unblended edge rotations R̂ₖ (n⁰ₖ ↦ nₖ). */
  edgeLocal: Float64Array;
  /** The blended edge rotations Rₖ. */
  edgeAngle: Float64Array;
  /** Step 3 (docs/math.md#step-3-vertex-rotations): the rest and deformed vertex normals. */
  restVertexNormals: Float64Array;
  vertexNormals: Float64Array;
  /** The unblended vertex rotations R̂ᵢ (n⁰ᵢ ↦ nᵢ). */
  vertexLocal: Float64Array;
  /** The blended vertex rotations Rᵢ. */
  vertexAngle: Float64Array;
  /** Step 4 (docs/math.md#step-4-stretches): tangential stretches λₖ. */
  lambda: Float64Array;
  /** Normal stretches ηₖ, bulging included (docs/math.md#bulging). */
  eta: Float64Array;
  /** Step 5 (docs/math.md#step-5-traction-magnitudes): traction magnitudes mₖ. */
  magnitude: Float64Array;
  /** Traction directions tₖ = Rₖ n⁰ₖ. */
  direction: Float64Array;
  /** Step 6 (docs/math.md#step-6-equilibrium): the magnitudes m′ₖ after the equilibrium projection. */
  balanced: Float64Array;
  /** The net force Σ A⁰ₖ mₖ tₖ before the projection. */
  netForce: [number, number];
}

/**
 * The engine's intermediate values of the 2D Somigliana pipeline for the deformed cage
 * `deformed` (flat xy, the rest cage's vertex order) of the 2D `cage`. Throws a typed
 * `SomiglianaError` / `CageError` for a 3D cage, a wrong vertex count, non-finite positions or
 * parameters out of range.
 */
export function pose2D(cage: Cage, deformed: ArrayLike<number>, params: DeformParams = {}): Pose2D {
  const C = 'pose2D';
  const raw = cage.live(C);
  const p = { ...DEFAULT_PARAMS, ...params };
  const b = Object.hasOwn(BULGING_CODE, p.bulging) ? BULGING_CODE[p.bulging] : undefined;
  if (b === undefined) {
    throw new SomiglianaError('bad-argument', `${C}: unknown bulging mode '${p.bulging}'; expected none, solid-angle or swept-volume`);
  }
  const r = guard(C, () => rawPose2(raw, Float64Array.from(deformed), p.nu, p.blend, b, p.sigma));
  try {
    const t = r.translation();
    const f = r.netForce();
    return {
      scale: r.scale,
      angle: r.angle,
      translation: [t[0], t[1]],
      registered: r.registered(),
      edgeLocal: r.edgeLocal(),
      edgeAngle: r.edgeAngle(),
      restVertexNormals: r.restVertexNormals(),
      vertexNormals: r.vertexNormals(),
      vertexLocal: r.vertexLocal(),
      vertexAngle: r.vertexAngle(),
      lambda: r.lambda(),
      eta: r.eta(),
      magnitude: r.magnitude(),
      direction: r.direction(),
      balanced: r.balanced(),
      netForce: [f[0], f[1]],
    };
  } finally {
    r.free();
  }
}
