// The 2D page's scene, in world units (y up): the cage, a rounded rectangle, and the shape
// inside it, a smaller rounded rectangle cut into a checkered triangle grid.

/** The cage: a rounded rectangle (half width, half height, corner radius) with 3 vertices per corner. */
export const CAGE = { halfW: 1.2, halfH: 0.8, radius: 0.4, perCorner: 3 };
/** The shape: a smaller rounded rectangle with the same corner centres, inset by 0.2. */
export const SHAPE = { halfW: 1.0, halfH: 0.6, radius: 0.2, perCorner: 9 };
/** Spacing of the shape's triangle grid, and grid cells per checker square. */
const GRID = 0.05;
const CHECKER = 4;

/** A counter-clockwise rounded rectangle centred at the origin, `perCorner` points per corner arc. */
export function roundedRectangle(r: { halfW: number; halfH: number; radius: number; perCorner: number }): Float64Array {
  const { halfW, halfH, radius, perCorner } = r;
  const corners: [number, number, number][] = [
    [halfW - radius, -halfH + radius, -90], // bottom right; its arc starts pointing down
    [halfW - radius, halfH - radius, 0],
    [-halfW + radius, halfH - radius, 90],
    [-halfW + radius, -halfH + radius, 180],
  ];
  const out: number[] = [];
  for (const [cx, cy, start] of corners) {
    for (let k = 0; k < perCorner; k++) {
      const a = ((start + (90 * k) / (perCorner - 1)) * Math.PI) / 180;
      out.push(cx + radius * Math.cos(a), cy + radius * Math.sin(a));
    }
  }
  return Float64Array.from(out);
}

/** A triangulated shape: flat xy vertices, 3 indices per triangle (counter-clockwise), a checker colour (0/1) per triangle. */
export interface Shape {
  points: Float64Array;
  triangles: Uint32Array;
  colours: Uint8Array;
}

/** Clips a convex polygon (array of [x, y]) by a convex counter-clockwise polygon (Sutherland–Hodgman). */
function clipConvex(subject: [number, number][], clip: Float64Array): [number, number][] {
  let poly = subject;
  const n = clip.length / 2;
  for (let e = 0; e < n && poly.length > 0; e++) {
    const ax = clip[2 * e];
    const ay = clip[2 * e + 1];
    const bx = clip[(2 * e + 2) % clip.length];
    const by = clip[(2 * e + 3) % clip.length];
    const side = ([x, y]: [number, number]): number => (bx - ax) * (y - ay) - (by - ay) * (x - ax);
    const next: [number, number][] = [];
    for (let i = 0; i < poly.length; i++) {
      const p = poly[i];
      const q = poly[(i + 1) % poly.length];
      const sp = side(p);
      const sq = side(q);
      if (sp >= 0) next.push(p);
      if ((sp >= 0) !== (sq >= 0)) {
        const t = sp / (sp - sq);
        next.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
      }
    }
    poly = next;
  }
  return poly;
}

/**
 * A regular grid of square cells clipped to the convex `outline`, each clipped cell split into
 * a triangle fan; vertices shared between cells are merged. Coloured as a checkerboard.
 */
export function buildShape(outline: Float64Array): Shape {
  let minX = Infinity;
  let minY = Infinity;
  let maxX = -Infinity;
  let maxY = -Infinity;
  for (let i = 0; i < outline.length; i += 2) {
    minX = Math.min(minX, outline[i]);
    maxX = Math.max(maxX, outline[i]);
    minY = Math.min(minY, outline[i + 1]);
    maxY = Math.max(maxY, outline[i + 1]);
  }
  const nx = Math.ceil((maxX - minX) / GRID - 1e-9);
  const ny = Math.ceil((maxY - minY) / GRID - 1e-9);

  const points: number[] = [];
  const triangles: number[] = [];
  const colours: number[] = [];
  const index = new Map<string, number>();
  const vertex = ([x, y]: [number, number]): number => {
    const key = `${Math.round(x * 1e7)},${Math.round(y * 1e7)}`;
    let k = index.get(key);
    if (k === undefined) {
      k = points.length / 2;
      index.set(key, k);
      points.push(x, y);
    }
    return k;
  };
  const MIN_AREA = 1e-6 * GRID * GRID;
  for (let j = 0; j < ny; j++) {
    for (let i = 0; i < nx; i++) {
      const x0 = minX + i * GRID;
      const y0 = minY + j * GRID;
      const cell = clipConvex(
        [
          [x0, y0],
          [x0 + GRID, y0],
          [x0 + GRID, y0 + GRID],
          [x0, y0 + GRID],
        ],
        outline,
      );
      const colour = (Math.floor(i / CHECKER) + Math.floor(j / CHECKER)) % 2;
      for (let k = 1; k + 1 < cell.length; k++) {
        const [a, b, c] = [cell[0], cell[k], cell[k + 1]];
        const area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        if (area <= MIN_AREA) continue; // a sliver where a corner arc grazes the cell
        const t = [vertex(a), vertex(b), vertex(c)];
        if (t[0] === t[1] || t[1] === t[2] || t[0] === t[2]) continue;
        triangles.push(...t);
        colours.push(colour);
      }
    }
  }
  return { points: Float64Array.from(points), triangles: Uint32Array.from(triangles), colours: Uint8Array.from(colours) };
}
