// What no choice of point rotations can do on a 2D quality case (docs/math.md#point-rotations):
// the defining per-point formula of the point mode, evaluated from the stored rows with a
// rotation field and face magnitudes of our choice, and the magnitudes that bring the points
// closest to the ideal map (least squares). scripts/bench-quality.mjs prints what it finds
// beside the targets; tests/bench-quality.test.ts checks the formula against the engine.

/**
 * The point formula of a 2D cage, `x̃ = P [Σ_i T_i Pᵀ (ṽ_i − c) + Σ_k m_k K_k n⁰_k] + c`, for the
 * stored Somigliana rows `rows` (one Float64Array per point, logical order), the rest polygon
 * `cage` and the deformed one `deformed` (flat), and Poisson ratio `nu`. Returns
 * `{ base(angles), faceColumn(angles, k) }`: the points with every magnitude zero, and the
 * displacement per unit magnitude of face `k`, for absolute rotation angles per point.
 */
export function pointFormula2(rows, cage, deformed, nu) {
  const nv = cage.length / 2;
  const c1 = (1 - 2 * nu) / (4 * Math.PI * (1 - nu));
  const c2 = 2 / (4 * Math.PI * (1 - nu));
  const kappa = 1 / (8 * Math.PI * (1 - nu));
  let cx = 0;
  let cy = 0;
  for (let i = 0; i < nv; i++) {
    cx += deformed[2 * i] / nv;
    cy += deformed[2 * i + 1] / nv;
  }
  const normals = [];
  for (let k = 0; k < nv; k++) {
    const j = (k + 1) % nv;
    const ex = cage[2 * j] - cage[2 * k];
    const ey = cage[2 * j + 1] - cage[2 * k + 1];
    const l = Math.hypot(ex, ey);
    normals.push([ey / l, -ex / l]);
  }
  const base = (angles) =>
    rows.map((row, p) => {
      const [co, si] = [Math.cos(angles[p]), Math.sin(angles[p])];
      let x = 0;
      let y = 0;
      for (let i = 0; i < nv; i++) {
        const [qxx, qyy, qxy, w] = row.subarray(4 * i, 4 * i + 4);
        const dx = deformed[2 * i] - cx;
        const dy = deformed[2 * i + 1] - cy;
        // u = Pᵀ (ṽ_i − c); T_i u = c1 (q u + w J u) + c2 Q u with J the quarter turn.
        const ux = co * dx + si * dy;
        const uy = -si * dx + co * dy;
        const q = qxx + qyy;
        x += c1 * (q * ux - w * uy) + c2 * (qxx * ux + qxy * uy);
        y += c1 * (q * uy + w * ux) + c2 * (qxy * ux + qyy * uy);
      }
      return [co * x - si * y + cx, si * x + co * y + cy];
    });
  const faceColumn = (angles, k) =>
    rows.map((row, p) => {
      const [co, si] = [Math.cos(angles[p]), Math.sin(angles[p])];
      const f = row.subarray(4 * nv + 3 * k, 4 * nv + 3 * k + 3);
      const x = kappa * (-(3 - 4 * nu) * f[0] * normals[k][0] + f[1]);
      const y = kappa * (-(3 - 4 * nu) * f[0] * normals[k][1] + f[2]);
      return [co * x - si * y, si * x + co * y];
    });
  return { base, faceColumn, faces: nv };
}

/** Least-squares solution of `A m ≈ b` (`A` as a list of columns) by Householder QR. */
export function leastSquares(columns, b) {
  const n = columns.length;
  const m = b.length;
  const a = columns.map((c) => Float64Array.from(c));
  const r = Float64Array.from(b);
  for (let k = 0; k < n; k++) {
    let norm = 0;
    for (let i = k; i < m; i++) norm += a[k][i] ** 2;
    norm = Math.sqrt(norm);
    if (norm === 0) continue;
    const alpha = a[k][k] > 0 ? -norm : norm;
    const v = new Float64Array(m);
    for (let i = k; i < m; i++) v[i] = a[k][i];
    v[k] -= alpha;
    let vv = 0;
    for (let i = k; i < m; i++) vv += v[i] ** 2;
    if (vv === 0) continue;
    const reflect = (col) => {
      let d = 0;
      for (let i = k; i < m; i++) d += v[i] * col[i];
      const f = (2 * d) / vv;
      for (let i = k; i < m; i++) col[i] -= f * v[i];
    };
    for (let j = k; j < n; j++) reflect(a[j]);
    reflect(r);
  }
  const x = new Float64Array(n);
  for (let k = n - 1; k >= 0; k--) {
    let s = r[k];
    for (let j = k + 1; j < n; j++) s -= a[j][k] * x[j];
    x[k] = a[k][k] === 0 ? 0 : s / a[k][k];
  }
  return x;
}

