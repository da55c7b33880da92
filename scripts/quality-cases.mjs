// The cases of the quality benchmark (scripts/bench-quality.mjs) with a known ideal map:
// cage geometry, interior sample lattices and the ideal maps in closed form
// (tests/bench-quality.test.ts checks the maps against their defining properties).

/** The 2D bar: length 4, height 1 along x, centred on y = 0, x ∈ [0, 4]. */
export const BAR2 = { length: 4, height: 1, segmentsX: 16, segmentsY: 4 };

/** Boundary polygon of the 2D bar, counter-clockwise, `segmentsX × segmentsY` segments a side. */
export function barPolygon(b = BAR2) {
  const { length: l, height: h, segmentsX: nx, segmentsY: ny } = b;
  const p = [];
  for (let i = 0; i < nx; i++) p.push([(l * i) / nx, -h / 2]);
  for (let j = 0; j < ny; j++) p.push([l, -h / 2 + (h * j) / ny]);
  for (let i = 0; i < nx; i++) p.push([l - (l * i) / nx, h / 2]);
  for (let j = 0; j < ny; j++) p.push([0, h / 2 - (h * j) / ny]);
  return p;
}

/**
 * The bar bent by `angle` along a circular arc: the centre line (y = 0) goes to the arc of
 * radius ρ = L/angle about (0, ρ), arc length preserved, cross-sections stay straight and
 * normal to it: (x, y) ↦ ((ρ − y) sin(x/ρ), ρ − (ρ − y) cos(x/ρ)).
 */
export function arcBend(angle, b = BAR2) {
  const rho = b.length / angle;
  return ([x, y]) => [(rho - y) * Math.sin(x / rho), rho - (rho - y) * Math.cos(x / rho)];
}

/**
 * The 2D twist: each cross-section x = const turns by θ(x) = angle·x/L about its midpoint
 * (x, 0): (x, y) ↦ (x − y sin θ, y cos θ).
 */
export function twist2(angle, b = BAR2) {
  return ([x, y]) => {
    const t = (angle * x) / b.length;
    return [x - y * Math.sin(t), y * Math.cos(t)];
  };
}

/** The 3D bar: 4 × 1 × 1 along x, centred on the x axis, x ∈ [0, 4]; cage cells 8 × 2 × 2. */
export const BAR3 = { length: 4, size: 1, cells: [8, 2, 2] };

/**
 * The 3D twist about the x axis: the cross-section at x turns by θ(x) = angle·x/L:
 * (x, y, z) ↦ (x, y cos θ − z sin θ, y sin θ + z cos θ).
 */
export function twist3(angle, b = BAR3) {
  return ([x, y, z]) => {
    const t = (angle * x) / b.length;
    const c = Math.cos(t);
    const s = Math.sin(t);
    return [x, c * y - s * z, s * y + c * z];
  };
}

/** A box surface subdivided into `cells` quads a side, each split into two triangles (outward). */
export function boxCage(b = BAR3) {
  const [nx, ny, nz] = b.cells;
  const lo = [0, -b.size / 2, -b.size / 2];
  const ext = [b.length, b.size, b.size];
  const n = [nx, ny, nz];
  const verts = [];
  const index = new Map();
  const vertex = (i, j, k) => {
    const key = `${i},${j},${k}`;
    if (!index.has(key)) {
      index.set(key, verts.length);
      verts.push([lo[0] + (ext[0] * i) / nx, lo[1] + (ext[1] * j) / ny, lo[2] + (ext[2] * k) / nz]);
    }
    return index.get(key);
  };
  const faces = [];
  // For each axis a and side s, the grid of the other two axes (u, v) with u × v = ±a.
  for (let a = 0; a < 3; a++) {
    const u = (a + 1) % 3;
    const v = (a + 2) % 3;
    for (const side of [0, 1]) {
      for (let p = 0; p < n[u]; p++) {
        for (let q = 0; q < n[v]; q++) {
          const at = (du, dv) => {
            const g = [0, 0, 0];
            g[a] = side * n[a];
            g[u] = p + du;
            g[v] = q + dv;
            return vertex(g[0], g[1], g[2]);
          };
          const [c00, c10, c11, c01] = [at(0, 0), at(1, 0), at(1, 1), at(0, 1)];
          // e_u × e_v = e_a: counter-clockwise seen from +a on the far side.
          if (side === 1) faces.push([c00, c10, c11], [c00, c11, c01]);
          else faces.push([c00, c11, c10], [c00, c01, c11]);
        }
      }
    }
  }
  return { verts, faces };
}

