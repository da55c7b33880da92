// Plane geometry for the teaching tool: polygon helpers, the live validation shown while a cage is
// drawn (the library's `Cage.polygon` is the authority; this finds the elements to highlight),
// the preset cages, and the content mesh to deform (a triangulated grid; the glyph outline and
// the default picture are in artwork.ts).
// World units, y up; every polygon is flat `[x0, y0, x1, y1, …]`.

export type Flat = Float64Array;

/** Twice the signed area (positive when counter-clockwise). */
export function twiceArea(p: ArrayLike<number>): number {
  const n = p.length / 2;
  let a = 0;
  for (let i = 0; i < n; i++) {
    const j = (i + 1) % n;
    a += p[2 * i] * p[2 * j + 1] - p[2 * j] * p[2 * i + 1];
  }
  return a;
}

/** The polygon read backwards, starting from the same vertex: `v0, v_{n-1}, …, v1`. */
export function reversed(p: Flat): Flat {
  const n = p.length / 2;
  const out = new Float64Array(p.length);
  for (let i = 0; i < n; i++) {
    const j = (n - i) % n;
    out[2 * i] = p[2 * j];
    out[2 * i + 1] = p[2 * j + 1];
  }
  return out;
}

function orient(ax: number, ay: number, bx: number, by: number, cx: number, cy: number): number {
  return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
}

function onSegment(ax: number, ay: number, bx: number, by: number, px: number, py: number): boolean {
  return Math.min(ax, bx) <= px && px <= Math.max(ax, bx) && Math.min(ay, by) <= py && py <= Math.max(ay, by);
}

/** Closed segments ab and cd share a point (touching and collinear overlap count). */
export function segmentsMeet(a: [number, number], b: [number, number], c: [number, number], d: [number, number]): boolean {
  const o1 = orient(a[0], a[1], b[0], b[1], c[0], c[1]);
  const o2 = orient(a[0], a[1], b[0], b[1], d[0], d[1]);
  const o3 = orient(c[0], c[1], d[0], d[1], a[0], a[1]);
  const o4 = orient(c[0], c[1], d[0], d[1], b[0], b[1]);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) return true;
  if (o1 === 0 && onSegment(a[0], a[1], b[0], b[1], c[0], c[1])) return true;
  if (o2 === 0 && onSegment(a[0], a[1], b[0], b[1], d[0], d[1])) return true;
  if (o3 === 0 && onSegment(c[0], c[1], d[0], d[1], a[0], a[1])) return true;
  if (o4 === 0 && onSegment(c[0], c[1], d[0], d[1], b[0], b[1])) return true;
  return false;
}

/** What the live validation highlights. */
export interface Defects {
  /** Pairs of edges (edge k joins vertices k and k+1) that cross or touch. */
  crossings: [number, number][];
  /** Edges of (near) zero length. */
  shortEdges: number[];
}

/** Edge pairs that meet other than at their shared vertex, and zero-length edges, of a closed polygon. */
export function findDefects(p: ArrayLike<number>, closed = true): Defects {
  const n = p.length / 2;
  const m = closed ? n : n - 1;
  const v = (i: number): [number, number] => [p[2 * (i % n)], p[2 * (i % n) + 1]];
  const crossings: [number, number][] = [];
  const shortEdges: number[] = [];
  let scale = 0;
  for (let i = 0; i < p.length; i++) scale = Math.max(scale, Math.abs(p[i]));
  for (let k = 0; k < m; k++) {
    const [a, b] = [v(k), v(k + 1)];
    if (Math.hypot(b[0] - a[0], b[1] - a[1]) <= 1e-9 * Math.max(1, scale)) shortEdges.push(k);
  }
  for (let i = 0; i < m; i++) {
    for (let j = i + 1; j < m; j++) {
      const adjacent = j === i + 1 || (closed && i === 0 && j === n - 1);
      if (adjacent) {
        // Adjacent edges share a vertex; they are a defect only when they fold back onto each other.
        const [s, q] = j === i + 1 ? [i, j] : [j, i];
        const a = v(s);
        const b = v(s + 1);
        const c = v(q + 1);
        const cross = orient(a[0], a[1], b[0], b[1], c[0], c[1]);
        const dot = (a[0] - b[0]) * (c[0] - b[0]) + (a[1] - b[1]) * (c[1] - b[1]);
        if (cross === 0 && dot > 0 && n > 2) crossings.push([i, j]);
        continue;
      }
      if (segmentsMeet(v(i), v(i + 1), v(j), v(j + 1))) crossings.push([i, j]);
    }
  }
  return { crossings, shortEdges };
}

