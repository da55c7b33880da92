// Geometry of the model generator: triangle mesh helpers, the surface generators, the distance
// from points to a cage (for fitting), cage fitting and the cage poses. A mesh is
// { pos: Float64Array(3n), tri: Int32Array(3m) }, 0-based.
import { DEG, fail } from './util.mjs';
import { insideCage } from './lib.mjs';

// ---------------------------------------------------------------------------
// Mesh helpers. A mesh is { pos: Float64Array(3n), tri: Int32Array(3m) },
// 0-based internally, 1-based in the OBJ files.

export function meshFromLists(points, faces) {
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

export function mapPositions(pos, fn) {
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
export const zUpToYUp = (p) => [p[0], p[2], -p[1]];

export function signedVolume(pos, tri) {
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

export function flipFaces(tri) {
  const t = Int32Array.from(tri);
  for (let f = 0; f < t.length; f += 3) {
    const s = t[f + 1];
    t[f + 1] = t[f + 2];
    t[f + 2] = s;
  }
  return t;
}

export function faceNormal(pos, tri, f, out) {
  const a = 3 * tri[3 * f], b = 3 * tri[3 * f + 1], c = 3 * tri[3 * f + 2];
  const ux = pos[b] - pos[a], uy = pos[b + 1] - pos[a + 1], uz = pos[b + 2] - pos[a + 2];
  const vx = pos[c] - pos[a], vy = pos[c + 1] - pos[a + 1], vz = pos[c + 2] - pos[a + 2];
  out[0] = uy * vz - uz * vy;
  out[1] = uz * vx - ux * vz;
  out[2] = ux * vy - uy * vx;
  return out; // length = 2 x area
}

// Area-weighted unit vertex normals.
export function vertexNormals(pos, tri) {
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

export function bounds(pos) {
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
export function diameter(pos) {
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
export function latticeBox(coords) {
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
export function geodesicSphere(freq) {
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
export function ringSurface(nu, nRings, top, bottom, point, diagonal = () => 0) {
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
export function torusGrid(nu, nv, point) {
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
export function orientedMesh({ points, faces }) {
  const m = meshFromLists(points, faces);
  if (signedVolume(m.pos, m.tri) < 0) m.tri = flipFaces(m.tri);
  return m;
}

// ---------------------------------------------------------------------------
// Geometry queries: point-triangle distance.

// For every query point: the distance to the surface, the closest face and the barycentric
// coordinates of the closest point (whether a point is inside is the library's `Cage.inside`).
export function queryPoints(points, cagePos, cageTri, faceRadius) {
  const nP = points.length / 3, nF = cageTri.length / 3;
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
    let best = Infinity, bestF = -1, b0 = 0, b1 = 0, b2 = 0;
    for (let f = 0; f < nF; f++) {
      const o = 3 * f;
      const ax = A[o] - px, ay = A[o + 1] - py, az = A[o + 2] - pz;
      const bx = B[o] - px, by = B[o + 1] - py, bz = B[o + 2] - pz;
      const cx = C[o] - px, cy = C[o + 1] - py, cz = C[o + 2] - pz;
      const la = Math.sqrt(ax * ax + ay * ay + az * az);
      const lb = Math.sqrt(bx * bx + by * by + bz * bz);
      const lc = Math.sqrt(cx * cx + cy * cy + cz * cz);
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
    dist[p] = Math.sqrt(best);
    face[p] = bestF;
    bary[3 * p] = b0;
    bary[3 * p + 1] = b1;
    bary[3 * p + 2] = b2;
  }
  return { dist, face, bary };
}
// Longest edge of every face (any point of a face is within it of each corner).
export function longestEdges(pos, tri) {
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
export function containment(points, cagePos, cageTri) {
  return queryPoints(points, cagePos, cageTri, longestEdges(cagePos, cageTri));
}

// ---------------------------------------------------------------------------
// Cage fitting: start from a coarse surface offset outwards, then push cage
// vertices out (along their normals) wherever a mesh vertex is closer than
// `clearance` or outside, until every mesh vertex has that clearance.

export function offsetAlongNormals(pos, tri, amount) {
  const n = vertexNormals(pos, tri);
  const out = new Float64Array(pos.length);
  for (let i = 0; i < pos.length; i++) out[i] = pos[i] + amount * n[i];
  return out;
}

export function fitCage(label, meshPos, cage, clearance, maxIter = 200) {
  let pos = Float64Array.from(cage.pos);
  const nV = pos.length / 3;
  for (let iter = 0; iter < maxIter; iter++) {
    const q = containment(meshPos, pos, cage.tri);
    const inside = insideCage(label, pos, cage.tri, meshPos);
    const push = new Float64Array(nV);
    let violators = 0;
    for (let p = 0; p < q.dist.length; p++) {
      const signed = inside[p] ? q.dist[p] : -q.dist[p];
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
export function poseBend(pos, { along, toward, angleDeg }) {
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
export function poseTwist(pos, { axis, angleDeg }) {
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
export function poseBulge(pos, tri, { center, radius, amount }) {
  const n = vertexNormals(pos, tri);
  return mapPositions(pos, (p, i) => {
    const d = Math.hypot(p[0] - center[0], p[1] - center[1], p[2] - center[2]);
    if (d >= radius) return p;
    const s = 1 - (d / radius) ** 2, w = amount * s * s;
    return [p[0] + w * n[3 * i], p[1] + w * n[3 * i + 1], p[2] + w * n[3 * i + 2]];
  });
}