/** Cell centres of an `nx × ny` lattice over the 2D bar (the interior sample points). */
export function lattice2(nx, ny, b = BAR2) {
  const pts = [];
  for (let i = 0; i < nx; i++) for (let j = 0; j < ny; j++) pts.push([(b.length * (i + 0.5)) / nx, -b.height / 2 + (b.height * (j + 0.5)) / ny]);
  return { pts, nx, ny };
}

/** Cell centres of an `nx × ny × nz` lattice over the 3D bar. */
export function lattice3(nx, ny, nz, b = BAR3) {
  const pts = [];
  for (let i = 0; i < nx; i++) {
    for (let j = 0; j < ny; j++) {
      for (let k = 0; k < nz; k++) pts.push([(b.length * (i + 0.5)) / nx, -b.size / 2 + (b.size * (j + 0.5)) / ny, -b.size / 2 + (b.size * (k + 0.5)) / nz]);
    }
  }
  return { pts, nx, ny, nz };
}

/** Area covered by a deformed `nx × ny` lattice (points flat, index i·ny + j): the sum of its quads' signed areas. */
export function latticeArea(p, nx, ny) {
  const at = (i, j) => [p[2 * (i * ny + j)], p[2 * (i * ny + j) + 1]];
  let a = 0;
  for (let i = 0; i + 1 < nx; i++) {
    for (let j = 0; j + 1 < ny; j++) {
      const q = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
      for (let k = 0; k < 4; k++) a += 0.5 * (q[k][0] * q[(k + 1) % 4][1] - q[(k + 1) % 4][0] * q[k][1]);
    }
  }
  return a;
}

/** Volume enclosed by a closed triangle mesh (positions flat, faces flat). */
export function meshVolume(p, faces) {
  let v = 0;
  for (let f = 0; f < faces.length; f += 3) {
    const [a, b, c] = [faces[f], faces[f + 1], faces[f + 2]].map((i) => [p[3 * i], p[3 * i + 1], p[3 * i + 2]]);
    v += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6;
  }
  return v;
}

/** Volume covered by a deformed `nx × ny × nz` lattice: each cell's boundary (12 triangles) summed. */
export function latticeVolume(p, nx, ny, nz) {
  const id = (i, j, k) => (i * ny + j) * nz + k;
  const faces = [];
  // One closed surface per cell, in the cell's corner numbering.
  const cellFaces = [[0, 1, 2], [1, 3, 2], [4, 6, 5], [5, 6, 7], [0, 4, 1], [1, 4, 5], [2, 3, 6], [3, 7, 6], [0, 2, 4], [2, 6, 4], [1, 5, 3], [3, 5, 7]];
  for (let i = 0; i + 1 < nx; i++) {
    for (let j = 0; j + 1 < ny; j++) {
      for (let k = 0; k + 1 < nz; k++) {
        // Corner c = 4·di + 2·dj + dk.
        const corner = [];
        for (let c = 0; c < 8; c++) corner.push(id(i + (c >> 2), j + ((c >> 1) & 1), k + (c & 1)));
        for (const f of cellFaces) faces.push(corner[f[0]], corner[f[1]], corner[f[2]]);
      }
    }
  }
  return meshVolume(p, faces);
}
