// The sample models: each builder returns its mesh, its coarse cage (fitted by the generator
// when `fit` is set), the poses and the text for MODELS.md.
import { DEG, seededRandom } from './util.mjs';
import { zUpToYUp, latticeBox, geodesicSphere, ringSurface, torusGrid, orientedMesh, offsetAlongNormals, poseBend, poseTwist, poseBulge } from './mesh.mjs';

// ---------------------------------------------------------------------------
// The models.

// 1. bar: a rounded box 3.9 x 1 x 1 (box with half sizes h grown by radius r),
// cage: a 2 x 2 x 8 subdivided box with a margin of 0.08.
export function makeBar() {
  const h = [1.7, 0.25, 0.25], r = 0.25;
  const roundSegs = 6, flatSegs = [68, 10, 10];
  const axisCoords = (k) => {
    const c = [];
    for (let i = roundSegs; i > 0; i--) c.push(-(h[k] + r * Math.tan((i / roundSegs) * 45 * DEG)));
    for (let i = 0; i <= flatSegs[k]; i++) c.push(-h[k] + (2 * h[k] * i) / flatSegs[k]);
    for (let i = 1; i <= roundSegs; i++) c.push(h[k] + r * Math.tan((i / roundSegs) * 45 * DEG));
    return c;
  };
  const box = latticeBox([axisCoords(0), axisCoords(1), axisCoords(2)]);
  const points = box.points.map((p) => {
    const q = p.map((x, k) => Math.max(-h[k], Math.min(h[k], x)));
    const d = p.map((x, k) => x - q[k]);
    const l = Math.hypot(d[0], d[1], d[2]);
    return q.map((x, k) => x + (r * d[k]) / l);
  });
  const mesh = orientedMesh({ points, faces: box.faces });
  const m = 0.08;
  const ext = [h[0] + r + m, h[1] + r + m, h[2] + r + m];
  const lin = (e, n) => Array.from({ length: n + 1 }, (_, i) => -e + (2 * e * i) / n);
  const cage = orientedMesh(latticeBox([lin(ext[0], 8), lin(ext[1], 2), lin(ext[2], 2)]));
  return {
    name: 'bar',
    title: 'Rounded bar',
    description: `A rounded box ${ext.map((e) => (2 * (e - m)).toFixed(1)).join(' x ')} along x (flat sides, edges and corners rounded with radius ${r}); ` +
      `cage: a 2 x 2 x 8 subdivided box ${m} away from the flat sides.`,
    genus: 0,
    mesh,
    cage,
    poses: {
      bend: { desc: '90° bend of the whole bar, curling towards +y', fn: (p) => poseBend(p, { along: 0, toward: 1, angleDeg: 90 }) },
      twist: { desc: '90° twist about the x axis, end to end', fn: (p) => poseTwist(p, { axis: 0, angleDeg: 90 }) },
      bulge: {
        desc: 'bump pushed out of the top face (+y), 0.3 at its centre, radius 1',
        fn: (p, t) => poseBulge(p, t, { center: [ext[0] / 8 * 2, ext[1], 0], radius: 1.0, amount: 0.3 }),
      },
    },
  };
}

