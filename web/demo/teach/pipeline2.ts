// The 2D Somigliana deformation pipeline (docs/math.md#deformation-pipeline, steps 1–7),
// recomputed in TypeScript for display only: the teaching tool shows every intermediate number.
// The page's deformation itself comes from the library; `solvePoint` (step 7) lets the page
// check that these numbers reproduce the library's output.
//
// Conventions (docs/math.md#conventions): the cage is counter-clockwise (the page reorients it
// before use), edge k joins vertices k and k+1, outward normal n = (e.y, −e.x)/|e|, μ = 1.

import type { Bulging } from '../../src/index.ts';
import { twiceArea } from './geometry.ts';

export type V2 = [number, number];

export interface PipelineParams {
  nu: number;
  blend: number;
  bulging: Bulging;
  sigma: number;
}

/** Every per-frame quantity of steps 1–6, plus the stored-row evaluation of step 7. */
export interface Pose {
  // Step 1
  scale: number;
  angle: number;
  translation: V2;
  /** The registered rest cage s R V⁰ + t (flat). */
  registered: Float64Array;
  restCentroid: V2;
  centroid: V2;
  // Step 2
  restNormal: V2[];
  normal: V2[];
  restLength: number[];
  length: number[];
  /** Angle of the rotation from the rest to the deformed edge normal (unblended). */
  edgeLocal: number[];
  /** Blended edge rotations R_k, as angles. */
  edgeAngle: number[];
  // Step 3
  restVertexNormal: V2[];
  vertexNormal: V2[];
  vertexLocal: number[];
  vertexAngle: number[];
  // Step 4
  lambda: number[];
  eta: number[];
  /** What the bulging exponent is built from (swept areas S_k, or angle changes θ_k − θ⁰_k). */
  bulge: number[];
  registeredArea: number;
  // Step 5
  magnitude: number[];
  direction: V2[];
  // Step 6
  netForce: V2;
  balanced: number[];
  netForceAfter: V2;
}

const rot = (a: number, v: V2): V2 => [Math.cos(a) * v[0] - Math.sin(a) * v[1], Math.sin(a) * v[0] + Math.cos(a) * v[1]];
const cross = (a: V2, b: V2): number => a[0] * b[1] - a[1] * b[0];
const dot = (a: V2, b: V2): number => a[0] * b[0] + a[1] * b[1];
const norm = (v: V2): V2 => {
  const l = Math.hypot(v[0], v[1]);
  return l > 0 ? [v[0] / l, v[1] / l] : [0, 0];
};

/** Wraps an angle to (−π, π]. */
export function wrap(a: number): number {
  const twoPi = 2 * Math.PI;
  let r = a % twoPi;
  if (r > Math.PI) r -= twoPi;
  else if (r <= -Math.PI) r += twoPi;
  return r;
}

/** cay(β cay(rot φ)) as an angle: 2 atan(β tan(φ/2)), written with atan2 so that φ = π stays finite. */
export function cayleyBlend(phi: number, beta: number): number {
  const half = 0.5 * wrap(phi);
  return 2 * Math.atan2(beta * Math.sin(half), Math.cos(half));
}

function vertexNormals(v: Float64Array, restLength: number[]): V2[] {
  const n = v.length / 2;
  const out: V2[] = Array.from({ length: n }, () => [0, 0] as V2);
  for (let k = 0; k < n; k++) {
    const b = (k + 1) % n;
    const ex = v[2 * b] - v[2 * k];
    const ey = v[2 * b + 1] - v[2 * k + 1];
    // L⁰_e · perp(b − a), the outward perpendicular of the unnormalized edge vector.
    const px = ey * restLength[k];
    const py = -ex * restLength[k];
    out[k][0] += px;
    out[k][1] += py;
    out[b][0] += px;
    out[b][1] += py;
  }
  return out.map(norm);
}

function edgeData(v: Float64Array): { length: number[]; normal: V2[] } {
  const n = v.length / 2;
  const length: number[] = [];
  const normal: V2[] = [];
  for (let k = 0; k < n; k++) {
    const b = (k + 1) % n;
    const ex = v[2 * b] - v[2 * k];
    const ey = v[2 * b + 1] - v[2 * k + 1];
    const l = Math.hypot(ex, ey);
    length.push(l);
    normal.push([ey / l, -ex / l]);
  }
  return { length, normal };
}

