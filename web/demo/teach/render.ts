// Draws one panel of the teaching tool (MVC, Green or Somigliana) through a Painter, so that the
// live canvas, the PNG and the SVG export are the same picture.

import type { Method } from '../../src/index.ts';
import { findDefects } from './geometry.ts';
import type { Defects, GridMesh } from './geometry.ts';
import type { Painter, Style } from './painter.ts';
import { edgeVector, vertexMatrix, type Pose, type V2 } from './pipeline2.ts';

export type Mode = 'draw' | 'edit' | 'deform';
export type Content = 'picture' | 'grid' | 'glyph';
export interface Pick {
  kind: 'vertex' | 'edge';
  index: number;
}

export interface View {
  cx: number;
  cy: number;
  scale: number;
  width: number;
  height: number;
}

export const toScreen = (v: View, x: number, y: number): V2 => [v.cx + v.scale * x, v.cy - v.scale * y];
export const toWorld = (v: View, x: number, y: number): V2 => [(x - v.cx) / v.scale, (v.cy - y) / v.scale];

export interface Texture {
  image: CanvasImageSource;
  id: string;
  width: number;
  height: number;
}

/** What a panel shows of its own method. */
export interface PanelData {
  method: Method;
  title: string;
  /** Deformed positions of every content point (mesh, then glyph), or null before the first deformation. */
  out: Float64Array | null;
  readout: string;
  /** The chosen coordinate's value at every mesh point (MVC, Green; Somigliana: ½ tr T_i), or null. */
  heat: Float64Array | null;
  note: string;
}

export interface Scene {
  mode: Mode;
  rest: Float64Array;
  deformed: Float64Array;
  drawing: number[];
  cursor: V2 | null;
  valid: boolean;
  defects: Defects;
  invalidMessage: string;
  content: Content;
  mesh: GridMesh | null;
  /** Texture pixel coordinates of every mesh point. */
  uv: Float64Array | null;
  texture: Texture;
  glyphLoops: { start: number; count: number }[];
  pick: Pick;
  overlays: { field: boolean; normals: boolean; tractions: boolean; ghost: boolean };
  pose: Pose | null;
  nu: number;
  step: number;
  /** Somigliana's stored rows (row length `rowLength`), for the matrix field. */
  somRows: Float64Array | null;
  rowLength: number;
  probe: number;
  hover: number;
  active: number;
  /** Where the probe point of step 7 lands (library output). */
  deformedProbe: V2 | null;
}

export const COLOURS = {
  background: '#fbfbfd',
  axis: '#eceef3',
  rest: '#a3acbb',
  cage: '#2f6fdf',
  invalid: '#d22f27',
  handle: '#ffffff',
  accent: '#e9804b',
  ghost: '#c2571a',
  normal: '#3a8a4d',
  traction: '#8e3fb5',
  balanced: '#2a9d8f',
  ink: '#1d2430',
  muted: '#5b6678',
  negative: '#6a2bb8',
};

// ---------------------------------------------------------------------------------------------
// Colour map for coordinate functions: white at 0, warm for positive values, and an unmistakable
// violet for negative ones (any negative value is at least clearly tinted).

const WARM: [number, number, number][] = [
  [255, 255, 255],
  [254, 224, 144],
  [253, 174, 97],
  [244, 109, 67],
  [215, 48, 39],
  [140, 20, 30],
];

function warm(t: number): [number, number, number] {
  const x = Math.min(1, Math.max(0, t)) * (WARM.length - 1);
  const i = Math.min(WARM.length - 2, Math.floor(x));
  const f = x - i;
  return [0, 1, 2].map((c) => WARM[i][c] + f * (WARM[i + 1][c] - WARM[i][c])) as [number, number, number];
}

