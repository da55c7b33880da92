// Reading Somigliana's stored coordinates of one point back as the matrix and vector fields the
// page draws (docs/math.md#nu-free-storage, docs/math.md#storage-order): per vertex
// [Qxx, Qyy, Qxy, w], then per edge [l, gx, gy]; ν enters only here.

import type { V2 } from './pose.ts';

/** The 2D traction factors c₁ = (1−2ν)/(4π(1−ν)), c₂ = 2/(4π(1−ν)). */
export function tractionFactors(nu: number): [number, number] {
  return [(1 - 2 * nu) / (4 * Math.PI * (1 - nu)), 2 / (4 * Math.PI * (1 - nu))];
}

/** The 2×2 vertex coordinate T_i = c₁(q I + W) + c₂ Q from its stored [Qxx, Qyy, Qxy, w], row-major [a, b, c, d]. */
export function vertexMatrix(stored: ArrayLike<number>, at: number, nu: number): [number, number, number, number] {
  const [c1, c2] = tractionFactors(nu);
  const qxx = stored[at];
  const qyy = stored[at + 1];
  const qxy = stored[at + 2];
  const w = stored[at + 3];
  const q = qxx + qyy;
  return [c1 * q + c2 * qxx, -c1 * w + c2 * qxy, c1 * w + c2 * qxy, c1 * q + c2 * qyy];
}

/** K_k n⁰_k = 1/(8π(1−ν)) [−(3−4ν) l_k n⁰_k + g_k] from the stored [l, gx, gy] of edge k. */
export function edgeVector(stored: ArrayLike<number>, at: number, n0: V2, nu: number): V2 {
  const c = 1 / (8 * Math.PI * (1 - nu));
  const l = stored[at];
  return [c * (-(3 - 4 * nu) * l * n0[0] + stored[at + 1]), c * (-(3 - 4 * nu) * l * n0[1] + stored[at + 2])];
}
