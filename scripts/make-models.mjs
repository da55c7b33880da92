#!/usr/bin/env node
// Generates the sample models of the project: fine triangle meshes, a tight
// closed cage around each, and a few deformed poses of every cage.
//
//   node scripts/make-models.mjs           build, verify, write public/models/, re-check the files
//   node scripts/make-models.mjs --check   only re-read public/models/ and re-verify everything
//
// Everything is procedural and deterministic (no clock, no Math.random; the
// only "noise" comes from a seeded generator), so two runs write identical
// bytes. Node built-ins only. Coordinate convention of the written files: +y up.
//
// Verification (done before writing and again, from the files, by --check):
//   cage  : triangles only, closed and edge-manifold (every edge in exactly two
//           faces, traversed in opposite directions), vertex-manifold, faces
//           counter-clockwise seen from outside (positive signed volume), no
//           duplicate or unused vertices, no zero-area faces, no self-intersection
//   mesh  : every vertex strictly inside the rest cage: generalized winding
//           number (sum of signed solid angles, Van Oosterom–Strackee) > 0.5
//           and distance to the cage > 1e-3 x cage diameter
//   poses : same vertex count as the cage and the very same faces; the same
//           cage checks (positive volume, no degenerate face, no self-intersection)
//   files : every `v` coordinate written with >= 9 significant digits, index.json
//           and MODELS.md consistent with the files, folder size below 8 MB

import { mkdirSync, readFileSync, readdirSync, statSync, unlinkSync, writeFileSync, existsSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const OUT_DIR = path.resolve(HERE, '..', 'public', 'models');
const GENERATOR = 'scripts/make-models.mjs';
const LICENCE = 'MIT';
const POSE_NAMES = ['bend', 'twist', 'bulge'];
const MIN_DIST_FACTOR = 1e-3; // mesh-to-cage distance must exceed this x cage diameter
const MAX_FOLDER_BYTES = 8 * 1024 * 1024;
const SIG_DIGITS = 9;
const DEG = Math.PI / 180;

class CheckError extends Error {}

function fail(msg) {
  throw new CheckError(msg);
}

// ---------------------------------------------------------------------------
// Number formatting. Coordinates are rounded to SIG_DIGITS significant digits
// *before* verification, so what is verified is bit-for-bit what is written.

function fmt(x) {
  if (!Number.isFinite(x)) fail(`non-finite coordinate ${x}`);
  // toPrecision switches to exponent notation below 1e-6; such tiny values are
  // flushed to zero (all models are of unit size, so this is far below noise).
  if (Math.abs(x) < 1e-6) return '0';
  return x.toPrecision(SIG_DIGITS);
}

function quantize(pos) {
  const q = new Float64Array(pos.length);
  for (let i = 0; i < pos.length; i++) q[i] = Number(fmt(pos[i]));
  return q;
}

function significantDigits(token) {
  let t = token.replace(/^[+-]/, '');
  const e = t.search(/[eE]/);
  if (e >= 0) t = t.slice(0, e);
  t = t.replace('.', '').replace(/^0+/, '');
  return t.length;
}

// ---------------------------------------------------------------------------
// Seeded pseudo-random numbers (xorshift32), used only by the blob model.

function seededRandom(seed) {
  let s = seed >>> 0 || 0x9e3779b9;
  return () => {
    s ^= s << 13;
    s >>>= 0;
    s ^= s >>> 17;
    s ^= s << 5;
    s >>>= 0;
    return s / 4294967296;
  };
}

// ---------------------------------------------------------------------------
// Mesh helpers. A mesh is { pos: Float64Array(3n), tri: Int32Array(3m) },
// 0-based internally, 1-based in the OBJ files.

function meshFromLists(points, faces) {
  const pos = new Float64Array(points.length * 3);
  points.forEach((p, i) => {
    pos[3 * i] = p[0];
    pos[3 * i + 1] = p[1];
    pos[3 * i + 2] = p[2];
  });
  const tri = new Int32Array(faces.length * 3);
  faces.forEach((f, i) => {
    tri[3 * i] = f[0];
    tri[3 * i + 1] = f[1];
    tri[3 * i + 2] = f[2];
  });
  return { pos, tri };
}

function mapPositions(pos, fn) {
  const out = new Float64Array(pos.length);
  const p = [0, 0, 0];
  for (let i = 0; i < pos.length; i += 3) {
    p[0] = pos[i];
    p[1] = pos[i + 1];
    p[2] = pos[i + 2];
    const q = fn(p, i / 3);
    out[i] = q[0];
    out[i + 1] = q[1];
    out[i + 2] = q[2];
  }
  return out;
}

// z-up (construction) -> y-up (files). A proper rotation, so orientation is kept.
const zUpToYUp = (p) => [p[0], p[2], -p[1]];

function signedVolume(pos, tri) {
  let v = 0;
  for (let f = 0; f < tri.length; f += 3) {
    const a = 3 * tri[f], b = 3 * tri[f + 1], c = 3 * tri[f + 2];
    const ax = pos[a], ay = pos[a + 1], az = pos[a + 2];
    const bx = pos[b], by = pos[b + 1], bz = pos[b + 2];
    const cx = pos[c], cy = pos[c + 1], cz = pos[c + 2];
    v += ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
  }
  return v / 6;
}

function flipFaces(tri) {
  const t = Int32Array.from(tri);
  for (let f = 0; f < t.length; f += 3) {
    const s = t[f + 1];
    t[f + 1] = t[f + 2];
    t[f + 2] = s;
  }
  return t;
}

function faceNormal(pos, tri, f, out) {
  const a = 3 * tri[3 * f], b = 3 * tri[3 * f + 1], c = 3 * tri[3 * f + 2];
  const ux = pos[b] - pos[a], uy = pos[b + 1] - pos[a + 1], uz = pos[b + 2] - pos[a + 2];
  const vx = pos[c] - pos[a], vy = pos[c + 1] - pos[a + 1], vz = pos[c + 2] - pos[a + 2];
  out[0] = uy * vz - uz * vy;
  out[1] = uz * vx - ux * vz;
  out[2] = ux * vy - uy * vx;
  return out; // length = 2 x area
}

// Area-weighted unit vertex normals.
function vertexNormals(pos, tri) {
  const n = new Float64Array(pos.length);
  const fn = [0, 0, 0];
  for (let f = 0; f < tri.length / 3; f++) {
    faceNormal(pos, tri, f, fn);
    for (let k = 0; k < 3; k++) {
      const v = 3 * tri[3 * f + k];
      n[v] += fn[0];
      n[v + 1] += fn[1];
      n[v + 2] += fn[2];
    }
  }
  for (let i = 0; i < n.length; i += 3) {
    const l = Math.hypot(n[i], n[i + 1], n[i + 2]) || 1;
    n[i] /= l;
    n[i + 1] /= l;
    n[i + 2] /= l;
  }
  return n;
}

function bounds(pos) {
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < pos.length; i += 3) {
    for (let k = 0; k < 3; k++) {
      lo[k] = Math.min(lo[k], pos[i + k]);
      hi[k] = Math.max(hi[k], pos[i + k]);
    }
  }
  return { lo, hi };
}

