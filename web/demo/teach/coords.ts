// The content and its coordinates: the grid mesh and the glyph outline inside the cage, their
// texture coordinates, each method's stored coordinates (read back row by row for the field
// view), the accuracy and area readouts, and the chosen coordinate's values as a heat map.
import { CageDeformer } from '../../src/index.ts';
import type { Cage } from '../../src/index.ts';
import { traceGlyph } from './artwork.ts';
import { bounds, segmentDistance, triangulateInside } from './geometry.ts';
import type { GridMesh } from './geometry.ts';
import { showError } from './page.ts';
import { tractionFactors } from './fields.ts';
import type { V2 } from './pose.ts';
import { METHODS } from './scene.ts';
import type { Teach } from './teach.ts';

/** Grid cells across the cage's bounding box for the content mesh. */
const CELLS = 26;

export function disposeDeformers(app: Teach): void {
  for (const m of METHODS) app.deformers[m]?.dispose();
  app.deformers = {};
  app.rows = {};
  app.out = {};
  app.pose = null;
  app.mesh = null;
}

/**
 * Triangulates the content inside the valid cage and computes the three methods' coordinates;
 * false (the error shown) when a precompute fails.
 */
export function buildContent(app: Teach): boolean {
  const cage = app.cage;
  if (!cage) return false;
  disposeDeformers(app);
  const mesh = triangulateInside(app.rest, CELLS, (pts) => cage.inside(pts));
  app.mesh = mesh;
  const glyph = glyphPoints(app, mesh, cage);
  const points = new Float64Array(mesh.points.length + glyph.points.length);
  points.set(mesh.points);
  points.set(glyph.points, mesh.points.length);
  app.points = points;
  const base = mesh.points.length / 2;
  app.glyphLoops = glyph.loops.map((l) => ({ start: base + l.start, count: l.count }));
  // Texture coordinates: the picture covers the rest cage's bounding square.
  const b = bounds(app.rest);
  const side = Math.max(b.maxX - b.minX, b.maxY - b.minY);
  const cx = (b.minX + b.maxX) / 2;
  const cy = (b.minY + b.maxY) / 2;
  const uv = new Float64Array(mesh.points.length);
  for (let i = 0; i < uv.length; i += 2) {
    uv[i] = ((mesh.points[i] - cx) / side + 0.5) * app.texture.width;
    uv[i + 1] = (0.5 - (mesh.points[i + 1] - cy) / side) * app.texture.height;
  }
  app.uv = uv;
  // The probe of step 7: the mesh point nearest the middle of the mesh.
  let mx = 0;
  let my = 0;
  for (let i = 0; i < base; i++) {
    mx += mesh.points[2 * i] / base;
    my += mesh.points[2 * i + 1] / base;
  }
  let best = Infinity;
  app.probe = -1;
  for (let i = 0; i < base; i++) {
    const d = Math.hypot(mesh.points[2 * i] - mx, mesh.points[2 * i + 1] - my);
    if (d < best) {
      best = d;
      app.probe = i;
    }
  }
  try {
    for (const m of METHODS) {
      const d = CageDeformer.create(cage, points, { method: m, precision: 'f64' });
      app.deformers[m] = d;
      const len = d.rowLength;
      const all = new Float64Array(len * d.count);
      for (let i = 0; i < d.count; i++) all.set(d.row(i), i * len);
      app.rows[m] = all;
      app.rowLength[m] = len;
    }
  } catch (e) {
    disposeDeformers(app);
    showError(e);
    app.requestFrame();
    return false;
  }
  measureAccuracy(app);
  updateHeat(app);
  return true;
}