/** Steps 1–6 for the deformed cage `def` (flat, the rest cage's vertex order). */
export function pose(rest: Float64Array, def: Float64Array, p: PipelineParams): Pose {
  const n = rest.length / 2;
  const beta = p.blend;
  // Step 1 (docs/math.md#step-1-similarity-fit):
  // Umeyama in 2D. With a = v⁰ − c⁰, b = v − c: R maximizes Σ a·Rᵀb, so its angle is
  // atan2(Σ a×b, Σ a·b); s = tr(ΣD)/var(V⁰) = |(Σ a·b, Σ a×b)| / Σ|a|².
  const c0: V2 = [0, 0];
  const c1: V2 = [0, 0];
  for (let i = 0; i < n; i++) {
    c0[0] += rest[2 * i] / n;
    c0[1] += rest[2 * i + 1] / n;
    c1[0] += def[2 * i] / n;
    c1[1] += def[2 * i + 1] / n;
  }
  let sDot = 0;
  let sCross = 0;
  let variance = 0;
  for (let i = 0; i < n; i++) {
    const a: V2 = [rest[2 * i] - c0[0], rest[2 * i + 1] - c0[1]];
    const b: V2 = [def[2 * i] - c1[0], def[2 * i + 1] - c1[1]];
    sDot += dot(a, b);
    sCross += cross(a, b);
    variance += dot(a, a);
  }
  const angle = Math.atan2(sCross, sDot);
  const scale = Math.hypot(sDot, sCross) / variance;
  const rc0 = rot(angle, c0);
  const translation: V2 = [c1[0] - scale * rc0[0], c1[1] - scale * rc0[1]];
  const registered = new Float64Array(2 * n);
  for (let i = 0; i < n; i++) {
    const r = rot(angle, [rest[2 * i], rest[2 * i + 1]]);
    registered[2 * i] = scale * r[0] + translation[0];
    registered[2 * i + 1] = scale * r[1] + translation[1];
  }

  // Step 2 (docs/math.md#step-2-face-rotations; a 2D face is an edge):
  // edge rotations, blended in Cayley space relative to R.
  const e0 = edgeData(rest);
  const e1 = edgeData(def);
  const edgeLocal = e0.normal.map((m, k) => Math.atan2(cross(m, e1.normal[k]), dot(m, e1.normal[k])));
  const edgeAngle = edgeLocal.map((a) => angle + cayleyBlend(wrap(a - angle), beta));

  // Step 3 (docs/math.md#step-3-vertex-rotations):
  // vertex rotations from the length-weighted vertex normals.
  const vn0 = vertexNormals(rest, e0.length);
  const vn1 = vertexNormals(def, e0.length);
  const vertexLocal = vn0.map((m, i) => Math.atan2(cross(m, vn1[i]), dot(m, vn1[i])));
  const vertexAngle = vertexLocal.map((a) => angle + cayleyBlend(wrap(a - angle), beta));

  // Step 4: stretches (docs/math.md#step-4-stretches).
  const lambda = e0.length.map((l0, k) => beta * (e1.length[k] / l0) + (1 - beta) * scale);
  const registeredArea = (scale * scale * twiceArea(rest)) / 2;
  const bulge: number[] = [];
  let eta: number[];
  if (p.bulging === 'solid-angle') {
    eta = lambda.map((l, k) => {
      const b = (k + 1) % n;
      const th = Math.atan2(cross(vn1[k], vn1[b]), dot(vn1[k], vn1[b]));
      const th0 = Math.atan2(cross(vn0[k], vn0[b]), dot(vn0[k], vn0[b]));
      bulge.push(th - th0);
      return p.sigma === 0 ? l : l * Math.exp((p.sigma * p.sigma * (th - th0)) / (2 * Math.PI));
    });
  } else if (p.bulging === 'swept-volume') {
    eta = lambda.map((l, k) => {
      const b = (k + 1) % n;
      // Signed area of the quad (deformed a, deformed b, registered b, registered a): positive
      // where the deformed edge lies outside the registered one.
      const quad = [def[2 * k], def[2 * k + 1], def[2 * b], def[2 * b + 1], registered[2 * b], registered[2 * b + 1], registered[2 * k], registered[2 * k + 1]];
      const swept = twiceArea(quad) / 2;
      bulge.push(swept);
      return p.sigma === 0 ? l : l * Math.exp((p.sigma * p.sigma * swept) / registeredArea);
    });
  } else {
    eta = lambda.slice();
    for (let k = 0; k < n; k++) bulge.push(0);
  }

  // Step 5: traction magnitudes and directions (docs/math.md#step-5-traction-magnitudes).
  const nu = p.nu;
  const magnitude = eta.map((h, k) => 2 * (h + (nu / (1 - 2 * nu)) * (h + lambda[k])));
  const direction = edgeAngle.map((a, k) => rot(a, e0.normal[k]));

  // Step 6 (docs/math.md#step-6-equilibrium):
  // m' = m − B⁻¹Aᵀ(AB⁻¹Aᵀ)⁻¹Am with A = [A⁰_k t_k], B = diag(A⁰): row k of B⁻¹Aᵀ is
  // t_k, AB⁻¹Aᵀ = G = Σ A⁰_k t_k t_kᵀ and Am = f = Σ A⁰_k m_k t_k (the net force).
  let gxx = 0;
  let gxy = 0;
  let gyy = 0;
  const f: V2 = [0, 0];
  for (let k = 0; k < n; k++) {
    const t = direction[k];
    const a = e0.length[k];
    f[0] += a * magnitude[k] * t[0];
    f[1] += a * magnitude[k] * t[1];
    gxx += a * t[0] * t[0];
    gxy += a * t[0] * t[1];
    gyy += a * t[1] * t[1];
  }
  const g = symPinv2(gxx, gxy, gyy);
  const corr: V2 = [g[0] * f[0] + g[1] * f[1], g[1] * f[0] + g[2] * f[1]];
  const balanced = magnitude.map((m, k) => m - dot(direction[k], corr));
  const after: V2 = [0, 0];
  for (let k = 0; k < n; k++) {
    after[0] += e0.length[k] * balanced[k] * direction[k][0];
    after[1] += e0.length[k] * balanced[k] * direction[k][1];
  }

  return {
    scale,
    angle,
    translation,
    registered,
    restCentroid: c0,
    centroid: c1,
    restNormal: e0.normal,
    normal: e1.normal,
    restLength: e0.length,
    length: e1.length,
    edgeLocal,
    edgeAngle,
    restVertexNormal: vn0,
    vertexNormal: vn1,
    vertexLocal,
    vertexAngle,
    lambda,
    eta,
    bulge,
    registeredArea,
    magnitude,
    direction,
    netForce: f,
    balanced,
    netForceAfter: after,
  };
}