// Largest distance between two vertices (exact; cages are small).
function diameter(pos) {
  let d2 = 0;
  for (let i = 0; i < pos.length; i += 3) {
    for (let j = i + 3; j < pos.length; j += 3) {
      const dx = pos[i] - pos[j], dy = pos[i + 1] - pos[j + 1], dz = pos[i + 2] - pos[j + 2];
      d2 = Math.max(d2, dx * dx + dy * dy + dz * dz);
    }
  }
  return Math.sqrt(d2);
}

// ---------------------------------------------------------------------------
// Surface generators.

// Boundary of an nx x ny x nz lattice box; coordinates per axis given by
// arrays xs, ys, zs. Quads split alternately; faces counter-clockwise from outside.
function latticeBox(coords) {
  const n = coords.map((c) => c.length - 1);
  const index = new Map();
  const points = [];
  const key = (i, j, k) => (i * (n[1] + 1) + j) * (n[2] + 1) + k;
  for (let i = 0; i <= n[0]; i++) {
    for (let j = 0; j <= n[1]; j++) {
      for (let k = 0; k <= n[2]; k++) {
        const onBoundary = i === 0 || i === n[0] || j === 0 || j === n[1] || k === 0 || k === n[2];
        if (!onBoundary) continue;
        index.set(key(i, j, k), points.length);
        points.push([coords[0][i], coords[1][j], coords[2][k]]);
      }
    }
  }
  const faces = [];
  for (let a = 0; a < 3; a++) {
    const b = (a + 1) % 3, c = (a + 2) % 3; // e_b x e_c = e_a
    for (const side of [0, n[a]]) {
      for (let u = 0; u < n[b]; u++) {
        for (let v = 0; v < n[c]; v++) {
          const id = (du, dv) => {
            const ijk = [0, 0, 0];
            ijk[a] = side;
            ijk[b] = u + du;
            ijk[c] = v + dv;
            return index.get(key(ijk[0], ijk[1], ijk[2]));
          };
          const p00 = id(0, 0), p10 = id(1, 0), p11 = id(1, 1), p01 = id(0, 1);
          const quad = (u + v) % 2 === 0
            ? [[p00, p10, p11], [p00, p11, p01]]
            : [[p00, p10, p01], [p10, p11, p01]];
          for (const t of quad) faces.push(side === 0 ? [t[0], t[2], t[1]] : t);
        }
      }
    }
  }
  return { points, faces };
}

// Geodesic sphere: icosahedron with a 5-fold axis along z, every face cut into
// freq^2 triangles, points projected onto the unit sphere. 10 freq^2 + 2 vertices.
function geodesicSphere(freq) {
  const ico = [[0, 0, 1]];
  const zr = 1 / Math.sqrt(5), rr = 2 / Math.sqrt(5);
  for (let k = 0; k < 5; k++) ico.push([rr * Math.cos(72 * k * DEG), rr * Math.sin(72 * k * DEG), zr]);
  for (let k = 0; k < 5; k++) ico.push([rr * Math.cos((36 + 72 * k) * DEG), rr * Math.sin((36 + 72 * k) * DEG), -zr]);
  ico.push([0, 0, -1]);
  const icoFaces = [];
  for (let k = 0; k < 5; k++) {
    const u0 = 1 + k, u1 = 1 + ((k + 1) % 5), l0 = 6 + k, l1 = 6 + ((k + 1) % 5);
    icoFaces.push([0, u0, u1], [u0, l0, u1], [u1, l0, l1], [11, l1, l0]);
  }
  // Orient every base face outwards.
  for (const f of icoFaces) {
    const [a, b, c] = f.map((i) => ico[i]);
    const nx = (b[1] - a[1]) * (c[2] - a[2]) - (b[2] - a[2]) * (c[1] - a[1]);
    const ny = (b[2] - a[2]) * (c[0] - a[0]) - (b[0] - a[0]) * (c[2] - a[2]);
    const nz = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    if (nx * (a[0] + b[0] + c[0]) + ny * (a[1] + b[1] + c[1]) + nz * (a[2] + b[2] + c[2]) < 0) {
      const s = f[1];
      f[1] = f[2];
      f[2] = s;
    }
  }
  const index = new Map();
  const points = [];
  const lerp = (p, q, t) => [p[0] + (q[0] - p[0]) * t, p[1] + (q[1] - p[1]) * t, p[2] + (q[2] - p[2]) * t];
  // A lattice point on an edge is computed from the edge in a canonical
  // direction so that the two faces sharing the edge produce the same point.
  const edgePoint = (p, q, steps) => {
    if (steps === 0) return [`v${p}`, ico[p]];
    if (steps === freq) return [`v${q}`, ico[q]];
    if (p > q) return edgePoint(q, p, freq - steps);
    return [`e${p}-${q}-${steps}`, lerp(ico[p], ico[q], steps / freq)];
  };
  const faces = [];
  icoFaces.forEach(([A, B, C], fi) => {
    const lattice = (i, j) => {
      // point A + (B-A) i/freq + (C-A) j/freq
      let kp;
      if (j === 0) kp = edgePoint(A, B, i);
      else if (i === 0) kp = edgePoint(A, C, j);
      else if (i + j === freq) kp = edgePoint(B, C, j);
      else {
        const a = ico[A], b = ico[B], c = ico[C];
        const s = i / freq, t = j / freq;
        kp = [`f${fi}-${i}-${j}`, [
          a[0] + (b[0] - a[0]) * s + (c[0] - a[0]) * t,
          a[1] + (b[1] - a[1]) * s + (c[1] - a[1]) * t,
          a[2] + (b[2] - a[2]) * s + (c[2] - a[2]) * t,
        ]];
      }
      let id = index.get(kp[0]);
      if (id === undefined) {
        const p = kp[1];
        const l = Math.hypot(p[0], p[1], p[2]);
        id = points.length;
        points.push([p[0] / l, p[1] / l, p[2] / l]);
        index.set(kp[0], id);
      }
      return id;
    };
    for (let i = 0; i < freq; i++) {
      for (let j = 0; i + j < freq; j++) {
        faces.push([lattice(i, j), lattice(i + 1, j), lattice(i, j + 1)]);
        if (i + j + 1 < freq) faces.push([lattice(i + 1, j), lattice(i + 1, j + 1), lattice(i, j + 1)]);
      }
    }
  });
  return { points, faces };
}

