// The teaching tool's picture model: what one panel shows (`Scene`, `PanelData`), the mapping
// between world and panel pixels, the colours, and the small drawing helpers shared by
// render.ts and overlays.ts.

import type { Method } from '../../src/index.ts';
import type { Defects, GridMesh } from './geometry.ts';
import type { Painter } from './painter.ts';
import type { Pose, V2 } from './pose.ts';
import type { Highlight } from './explain.ts';

/** The three panels, left to right. */
export const METHODS: Method[] = ['mvc', 'green', 'somigliana'];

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
  /** What the heat map shows (φ, ψ, ½ tr T), named over the colour bar. */
  heatName: string;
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
  /** What a hovered glossary entry names. */
  highlight: Highlight | null;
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
  highlight: '#ffcc00',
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

export function loopScreen(v: View, flat: ArrayLike<number>): number[] {
  const out: number[] = [];
  for (let i = 0; i < flat.length; i += 2) out.push(...toScreen(v, flat[i], flat[i + 1]));
  return out;
}

/** An arrow from (x, y) by (dx, dy), all in screen pixels. */
export function arrow(p: Painter, x: number, y: number, dx: number, dy: number, colour: string, width = 2, dash?: number[]): void {
  const l = Math.hypot(dx, dy);
  if (!(l > 0.5)) return;
  const ux = dx / l;
  const uy = dy / l;
  const h = Math.min(8, 0.4 * l + 3);
  const tx = x + dx;
  const ty = y + dy;
  p.segments([x, y, tx - ux * h * 0.6, ty - uy * h * 0.6], { stroke: colour, width, dash });
  p.path([[tx, ty, tx - ux * h - uy * h * 0.45, ty - uy * h + ux * h * 0.45, tx - ux * h + uy * h * 0.45, ty - uy * h - ux * h * 0.45]], true, {
    fill: colour,
  });
}

export function label(p: Painter, x: number, y: number, s: string, colour: string = COLOURS.ink, size = 11): void {
  p.text(x, y, s, { colour, size, align: 'center', halo: true });
}

/** Screen positions of the mesh points (the first `mesh.points.length/2` of `out`). */
export function meshScreen(v: View, out: Float64Array, count: number): Float64Array {
  const s = new Float64Array(2 * count);
  for (let i = 0; i < count; i++) {
    s[2 * i] = v.cx + v.scale * out[2 * i];
    s[2 * i + 1] = v.cy - v.scale * out[2 * i + 1];
  }
  return s;
}

export function midpoint(c: Float64Array, k: number): V2 {
  const n = c.length / 2;
  const b = (k + 1) % n;
  return [(c[2 * k] + c[2 * b]) / 2, (c[2 * k + 1] + c[2 * b + 1]) / 2];
}