/** Pseudo-inverse of the symmetric 2×2 [[a, b], [b, c]] as [xx, xy, yy] (eigenvalues below 1e-12 × the largest dropped). */
function symPinv2(a: number, b: number, c: number): [number, number, number] {
  const mean = (a + c) / 2;
  const rad = Math.hypot((a - c) / 2, b);
  const l1 = mean + rad;
  const l2 = mean - rad;
  const top = Math.max(Math.abs(l1), Math.abs(l2));
  // Eigenvector of l1: (b, l1 − a) or (l1 − c, b), whichever is larger.
  let u: V2 = Math.abs(b) > 0 || Math.abs(l1 - a) > 0 ? [b, l1 - a] : [1, 0];
  if (Math.hypot(u[0], u[1]) < 1e-300) u = [1, 0];
  if (Math.abs(l1 - c) > Math.hypot(u[0], u[1])) u = [l1 - c, b];
  u = norm(u);
  const w: V2 = [-u[1], u[0]];
  const out: [number, number, number] = [0, 0, 0];
  for (const [l, e] of [[l1, u], [l2, w]] as [number, V2][]) {
    if (top === 0 || Math.abs(l) <= 1e-12 * top) continue;
    out[0] += (e[0] * e[0]) / l;
    out[1] += (e[0] * e[1]) / l;
    out[2] += (e[1] * e[1]) / l;
  }
  return out;
}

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

/**
 * Step 7 (docs/math.md#step-7-per-point) for one point from its stored Somigliana row (per vertex
 * [Qxx, Qyy, Qxy, w], then per edge [l, gx, gy]; docs/math.md#storage-order):
 * x̃ = M⁻¹ [Σ_i R_i T_i R_iᵀ ṽ_i + Σ_k m'_k R_k K_k n⁰_k], M = Σ_i R_i T_i R_iᵀ.
 */
export function solvePoint(row: ArrayLike<number>, def: Float64Array, ps: Pose, nu: number): V2 {
  const n = def.length / 2;
  let m00 = 0;
  let m01 = 0;
  let m10 = 0;
  let m11 = 0;
  let rx = 0;
  let ry = 0;
  for (let i = 0; i < n; i++) {
    const [a, b, c, d] = vertexMatrix(row, 4 * i, nu);
    const cs = Math.cos(ps.vertexAngle[i]);
    const sn = Math.sin(ps.vertexAngle[i]);
    // R T Rᵀ with R = [[cs, −sn], [sn, cs]].
    const t00 = cs * a - sn * c;
    const t01 = cs * b - sn * d;
    const t10 = sn * a + cs * c;
    const t11 = sn * b + cs * d;
    const r00 = t00 * cs - t01 * sn;
    const r01 = t00 * sn + t01 * cs;
    const r10 = t10 * cs - t11 * sn;
    const r11 = t10 * sn + t11 * cs;
    m00 += r00;
    m01 += r01;
    m10 += r10;
    m11 += r11;
    rx += r00 * def[2 * i] + r01 * def[2 * i + 1];
    ry += r10 * def[2 * i] + r11 * def[2 * i + 1];
  }
  for (let k = 0; k < n; k++) {
    const kn = edgeVector(row, 4 * n + 3 * k, ps.restNormal[k], nu);
    const r = rot(ps.edgeAngle[k], kn);
    rx += ps.balanced[k] * r[0];
    ry += ps.balanced[k] * r[1];
  }
  const det = m00 * m11 - m01 * m10;
  return [(m11 * rx - m01 * ry) / det, (-m10 * rx + m00 * ry) / det];
}