// Sphere-like ring surface: a top pole, rings of `nu` points, a bottom pole.
// point(k, j) gives ring j's k-th point; diagonal(k) picks the quad split.
function ringSurface(nu, nRings, top, bottom, point, diagonal = () => 0) {
  const points = [top];
  for (let j = 0; j < nRings; j++) for (let k = 0; k < nu; k++) points.push(point(k, j));
  points.push(bottom);
  const id = (k, j) => 1 + j * nu + (((k % nu) + nu) % nu);
  const last = points.length - 1;
  const faces = [];
  for (let k = 0; k < nu; k++) faces.push([0, id(k, 0), id(k + 1, 0)]);
  for (let j = 0; j + 1 < nRings; j++) {
    for (let k = 0; k < nu; k++) {
      const a = id(k, j), b = id(k + 1, j), c = id(k + 1, j + 1), d = id(k, j + 1);
      if (diagonal(k)) faces.push([a, d, b], [b, d, c]);
      else faces.push([a, c, b], [a, d, c]);
    }
  }
  for (let k = 0; k < nu; k++) faces.push([last, id(k + 1, nRings - 1), id(k, nRings - 1)]);
  return { points, faces };
}

// Torus-like grid, periodic in both directions.
function torusGrid(nu, nv, point) {
  const points = [];
  for (let i = 0; i < nu; i++) for (let j = 0; j < nv; j++) points.push(point(i, j));
  const id = (i, j) => (((i % nu) + nu) % nu) * nv + (((j % nv) + nv) % nv);
  const faces = [];
  for (let i = 0; i < nu; i++) {
    for (let j = 0; j < nv; j++) {
      const a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if ((i + j) % 2 === 0) faces.push([a, b, c], [a, c, d]);
      else faces.push([a, b, d], [b, c, d]);
    }
  }
  return { points, faces };
}

// Makes a mesh with outward orientation (flips all faces if the volume is negative).
function orientedMesh({ points, faces }) {
  const m = meshFromLists(points, faces);
  if (signedVolume(m.pos, m.tri) < 0) m.tri = flipFaces(m.tri);
  return m;
}

// ---------------------------------------------------------------------------
// Geometry queries: solid angles, point-triangle distance, segment-triangle test.

// For every query point: generalized winding number w.r.t. the closed surface
// (sum over triangles of the signed solid angle / 4 pi, with the formula of
// Van Oosterom & Strackee: tan(Omega/2) = a.(b x c) / (|a||b||c| + (a.b)|c| +
// (b.c)|a| + (c.a)|b|)), the distance to the surface, the closest face and the
// barycentric coordinates of the closest point.
function queryPoints(points, cagePos, cageTri, faceRadius) {
  const nP = points.length / 3, nF = cageTri.length / 3;
  const winding = new Float64Array(nP);
  const dist = new Float64Array(nP);
  const face = new Int32Array(nP);
  const bary = new Float64Array(3 * nP);
  // Per-face data, relative coordinates are formed per point.
  const A = new Float64Array(3 * nF), B = new Float64Array(3 * nF), C = new Float64Array(3 * nF);
  for (let f = 0; f < nF; f++) {
    for (let k = 0; k < 3; k++) {
      A[3 * f + k] = cagePos[3 * cageTri[3 * f] + k];
      B[3 * f + k] = cagePos[3 * cageTri[3 * f + 1] + k];
      C[3 * f + k] = cagePos[3 * cageTri[3 * f + 2] + k];
    }
  }
  const seg = [0, 0]; // [squared distance, parameter]
  const segDist2 = (px, py, pz, qx, qy, qz) => {
    // distance from the origin to segment p..q
    const dx = qx - px, dy = qy - py, dz = qz - pz;
    const dd = dx * dx + dy * dy + dz * dz;
    let t = dd > 0 ? -(px * dx + py * dy + pz * dz) / dd : 0;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    const x = px + t * dx, y = py + t * dy, z = pz + t * dz;
    seg[0] = x * x + y * y + z * z;
    seg[1] = t;
  };
  for (let p = 0; p < nP; p++) {
    const px = points[3 * p], py = points[3 * p + 1], pz = points[3 * p + 2];
    let half = 0; // sum of Omega/2
    let best = Infinity, bestF = -1, b0 = 0, b1 = 0, b2 = 0;
    for (let f = 0; f < nF; f++) {
      const o = 3 * f;
      const ax = A[o] - px, ay = A[o + 1] - py, az = A[o + 2] - pz;
      const bx = B[o] - px, by = B[o + 1] - py, bz = B[o + 2] - pz;
      const cx = C[o] - px, cy = C[o + 1] - py, cz = C[o + 2] - pz;
      const la = Math.sqrt(ax * ax + ay * ay + az * az);
      const lb = Math.sqrt(bx * bx + by * by + bz * bz);
      const lc = Math.sqrt(cx * cx + cy * cy + cz * cz);
      const det = ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
      const den = la * lb * lc + (ax * bx + ay * by + az * bz) * lc + (bx * cx + by * cy + bz * cz) * la + (cx * ax + cy * ay + cz * az) * lb;
      half += Math.atan2(det, den);
      // Quick reject for the distance: the closest point is at least
      // min(|a|,|b|,|c|) - (longest edge) away; skip if surely farther than best.
      const near = Math.min(la, lb, lc);
      const lower = near - faceRadius[f];
      if (lower > 0 && lower * lower > best) continue;
      // Closest point of the triangle to the origin (the query point).
      const ux = bx - ax, uy = by - ay, uz = bz - az;
      const vx = cx - ax, vy = cy - ay, vz = cz - az;
      const nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
      const nn = nx * nx + ny * ny + nz * nz;
      const h = (ax * nx + ay * ny + az * nz) / nn; // origin projects to q = h n
      const qx = h * nx, qy = h * ny, qz = h * nz;
      // barycentrics of q from sub-triangle areas (signed, along n)
      const w0 = ((by - qy) * (cz - qz) - (bz - qz) * (cy - qy)) * nx + ((bz - qz) * (cx - qx) - (bx - qx) * (cz - qz)) * ny + ((bx - qx) * (cy - qy) - (by - qy) * (cx - qx)) * nz;
      const w1 = ((cy - qy) * (az - qz) - (cz - qz) * (ay - qy)) * nx + ((cz - qz) * (ax - qx) - (cx - qx) * (az - qz)) * ny + ((cx - qx) * (ay - qy) - (cy - qy) * (ax - qx)) * nz;
      const w2 = nn - w0 - w1;
      let d2, t0, t1, t2;
      if (w0 >= 0 && w1 >= 0 && w2 >= 0) {
        d2 = h * h * nn;
        t0 = w0 / nn;
        t1 = w1 / nn;
        t2 = w2 / nn;
      } else {
        segDist2(ax, ay, az, bx, by, bz);
        d2 = seg[0];
        t0 = 1 - seg[1];
        t1 = seg[1];
        t2 = 0;
        segDist2(bx, by, bz, cx, cy, cz);
        if (seg[0] < d2) {
          d2 = seg[0];
          t0 = 0;
          t1 = 1 - seg[1];
          t2 = seg[1];
        }
        segDist2(cx, cy, cz, ax, ay, az);
        if (seg[0] < d2) {
          d2 = seg[0];
          t0 = seg[1];
          t1 = 0;
          t2 = 1 - seg[1];
        }
      }
      if (d2 < best) {
        best = d2;
        bestF = f;
        b0 = t0;
        b1 = t1;
        b2 = t2;
      }
    }
    winding[p] = half / (2 * Math.PI);
    dist[p] = Math.sqrt(best);
    face[p] = bestF;
    bary[3 * p] = b0;
    bary[3 * p + 1] = b1;
    bary[3 * p + 2] = b2;
  }
  return { winding, dist, face, bary };
}
// Longest edge of every face (any point of a face is within it of each corner).
function longestEdges(pos, tri) {
  const out = new Float64Array(tri.length / 3);
  for (let f = 0; f < tri.length / 3; f++) {
    let m = 0;
    for (let k = 0; k < 3; k++) {
      const a = 3 * tri[3 * f + k], b = 3 * tri[3 * f + ((k + 1) % 3)];
      m = Math.max(m, Math.hypot(pos[a] - pos[b], pos[a + 1] - pos[b + 1], pos[a + 2] - pos[b + 2]));
    }
    out[f] = m;
  }
  return out;
}
function containment(points, cagePos, cageTri) {
  return queryPoints(points, cagePos, cageTri, longestEdges(cagePos, cageTri));
}