// 2. star: a five-armed starfish, radial profile (in construction coordinates, z up),
// tessellated as a geodesic sphere mapped onto the shape.
export const STAR = { rIn: 0.36, rOut: 1.0, power: 2.2, curl: 0.06 };
export function starOutline(theta) {
  const s = (1 + Math.cos(5 * theta)) / 2;
  return STAR.rIn + (STAR.rOut - STAR.rIn) * Math.pow(s, STAR.power);
}
// Half thickness above the mid-plane; flat (zero slope) at the centre, so the
// top of the disc is smooth, tapering towards the arm tips.
export function starThickTop(r) {
  const t = Math.max(0, 1 - r * r);
  return 0.045 + 0.17 * Math.pow(t, 1.5);
}
export function starThickBottom(r) {
  return 0.6 * starThickTop(r);
}
// Azimuth warp: theta(alpha) makes equal steps of alpha equal steps of outline
// arc length, so the arms get as many samples as their outline is long.
// Built on half an arm (tip at 0, valley at 36°) and extended by symmetry.
export const STAR_WARP = (() => {
  const n = 4096, half = 36 * DEG;
  const theta = new Float64Array(n + 1), arc = new Float64Array(n + 1);
  for (let i = 0; i <= n; i++) theta[i] = (half * i) / n;
  for (let i = 1; i <= n; i++) {
    const t0 = theta[i - 1], t1 = theta[i];
    const r0 = starOutline(t0), r1 = starOutline(t1);
    arc[i] = arc[i - 1] + Math.hypot(r1 * Math.cos(t1) - r0 * Math.cos(t0), r1 * Math.sin(t1) - r0 * Math.sin(t0));
  }
  // alpha grid -> theta by inverse interpolation
  const table = new Float64Array(n + 1);
  let j = 0;
  for (let i = 0; i <= n; i++) {
    const target = (arc[n] * i) / n;
    while (j < n - 1 && arc[j + 1] < target) j++;
    const f = arc[j + 1] > arc[j] ? (target - arc[j]) / (arc[j + 1] - arc[j]) : 0;
    table[i] = theta[j] + f * (theta[j + 1] - theta[j]);
  }
  table[0] = 0;
  table[n] = half;
  return { n, half, table };
})();
export function starWarp(alpha) {
  const { n, half, table } = STAR_WARP;
  const arm = 2 * half;
  let k = Math.floor(alpha / arm);
  let a = alpha - k * arm; // in [0, 72°)
  let mirror = false;
  if (a > half) {
    a = arm - a;
    mirror = true;
  }
  const x = (a / half) * n, i = Math.min(n - 1, Math.floor(x)), f = x - i;
  const t = table[i] + f * (table[i + 1] - table[i]);
  return k * arm + (mirror ? arm - t : t);
}
// Unit direction (x, y, z) -> point of the starfish (z up).
export function starPoint(x, y, z) {
  const s = Math.min(1, Math.hypot(x, y));
  const alpha = s > 0 ? Math.atan2(y, x) : 0;
  const theta = starWarp(alpha < 0 ? alpha + 2 * Math.PI : alpha);
  const r = s * starOutline(theta);
  // Superelliptic vertical profile (exponent 3): flat over the central disc, so
  // the disc is an even dome instead of a five-pointed tent, and still a
  // vertical tangent at the rim.
  const e = Math.cbrt(Math.max(0, 1 - s * s * s));
  const zz = (z >= 0 ? e * starThickTop(r) : -e * starThickBottom(r)) + STAR.curl * r * r;
  return [r * Math.cos(theta), r * Math.sin(theta), zz];
}
export function makeStar() {
  const sphere = geodesicSphere(45);
  const mesh = orientedMesh({
    points: sphere.points.map((p) => zUpToYUp(starPoint(p[0], p[1], p[2]))),
    faces: sphere.faces,
  });
  // Coarse version of the same shape: 4 samples per arm around, 5 rings.
  const perArm = 6, nu = 5 * perArm;
  const ringPhis = [38, 68, 90, 112, 142].map((d) => d * DEG);
  const coarse = ringSurface(
    nu,
    ringPhis.length,
    zUpToYUp(starPoint(0, 0, 1)),
    zUpToYUp(starPoint(0, 0, -1)),
    (k, j) => {
      const a = (2 * Math.PI * k) / nu, phi = ringPhis[j];
      return zUpToYUp(starPoint(Math.sin(phi) * Math.cos(a), Math.sin(phi) * Math.sin(a), Math.cos(phi)));
    },
    (k) => (k % perArm < perArm / 2 ? 0 : 1),
  );
  const start = orientedMesh(coarse);
  const clearance = 0.012;
  start.pos = offsetAlongNormals(start.pos, start.tri, clearance);
  return {
    name: 'star',
    title: 'Starfish',
    description: `A five-armed starfish (radius ${STAR.rOut}, thickness ${(starThickTop(0) + starThickBottom(0)).toFixed(2)} at the centre tapering towards the tips, ` +
      `arms curling slightly up), a finely tessellated smooth surface (geodesic sphere mapped onto the shape); cage: a coarse version of the same shape ` +
      `(${perArm} samples per arm, ${ringPhis.length} rings and 2 poles) fitted to keep ${clearance} clearance.`,
    genus: 0,
    mesh,
    cage: start,
    fit: { clearance },
    poses: {
      bend: { desc: '80° bend across x, curling the arms up (+y) like a cupped hand', fn: (p) => poseBend(p, { along: 0, toward: 1, angleDeg: 80 }) },
      twist: { desc: '70° propeller twist about the x axis, end to end', fn: (p) => poseTwist(p, { axis: 0, angleDeg: 70 }) },
      bulge: {
        desc: 'the top of the +x arm pushed up and out, 0.12 at its centre, radius 0.55',
        fn: (p, t) => poseBulge(p, t, { center: [0.55, 0.15, 0], radius: 0.55, amount: 0.12 }),
      },
    },
  };
}