/** The rotation angle of the polar decomposition of the map's gradient at `p` (central differences). */
export function polarAngle(map, [x, y], h = 1e-6) {
  const [ax, ay] = map([x + h, y]);
  const [bx, by] = map([x - h, y]);
  const [cx, cy] = map([x, y + h]);
  const [dx, dy] = map([x, y - h]);
  const [f00, f10, f01, f11] = [(ax - bx) / (2 * h), (ay - by) / (2 * h), (cx - dx) / (2 * h), (cy - dy) / (2 * h)];
  return Math.atan2(f10 - f01, f00 + f11);
}

/**
 * The points for the rotation angles `angles` (one per point) and the face magnitudes that
 * bring them closest to `ideal` (flat) in least squares, the best any magnitudes can do with
 * that rotation field.
 */
export function bestMagnitudes(formula, angles, ideal) {
  const base = formula.base(angles);
  const cols = Array.from({ length: formula.faces }, (_, k) => formula.faceColumn(angles, k).flat());
  const flatBase = base.flat();
  const mags = leastSquares(cols, Array.from(ideal, (v, i) => v - flatBase[i]));
  const out = Float64Array.from(flatBase);
  cols.forEach((col, k) => col.forEach((v, i) => (out[i] += mags[k] * v)));
  return { points: out, magnitudes: mags };
}

/**
 * Steps 5–6 (docs/math.md#step-5-traction-magnitudes) with the ideal map's own stretches: at
 * each edge's midpoint the map's gradient `F = R U` (polar decomposition, central differences)
 * gives the normal stretch `nᵀ U n` and the tangential one `tᵀ U t`; the magnitudes are then
 * balanced along `t_k = R(phi) n⁰_k` (zero net force) as step 6 does.
 */
export function idealStretchMagnitudes(map, cage, nu, phi, h = 1e-6) {
  const nv = cage.length / 2;
  const c = nu / (1 - 2 * nu);
  const mags = [];
  const dirs = [];
  const lens = [];
  for (let k = 0; k < nv; k++) {
    const j = (k + 1) % nv;
    const [ax, ay, bx, by] = [cage[2 * k], cage[2 * k + 1], cage[2 * j], cage[2 * j + 1]];
    const l = Math.hypot(bx - ax, by - ay);
    const [nx, ny] = [(by - ay) / l, -(bx - ax) / l];
    const mid = [(ax + bx) / 2, (ay + by) / 2];
    const [px, py] = map([mid[0] + h, mid[1]]);
    const [qx, qy] = map([mid[0] - h, mid[1]]);
    const [rx, ry] = map([mid[0], mid[1] + h]);
    const [sx, sy] = map([mid[0], mid[1] - h]);
    const f = [(px - qx) / (2 * h), (rx - sx) / (2 * h), (py - qy) / (2 * h), (ry - sy) / (2 * h)]; // row-major
    const a = Math.atan2(f[2] - f[1], f[0] + f[3]);
    const [co, si] = [Math.cos(a), Math.sin(a)];
    // U = Rᵀ F, row-major.
    const u = [co * f[0] + si * f[2], co * f[1] + si * f[3], -si * f[0] + co * f[2], -si * f[1] + co * f[3]];
    const quad = (x, y) => x * (u[0] * x + u[1] * y) + y * (u[2] * x + u[3] * y);
    const eta = quad(nx, ny);
    const lam = quad(-ny, nx);
    mags.push(2 * (eta + c * (eta + lam)));
    dirs.push([Math.cos(phi) * nx - Math.sin(phi) * ny, Math.sin(phi) * nx + Math.cos(phi) * ny]);
    lens.push(l);
  }
  let [g00, g01, g11, f0, f1] = [0, 0, 0, 0, 0];
  for (let k = 0; k < nv; k++) {
    const [tx, ty] = dirs[k];
    g00 += lens[k] * tx * tx;
    g01 += lens[k] * tx * ty;
    g11 += lens[k] * ty * ty;
    f0 += lens[k] * mags[k] * tx;
    f1 += lens[k] * mags[k] * ty;
  }
  const det = g00 * g11 - g01 * g01;
  const [y0, y1] = [(g11 * f0 - g01 * f1) / det, (g00 * f1 - g01 * f0) / det];
  return mags.map((m, k) => m - dirs[k][0] * y0 - dirs[k][1] * y1);
}

/** The points for the rotation angles `angles` (one per point) and the face magnitudes `mags`. */
export function withMagnitudes(formula, angles, mags) {
  const out = Float64Array.from(formula.base(angles).flat());
  for (let k = 0; k < formula.faces; k++) formula.faceColumn(angles, k).flat().forEach((v, i) => (out[i] += mags[k] * v));
  return out;
}