export function heatColour(v: number, positiveScale: number): string {
  if (v < 0) {
    const t = 0.45 + 0.55 * Math.min(1, -v / (0.1 * positiveScale));
    const r = Math.round(255 + t * (106 - 255));
    const g = Math.round(255 + t * (43 - 255));
    const b = Math.round(255 + t * (184 - 255));
    return `rgb(${r},${g},${b})`;
  }
  // Quantized so that the triangles batch into few paths.
  const q = Math.round(Math.min(1, v / positiveScale) * 48) / 48;
  const [r, g, b] = warm(q);
  return `rgb(${Math.round(r)},${Math.round(g)},${Math.round(b)})`;
}

/** A step of about a tenth of `range`, of the form 1, 2 or 5 × 10^k. */
export function niceStep(range: number): number {
  if (!(range > 0)) return 1;
  const raw = range / 10;
  const p = 10 ** Math.floor(Math.log10(raw));
  const m = raw / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

// ---------------------------------------------------------------------------------------------

function loopScreen(v: View, flat: ArrayLike<number>): number[] {
  const out: number[] = [];
  for (let i = 0; i < flat.length; i += 2) out.push(...toScreen(v, flat[i], flat[i + 1]));
  return out;
}

/** An arrow from (x, y) by (dx, dy), all in screen pixels. */
export function arrow(p: Painter, x: number, y: number, dx: number, dy: number, colour: string, width = 2): void {
  const l = Math.hypot(dx, dy);
  if (!(l > 0.5)) return;
  const ux = dx / l;
  const uy = dy / l;
  const h = Math.min(8, 0.4 * l + 3);
  const tx = x + dx;
  const ty = y + dy;
  p.segments([x, y, tx - ux * h * 0.6, ty - uy * h * 0.6], { stroke: colour, width });
  p.path([[tx, ty, tx - ux * h - uy * h * 0.45, ty - uy * h + ux * h * 0.45, tx - ux * h + uy * h * 0.45, ty - uy * h - ux * h * 0.45]], true, {
    fill: colour,
  });
}

function label(p: Painter, x: number, y: number, s: string, colour: string = COLOURS.ink, size = 11): void {
  p.text(x, y, s, { colour, size, align: 'center', halo: true });
}

/** Screen positions of the mesh points (the first `mesh.points.length/2` of `out`). */
function meshScreen(v: View, out: Float64Array, count: number): Float64Array {
  const s = new Float64Array(2 * count);
  for (let i = 0; i < count; i++) {
    s[2 * i] = v.cx + v.scale * out[2 * i];
    s[2 * i + 1] = v.cy - v.scale * out[2 * i + 1];
  }
  return s;
}

function drawContent(p: Painter, v: View, s: Scene, d: PanelData, screen: Float64Array): void {
  const mesh = s.mesh!;
  const t = mesh.triangles;
  if (s.content === 'picture' && s.uv) {
    const src = new Float64Array(6);
    const dst = new Float64Array(6);
    for (let k = 0; k < t.length; k += 3) {
      for (let c = 0; c < 3; c++) {
        src[2 * c] = s.uv[2 * t[k + c]];
        src[2 * c + 1] = s.uv[2 * t[k + c] + 1];
        dst[2 * c] = screen[2 * t[k + c]];
        dst[2 * c + 1] = screen[2 * t[k + c] + 1];
      }
      p.texturedTriangle(s.texture.image, s.texture.id, src, dst);
    }
  } else if (s.content === 'grid') {
    const seg: number[] = [];
    const bold: number[] = [];
    const { cols, rows, index } = mesh;
    for (let j = 0; j < rows; j++) {
      for (let i = 0; i < cols; i++) {
        const a = index[j * cols + i];
        if (a < 0) continue;
        for (const [di, dj, major] of [
          [1, 0, j % 4 === 0],
          [0, 1, i % 4 === 0],
        ] as [number, number, boolean][]) {
          if (i + di >= cols || j + dj >= rows) continue;
          const b = index[(j + dj) * cols + i + di];
          if (b < 0) continue;
          (major ? bold : seg).push(screen[2 * a], screen[2 * a + 1], screen[2 * b], screen[2 * b + 1]);
        }
      }
    }
    p.segments(seg, { stroke: '#8aa0c8', width: 0.8 });
    p.segments(bold, { stroke: '#2f4f8f', width: 1.4 });
  } else if (s.content === 'glyph' && d.out) {
    const loops: number[][] = [];
    for (const { start, count } of s.glyphLoops) {
      const l: number[] = [];
      for (let i = start; i < start + count; i++) l.push(...toScreen(v, d.out[2 * i], d.out[2 * i + 1]));
      loops.push(l);
    }
    p.path(loops, true, { fill: '#f3c9a8', stroke: '#b04a12', width: 1.6, evenOdd: true });
    // The mesh faintly, to show the space around the glyph bending too.
    const seg: number[] = [];
    for (let k = 0; k < t.length; k += 3) {
      for (let c = 0; c < 3; c++) {
        const a = t[k + c];
        const b = t[k + ((c + 1) % 3)];
        if (a < b) seg.push(screen[2 * a], screen[2 * a + 1], screen[2 * b], screen[2 * b + 1]);
      }
    }
    p.segments(seg, { stroke: 'rgba(47, 79, 143, 0.12)', width: 0.6 });
  }
}

function drawHeat(p: Painter, s: Scene, values: Float64Array, screen: Float64Array, alpha: number): void {
  const t = s.mesh!.triangles;
  let max = 0;
  for (const x of values) max = Math.max(max, x);
  const scale = max > 0 ? max : 1;
  const buckets = new Map<string, number[][]>();
  const add = (colour: string, tri: number[]): void => {
    let list = buckets.get(colour);
    if (!list) buckets.set(colour, (list = []));
    list.push(tri);
  };
  for (let k = 0; k < t.length; k += 3) {
    const [a, b, c] = [t[k], t[k + 1], t[k + 2]];
    // Four sub-triangles through the edge midpoints, each coloured by its own centre value.
    const P = [
      [screen[2 * a], screen[2 * a + 1], values[a]],
      [screen[2 * b], screen[2 * b + 1], values[b]],
      [screen[2 * c], screen[2 * c + 1], values[c]],
    ];
    const mid = (i: number, j: number): number[] => [(P[i][0] + P[j][0]) / 2, (P[i][1] + P[j][1]) / 2, (P[i][2] + P[j][2]) / 2];
    const [ab, bc, ca] = [mid(0, 1), mid(1, 2), mid(2, 0)];
    for (const q of [
      [P[0], ab, ca],
      [ab, P[1], bc],
      [ca, bc, P[2]],
      [ab, bc, ca],
    ]) {
      add(heatColour((q[0][2] + q[1][2] + q[2][2]) / 3, scale), [q[0][0], q[0][1], q[1][0], q[1][1], q[2][0], q[2][1]]);
    }
  }
  for (const [colour, tris] of buckets) p.path(tris, true, { fill: colour, stroke: colour, width: 0.6, alpha });
  // Isolines by marching triangles.
  let min = 0;
  for (const x of values) min = Math.min(min, x);
  const step = niceStep(max - Math.min(0, min));
  const positive: number[] = [];
  const negative: number[] = [];
  const zero: number[] = [];
  const levels: number[] = [];
  for (let l = step; l < max; l += step) levels.push(l);
  for (let l = -step; l > min; l -= step) levels.push(l);
  if (min < 0) levels.push(0, -step / 10);
  for (const level of levels) {
    const out = level === 0 ? zero : level < 0 ? negative : positive;
    for (let k = 0; k < t.length; k += 3) {
      const idx = [t[k], t[k + 1], t[k + 2]];
      const pts: number[] = [];
      for (let e = 0; e < 3; e++) {
        const i = idx[e];
        const j = idx[(e + 1) % 3];
        const vi = values[i] - level;
        const vj = values[j] - level;
        if ((vi < 0 && vj >= 0) || (vi >= 0 && vj < 0)) {
          const f = vi / (vi - vj);
          pts.push(screen[2 * i] + f * (screen[2 * j] - screen[2 * i]), screen[2 * i + 1] + f * (screen[2 * j + 1] - screen[2 * i + 1]));
        }
      }
      if (pts.length === 4) out.push(...pts);
    }
  }
  p.segments(positive, { stroke: 'rgba(60, 20, 10, 0.55)', width: 0.9 });
  p.segments(negative, { stroke: COLOURS.negative, width: 1.2, dash: [3, 2] });
  p.segments(zero, { stroke: COLOURS.negative, width: 2 });
}

/** The 85th percentile of `v`: the size drawn full length (the few larger ones, next to the cage, are clamped). */
function typical(v: number[]): number {
  const sorted = v.filter((x) => x > 0).sort((a, b) => a - b);
  return sorted.length ? sorted[Math.floor(0.85 * (sorted.length - 1))] : 1;
}

/** The chosen Somigliana coordinate as a field: T_i as frames and ellipses, or K_k n⁰_k as arrows. */
function drawMatrixField(p: Painter, v: View, s: Scene, screen: Float64Array): void {
  const mesh = s.mesh!;
  const rows = s.somRows;
  if (!rows || !s.pose) return;
  const n = s.rest.length / 2;
  const stride = mesh.spacing * v.scale;
  // Every other grid point (every third when the grid is dense on screen).
  const every = stride < 8 ? 3 : 2;
  const samples: number[] = [];
  for (let i = 0; i < mesh.points.length / 2; i++) {
    if (mesh.cell[2 * i] >= 0 && mesh.cell[2 * i] % every === 0 && mesh.cell[2 * i + 1] % every === 0) samples.push(i);
  }
  const radius = 0.46 * stride * every;
  if (s.pick.kind === 'vertex') {
    const mats = samples.map((i) => vertexMatrix(rows, i * s.rowLength + 4 * s.pick.index, s.nu));
    const norms = mats.map((m) => Math.hypot(m[0], m[1], m[2], m[3]));
    const top = typical(norms);
    const ellipsesPos: number[][] = [];
    const ellipsesNeg: number[][] = [];
    const xs: number[] = [];
    const ys: number[] = [];
    samples.forEach((i, k) => {
      const m = mats[k];
      const g = norms[k] > 0 ? (radius * Math.min(1, Math.sqrt(norms[k] / top))) / norms[k] : 0;
      const cx = screen[2 * i];
      const cy = screen[2 * i + 1];
      const loop: number[] = [];
      for (let a = 0; a < 16; a++) {
        const c = Math.cos((a * Math.PI) / 8);
        const sn = Math.sin((a * Math.PI) / 8);
        loop.push(cx + g * (m[0] * c + m[1] * sn), cy - g * (m[2] * c + m[3] * sn));
      }
      (m[0] * m[3] - m[1] * m[2] < 0 ? ellipsesNeg : ellipsesPos).push(loop);
      xs.push(cx, cy, cx + g * m[0], cy - g * m[2]);
      ys.push(cx, cy, cx + g * m[1], cy - g * m[3]);
    });
    p.path(ellipsesPos, true, { fill: 'rgba(47, 111, 223, 0.10)', stroke: 'rgba(29, 36, 48, 0.55)', width: 0.8 });
    p.path(ellipsesNeg, true, { fill: 'rgba(106, 43, 184, 0.35)', stroke: COLOURS.negative, width: 1 });
    p.segments(xs, { stroke: '#d22f27', width: 1.3 });
    p.segments(ys, { stroke: '#2a8a3a', width: 1.3 });
  } else {
    const k = s.pick.index;
    const n0 = s.pose.restNormal[k];
    const vecs = samples.map((i) => edgeVector(rows, i * s.rowLength + 4 * n + 3 * k, n0, s.nu));
    const norms = vecs.map((q) => Math.hypot(q[0], q[1]));
    const top = typical(norms);
    samples.forEach((i, j) => {
      const g = norms[j] > 0 ? (radius * Math.min(1, Math.sqrt(norms[j] / top))) / norms[j] : 0;
      arrow(p, screen[2 * i], screen[2 * i + 1], g * vecs[j][0], -g * vecs[j][1], COLOURS.traction, 1.2);
    });
  }
}

function midpoint(c: Float64Array, k: number): V2 {
  const n = c.length / 2;
  const b = (k + 1) % n;
  return [(c[2 * k] + c[2 * b]) / 2, (c[2 * k + 1] + c[2 * b + 1]) / 2];
}

/** What explanation step `s.step` computes, drawn over the Somigliana panel. */
function drawStep(p: Painter, v: View, s: Scene): void {
  const ps = s.pose;
  if (!ps) return;
  const n = s.rest.length / 2;
  const def = s.deformed;
  const L = 26;
  const rest0 = ps.restCentroid;
  const scaleForce = 2 / (1 - 2 * s.nu); // the rest traction magnitude c_d, drawn L pixels long
  switch (s.step) {
    case 0: {
      p.path([loopScreen(v, ps.registered)], true, { stroke: COLOURS.ghost, width: 2.5, dash: [7, 4] });
      const a = toScreen(v, rest0[0], rest0[1]);
      const b = toScreen(v, ps.centroid[0], ps.centroid[1]);
      arrow(p, a[0], a[1], b[0] - a[0], b[1] - a[1], COLOURS.ghost, 2);
      // R as a little frame at the deformed centroid.
      arrow(p, b[0], b[1], L * Math.cos(ps.angle), -L * Math.sin(ps.angle), '#d22f27', 2);
      arrow(p, b[0], b[1], -L * Math.sin(ps.angle), -L * Math.cos(ps.angle), '#2a8a3a', 2);
      label(p, b[0], b[1] + 30, `s = ${ps.scale.toFixed(3)}, θ = ${((ps.angle * 180) / Math.PI).toFixed(1)}°`, COLOURS.ghost, 12);
      break;
    }
    case 1:
      for (let k = 0; k < n; k++) {
        const m = toScreen(v, ...midpoint(def, k));
        const g: V2 = [Math.cos(ps.angle) * ps.restNormal[k][0] - Math.sin(ps.angle) * ps.restNormal[k][1], Math.sin(ps.angle) * ps.restNormal[k][0] + Math.cos(ps.angle) * ps.restNormal[k][1]];
        arrow(p, m[0], m[1], L * g[0], -L * g[1], COLOURS.rest, 1.5);
        arrow(p, m[0], m[1], L * ps.direction[k][0], -L * ps.direction[k][1], COLOURS.accent, 2.2);
      }
      break;
    case 2:
      for (let i = 0; i < n; i++) {
        const q = toScreen(v, def[2 * i], def[2 * i + 1]);
        const a = ps.vertexAngle[i];
        const r0 = ps.restVertexNormal[i];
        const t: V2 = [Math.cos(a) * r0[0] - Math.sin(a) * r0[1], Math.sin(a) * r0[0] + Math.cos(a) * r0[1]];
        arrow(p, q[0], q[1], L * ps.vertexNormal[i][0], -L * ps.vertexNormal[i][1], COLOURS.rest, 1.5);
        arrow(p, q[0], q[1], L * t[0], -L * t[1], COLOURS.accent, 2.2);
      }
      break;
    case 3:
      for (let k = 0; k < n; k++) {
        const b = (k + 1) % n;
        const e = ps.eta[k] / ps.scale;
        const colour = e > 1.0005 ? '#d22f27' : e < 0.9995 ? '#2f6fdf' : '#7a8699';
        const w = 2 + Math.min(6, 40 * Math.abs(e - 1));
        p.path([loopScreen(v, [def[2 * k], def[2 * k + 1], def[2 * b], def[2 * b + 1]])], false, { stroke: colour, width: w, alpha: 0.8 });
        const m = toScreen(v, ...midpoint(def, k));
        label(p, m[0] + 18 * ps.normal[k][0], m[1] - 18 * ps.normal[k][1] + 4, `λ ${ps.lambda[k].toFixed(2)} η ${ps.eta[k].toFixed(2)}`, colour, 10);
      }
      break;
    case 4:
    case 5: {
      const values = s.step === 4 ? ps.magnitude : ps.balanced;
      const colour = s.step === 4 ? COLOURS.traction : COLOURS.balanced;
      for (let k = 0; k < n; k++) {
        const m = toScreen(v, ...midpoint(def, k));
        const len = (L * values[k]) / scaleForce;
        arrow(p, m[0], m[1], len * ps.direction[k][0], -len * ps.direction[k][1], colour, 2.2);
      }
      if (s.step === 5) {
        const c = toScreen(v, ps.centroid[0], ps.centroid[1]);
        let perimeter = 0;
        for (const l of ps.restLength) perimeter += l;
        const f = ps.netForce;
        // Saturating length: small forces stay visible, large ones stay on the panel.
        const size = Math.hypot(f[0], f[1]);
        const len = size > 0 ? (80 * size) / (size + 0.002 * scaleForce * perimeter) / size : 0;
        arrow(p, c[0], c[1], len * f[0], -len * f[1], '#d22f27', 3);
        label(p, c[0], c[1] + 30, `net force before: (${f[0].toFixed(3)}, ${f[1].toFixed(3)}), after: 0`, '#d22f27', 11);
      }
      break;
    }
    case 6: {
      if (s.probe >= 0 && s.deformedProbe) {
        const q = toScreen(v, s.deformedProbe[0], s.deformedProbe[1]);
        p.circle(q[0], q[1], 9, { stroke: COLOURS.accent, width: 2.5 });
        p.segments([q[0] - 14, q[1], q[0] + 14, q[1], q[0], q[1] - 14, q[0], q[1] + 14], { stroke: COLOURS.accent, width: 1.5 });
        label(p, q[0], q[1] - 16, 'x̃ = M⁻¹[…]', COLOURS.accent, 12);
      }
      break;
    }
  }
}

/** Draws a whole panel. */
export function drawPanel(p: Painter, v: View, s: Scene, d: PanelData, isSomigliana: boolean): void {
  p.clear(COLOURS.background);
  // Axes through the origin.
  p.segments([0, v.cy, v.width, v.cy, v.cx, 0, v.cx, v.height], { stroke: COLOURS.axis, width: 1 });
  const n = s.rest.length / 2;

  if (s.mode === 'draw') {
    const pts = loopScreen(v, s.drawing);
    if (s.cursor && pts.length) pts.push(...toScreen(v, s.cursor[0], s.cursor[1]));
    p.path([pts], false, { stroke: COLOURS.cage, width: 2 });
    // Live validation while drawing: segments (the rubber band included) that cross are red.
    const open = findDefects(pts, false);
    const m = pts.length / 2;
    for (const [a, b] of open.crossings) {
      for (const k of [a, b]) {
        if (k + 1 < m) p.segments([pts[2 * k], pts[2 * k + 1], pts[2 * k + 2], pts[2 * k + 3]], { stroke: COLOURS.invalid, width: 5, alpha: 0.85 });
      }
    }
    if (open.crossings.length) label(p, v.width / 2, v.height - 32, 'these edges cross: the cage would be rejected', COLOURS.invalid, 12);
    for (let i = 0; i < s.drawing.length; i += 2) {
      const q = toScreen(v, s.drawing[i], s.drawing[i + 1]);
      p.circle(q[0], q[1], i === 0 ? 9 : 5, { fill: i === 0 ? 'rgba(233, 128, 75, 0.35)' : COLOURS.handle, stroke: i === 0 ? COLOURS.accent : COLOURS.cage, width: 2 });
    }
    label(p, v.width / 2, v.height - 14, 'click to add vertices · click the first vertex to close · Esc cancels', COLOURS.muted, 12);
    drawTitle(p, d, 'drawing a cage');
    return;
  }

  if (s.valid && s.mesh && d.out) {
    // Rest cage, faint and dashed, under everything.
    p.path([loopScreen(v, s.rest)], true, { stroke: COLOURS.rest, width: 1, dash: [5, 4] });
    const screen = meshScreen(v, d.out, s.mesh.points.length / 2);
    if (s.overlays.field && d.heat) drawHeat(p, s, d.heat, screen, isSomigliana ? 0.45 : 0.92);
    else drawContent(p, v, s, d, screen);
    if (s.overlays.field && isSomigliana) drawMatrixField(p, v, s, screen);
    if (isSomigliana && s.overlays.ghost && s.pose && s.step !== 0) {
      p.path([loopScreen(v, s.pose.registered)], true, { stroke: COLOURS.ghost, width: 1.5, dash: [6, 4], alpha: 0.7 });
    }
  }

  // The cage being deformed (or edited), with its defects.
  const cageLoop = loopScreen(v, s.deformed);
  p.path([cageLoop], true, { stroke: s.valid ? COLOURS.cage : COLOURS.invalid, width: s.valid ? 2 : 1.5 });
  const bad = new Set<number>();
  for (const [a, b] of s.defects.crossings) bad.add(a).add(b);
  for (const k of s.defects.shortEdges) bad.add(k);
  for (const k of bad) {
    const b = (k + 1) % n;
    p.path([loopScreen(v, [s.deformed[2 * k], s.deformed[2 * k + 1], s.deformed[2 * b], s.deformed[2 * b + 1]])], false, {
      stroke: COLOURS.invalid,
      width: 5,
      alpha: 0.85,
    });
  }
  if (s.pick.kind === 'edge' && s.pick.index < n) {
    const k = s.pick.index;
    const b = (k + 1) % n;
    p.path([loopScreen(v, [s.deformed[2 * k], s.deformed[2 * k + 1], s.deformed[2 * b], s.deformed[2 * b + 1]])], false, { stroke: COLOURS.accent, width: 5 });
  }

  if (s.valid && s.pose) {
    if (s.overlays.normals) {
      for (let k = 0; k < n; k++) {
        const m = toScreen(v, ...midpoint(s.deformed, k));
        arrow(p, m[0], m[1], 22 * s.pose.normal[k][0], -22 * s.pose.normal[k][1], COLOURS.normal, 1.6);
      }
    }
    if (isSomigliana && s.overlays.tractions) {
      const cd = 2 / (1 - 2 * s.nu);
      for (let k = 0; k < n; k++) {
        const m = toScreen(v, ...midpoint(s.deformed, k));
        const len = (30 * s.pose.balanced[k]) / cd;
        arrow(p, m[0], m[1], len * s.pose.direction[k][0], -len * s.pose.direction[k][1], COLOURS.balanced, 2);
      }
    }
    if (isSomigliana) drawStep(p, v, s);
  }

  for (let i = 0; i < n; i++) {
    const q = toScreen(v, s.deformed[2 * i], s.deformed[2 * i + 1]);
    const chosen = s.pick.kind === 'vertex' && s.pick.index === i;
    const hot = i === s.active || i === s.hover;
    p.circle(q[0], q[1], hot ? 7 : 5.5, { fill: chosen ? COLOURS.accent : hot ? COLOURS.cage : COLOURS.handle, stroke: s.valid ? COLOURS.cage : COLOURS.invalid, width: 2 });
  }
  if (!s.valid) label(p, v.width / 2, v.height - 14, s.invalidMessage, COLOURS.invalid, 12);
  else if (d.note) label(p, v.width / 2, v.height - 14, d.note, COLOURS.muted, 11);
  drawTitle(p, d, d.readout);
}

function drawTitle(p: Painter, d: PanelData, line: string): void {
  p.text(12, 22, d.title, { colour: COLOURS.ink, size: 15, bold: true, halo: true });
  p.text(12, 40, line, { colour: COLOURS.muted, size: 11, halo: true });
}

export type { Style };