// 3. torus: major radius 1, tube radius 0.4, lying in the xz plane; cage: a
// coarse 12 x 6 torus (hexagonal tube, flat top and bottom), fitted.
export function makeTorus() {
  const R = 1, r = 0.4;
  const point = (theta, psi, rr) => zUpToYUp([(R + rr * Math.cos(psi)) * Math.cos(theta), (R + rr * Math.cos(psi)) * Math.sin(theta), rr * Math.sin(psi)]);
  const nu = 160, nv = 64;
  const mesh = orientedMesh(torusGrid(nu, nv, (i, j) => point((2 * Math.PI * i) / nu, (2 * Math.PI * j) / nv, r)));
  const cu = 12, cv = 6, clearance = 0.04;
  const start = orientedMesh(torusGrid(cu, cv, (i, j) => point((2 * Math.PI * i) / cu, (2 * Math.PI * j) / cv, r)));
  start.pos = offsetAlongNormals(start.pos, start.tri, clearance);
  return {
    name: 'torus',
    title: 'Torus',
    description: `A torus (major radius ${R}, tube radius ${r}) lying in the xz plane; cage: a non-convex coarse torus of ${cu} x ${cv} vertices ` +
      `with a hexagonal tube (flat top and bottom), fitted to keep ${clearance} clearance.`,
    genus: 1,
    mesh,
    cage: start,
    fit: { clearance },
    poses: {
      bend: { desc: '80° bend across x, folding the ring up (+y) like a taco', fn: (p) => poseBend(p, { along: 0, toward: 1, angleDeg: 80 }) },
      twist: { desc: '70° twist about the x axis, end to end (a saddle)', fn: (p) => poseTwist(p, { axis: 0, angleDeg: 70 }) },
      bulge: {
        desc: 'the outer side of the tube at +x pushed out, 0.25 at its centre, radius 0.8',
        fn: (p, t) => poseBulge(p, t, { center: [1.5, 0, 0], radius: 0.8, amount: 0.25 }),
      },
    },
  };
}

// 4. blob: a pebble-like ellipsoid displaced by seeded low-frequency noise
// (a sum of smooth lobes on the sphere); cage: a coarse geodesic version, fitted.
export function makeBlob() {
  const rand = seededRandom(20240611);
  const lobes = [];
  for (let i = 0; i < 12; i++) {
    // uniform direction
    const z = 2 * rand() - 1, a = 2 * Math.PI * rand(), s = Math.sqrt(1 - z * z);
    lobes.push({ d: [s * Math.cos(a), s * Math.sin(a), z], amp: 0.5 * (rand() - 0.5), sharp: 2 + 4 * rand() });
  }
  const axes = [1.25, 0.8, 0.95];
  const blobPoint = (p) => {
    let f = 1;
    for (const l of lobes) f += l.amp * Math.exp(l.sharp * (p[0] * l.d[0] + p[1] * l.d[1] + p[2] * l.d[2] - 1));
    return [axes[0] * f * p[0], axes[1] * f * p[1], axes[2] * f * p[2]];
  };
  const sphere = geodesicSphere(32);
  const mesh = orientedMesh({ points: sphere.points.map(blobPoint), faces: sphere.faces });
  const coarse = geodesicSphere(3);
  const start = orientedMesh({ points: coarse.points.map(blobPoint), faces: coarse.faces });
  const clearance = 0.05;
  start.pos = offsetAlongNormals(start.pos, start.tri, clearance);
  return {
    name: 'blob',
    title: 'Pebble blob',
    description: `A smooth pebble (ellipsoid ${axes.map((a) => 2 * a).join(' x ')} displaced by ${lobes.length} seeded low-frequency lobes); ` +
      `cage: a coarse geodesic polyhedron (frequency 3) of the same shape fitted to keep ${clearance} clearance.`,
    genus: 0,
    mesh,
    cage: start,
    fit: { clearance },
    poses: {
      bend: { desc: '70° bend along x, curling towards +y', fn: (p) => poseBend(p, { along: 0, toward: 1, angleDeg: 70 }) },
      twist: { desc: '80° twist about the x axis, end to end', fn: (p) => poseTwist(p, { axis: 0, angleDeg: 80 }) },
      bulge: {
        desc: 'a bump pushed out of the +z side, 0.3 at its centre, radius 0.9',
        fn: (p, t) => poseBulge(p, t, { center: [0.3, 0.2, 1.0], radius: 0.9, amount: 0.3 }),
      },
    },
  };
}

export const MODEL_BUILDERS = [makeBar, makeStar, makeTorus, makeBlob];