// Self-intersection: does any edge pierce a face that shares none of its endpoints?
function selfIntersections(pos, tri, diam) {
  const eps = 1e-12 * diam * diam * diam;
  const edges = new Map();
  for (let f = 0; f < tri.length; f += 3) {
    for (let k = 0; k < 3; k++) {
      const a = tri[f + k], b = tri[f + ((k + 1) % 3)];
      edges.set(a < b ? `${a},${b}` : `${b},${a}`, [Math.min(a, b), Math.max(a, b)]);
    }
  }
  const P = (i) => [pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]];
  const orient = (a, b, c, d) => {
    const ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
    const vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
    const wx = d[0] - a[0], wy = d[1] - a[1], wz = d[2] - a[2];
    return ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx);
  };
  const hits = [];
  for (const [u, v] of edges.values()) {
    const p = P(u), q = P(v);
    for (let f = 0; f < tri.length; f += 3) {
      const i = tri[f], j = tri[f + 1], k = tri[f + 2];
      if (i === u || i === v || j === u || j === v || k === u || k === v) continue;
      const a = P(i), b = P(j), c = P(k);
      const s0 = orient(a, b, c, p), s1 = orient(a, b, c, q);
      if (!((s0 > eps && s1 < -eps) || (s0 < -eps && s1 > eps))) continue;
      const t0 = orient(p, q, a, b), t1 = orient(p, q, b, c), t2 = orient(p, q, c, a);
      if ((t0 > eps && t1 > eps && t2 > eps) || (t0 < -eps && t1 < -eps && t2 < -eps)) hits.push([u, v, f / 3]);
    }
  }
  return hits;
}

// ---------------------------------------------------------------------------
// Cage validity (topology + geometry). Returns a report; throws on failure.

