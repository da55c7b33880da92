// The pose the explanation shows: the engine's own steps 1–6 (the library's `pose2D`, the
// numbers the deformation itself uses; docs/math.md#deformation-pipeline), regrouped per edge
// and vertex for drawing, with the plain geometry of the two cages (centroids, edge normals
// and lengths) that the overlays draw them on. Nothing of the pipeline is computed here.
//
// Conventions (docs/math.md#conventions): the page keeps its cage counter-clockwise, so edge k
// joins vertices k and k + 1 and the engine's oriented edge k is the same edge.

import { pose2D } from '../../src/index.ts';
import type { Cage, DeformParams, Pose2D } from '../../src/index.ts';
import { twiceArea } from './geometry.ts';

export type V2 = [number, number];

/** The engine's pose with its per-edge and per-vertex vectors as pairs, and the drawing geometry. */
export interface Pose {
  /** What the wasm API returned, as it returned it (the test hooks compare with it). */
  engine: Pose2D;
  scale: number;
  angle: number;
  translation: V2;
  registered: Float64Array;
  edgeLocal: number[];
  edgeAngle: number[];
  restVertexNormal: V2[];
  vertexNormal: V2[];
  vertexLocal: number[];
  vertexAngle: number[];
  lambda: number[];
  eta: number[];
  /** ηₖ / λₖ: the bulging factor of each edge (1 without bulging). */
  bulgeFactor: number[];
  magnitude: number[];
  direction: V2[];
  balanced: number[];
  netForce: V2;
  /** Geometry: centroids, edge normals and lengths of the rest and deformed cages. */
  restCentroid: V2;
  centroid: V2;
  restNormal: V2[];
  normal: V2[];
  restLength: number[];
  length: number[];
  /** Area of the registered rest cage s R V⁰ + t. */
  registeredArea: number;
  /** Σ A⁰ₖ m′ₖ tₖ, the net force left after step 6 (the check that the projection balances). */
  netForceAfter: V2;
}

const pairs = (f: ArrayLike<number>): V2[] => Array.from({ length: f.length / 2 }, (_, i) => [f[2 * i], f[2 * i + 1]] as V2);

function centroid(v: Float64Array): V2 {
  const n = v.length / 2;
  let x = 0;
  let y = 0;
  for (let i = 0; i < n; i++) {
    x += v[2 * i] / n;
    y += v[2 * i + 1] / n;
  }
  return [x, y];
}

function edges(v: Float64Array): { length: number[]; normal: V2[] } {
  const n = v.length / 2;
  const length: number[] = [];
  const normal: V2[] = [];
  for (let k = 0; k < n; k++) {
    const b = (k + 1) % n;
    const ex = v[2 * b] - v[2 * k];
    const ey = v[2 * b + 1] - v[2 * k + 1];
    const l = Math.hypot(ex, ey);
    length.push(l);
    // Outward for a counter-clockwise loop (docs/math.md#conventions).
    normal.push(l > 0 ? [ey / l, -ex / l] : [0, 0]);
  }
  return { length, normal };
}

/** The engine's pose of `deformed` on the (counter-clockwise) `cage` with rest positions `rest`. */
export function enginePose(cage: Cage, rest: Float64Array, deformed: Float64Array, params: Required<DeformParams>): Pose {
  const e = pose2D(cage, deformed, params);
  const e0 = edges(rest);
  const e1 = edges(deformed);
  const direction = pairs(e.direction);
  const balanced = Array.from(e.balanced);
  const after: V2 = [0, 0];
  for (let k = 0; k < balanced.length; k++) {
    after[0] += e0.length[k] * balanced[k] * direction[k][0];
    after[1] += e0.length[k] * balanced[k] * direction[k][1];
  }
  const lambda = Array.from(e.lambda);
  const eta = Array.from(e.eta);
  return {
    engine: e,
    scale: e.scale,
    angle: e.angle,
    translation: e.translation,
    registered: e.registered,
    edgeLocal: Array.from(e.edgeLocal),
    edgeAngle: Array.from(e.edgeAngle),
    restVertexNormal: pairs(e.restVertexNormals),
    vertexNormal: pairs(e.vertexNormals),
    vertexLocal: Array.from(e.vertexLocal),
    vertexAngle: Array.from(e.vertexAngle),
    lambda,
    eta,
    bulgeFactor: eta.map((h, k) => h / lambda[k]),
    magnitude: Array.from(e.magnitude),
    direction,
    balanced,
    netForce: e.netForce,
    restCentroid: centroid(rest),
    centroid: centroid(deformed),
    restNormal: e0.normal,
    normal: e1.normal,
    restLength: e0.length,
    length: e1.length,
    registeredArea: twiceArea(e.registered) / 2,
    netForceAfter: after,
  };
}