/** The glyph outline, fitted into the cage around its most interior mesh point. */
function glyphPoints(app: Teach, mesh: GridMesh, cage: Cage): { points: Float64Array; loops: { start: number; count: number }[] } {
  const loops = traceGlyph('A', 160);
  if (!loops.length || !mesh.points.length) return { points: new Float64Array(0), loops: [] };
  const rest = app.rest;
  const n = rest.length / 2;
  let centre: V2 = [0, 0];
  let radius = 0;
  for (let i = 0; i < mesh.points.length; i += 2) {
    let d = Infinity;
    for (let k = 0; k < n; k++) {
      const b = (k + 1) % n;
      d = Math.min(d, segmentDistance(mesh.points[i], mesh.points[i + 1], rest[2 * k], rest[2 * k + 1], rest[2 * b], rest[2 * b + 1]).d);
    }
    if (d > radius) {
      radius = d;
      centre = [mesh.points[i], mesh.points[i + 1]];
    }
  }
  const all = new Float64Array(loops.reduce((s, l) => s + l.length, 0));
  let at = 0;
  for (const l of loops) {
    all.set(l, at);
    at += l.length;
  }
  const g = bounds(all);
  const gx = (g.minX + g.maxX) / 2;
  const gy = (g.minY + g.maxY) / 2;
  const half = Math.hypot(g.maxX - g.minX, g.maxY - g.minY) / 2;
  for (let scale = (0.95 * radius) / half, tries = 0; tries < 8; tries++, scale *= 0.85) {
    const pts = new Float64Array(all.length);
    for (let i = 0; i < all.length; i += 2) {
      pts[i] = centre[0] + (all[i] - gx) * scale;
      pts[i + 1] = centre[1] - (all[i + 1] - gy) * scale;
    }
    if (cage.inside(pts).every((f) => f === 1)) {
      const out: { start: number; count: number }[] = [];
      let start = 0;
      for (const l of loops) {
        out.push({ start, count: l.length / 2 });
        start += l.length / 2;
      }
      return { points: pts, loops: out };
    }
  }
  return { points: new Float64Array(0), loops: [] };
}

/** Partition-of-unity and reproduction errors (Somigliana's depend on ν). */
export function measureAccuracy(app: Teach): void {
  for (const m of METHODS) {
    const d = app.deformers[m];
    if (!d) continue;
    const rep = d.deformF64(app.rest, app.params);
    let err = 0;
    for (let i = 0; i < rep.length; i++) err = Math.max(err, Math.abs(rep[i] - app.points[i]));
    app.readouts[m] = { area: 1, flipped: 0, pou: d.partitionOfUnityError(app.params.nu), repro: err };
  }
}

/** Each method's area change of the content mesh (deformed over rest) and its folded-over triangles. */
export function measureArea(app: Teach): void {
  if (!app.mesh) return;
  const t = app.mesh.triangles;
  const P = app.mesh.points;
  const area = (q: ArrayLike<number>, a: number, b: number, c: number): number =>
    (q[2 * b] - q[2 * a]) * (q[2 * c + 1] - q[2 * a + 1]) - (q[2 * c] - q[2 * a]) * (q[2 * b + 1] - q[2 * a + 1]);
  let rest = 0;
  for (let k = 0; k < t.length; k += 3) rest += area(P, t[k], t[k + 1], t[k + 2]);
  for (const m of METHODS) {
    const o = app.out[m];
    const r = app.readouts[m];
    if (!o || !r) continue;
    let now = 0;
    let flipped = 0;
    for (let k = 0; k < t.length; k += 3) {
      const a = area(o, t[k], t[k + 1], t[k + 2]);
      now += a;
      if (a < 0) flipped++;
    }
    r.area = now / rest;
    r.flipped = flipped;
  }
}

/** The chosen coordinate's values at the mesh points, per method. */
export function updateHeat(app: Teach): void {
  const mesh = app.mesh;
  if (!mesh) return;
  const count = mesh.points.length / 2;
  const n = app.rest.length / 2;
  const pick = app.pick;
  const [c1, c2] = tractionFactors(app.params.nu);
  for (const m of METHODS) {
    const rows = app.rows[m];
    const len = app.rowLength[m] ?? 0;
    let column = -1;
    if (m === 'mvc') column = pick.kind === 'vertex' ? pick.index : -1;
    if (m === 'green') column = pick.kind === 'vertex' ? pick.index : n + pick.index;
    if (m === 'somigliana') column = pick.kind === 'vertex' ? 4 * pick.index : -1;
    if (!rows || column < 0) {
      app.heat[m] = null;
      app.heatStats[m] = null;
      continue;
    }
    const v = new Float64Array(count);
    let min = Infinity;
    let max = -Infinity;
    let negative = 0;
    for (let i = 0; i < count; i++) {
      // Somigliana: ½ tr T_i = (c₁ + c₂/2) q_i, its scalar (Green-like) part.
      const x = m === 'somigliana' ? (c1 + c2 / 2) * (rows[i * len + column] + rows[i * len + column + 1]) : rows[i * len + column];
      v[i] = x;
      min = Math.min(min, x);
      max = Math.max(max, x);
      if (x < 0) negative++;
    }
    app.heat[m] = v;
    app.heatStats[m] = { kind: pick.kind, index: pick.index, min, max, negative };
  }
}
