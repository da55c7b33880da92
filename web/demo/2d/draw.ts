// Drawing the 2D page on its canvas: a background grid, the checkered shape, the rest and the
// deformed cage, and the handles. World units map to CSS pixels through the `View2D`, y down.

/** The world-to-pixel map: the origin at (cx, cy), `scale` pixels per unit; the canvas's CSS size. */
export interface View2D {
  cx: number;
  cy: number;
  scale: number;
  width: number;
  height: number;
}

export interface Point2 {
  x: number;
  y: number;
}

/** Handle radius, CSS pixels. */
const HANDLE_RADIUS = 6;

export const COLOURS = {
  background: '#f4f5f8',
  backgroundGrid: '#e4e7ee',
  checker: ['#e9804b', '#f8dcc0'] as const,
  meshEdge: 'rgba(110, 55, 20, 0.14)',
  restCage: '#a3acbb',
  cage: '#2f6fdf',
  handleFill: '#ffffff',
  handleActive: '#2f6fdf',
};

export function toScreen(v: View2D, x: number, y: number): Point2 {
  return { x: v.cx + v.scale * x, y: v.cy - v.scale * y };
}

export function toWorld(v: View2D, x: number, y: number): Point2 {
  return { x: (x - v.cx) / v.scale, y: (v.cy - y) / v.scale };
}

/** Grid lines every quarter unit, through the origin (none when they would be closer than 4 px). */
export function drawBackgroundGrid(ctx: CanvasRenderingContext2D, view: View2D): void {
  const step = view.scale * 0.25;
  if (step < 4) return;
  ctx.beginPath();
  for (let x = view.cx % step; x < view.width; x += step) {
    ctx.moveTo(Math.round(x) + 0.5, 0);
    ctx.lineTo(Math.round(x) + 0.5, view.height);
  }
  for (let y = view.cy % step; y < view.height; y += step) {
    ctx.moveTo(0, Math.round(y) + 0.5);
    ctx.lineTo(view.width, Math.round(y) + 0.5);
  }
  ctx.strokeStyle = COLOURS.backgroundGrid;
  ctx.lineWidth = 1;
  ctx.stroke();
}

/**
 * The deformed shape: `positions` (world, flat xy) is mapped into `screen`, then the triangles
 * are filled in their checker colour and their edges stroked.
 */
export function drawShape(
  ctx: CanvasRenderingContext2D,
  view: View2D,
  shape: { triangles: Uint32Array; colours: Uint8Array },
  positions: Float32Array,
  screen: Float32Array,
): void {
  const { triangles, colours } = shape;
  for (let i = 0; i < positions.length; i += 2) {
    screen[i] = view.cx + view.scale * positions[i];
    screen[i + 1] = view.cy - view.scale * positions[i + 1];
  }
  // One path per colour: a single fill has no seams between its triangles.
  const fills = [new Path2D(), new Path2D()];
  const edges = new Path2D();
  for (let t = 0; t < colours.length; t++) {
    const a = 2 * triangles[3 * t];
    const b = 2 * triangles[3 * t + 1];
    const c = 2 * triangles[3 * t + 2];
    for (const path of [fills[colours[t]], edges]) {
      path.moveTo(screen[a], screen[a + 1]);
      path.lineTo(screen[b], screen[b + 1]);
      path.lineTo(screen[c], screen[c + 1]);
      path.closePath();
    }
  }
  fills.forEach((path, k) => {
    ctx.fillStyle = COLOURS.checker[k];
    ctx.fill(path);
  });
  ctx.strokeStyle = COLOURS.meshEdge;
  ctx.lineWidth = 0.75;
  ctx.lineJoin = 'round';
  ctx.stroke(edges);
}

/** A cage (world, flat xy) as a closed line. */
export function drawCage(ctx: CanvasRenderingContext2D, view: View2D, cage: Float64Array, colour: string, dash: number[], width: number): void {
  ctx.beginPath();
  for (let i = 0; i < cage.length; i += 2) {
    const p = toScreen(view, cage[i], cage[i + 1]);
    if (i === 0) ctx.moveTo(p.x, p.y);
    else ctx.lineTo(p.x, p.y);
  }
  ctx.closePath();
  ctx.setLineDash(dash);
  ctx.strokeStyle = colour;
  ctx.lineWidth = width;
  ctx.lineJoin = 'round';
  ctx.stroke();
  ctx.setLineDash([]);
}

/** The cage's handles; the `active` one (dragged or hovered) larger and filled. */
export function drawHandles(ctx: CanvasRenderingContext2D, view: View2D, cage: Float64Array, active: number): void {
  for (let i = 0; i < cage.length / 2; i++) {
    const p = toScreen(view, cage[2 * i], cage[2 * i + 1]);
    const on = i === active;
    ctx.beginPath();
    ctx.arc(p.x, p.y, on ? HANDLE_RADIUS + 2 : HANDLE_RADIUS, 0, 2 * Math.PI);
    ctx.fillStyle = on ? COLOURS.handleActive : COLOURS.handleFill;
    ctx.fill();
    ctx.strokeStyle = COLOURS.cage;
    ctx.lineWidth = 2;
    ctx.stroke();
  }
}
