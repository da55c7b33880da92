// The overlays of the teaching tool's panels: a coordinate function as a heat map, Somigliana's
// matrix-valued coordinates as a field of frames and arrows, and what each explanation step
// computes, drawn over the Somigliana panel.

import type { Painter } from './painter.ts';
import { edgeVector, vertexMatrix } from './fields.ts';
import type { V2 } from './pose.ts';
import { arrow, COLOURS, heatColour, label, loopScreen, midpoint, niceStep, toScreen } from './scene.ts';
import type { Scene, View } from './scene.ts';

export function drawHeat(p: Painter, s: Scene, values: Float64Array, screen: Float64Array, alpha: number): void {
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
export function drawMatrixField(p: Painter, v: View, s: Scene, screen: Float64Array): void {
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

/** A label's box on the panel, CSS pixels. */
export interface LabelBox {
  edge: number;
  x: number;
  y: number;
  width: number;
  height: number;
}

const overlaps = (a: LabelBox, b: LabelBox): boolean => a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;

/**
 * Step 4's "λ … η …" labels beside the edges: each tries a few places along its edge normal
 * (outside first) and is left out when every place would overlap a label already placed, the
 * panel's title or its edge; the table below the formula lists every edge.
 */
function placeStretchLabels(p: Painter, v: View, s: Scene): { shown: LabelBox[]; total: number } {
  const ps = s.pose!;
  const n = s.rest.length / 2;
  const size = 10;
  const shown: LabelBox[] = [];
  const blocked: LabelBox[] = [{ edge: -1, x: 0, y: 0, width: v.width, height: 46 }];
  // The handles stay clear, so that a label never sits where the user grabs a vertex.
  for (let i = 0; i < n; i++) {
    const q = toScreen(v, s.deformed[2 * i], s.deformed[2 * i + 1]);
    blocked.push({ edge: -1, x: q[0] - 8, y: q[1] - 8, width: 16, height: 16 });
  }
  // Longest edges first: their labels matter most and have the most room.
  const order = Array.from({ length: n }, (_, k) => k).sort((a, b) => ps.length[b] - ps.length[a]);
  for (const k of order) {
    const text = `λ ${ps.lambda[k].toFixed(2)} η ${ps.eta[k].toFixed(2)}`;
    const width = p.measure(text, size) + 4;
    const height = size + 4;
    const m = toScreen(v, ...midpoint(s.deformed, k));
    const nx = ps.normal[k][0];
    const ny = -ps.normal[k][1];
    for (const d of [16, 30, 46, -16]) {
      const cx = m[0] + d * nx;
      const cy = m[1] + d * ny;
      const box: LabelBox = { edge: k, x: cx - width / 2, y: cy - height / 2, width, height };
      if (box.x < 0 || box.y < 0 || box.x + width > v.width || box.y + height > v.height - 24) continue;
      if (shown.some((o) => overlaps(o, box)) || blocked.some((o) => overlaps(o, box))) continue;
      shown.push(box);
      const e = ps.eta[k] / ps.scale;
      const colour = e > 1.0005 ? '#d22f27' : e < 0.9995 ? '#2f6fdf' : '#5b6678';
      p.text(cx, cy + size / 2 - 1, text, { colour, size, align: 'center', halo: true });
      break;
    }
  }
  if (shown.length < n) p.text(v.width - 8, v.height - 30, `${shown.length}/${n} labels fit (all in the table)`, { colour: COLOURS.muted, size: 11, align: 'right', halo: true });
  return { shown, total: n };
}

/** The quantity a glossary entry names, drawn bold in yellow over the Somigliana panel. */
export function drawHighlight(p: Painter, v: View, s: Scene): void {
  const ps = s.pose;
  const h = s.highlight;
  if (!ps || !h) return;
  const n = s.rest.length / 2;
  const def = s.deformed;
  const hl = { stroke: COLOURS.highlight, width: 7, alpha: 0.8 };
  const L = 30;
  const mid = (k: number): V2 => toScreen(v, ...midpoint(def, k));
  switch (h) {
    case 'rest':
      p.path([loopScreen(v, s.rest)], true, hl);
      break;
    case 'deformed':
      p.path([loopScreen(v, def)], true, hl);
      for (let i = 0; i < n; i++) p.circle(...toScreen(v, def[2 * i], def[2 * i + 1]), 9, { fill: COLOURS.highlight, alpha: 0.8 });
      break;
    case 'registered':
      p.path([loopScreen(v, ps.registered)], true, hl);
      break;
    case 'centroids': {
      const a = toScreen(v, ...ps.restCentroid);
      const b = toScreen(v, ...ps.centroid);
      p.circle(a[0], a[1], 10, { fill: COLOURS.highlight, alpha: 0.85 });
      p.circle(b[0], b[1], 10, { fill: COLOURS.highlight, alpha: 0.85 });
      break;
    }
    case 'rotation': {
      const b = toScreen(v, ...ps.centroid);
      arrow(p, b[0], b[1], 40 * Math.cos(ps.angle), -40 * Math.sin(ps.angle), COLOURS.highlight, 6);
      break;
    }
    case 'edge-normals':
    case 'edge-rotations':
    case 'tractions':
    case 'balanced':
      for (let k = 0; k < n; k++) {
        const m = mid(k);
        const d = h === 'edge-normals' ? [ps.normal[k][0], ps.normal[k][1]] : ps.direction[k];
        const len = h === 'balanced' ? (L * ps.balanced[k]) / (2 / (1 - 2 * s.nu)) : h === 'tractions' ? (L * ps.magnitude[k]) / (2 / (1 - 2 * s.nu)) : L;
        arrow(p, m[0], m[1], len * d[0], -len * d[1], COLOURS.highlight, 6);
      }
      break;
    case 'vertex-normals':
    case 'vertex-rotations':
      for (let i = 0; i < n; i++) {
        const q = toScreen(v, def[2 * i], def[2 * i + 1]);
        const a = ps.vertexAngle[i];
        const r0 = ps.restVertexNormal[i];
        const d = h === 'vertex-normals' ? ps.vertexNormal[i] : [Math.cos(a) * r0[0] - Math.sin(a) * r0[1], Math.sin(a) * r0[0] + Math.cos(a) * r0[1]];
        arrow(p, q[0], q[1], L * d[0], -L * d[1], COLOURS.highlight, 6);
      }
      break;
    case 'edge-lengths':
    case 'stretch-labels':
      for (let k = 0; k < n; k++) {
        const b = (k + 1) % n;
        p.path([loopScreen(v, [def[2 * k], def[2 * k + 1], def[2 * b], def[2 * b + 1]])], false, hl);
      }
      break;
    case 'net-force': {
      const c = toScreen(v, ...ps.centroid);
      p.circle(c[0], c[1], 14, { stroke: COLOURS.highlight, width: 6, alpha: 0.85 });
      break;
    }
    case 'probe':
      if (s.deformedProbe) {
        const q = toScreen(v, ...s.deformedProbe);
        p.circle(q[0], q[1], 14, { fill: COLOURS.highlight, alpha: 0.8 });
      }
      break;
    case 'vertex-field':
    case 'edge-field': {
      // The chosen vertex (or edge) whose coordinate "field" shows.
      const k = s.pick.index;
      if (s.pick.kind === 'vertex' && k < n) p.circle(...toScreen(v, def[2 * k], def[2 * k + 1]), 14, { fill: COLOURS.highlight, alpha: 0.85 });
      else if (k < n) {
        const b = (k + 1) % n;
        p.path([loopScreen(v, [def[2 * k], def[2 * k + 1], def[2 * b], def[2 * b + 1]])], false, hl);
      }
      break;
    }
  }
}

/** One line of a panel's legend: a short sample of the stroke and what it means. */
export interface LegendItem {
  label: string;
  colour: string;
  dash?: number[];
  width: number;
  /** Drawn as an arrow (else as a line). */
  arrow: boolean;
}

/** The legend box at the panel's lower left. */
export function drawLegend(p: Painter, v: View, items: LegendItem[]): void {
  if (!items.length) return;
  const size = 11;
  const row = 16;
  const w = 44 + Math.max(...items.map((i) => p.measure(i.label, size)));
  const h = 8 + row * items.length;
  const x = 8;
  const y = v.height - 30 - h;
  p.path([[x, y, x + w, y, x + w, y + h, x, y + h]], true, { fill: 'rgba(255, 255, 255, 0.9)', stroke: COLOURS.axis, width: 1 });
  items.forEach((it, j) => {
    const cy = y + 4 + row * j + row / 2;
    if (it.arrow) arrow(p, x + 6, cy, 26, 0, it.colour, it.width, it.dash);
    else p.segments([x + 6, cy, x + 32, cy], { stroke: it.colour, width: it.width, dash: it.dash });
    p.text(x + 38, cy + 4, it.label, { colour: COLOURS.ink, size });
  });
}

/** A vertical colour bar at the panel's right edge for the heat map's range [min, max]. */
export function drawColourBar(p: Painter, v: View, min: number, max: number, name: string): void {
  const scale = max > 0 ? max : 1;
  const lo = Math.min(0, min);
  const hi = Math.max(max, lo + 1e-12);
  const x = v.width - 26;
  const top = 72;
  const bottom = v.height - 40;
  const steps = 48;
  for (let j = 0; j < steps; j++) {
    const y0 = bottom - ((bottom - top) * j) / steps;
    const y1 = bottom - ((bottom - top) * (j + 1)) / steps;
    const value = lo + ((hi - lo) * (j + 0.5)) / steps;
    const c = heatColour(value, scale);
    p.path([[x, y0, x + 12, y0, x + 12, y1, x, y1]], true, { fill: c, stroke: c, width: 0.5 });
  }
  p.path([[x, top, x + 12, top, x + 12, bottom, x, bottom]], true, { stroke: COLOURS.muted, width: 1 });
  p.text(x + 12, top - 20, name, { colour: COLOURS.muted, size: 11, align: 'right', halo: true });
  p.text(x + 12, top - 6, max.toFixed(3), { colour: COLOURS.ink, size: 10, align: 'right', halo: true });
  p.text(x + 12, bottom + 13, min.toFixed(3), { colour: COLOURS.ink, size: 10, align: 'right', halo: true });
  if (min < 0 && max > 0) {
    const y0 = bottom - ((bottom - top) * (0 - lo)) / (hi - lo);
    p.segments([x - 4, y0, x + 12, y0], { stroke: COLOURS.ink, width: 1 });
    p.text(x - 6, y0 + 4, '0', { colour: COLOURS.ink, size: 10, align: 'right', halo: true });
  }
}

/** What explanation step `s.step` computes, drawn over the Somigliana panel; step 4 returns its labels. */
export function drawStep(p: Painter, v: View, s: Scene): { shown: LabelBox[]; total: number } | null {
  const ps = s.pose;
  if (!ps) return null;
  let placed: { shown: LabelBox[]; total: number } | null = null;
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
      }
      placed = placeStretchLabels(p, v, s);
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
  return placed;
}
