// Draws one panel of the teaching tool (MVC, Green or Somigliana) through a Painter, so that the
// live canvas, the PNG and the SVG export are the same picture.

import { findDefects } from './geometry.ts';
import type { Painter } from './painter.ts';
import { drawColourBar, drawHeat, drawHighlight, drawLegend, drawMatrixField, drawStep } from './overlays.ts';
import type { LabelBox, LegendItem } from './overlays.ts';
import { arrow, COLOURS, label, loopScreen, meshScreen, midpoint, toScreen } from './scene.ts';
import type { PanelData, Scene, View } from './scene.ts';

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

/** What a panel's draw placed: its legend, its colour bar's range, step 4's labels. */
export interface PanelDrawn {
  legend: LegendItem[];
  bar: { min: number; max: number } | null;
  labels: { shown: LabelBox[]; total: number } | null;
}

/** The overlays' looks, shared by the drawing and the legend. */
const NORMAL_LOOK = { colour: COLOURS.normal, width: 1.4, dash: [4, 3] };
const TRACTION_LOOK = { colour: COLOURS.balanced, width: 3 };

/** Draws a whole panel. */
export function drawPanel(p: Painter, v: View, s: Scene, d: PanelData, isSomigliana: boolean): PanelDrawn {
  const drawn: PanelDrawn = { legend: [], bar: null, labels: null };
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
    return drawn;
  }

  if (s.valid && s.mesh && d.out) {
    // Rest cage, faint and dashed, under everything.
    p.path([loopScreen(v, s.rest)], true, { stroke: COLOURS.rest, width: 1, dash: [5, 4] });
    const screen = meshScreen(v, d.out, s.mesh.points.length / 2);
    if (s.overlays.field && d.heat) {
      drawHeat(p, s, d.heat, screen, isSomigliana ? 0.45 : 0.92);
      let min = Infinity;
      let max = -Infinity;
      for (const x of d.heat) {
        min = Math.min(min, x);
        max = Math.max(max, x);
      }
      drawn.bar = { min, max };
    } else drawContent(p, v, s, d, screen);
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
        arrow(p, m[0], m[1], 22 * s.pose.normal[k][0], -22 * s.pose.normal[k][1], NORMAL_LOOK.colour, NORMAL_LOOK.width, NORMAL_LOOK.dash);
      }
      drawn.legend.push({ label: 'normals nₖ (unit, outward)', arrow: true, ...NORMAL_LOOK });
    }
    if (isSomigliana && s.overlays.tractions) {
      const cd = 2 / (1 - 2 * s.nu);
      for (let k = 0; k < n; k++) {
        const m = toScreen(v, ...midpoint(s.deformed, k));
        const len = (30 * s.pose.balanced[k]) / cd;
        arrow(p, m[0], m[1], len * s.pose.direction[k][0], -len * s.pose.direction[k][1], TRACTION_LOOK.colour, TRACTION_LOOK.width);
      }
      drawn.legend.push({ label: 'tractions m′ₖ tₖ (rest: 30 px)', arrow: true, ...TRACTION_LOOK });
    }
    if (isSomigliana) {
      drawn.labels = drawStep(p, v, s);
      drawHighlight(p, v, s);
    }
  }

  for (let i = 0; i < n; i++) {
    const q = toScreen(v, s.deformed[2 * i], s.deformed[2 * i + 1]);
    const chosen = s.pick.kind === 'vertex' && s.pick.index === i;
    const hot = i === s.active || i === s.hover;
    p.circle(q[0], q[1], hot ? 7 : 5.5, { fill: chosen ? COLOURS.accent : hot ? COLOURS.cage : COLOURS.handle, stroke: s.valid ? COLOURS.cage : COLOURS.invalid, width: 2 });
  }
  if (!s.valid) label(p, v.width / 2, v.height - 14, s.invalidMessage, COLOURS.invalid, 12);
  else if (d.note) label(p, v.width / 2, v.height - 14, d.note, COLOURS.muted, 11);
  if (drawn.legend.length) {
    drawn.legend.unshift({ label: 'rest cage', arrow: false, colour: COLOURS.rest, width: 1, dash: [5, 4] });
    drawLegend(p, v, drawn.legend);
  }
  if (drawn.bar) drawColourBar(p, v, drawn.bar.min, drawn.bar.max, d.heatName);
  drawTitle(p, d, d.readout);
  return drawn;
}

function drawTitle(p: Painter, d: PanelData, line: string): void {
  p.text(12, 22, d.title, { colour: COLOURS.ink, size: 15, bold: true, halo: true });
  // A narrow panel keeps the readout's first parts whole rather than cutting the line.
  const parts = line.split(' · ');
  while (parts.length > 1 && p.measure(parts.join(' · '), 11) > p.width - 24) parts.pop();
  p.text(12, 40, parts.join(' · '), { colour: COLOURS.muted, size: 11, halo: true });
}