function checkClosedSurface(label, pos, tri, { requireGenus } = {}) {
  const nV = pos.length / 3, nF = tri.length / 3;
  if (nF === 0) fail(`${label}: no faces`);
  const used = new Uint8Array(nV);
  const directed = new Map();
  for (let f = 0; f < nF; f++) {
    const t = [tri[3 * f], tri[3 * f + 1], tri[3 * f + 2]];
    for (const i of t) {
      if (!Number.isInteger(i) || i < 0 || i >= nV) fail(`${label}: face ${f + 1} has vertex index ${i + 1} out of range`);
      used[i] = 1;
    }
    if (t[0] === t[1] || t[1] === t[2] || t[2] === t[0]) fail(`${label}: face ${f + 1} repeats a vertex`);
    for (let k = 0; k < 3; k++) {
      const a = t[k], b = t[(k + 1) % 3];
      const key = a * nV + b;
      if (directed.has(key)) fail(`${label}: directed edge ${a + 1}->${b + 1} used by two faces (non-manifold or inconsistently oriented)`);
      directed.set(key, f);
    }
  }
  for (const key of directed.keys()) {
    const a = Math.floor(key / nV), b = key % nV;
    if (!directed.has(b * nV + a)) fail(`${label}: edge ${a + 1}-${b + 1} is a boundary edge or its neighbour is flipped`);
  }
  const unused = [];
  for (let i = 0; i < nV; i++) if (!used[i]) unused.push(i + 1);
  if (unused.length) fail(`${label}: ${unused.length} unused vertices (first ${unused.slice(0, 5).join(', ')})`);
  // Vertex-manifold: the faces around each vertex form one fan.
  const nextAround = new Map();
  for (let f = 0; f < nF; f++) {
    for (let k = 0; k < 3; k++) {
      const v = tri[3 * f + k], a = tri[3 * f + ((k + 1) % 3)], b = tri[3 * f + ((k + 2) % 3)];
      nextAround.set(v * nV + a, b);
    }
  }
  const degree = new Int32Array(nV);
  const firstNeighbour = new Int32Array(nV).fill(-1);
  for (const key of nextAround.keys()) {
    const v = Math.floor(key / nV);
    degree[v]++;
    if (firstNeighbour[v] < 0) firstNeighbour[v] = key % nV;
  }
  for (let v = 0; v < nV; v++) {
    let a = firstNeighbour[v], steps = 0;
    do {
      a = nextAround.get(v * nV + a);
      steps++;
    } while (a !== firstNeighbour[v] && steps <= degree[v]);
    if (steps !== degree[v]) fail(`${label}: vertex ${v + 1} is not manifold (its faces form more than one fan)`);
  }
  // Geometry.
  const bb = bounds(pos);
  const diag = Math.hypot(bb.hi[0] - bb.lo[0], bb.hi[1] - bb.lo[1], bb.hi[2] - bb.lo[2]);
  const fn = [0, 0, 0];
  let minArea = Infinity;
  for (let f = 0; f < nF; f++) {
    faceNormal(pos, tri, f, fn);
    minArea = Math.min(minArea, Math.hypot(fn[0], fn[1], fn[2]) / 2);
  }
  if (!(minArea > 1e-10 * diag * diag)) fail(`${label}: degenerate (zero-area) face, min area ${minArea}`);
  const volume = signedVolume(pos, tri);
  if (!(volume > 0)) fail(`${label}: signed volume ${volume} is not positive (faces must be counter-clockwise seen from outside)`);
  const edges = directed.size / 2;
  const euler = nV - edges + nF;
  // components (for the genus)
  const parent = Int32Array.from({ length: nV }, (_, i) => i);
  const find = (x) => {
    while (parent[x] !== x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (let f = 0; f < nF; f++) {
    const a = find(tri[3 * f]);
    parent[find(tri[3 * f + 1])] = a;
    parent[find(tri[3 * f + 2])] = a;
  }
  let components = 0;
  for (let i = 0; i < nV; i++) if (find(i) === i) components++;
  const genus = (2 * components - euler) / 2;
  if (requireGenus !== undefined && (components !== 1 || genus !== requireGenus)) {
    fail(`${label}: expected one component of genus ${requireGenus}, got ${components} component(s), genus ${genus}`);
  }
  return { vertices: nV, faces: nF, edges, euler, components, genus, volume, minArea, diag };
}

function checkCage(label, pos, tri, opts) {
  const topo = checkClosedSurface(label, pos, tri, opts);
  const nV = pos.length / 3;
  const diam = diameter(pos);
  // duplicate vertices (exact or nearly): closest pair
  let minSep = Infinity;
  for (let i = 0; i < nV; i++) {
    for (let j = i + 1; j < nV; j++) {
      minSep = Math.min(minSep, Math.hypot(pos[3 * i] - pos[3 * j], pos[3 * i + 1] - pos[3 * j + 1], pos[3 * i + 2] - pos[3 * j + 2]));
    }
  }
  if (!(minSep > 1e-6 * diam)) fail(`${label}: duplicate vertices (closest pair ${minSep} apart)`);
  const hits = selfIntersections(pos, tri, diam);
  if (hits.length) fail(`${label}: self-intersecting, edge ${hits[0][0] + 1}-${hits[0][1] + 1} crosses face ${hits[0][2] + 1} (${hits.length} crossings)`);
  return { ...topo, diam, minSep };
}

function checkInside(label, meshPos, cagePos, cageTri, diam) {
  const q = containment(meshPos, cagePos, cageTri);
  const limit = MIN_DIST_FACTOR * diam;
  let minW = Infinity, maxW = -Infinity, minD = Infinity, outside = 0, close = 0, worst = -1, worstW = -1;
  for (let i = 0; i < q.dist.length; i++) {
    const w = q.winding[i], d = q.dist[i];
    if (w < minW) {
      minW = w;
      worstW = i;
    }
    if (w > maxW) maxW = w;
    if (d < minD) {
      minD = d;
      worst = i;
    }
    if (!(w > 0.5)) outside++;
    else if (!(d > limit)) close++;
  }
  if (outside || close) {
    const at = (i) => `vertex ${i + 1} (${[meshPos[3 * i], meshPos[3 * i + 1], meshPos[3 * i + 2]].map((x) => x.toFixed(4)).join(', ')})`;
    fail(`${label}: ${outside} mesh vertices outside the cage and ${close} inside but closer than ${limit.toExponential(3)} to it ` +
      `(min winding ${minW.toFixed(6)} at ${at(worstW)}; min distance ${minD.toExponential(3)} at ${at(worst)})`);
  }
  return { minWinding: minW, maxWinding: maxW, minDist: minD, limit };
}

// ---------------------------------------------------------------------------
// Cage fitting: start from a coarse surface offset outwards, then push cage
// vertices out (along their normals) wherever a mesh vertex is closer than
// `clearance` or outside, until every mesh vertex has that clearance.

function offsetAlongNormals(pos, tri, amount) {
  const n = vertexNormals(pos, tri);
  const out = new Float64Array(pos.length);
  for (let i = 0; i < pos.length; i++) out[i] = pos[i] + amount * n[i];
  return out;
}

function fitCage(label, meshPos, cage, clearance, maxIter = 200) {
  let pos = Float64Array.from(cage.pos);
  const nV = pos.length / 3;
  for (let iter = 0; iter < maxIter; iter++) {
    const q = containment(meshPos, pos, cage.tri);
    const push = new Float64Array(nV);
    let violators = 0;
    for (let p = 0; p < q.dist.length; p++) {
      const signed = q.winding[p] > 0.5 ? q.dist[p] : -q.dist[p];
      if (signed >= clearance) continue;
      violators++;
      const need = (clearance - signed) * 1.05 + 1e-4 * clearance;
      const f = q.face[p];
      for (let k = 0; k < 3; k++) {
        const v = cage.tri[3 * f + k];
        const w = 0.25 + 0.75 * Math.min(1, 3 * q.bary[3 * p + k]);
        push[v] = Math.max(push[v], need * w);
      }
    }
    if (violators === 0) return { pos, iterations: iter };
    const n = vertexNormals(pos, cage.tri);
    for (let v = 0; v < nV; v++) {
      for (let k = 0; k < 3; k++) pos[3 * v + k] += push[v] * n[3 * v + k];
    }
  }
  fail(`${label}: cage fitting did not converge`);
}

// ---------------------------------------------------------------------------
// Poses (functions of the rest cage's vertex positions).

// Bends the shape along axis `along` so that it curls towards +`toward`; the
// whole extent along `along` turns by `angleDeg` (length of the mid-surface kept).
function poseBend(pos, { along, toward, angleDeg }) {
  const bb = bounds(pos);
  const mid = (bb.lo[along] + bb.hi[along]) / 2, len = bb.hi[along] - bb.lo[along];
  const h0 = (bb.lo[toward] + bb.hi[toward]) / 2;
  const R = len / (angleDeg * DEG);
  return mapPositions(pos, (p) => {
    const q = [p[0], p[1], p[2]];
    const u = p[along] - mid, h = p[toward] - h0, phi = u / R;
    q[along] = mid + (R - h) * Math.sin(phi);
    q[toward] = h0 + R - (R - h) * Math.cos(phi);
    return q;
  });
}

// Rotates cross-sections about `axis` (through the bounding-box centre) by an
// angle growing linearly along the axis; total twist end to end `angleDeg`.
function poseTwist(pos, { axis, angleDeg }) {
  const bb = bounds(pos);
  const mid = (bb.lo[axis] + bb.hi[axis]) / 2, len = bb.hi[axis] - bb.lo[axis];
  const b = (axis + 1) % 3, c = (axis + 2) % 3;
  const cb = (bb.lo[b] + bb.hi[b]) / 2, cc = (bb.lo[c] + bb.hi[c]) / 2;
  return mapPositions(pos, (p) => {
    const t = (p[axis] - mid) / len, a = t * angleDeg * DEG;
    const x = p[b] - cb, y = p[c] - cc;
    const q = [p[0], p[1], p[2]];
    q[b] = cb + x * Math.cos(a) - y * Math.sin(a);
    q[c] = cc + x * Math.sin(a) + y * Math.cos(a);
    return q;
  });
}

// Pushes the cage vertices near `center` outwards along their normals, by
// `amount` x (1 - (d/radius)^2)^2.
function poseBulge(pos, tri, { center, radius, amount }) {
  const n = vertexNormals(pos, tri);
  return mapPositions(pos, (p, i) => {
    const d = Math.hypot(p[0] - center[0], p[1] - center[1], p[2] - center[2]);
    if (d >= radius) return p;
    const s = 1 - (d / radius) ** 2, w = amount * s * s;
    return [p[0] + w * n[3 * i], p[1] + w * n[3 * i + 1], p[2] + w * n[3 * i + 2]];
  });
}

// ---------------------------------------------------------------------------
// The models.

// 1. bar: a rounded box 3.9 x 1 x 1 (box with half sizes h grown by radius r),
// cage: a 2 x 2 x 8 subdivided box with a margin of 0.08.
function makeBar() {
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
const STAR = { rIn: 0.36, rOut: 1.0, power: 2.2, curl: 0.06 };
function starOutline(theta) {
  const s = (1 + Math.cos(5 * theta)) / 2;
  return STAR.rIn + (STAR.rOut - STAR.rIn) * Math.pow(s, STAR.power);
}
// Half thickness above the mid-plane; flat (zero slope) at the centre, so the
// top of the disc is smooth, tapering towards the arm tips.
function starThickTop(r) {
  const t = Math.max(0, 1 - r * r);
  return 0.045 + 0.17 * Math.pow(t, 1.5);
}
function starThickBottom(r) {
  return 0.6 * starThickTop(r);
}
// Azimuth warp: theta(alpha) makes equal steps of alpha equal steps of outline
// arc length, so the arms get as many samples as their outline is long.
// Built on half an arm (tip at 0, valley at 36°) and extended by symmetry.
const STAR_WARP = (() => {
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
function starWarp(alpha) {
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
function starPoint(x, y, z) {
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
function makeStar() {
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
function makeTorus() {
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
function makeBlob() {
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

const MODEL_BUILDERS = [makeBar, makeStar, makeTorus, makeBlob];

// ---------------------------------------------------------------------------
// OBJ input/output.

function objText(header, pos, tri) {
  const lines = header.map((h) => `# ${h}`);
  for (let i = 0; i < pos.length; i += 3) lines.push(`v ${fmt(pos[i])} ${fmt(pos[i + 1])} ${fmt(pos[i + 2])}`);
  for (let f = 0; f < tri.length; f += 3) lines.push(`f ${tri[f] + 1} ${tri[f + 1] + 1} ${tri[f + 2] + 1}`);
  return lines.join('\n') + '\n';
}

function parseObj(file) {
  const text = readFileSync(file, 'utf8');
  const pos = [], tri = [];
  let minSig = Infinity;
  text.split('\n').forEach((line, ln) => {
    const s = line.trim();
    if (s === '' || s.startsWith('#')) return;
    const parts = s.split(/\s+/);
    if (parts[0] === 'v') {
      if (parts.length !== 4) fail(`${file}:${ln + 1}: a vertex needs 3 coordinates`);
      for (const t of parts.slice(1)) {
        const x = Number(t);
        if (!Number.isFinite(x)) fail(`${file}:${ln + 1}: bad number ${t}`);
        if (x !== 0) minSig = Math.min(minSig, significantDigits(t));
        pos.push(x);
      }
    } else if (parts[0] === 'f') {
      if (parts.length !== 4) fail(`${file}:${ln + 1}: only triangles are allowed`);
      for (const t of parts.slice(1)) {
        const i = Number(t.split('/')[0]);
        if (!Number.isInteger(i) || i < 1) fail(`${file}:${ln + 1}: bad vertex index ${t}`);
        tri.push(i - 1);
      }
    } else {
      fail(`${file}:${ln + 1}: unexpected line '${s.slice(0, 20)}'`);
    }
  });
  for (const i of tri) if (i >= pos.length / 3) fail(`${file}: face index ${i + 1} beyond the ${pos.length / 3} vertices`);
  return { pos: Float64Array.from(pos), tri: Int32Array.from(tri), minSig };
}

// ---------------------------------------------------------------------------
// Verification of one model (in memory or read back).

function verifyModel(m) {
  const cage = checkCage(`${m.name}.cage`, m.cage.pos, m.cage.tri, { requireGenus: m.genus });
  const meshTopo = checkClosedSurface(`${m.name} mesh`, m.mesh.pos, m.mesh.tri, { requireGenus: m.genus });
  const inside = checkInside(`${m.name}`, m.mesh.pos, m.cage.pos, m.cage.tri, cage.diam);
  const poses = {};
  for (const [pname, ppos] of Object.entries(m.posePos)) {
    const label = `${m.name}.pose-${pname}`;
    if (ppos.length !== m.cage.pos.length) fail(`${label}: ${ppos.length / 3} vertices, the cage has ${m.cage.pos.length / 3}`);
    const info = checkCage(label, ppos, m.cage.tri, { requireGenus: m.genus });
    let maxMove = 0;
    for (let i = 0; i < ppos.length; i += 3) {
      maxMove = Math.max(maxMove, Math.hypot(ppos[i] - m.cage.pos[i], ppos[i + 1] - m.cage.pos[i + 1], ppos[i + 2] - m.cage.pos[i + 2]));
    }
    if (!(maxMove > 1e-3 * cage.diam)) fail(`${label}: does not move the cage`);
    poses[pname] = { maxMove, volumeRatio: info.volume / cage.volume };
  }
  return { cage, meshTopo, inside, poses };
}

// Nearest mesh vertex of each cage vertex (a tightness measure for the summary).
function cageOffsets(cagePos, meshPos) {
  let max = 0, sum = 0;
  const n = cagePos.length / 3;
  for (let c = 0; c < cagePos.length; c += 3) {
    let best = Infinity;
    for (let i = 0; i < meshPos.length; i += 3) {
      const dx = cagePos[c] - meshPos[i], dy = cagePos[c + 1] - meshPos[i + 1], dz = cagePos[c + 2] - meshPos[i + 2];
      const d = dx * dx + dy * dy + dz * dz;
      if (d < best) best = d;
    }
    best = Math.sqrt(best);
    max = Math.max(max, best);
    sum += best;
  }
  return { mean: sum / n, max };
}

function printSummary(rows) {
  const head = ['model', 'mesh V', 'mesh F', 'cage V', 'cage F', 'genus', 'min winding', 'min dist', 'limit', 'cage offset mean/max', 'poses (max move)'];
  const table = [head, ...rows];
  const widths = head.map((_, c) => Math.max(...table.map((r) => String(r[c]).length)));
  for (const r of table) console.log(r.map((x, c) => String(x).padEnd(widths[c])).join('  '));
}

function summaryRow(m, v) {
  const off = cageOffsets(m.cage.pos, m.mesh.pos);
  return [
    m.name,
    m.mesh.pos.length / 3,
    m.mesh.tri.length / 3,
    m.cage.pos.length / 3,
    m.cage.tri.length / 3,
    v.cage.genus,
    v.inside.minWinding.toFixed(9),
    v.inside.minDist.toFixed(4),
    v.inside.limit.toFixed(4),
    `${off.mean.toFixed(3)}/${off.max.toFixed(3)}`,
    Object.entries(v.poses).map(([k, p]) => `${k} ${p.maxMove.toFixed(2)}`).join(', '),
  ];
}

// ---------------------------------------------------------------------------
// Documentation files.

function modelsMarkdown(models) {
  const L = [];
  L.push('# Sample models');
  L.push('');
  L.push(`Generated by \`node ${GENERATOR}\`; do not edit by hand (re-run the script instead; \`--check\` re-verifies the files).`);
  L.push('All files are the project\'s own work, licensed under the MIT licence, like the rest of the project.');
  L.push('');
  L.push('Conventions: Wavefront OBJ with `v x y z` lines (9 significant digits) and 1-based triangle faces `f a b c`;');
  L.push('+y is up; faces are counter-clockwise seen from outside. `NAME.obj` is the mesh, `NAME.cage.obj` the rest');
  L.push('cage (closed, edge-manifold, consistently oriented, positive volume, no duplicate/unused vertices, no degenerate');
  L.push('or self-intersecting faces), `NAME.pose-POSE.obj` a deformed cage with the same vertices (same count and order)');
  L.push('and the same faces as the rest cage. Every mesh vertex is strictly inside its rest cage: generalized winding');
  L.push(`number > 0.5 and distance to the cage > ${MIN_DIST_FACTOR} x cage diameter (the minimum found is listed below).`);
  L.push('`index.json` lists the same in machine-readable form.');
  L.push('');
  L.push('| model | mesh vertices | mesh faces | cage vertices | cage faces | poses |');
  L.push('| --- | ---: | ---: | ---: | ---: | --- |');
  for (const m of models) {
    L.push(`| \`${m.name}\` | ${m.mesh.pos.length / 3} | ${m.mesh.tri.length / 3} | ${m.cage.pos.length / 3} | ${m.cage.tri.length / 3} | ${Object.keys(m.poseInfo).join(', ')} |`);
  }
  for (const m of models) {
    L.push('');
    L.push(`## \`${m.name}\` — ${m.title}`);
    L.push('');
    L.push(m.description);
    L.push('');
    L.push(`- Origin: made procedurally by ${GENERATOR}.`);
    L.push(`- Licence: ${LICENCE} (the project's own).`);
    L.push(`- Mesh \`${m.name}.obj\`: ${m.mesh.pos.length / 3} vertices, ${m.mesh.tri.length / 3} faces (closed, genus ${m.genus}).`);
    L.push(`- Cage \`${m.name}.cage.obj\`: ${m.cage.pos.length / 3} vertices, ${m.cage.tri.length / 3} faces (genus ${m.genus}); ` +
      `closest mesh vertex ${m.verify.inside.minDist.toFixed(4)} from the cage (cage diameter ${m.verify.cage.diam.toFixed(3)}).`);
    L.push('- Poses:');
    for (const [p, info] of Object.entries(m.poseInfo)) L.push(`  - \`${p}\` (\`${m.name}.pose-${p}.obj\`): ${info.desc}.`);
  }
  L.push('');
  return L.join('\n');
}

function indexEntry(m) {
  return {
    name: m.name,
    mesh: `${m.name}.obj`,
    cage: `${m.name}.cage.obj`,
    poses: Object.fromEntries(Object.keys(m.poseInfo).map((p) => [p, `${m.name}.pose-${p}.obj`])),
    meshVertices: m.mesh.pos.length / 3,
    meshFaces: m.mesh.tri.length / 3,
    cageVertices: m.cage.pos.length / 3,
    cageFaces: m.cage.tri.length / 3,
  };
}

// ---------------------------------------------------------------------------
// Build mode.

function build() {
  const t0 = performance.now();
  const models = [];
  for (const make of MODEL_BUILDERS) {
    const m = make();
    m.mesh.pos = quantize(m.mesh.pos);
    if (m.fit) {
      const fitted = fitCage(m.name, m.mesh.pos, m.cage, m.fit.clearance);
      m.cage.pos = fitted.pos;
      m.fit.iterations = fitted.iterations;
    }
    m.cage.pos = quantize(m.cage.pos);
    m.posePos = {};
    m.poseInfo = {};
    for (const p of POSE_NAMES) {
      m.posePos[p] = quantize(m.poses[p].fn(m.cage.pos, m.cage.tri));
      m.poseInfo[p] = { desc: m.poses[p].desc };
    }
    m.verify = verifyModel(m);
    models.push(m);
    console.log(`built ${m.name}${m.fit ? ` (cage fitted in ${m.fit.iterations} iterations)` : ''}`);
  }

  mkdirSync(OUT_DIR, { recursive: true });
  const written = new Set();
  const put = (name, text) => {
    writeFileSync(path.join(OUT_DIR, name), text);
    written.add(name);
  };
  for (const m of models) {
    const common = `made procedurally by ${GENERATOR}; licence ${LICENCE}`;
    put(`${m.name}.obj`, objText([`${m.name}: mesh, ${m.mesh.pos.length / 3} vertices, ${m.mesh.tri.length / 3} triangles`, common], m.mesh.pos, m.mesh.tri));
    put(`${m.name}.cage.obj`, objText([`${m.name}: rest cage, ${m.cage.pos.length / 3} vertices, ${m.cage.tri.length / 3} triangles`, common], m.cage.pos, m.cage.tri));
    for (const p of POSE_NAMES) {
      const ascii = m.poseInfo[p].desc.replace(/°/g, ' deg');
      put(`${m.name}.pose-${p}.obj`, objText([`${m.name}: cage pose '${p}': ${ascii}`, 'same vertex order and faces as the rest cage', common], m.posePos[p], m.cage.tri));
    }
  }
  put('MODELS.md', modelsMarkdown(models));
  put('index.json', JSON.stringify(models.map(indexEntry), null, 2) + '\n');
  // Remove stale generated files (old models) so the folder matches index.json.
  for (const f of readdirSync(OUT_DIR)) {
    if (!written.has(f) && /\.obj$/.test(f)) unlinkSync(path.join(OUT_DIR, f));
  }
  console.log(`wrote ${written.size} files to ${path.relative(process.cwd(), OUT_DIR) || OUT_DIR} in ${((performance.now() - t0) / 1000).toFixed(1)} s`);
  console.log('');
  printSummary(models.map((m) => summaryRow(m, m.verify)));
  console.log('');
}

// ---------------------------------------------------------------------------
// Check mode: everything from the files.

function check() {
  const indexFile = path.join(OUT_DIR, 'index.json');
  if (!existsSync(indexFile)) fail(`${indexFile} is missing (run without --check first)`);
  const index = JSON.parse(readFileSync(indexFile, 'utf8'));
  if (!Array.isArray(index) || index.length < 3) fail('index.json must list at least three models');
  const md = readFileSync(path.join(OUT_DIR, 'MODELS.md'), 'utf8');
  const rows = [];
  const referenced = new Set(['index.json', 'MODELS.md']);
  let bigMesh = 0;
  for (const e of index) {
    for (const k of ['name', 'mesh', 'cage', 'poses', 'meshVertices', 'meshFaces', 'cageVertices', 'cageFaces']) {
      if (!(k in e)) fail(`index.json: entry ${JSON.stringify(e.name)} lacks '${k}'`);
    }
    if (e.mesh !== `${e.name}.obj` || e.cage !== `${e.name}.cage.obj`) fail(`index.json: ${e.name}: unexpected file names`);
    for (const p of POSE_NAMES) if (!e.poses[p]) fail(`index.json: ${e.name} lacks pose '${p}'`);
    const mesh = parseObj(path.join(OUT_DIR, e.mesh));
    const cage = parseObj(path.join(OUT_DIR, e.cage));
    const posePos = {}, poseTri = {};
    for (const [p, file] of Object.entries(e.poses)) {
      if (file !== `${e.name}.pose-${p}.obj`) fail(`index.json: ${e.name}: pose file ${file} is misnamed`);
      const po = parseObj(path.join(OUT_DIR, file));
      if (po.minSig < SIG_DIGITS) fail(`${file}: coordinates with only ${po.minSig} significant digits`);
      posePos[p] = po.pos;
      poseTri[p] = po.tri;
      referenced.add(file);
    }
    for (const [f, o] of [[e.mesh, mesh], [e.cage, cage]]) {
      if (o.minSig < SIG_DIGITS) fail(`${f}: coordinates with only ${o.minSig} significant digits`);
      referenced.add(f);
    }
    const counts = { meshVertices: mesh.pos.length / 3, meshFaces: mesh.tri.length / 3, cageVertices: cage.pos.length / 3, cageFaces: cage.tri.length / 3 };
    for (const [k, v] of Object.entries(counts)) if (e[k] !== v) fail(`index.json: ${e.name}.${k} = ${e[k]}, the files have ${v}`);
    bigMesh = Math.max(bigMesh, counts.meshVertices);
    const genus = (2 - (counts.cageVertices - (3 * counts.cageFaces) / 2 + counts.cageFaces)) / 2; // genus from Euler (one component checked below)
    const m = { name: e.name, mesh: { pos: mesh.pos, tri: mesh.tri }, cage: { pos: cage.pos, tri: cage.tri }, posePos, genus };
    const v = verifyModel(m); // the rest cage first, then the mesh, then each pose with the cage's faces
    for (const [p, t] of Object.entries(poseTri)) {
      if (t.length !== cage.tri.length || t.some((x, i) => x !== cage.tri[i])) fail(`${e.poses[p]}: faces differ from the rest cage`);
    }
    if (!md.includes(`\`${e.name}\``) || !md.includes(`${counts.meshVertices} vertices, ${counts.meshFaces} faces`) || !md.includes(`${counts.cageVertices} vertices, ${counts.cageFaces} faces`)) {
      fail(`MODELS.md does not describe ${e.name} with its current counts`);
    }
    for (const p of Object.keys(e.poses)) if (!md.includes(`\`${p}\` (\`${e.name}.pose-${p}.obj\`)`)) fail(`MODELS.md does not list pose ${p} of ${e.name}`);
    rows.push(summaryRow(m, v));
  }
  if (bigMesh < 20000) fail('no model has a mesh of at least 20 000 vertices');
  let total = 0;
  const stray = [];
  for (const f of readdirSync(OUT_DIR)) {
    total += statSync(path.join(OUT_DIR, f)).size;
    if (!referenced.has(f)) stray.push(f);
  }
  if (stray.length) fail(`files not listed in index.json: ${stray.join(', ')}`);
  if (total > MAX_FOLDER_BYTES) fail(`folder is ${total} bytes, more than ${MAX_FOLDER_BYTES}`);
  printSummary(rows);
  console.log('');
  console.log(`check passed: ${index.length} models, ${referenced.size} files, ${(total / 1048576).toFixed(2)} MiB in ${path.relative(process.cwd(), OUT_DIR) || OUT_DIR}`);
}

// ---------------------------------------------------------------------------

try {
  if (process.argv.includes('--check')) {
    check();
  } else {
    build();
    console.log('re-reading the written files (--check):');
    check();
  }
} catch (err) {
  if (err instanceof CheckError) {
    console.error(`\nFAILED: ${err.message}`);
    process.exit(1);
  }
  throw err;
}