/** Even–odd point-in-polygon test. */
export function pointInPolygon(p: ArrayLike<number>, x: number, y: number): boolean {
  const n = p.length / 2;
  let inside = false;
  for (let i = 0, j = n - 1; i < n; j = i++) {
    const xi = p[2 * i];
    const yi = p[2 * i + 1];
    const xj = p[2 * j];
    const yj = p[2 * j + 1];
    if (yi > y !== yj > y && x < ((xj - xi) * (y - yi)) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

export interface Box {
  minX: number;
  minY: number;
  maxX: number;
  maxY: number;
}

export function bounds(p: ArrayLike<number>): Box {
  const b = { minX: Infinity, minY: Infinity, maxX: -Infinity, maxY: -Infinity };
  for (let i = 0; i < p.length; i += 2) {
    b.minX = Math.min(b.minX, p[i]);
    b.maxX = Math.max(b.maxX, p[i]);
    b.minY = Math.min(b.minY, p[i + 1]);
    b.maxY = Math.max(b.maxY, p[i + 1]);
  }
  return b;
}

/** Distance from p to segment ab and the parameter of the nearest point. */
export function segmentDistance(px: number, py: number, ax: number, ay: number, bx: number, by: number): { d: number; t: number } {
  const ex = bx - ax;
  const ey = by - ay;
  const l2 = ex * ex + ey * ey;
  const t = l2 > 0 ? Math.min(1, Math.max(0, ((px - ax) * ex + (py - ay) * ey) / l2)) : 0;
  return { d: Math.hypot(ax + t * ex - px, ay + t * ey - py), t };
}

// ---------------------------------------------------------------------------------------------
// Presets (counter-clockwise, within about ±1.15).

function ring(count: number, radius: (k: number) => number, start = Math.PI / 2): Flat {
  const out: number[] = [];
  for (let k = 0; k < count; k++) {
    const a = start + (2 * Math.PI * k) / count;
    out.push(radius(k) * Math.cos(a), radius(k) * Math.sin(a));
  }
  return Float64Array.from(out);
}

/** The bar preset: 4:1, 16 × 4 boundary segments, centred on the origin. */
function bar(): Flat {
  const [l, h, nx, ny] = [2.4, 0.6, 16, 4];
  const p: number[] = [];
  for (let i = 0; i < nx; i++) p.push(-l / 2 + (l * i) / nx, -h / 2);
  for (let j = 0; j < ny; j++) p.push(l / 2, -h / 2 + (h * j) / ny);
  for (let i = 0; i < nx; i++) p.push(l / 2 - (l * i) / nx, h / 2);
  for (let j = 0; j < ny; j++) p.push(-l / 2, h / 2 - (h * j) / ny);
  return Float64Array.from(p);
}

/**
 * A cage bent by 90° along a circular arc (as the quality benchmark's arc bend): the bar's
 * centre line y = 0, of length 2.4, goes to the arc of radius ρ = 2.4/(π/2) about (0, ρ) with
 * its length kept, cross-sections stay straight and normal to it; the result is centred.
 */
function arcBent(rest: Flat): Flat {
  const rho = 2.4 / (Math.PI / 2);
  const out = new Float64Array(rest.length);
  for (let i = 0; i < rest.length; i += 2) {
    const [x, y] = [rest[i] + 1.2, rest[i + 1]];
    out[i] = (rho - y) * Math.sin(x / rho);
    out[i + 1] = rho - (rho - y) * Math.cos(x / rho);
  }
  const xs = out.filter((_, i) => i % 2 === 0);
  const ys = out.filter((_, i) => i % 2 === 1);
  const [cx, cy] = [(Math.min(...xs) + Math.max(...xs)) / 2, (Math.min(...ys) + Math.max(...ys)) / 2];
  for (let i = 0; i < out.length; i += 2) {
    out[i] -= cx;
    out[i + 1] -= cy;
  }
  return out;
}

/**
 * The presets: the rest cage, and for a preset that comes posed, its deformed cage and the
 * parameters it sets.
 */
export const PRESETS: Record<string, { label: string; make: () => Flat; pose?: (rest: Flat) => Flat; params?: { blend: number; rotations: 'vertex' | 'point' } }> = {
  square: {
    label: 'square',
    make: () => Float64Array.from([-1, -1, 0, -1, 1, -1, 1, 0, 1, 1, 0, 1, -1, 1, -1, 0]),
  },
  star: { label: 'star', make: () => ring(10, (k) => (k % 2 === 0 ? 1.15 : 0.5)) },
  // A 4:1 bar with 16 × 4 boundary segments, to bend: with blend near 1 the paper's vertex
  // rotations pull its middle out of the cage, point rotations do not (docs/math.md#point-rotations).
  bar: { label: 'bar (to bend)', make: bar },
  // The bar already bent 90° at blend 1 with the paper's vertex rotations, whose drift pulls
  // the content towards the centre of curvature and out of the cage; the rotations menu
  // switches to point rotations, which keep it inside.
  'bar-bent': { label: 'bar, bent (compare rotations)', make: bar, pose: arcBent, params: { blend: 1, rotations: 'vertex' } },
  'l-shape': {
    label: 'L-shape',
    make: () => Float64Array.from([-0.9, -1, 0, -1, 0.95, -1, 0.95, -0.2, 0, -0.2, -0.1, 0.4, -0.1, 1.05, -0.9, 1.05, -0.9, 0]),
  },
  person: {
    label: 'character',
    make: () =>
      Float64Array.from([
        -0.55, -1.1, -0.15, -1.1, 0, -0.45, 0.15, -1.1, 0.55, -1.1, 0.4, 0.05, 1.05, -0.08, 1.12, 0.2, 0.45, 0.52, 0.18, 0.6,
        0.32, 0.8, 0.3, 1.0, 0.15, 1.12, -0.15, 1.12, -0.3, 1.0, -0.32, 0.8, -0.18, 0.6, -0.45, 0.52, -1.12, 0.2, -1.05, -0.08,
        -0.4, 0.05,
      ]),
  },
};

// ---------------------------------------------------------------------------------------------
// Content: a triangulated grid inside the cage.

export interface GridMesh {
  /** Rest positions of the mesh vertices (flat xy). */
  points: Float64Array;
  /** Triangles, 3 indices each, counter-clockwise. */
  triangles: Uint32Array;
  /** Grid column and row of each vertex. */
  cell: Int32Array;
  /** Index of the vertex at grid (i, j), or -1: `index[j * cols + i]`. */
  index: Int32Array;
  cols: number;
  rows: number;
  spacing: number;
  origin: [number, number];
}

/**
 * The content mesh: a square grid over the cage's bounding box plus a ring of points just inside
 * the cage's boundary (every point kept is strictly inside by the library's `inside` test), joined
 * by a Delaunay triangulation whose triangles outside the (possibly non-convex) cage are dropped.
 */
export function triangulateInside(cage: Flat, cellsAcross: number, inside: (pts: Float64Array) => Uint8Array): GridMesh {
  const b = bounds(cage);
  const spacing = Math.max(b.maxX - b.minX, b.maxY - b.minY) / cellsAcross;
  const cols = Math.floor((b.maxX - b.minX) / spacing) + 2;
  const rows = Math.floor((b.maxY - b.minY) / spacing) + 2;
  const ox = (b.minX + b.maxX) / 2 - ((cols - 1) * spacing) / 2;
  const oy = (b.minY + b.maxY) / 2 - ((rows - 1) * spacing) / 2;
  const candidates = new Float64Array(2 * cols * rows);
  for (let j = 0; j < rows; j++) {
    for (let i = 0; i < cols; i++) {
      // A tiny deterministic jitter keeps the Delaunay step away from co-circular grid points.
      const h = Math.sin(12.9898 * i + 78.233 * j) * 43758.5453;
      const jit = (h - Math.floor(h) - 0.5) * 1e-4 * spacing;
      candidates[2 * (j * cols + i)] = ox + i * spacing + jit;
      candidates[2 * (j * cols + i) + 1] = oy + j * spacing - 0.7 * jit;
    }
  }
  const flags = inside(candidates);

  // The ring: samples of every edge and the mitred corners, offset inward by δ.
  const n = cage.length / 2;
  const delta = 0.12 * spacing;
  const ringCandidates: number[] = [];
  const inward = (k: number): [number, number] => {
    const q = (k + 1) % n;
    const ex = cage[2 * q] - cage[2 * k];
    const ey = cage[2 * q + 1] - cage[2 * k + 1];
    const l = Math.hypot(ex, ey) || 1;
    return [-ey / l, ex / l]; // the cage is counter-clockwise: inward is the left normal
  };
  for (let k = 0; k < n; k++) {
    const q = (k + 1) % n;
    const [nx, ny] = inward(k);
    const [px, py] = inward((k + n - 1) % n);
    const c = 1 + nx * px + ny * py;
    if (c > 0.05) ringCandidates.push(cage[2 * k] + (delta * (nx + px)) / c, cage[2 * k + 1] + (delta * (ny + py)) / c);
    const ex = cage[2 * q] - cage[2 * k];
    const ey = cage[2 * q + 1] - cage[2 * k + 1];
    const m = Math.max(1, Math.round(Math.hypot(ex, ey) / (0.8 * spacing)));
    for (let j = 1; j < m; j++) ringCandidates.push(cage[2 * k] + (j / m) * ex + delta * nx, cage[2 * k + 1] + (j / m) * ey + delta * ny);
  }
  const ringFlat = Float64Array.from(ringCandidates);
  const ringFlags = inside(ringFlat);
  const ring: number[] = [];
  for (let i = 0; i < ringFlat.length / 2; i++) {
    if (!ringFlags[i]) continue;
    const x = ringFlat[2 * i];
    const y = ringFlat[2 * i + 1];
    let close = false;
    for (let r = 0; r < ring.length && !close; r += 2) close = Math.hypot(ring[r] - x, ring[r + 1] - y) < 0.3 * spacing;
    if (!close) ring.push(x, y);
  }

  const index = new Int32Array(cols * rows).fill(-1);
  const points: number[] = [];
  const cell: number[] = [];
  for (let k = 0; k < cols * rows; k++) {
    if (!flags[k]) continue;
    const x = candidates[2 * k];
    const y = candidates[2 * k + 1];
    let close = false;
    for (let r = 0; r < ring.length && !close; r += 2) close = Math.hypot(ring[r] - x, ring[r + 1] - y) < 0.55 * spacing;
    if (close) continue;
    index[k] = points.length / 2;
    points.push(x, y);
    cell.push(k % cols, Math.floor(k / cols));
  }
  for (let r = 0; r < ring.length; r += 2) {
    points.push(ring[r], ring[r + 1]);
    cell.push(-1, -1);
  }
  const all = Float64Array.from(points);
  const triangles: number[] = [];
  const tri = delaunay(all);
  const within = (x: number, y: number): boolean => pointInPolygon(cage, x, y);
  for (let t = 0; t < tri.length; t += 3) {
    const [a, b2, c] = [tri[t], tri[t + 1], tri[t + 2]];
    const P = (i: number): [number, number] => [all[2 * i], all[2 * i + 1]];
    const [pa, pb, pc] = [P(a), P(b2), P(c)];
    const ok =
      within((pa[0] + pb[0] + pc[0]) / 3, (pa[1] + pb[1] + pc[1]) / 3) &&
      within((pa[0] + pb[0]) / 2, (pa[1] + pb[1]) / 2) &&
      within((pb[0] + pc[0]) / 2, (pb[1] + pc[1]) / 2) &&
      within((pc[0] + pa[0]) / 2, (pc[1] + pa[1]) / 2);
    if (!ok) continue;
    // Drop triangles that cross the cage (possible next to reflex corners).
    let crosses = false;
    for (let k = 0; k < n && !crosses; k++) {
      const q = (k + 1) % n;
      const e0: [number, number] = [cage[2 * k], cage[2 * k + 1]];
      const e1: [number, number] = [cage[2 * q], cage[2 * q + 1]];
      crosses = segmentsMeet(pa, pb, e0, e1) || segmentsMeet(pb, pc, e0, e1) || segmentsMeet(pc, pa, e0, e1);
    }
    if (!crosses) triangles.push(a, b2, c);
  }
  return { points: all, triangles: Uint32Array.from(triangles), cell: Int32Array.from(cell), index, cols, rows, spacing, origin: [ox, oy] };
}

/** Delaunay triangulation (Bowyer–Watson) of flat xy points; counter-clockwise triangles. */
export function delaunay(p: Float64Array): number[] {
  const n = p.length / 2;
  if (n < 3) return [];
  const bx = bounds(p);
  const size = Math.max(bx.maxX - bx.minX, bx.maxY - bx.minY) || 1;
  const mx = (bx.minX + bx.maxX) / 2;
  const my = (bx.minY + bx.maxY) / 2;
  const x = Array.from({ length: n + 3 }, (_, i) => (i < n ? p[2 * i] : 0));
  const y = Array.from({ length: n + 3 }, (_, i) => (i < n ? p[2 * i + 1] : 0));
  // The super-triangle.
  x[n] = mx - 20 * size;
  y[n] = my - 10 * size;
  x[n + 1] = mx + 20 * size;
  y[n + 1] = my - 10 * size;
  x[n + 2] = mx;
  y[n + 2] = my + 20 * size;
  interface Tri {
    a: number;
    b: number;
    c: number;
    cx: number;
    cy: number;
    r2: number;
  }
  const make = (a: number, b: number, c: number): Tri => {
    const ax = x[a];
    const ay = y[a];
    const d = 2 * ((x[b] - ax) * (y[c] - ay) - (y[b] - ay) * (x[c] - ax));
    const b2 = (x[b] - ax) ** 2 + (y[b] - ay) ** 2;
    const c2 = (x[c] - ax) ** 2 + (y[c] - ay) ** 2;
    const ux = ((y[c] - ay) * b2 - (y[b] - ay) * c2) / d;
    const uy = ((x[b] - ax) * c2 - (x[c] - ax) * b2) / d;
    return { a, b, c, cx: ax + ux, cy: ay + uy, r2: ux * ux + uy * uy };
  };
  let tris: Tri[] = [make(n, n + 1, n + 2)];
  for (let i = 0; i < n; i++) {
    const px = x[i];
    const py = y[i];
    const bad: Tri[] = [];
    const keep: Tri[] = [];
    for (const t of tris) ((px - t.cx) ** 2 + (py - t.cy) ** 2 < t.r2 * (1 + 1e-12) ? bad : keep).push(t);
    // The boundary of the cavity: edges of bad triangles not shared by two of them.
    const edges = new Map<string, [number, number]>();
    for (const t of bad) {
      for (const [u, v] of [
        [t.a, t.b],
        [t.b, t.c],
        [t.c, t.a],
      ]) {
        const key = u < v ? `${u},${v}` : `${v},${u}`;
        if (edges.has(key)) edges.delete(key);
        else edges.set(key, [u, v]);
      }
    }
    for (const [u, v] of edges.values()) keep.push(make(u, v, i));
    tris = keep;
  }
  const out: number[] = [];
  for (const t of tris) {
    if (t.a >= n || t.b >= n || t.c >= n) continue;
    const o = (x[t.b] - x[t.a]) * (y[t.c] - y[t.a]) - (y[t.b] - y[t.a]) * (x[t.c] - x[t.a]);
    if (o > 0) out.push(t.a, t.b, t.c);
    else if (o < 0) out.push(t.a, t.c, t.b);
  }
  return out;
}
