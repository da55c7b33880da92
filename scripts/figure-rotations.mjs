#!/usr/bin/env node
// Writes docs/images/rotations-arc.png: the 2D bar of the quality benchmark bent 90° along an
// arc, deformed by Somigliana at β = 1 with the paper's vertex rotations (left) and with point
// rotations (right, docs/math.md#point-rotations). Both panels draw the deformed cage (black),
// the ideal images of the sample lattice (the exact arc map, grey) and the engine's deformed
// samples: blue inside the deformed cage, red outside. Needs `npm run build`; uses pngjs.
import { writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { PNG } from 'pngjs';
import * as Q from './quality-cases.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const lib = await import(join(root, 'dist', 'src', 'index.js'));
await lib.init();

const poly = Q.barPolygon();
const arc = Q.arcBend(Math.PI / 2);
const lattice = Q.lattice2(40, 10).pts;
const rest = lib.Cage.polygon(poly.flat());
const bent = poly.map(arc).flat();
const deformed = lib.Cage.polygon(bent);
const d = lib.CageDeformer.create(rest, lattice.flat(), { precision: 'f64' });
const panels = ['vertex', 'point'].map((rotations) => {
  const out = d.deformF64(bent, { blend: 1, rotations, bulging: 'none' });
  return { out, inside: deformed.inside(out) };
});
d.dispose();
rest.dispose();
deformed.dispose();
const ideal = lattice.map(arc).flat();

// Both panels share one view of the bent bar (with a margin for the points that leave it).
const all = [bent, ideal, ...panels.map((p) => p.out)];
const xs = all.flatMap((a) => Array.from(a).filter((_, i) => i % 2 === 0));
const ys = all.flatMap((a) => Array.from(a).filter((_, i) => i % 2 === 1));
const [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
const size = 420;
const pad = 16;
const scale = (size - 2 * pad) / Math.max(x1 - x0, y1 - y0);
const W = 2 * size;
const png = new PNG({ width: W, height: size });
png.data.fill(255);

function blend(px, py, rgb, a) {
  if (px < 0 || py < 0 || px >= W || py >= size) return;
  const i = 4 * (py * W + px);
  for (let k = 0; k < 3; k++) png.data[i + k] = Math.round(png.data[i + k] * (1 - a) + rgb[k] * a);
}
const toPixel = (panel, x, y) => [panel * size + pad + (x - x0) * scale, size - pad - (y - y0) * scale];
/** An anti-aliased disc of radius r at pixel (cx, cy). */
function disc(cx, cy, r, rgb) {
  for (let py = Math.floor(cy - r - 1); py <= Math.ceil(cy + r + 1); py++) {
    for (let px = Math.floor(cx - r - 1); px <= Math.ceil(cx + r + 1); px++) {
      const a = Math.min(1, Math.max(0, r + 0.5 - Math.hypot(px + 0.5 - cx, py + 0.5 - cy)));
      if (a > 0) blend(px, py, rgb, a);
    }
  }
}
/** A line of width w from a to b (pixels), drawn as overlapping discs. */
function line(a, b, w, rgb) {
  const n = Math.ceil(Math.hypot(b[0] - a[0], b[1] - a[1]) * 2) + 1;
  for (let k = 0; k <= n; k++) disc(a[0] + ((b[0] - a[0]) * k) / n, a[1] + ((b[1] - a[1]) * k) / n, w / 2, rgb);
}

const [grey, black, blue, red] = [[185, 185, 185], [20, 20, 20], [40, 90, 200], [220, 40, 30]];
panels.forEach((p, panel) => {
  const m = bent.length / 2;
  for (let k = 0; k < m; k++) {
    const j = (k + 1) % m;
    line(toPixel(panel, bent[2 * k], bent[2 * k + 1]), toPixel(panel, bent[2 * j], bent[2 * j + 1]), 1.6, black);
  }
  for (let i = 0; i < ideal.length / 2; i++) disc(...toPixel(panel, ideal[2 * i], ideal[2 * i + 1]), 1.6, grey);
  for (let i = 0; i < p.out.length / 2; i++) disc(...toPixel(panel, p.out[2 * i], p.out[2 * i + 1]), 2.1, p.inside[i] ? blue : red);
});
// A thin rule between the panels.
for (let py = 0; py < size; py++) blend(size, py, grey, 1);

const file = join(root, 'docs', 'images', 'rotations-arc.png');
writeFileSync(file, PNG.sync.write(png));
const outside = panels.map((p) => p.inside.filter((x) => !x).length);
process.stdout.write(`wrote ${file}: outside the deformed cage, vertex ${outside[0]} and point ${outside[1]} of ${lattice.length} samples\n`);
