// The teaching tool's artwork: the outline of a text glyph, traced from a rasterized glyph
// (marching squares), and the default picture. Raster pixels, y down.

/** Closed loops (flat xy in raster pixels, y down) of the glyph `text` rendered at `size` px. */
export function traceGlyph(text: string, size: number, font = 'bold serif'): Float64Array[] {
  const w = Math.ceil(size * 1.2);
  const h = Math.ceil(size * 1.2);
  const canvas = document.createElement('canvas');
  canvas.width = w;
  canvas.height = h;
  const ctx = canvas.getContext('2d', { willReadFrequently: true });
  if (!ctx) return [];
  ctx.fillStyle = '#000';
  ctx.textAlign = 'center';
  ctx.textBaseline = 'middle';
  ctx.font = `${size}px ${font}`;
  ctx.fillText(text, w / 2, h / 2);
  const alpha = ctx.getImageData(0, 0, w, h).data;
  const on = (x: number, y: number): boolean => x >= 0 && y >= 0 && x < w && y < h && alpha[4 * (y * w + x) + 3] >= 128;
  // Crossing points live on the grid edges between pixel centres; an edge id names each one.
  const stride = w + 3;
  const hId = (x: number, y: number): number => 2 * (y * stride + x); // between (x, y) and (x+1, y)
  const vId = (x: number, y: number): number => 2 * (y * stride + x) + 1; // between (x, y) and (x, y+1)
  const pos = new Map<number, [number, number]>();
  const links = new Map<number, number[]>();
  const link = (a: number, b: number): void => {
    (links.get(a) ?? links.set(a, []).get(a)!).push(b);
    (links.get(b) ?? links.set(b, []).get(b)!).push(a);
  };
  for (let y = -1; y < h; y++) {
    for (let x = -1; x < w; x++) {
      const c = [on(x, y), on(x + 1, y), on(x + 1, y + 1), on(x, y + 1)];
      const edges: number[] = [];
      const ex = x + 1;
      const ey = y + 1; // shift by one so that ids stay non-negative
      if (c[0] !== c[1]) edges.push(hId(ex, ey)), pos.set(hId(ex, ey), [x + 0.5, y]);
      if (c[1] !== c[2]) edges.push(vId(ex + 1, ey)), pos.set(vId(ex + 1, ey), [x + 1, y + 0.5]);
      if (c[2] !== c[3]) edges.push(hId(ex, ey + 1)), pos.set(hId(ex, ey + 1), [x + 0.5, y + 1]);
      if (c[3] !== c[0]) edges.push(vId(ex, ey)), pos.set(vId(ex, ey), [x, y + 0.5]);
      if (edges.length === 2) link(edges[0], edges[1]);
      else if (edges.length === 4) {
        link(edges[0], edges[1]);
        link(edges[2], edges[3]);
      }
    }
  }
  const seen = new Set<number>();
  const loops: Float64Array[] = [];
  for (const startId of links.keys()) {
    if (seen.has(startId)) continue;
    const loop: number[] = [];
    let prev = -1;
    let cur = startId;
    while (!seen.has(cur)) {
      seen.add(cur);
      const p = pos.get(cur)!;
      loop.push(p[0], p[1]);
      const next = (links.get(cur) ?? []).find((q) => q !== prev && !seen.has(q));
      if (next === undefined) break;
      prev = cur;
      cur = next;
    }
    if (loop.length >= 16) loops.push(smoothLoop(Float64Array.from(loop), 2, 3));
  }
  return loops;
}

/** Neighbour-averages a closed loop `passes` times, then keeps every `keep`-th point. */
function smoothLoop(p: Float64Array, passes: number, keep: number): Float64Array {
  let cur = p;
  const n = p.length / 2;
  for (let s = 0; s < passes; s++) {
    const next = new Float64Array(cur.length);
    for (let i = 0; i < n; i++) {
      const a = (i + n - 1) % n;
      const b = (i + 1) % n;
      next[2 * i] = 0.25 * cur[2 * a] + 0.5 * cur[2 * i] + 0.25 * cur[2 * b];
      next[2 * i + 1] = 0.25 * cur[2 * a + 1] + 0.5 * cur[2 * i + 1] + 0.25 * cur[2 * b + 1];
    }
    cur = next;
  }
  const out: number[] = [];
  for (let i = 0; i < n; i += keep) out.push(cur[2 * i], cur[2 * i + 1]);
  return Float64Array.from(out);
}

// ---------------------------------------------------------------------------------------------
// The project's default picture.

/** A 512×512 picture drawn by the page: sky, sun, hills, a house, a checker frame and a label. */
export function defaultPicture(): HTMLCanvasElement {
  const c = document.createElement('canvas');
  c.width = 512;
  c.height = 512;
  const g = c.getContext('2d')!;
  const sky = g.createLinearGradient(0, 0, 0, 512);
  sky.addColorStop(0, '#7fb8f0');
  sky.addColorStop(1, '#e8f3ff');
  g.fillStyle = sky;
  g.fillRect(0, 0, 512, 512);
  g.fillStyle = '#ffd34d';
  g.beginPath();
  g.arc(380, 130, 58, 0, 2 * Math.PI);
  g.fill();
  g.fillStyle = '#5aa55a';
  g.beginPath();
  g.moveTo(0, 360);
  g.quadraticCurveTo(140, 270, 280, 350);
  g.quadraticCurveTo(400, 420, 512, 330);
  g.lineTo(512, 512);
  g.lineTo(0, 512);
  g.fill();
  g.fillStyle = '#c8553d';
  g.fillRect(110, 250, 150, 120);
  g.fillStyle = '#7d2e1f';
  g.beginPath();
  g.moveTo(95, 255);
  g.lineTo(185, 180);
  g.lineTo(275, 255);
  g.fill();
  g.fillStyle = '#ffe9a8';
  g.fillRect(135, 280, 36, 36);
  g.fillRect(200, 280, 36, 36);
  g.fillStyle = '#3b2a20';
  g.fillRect(168, 320, 34, 50);
  // Checker frame: straight lines that show bending clearly.
  for (let k = 0; k < 16; k++) {
    g.fillStyle = k % 2 ? '#1d2430' : '#ffffff';
    g.fillRect(32 * k, 0, 32, 16);
    g.fillRect(32 * k, 496, 32, 16);
    g.fillRect(0, 32 * k, 16, 32);
    g.fillRect(496, 32 * k, 16, 32);
  }
  g.strokeStyle = 'rgba(29, 36, 48, 0.35)';
  g.lineWidth = 2;
  for (let k = 64; k < 512; k += 64) {
    g.beginPath();
    g.moveTo(k, 16);
    g.lineTo(k, 496);
    g.moveTo(16, k);
    g.lineTo(496, k);
    g.stroke();
  }
  g.fillStyle = '#1d2430';
  g.font = 'bold 44px sans-serif';
  g.textAlign = 'center';
  g.fillText('Somigliana', 256, 470);
  return c;
}
