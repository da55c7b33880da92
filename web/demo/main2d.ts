// Somigliana — 2D: a cage around a checkered, triangulated shape. Drag the cage's handles and
// the shape follows, deformed by Somigliana, Green or mean value coordinates computed once
// for the shape's vertices. This page uses only the library's public entry, as a user would.
import { init, Cage, CageDeformer, DEFAULT_PARAMS, SomiglianaError } from '../src/index.ts';
import type { Bulging, DeformParams, Method } from '../src/index.ts';

// ---------------------------------------------------------------------------------------------
// Scene: world units, y up. The view maps them to CSS pixels, y down.

/** The cage: a rounded rectangle (half width, half height, corner radius) with 3 vertices per corner. */
const CAGE = { halfW: 1.2, halfH: 0.8, radius: 0.4, perCorner: 3 };
/** The shape: a smaller rounded rectangle with the same corner centres, inset by 0.2. */
const SHAPE = { halfW: 1.0, halfH: 0.6, radius: 0.2, perCorner: 9 };
/** Spacing of the shape's triangle grid, and grid cells per checker square. */
const GRID = 0.05;
const CHECKER = 4;
/** Pixels per world unit: at most this fraction of the smaller side of the canvas… */
const ZOOM = 0.32;
/** …and small enough that this box (world units, centred on the origin) fits beside the toolbar. */
const VIEW_HALF = { x: CAGE.halfW * 1.3, y: CAGE.halfH * 1.6 };
/** Handle radius and pick radius, CSS pixels. */
const HANDLE_RADIUS = 6;
const HIT_RADIUS = 10;

const COLOURS = {
  background: '#f4f5f8',
  backgroundGrid: '#e4e7ee',
  checker: ['#e9804b', '#f8dcc0'] as const,
  meshEdge: 'rgba(110, 55, 20, 0.14)',
  restCage: '#a3acbb',
  cage: '#2f6fdf',
  handleFill: '#ffffff',
  handleActive: '#2f6fdf',
};

/** A counter-clockwise rounded rectangle centred at the origin, `perCorner` points per corner arc. */
function roundedRectangle(r: { halfW: number; halfH: number; radius: number; perCorner: number }): Float64Array {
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
interface Shape {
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
function buildShape(outline: Float64Array): Shape {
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

// ---------------------------------------------------------------------------------------------
// Page elements

function element<T extends HTMLElement>(id: string, type: new () => T): T {
  const el = document.getElementById(id);
  if (!(el instanceof type)) throw new Error(`main2d: element #${id} is missing from the page`);
  return el;
}

const ui = {
  canvas: element('view', HTMLCanvasElement),
  toolbar: element('toolbar', HTMLFormElement),
  method: element('method', HTMLSelectElement),
  nu: element('nu', HTMLInputElement),
  blend: element('blend', HTMLInputElement),
  sigma: element('sigma', HTMLInputElement),
  nuValue: element('nu-value', HTMLOutputElement),
  blendValue: element('blend-value', HTMLOutputElement),
  sigmaValue: element('sigma-value', HTMLOutputElement),
  bulging: element('bulging', HTMLSelectElement),
  reset: element('reset', HTMLButtonElement),
  status: element('status', HTMLDivElement),
  error: element('error', HTMLDivElement),
  errorTitle: element('error-title', HTMLElement),
  errorMessage: element('error-message', HTMLSpanElement),
  errorClose: element('error-close', HTMLButtonElement),
};

/** Shows an error in the page's error panel (and in the console, for developers). */
function showError(e: unknown): void {
  const err = e instanceof Error ? e : new Error(String(e));
  ui.errorTitle.textContent = err instanceof SomiglianaError ? `${err.name} [${err.code}]` : err.name || 'Error';
  ui.errorMessage.textContent = err.message;
  ui.error.hidden = false;
  console.error(err);
}

function clearError(): void {
  ui.error.hidden = true;
}

ui.errorClose.addEventListener('click', clearError);
window.addEventListener('error', (ev) => showError(ev.error ?? ev.message));
window.addEventListener('unhandledrejection', (ev) => showError(ev.reason));

// ---------------------------------------------------------------------------------------------
// Test hooks

interface Point2 {
  x: number;
  y: number;
}

/** What the browser tests read; `ready` turns true after the first draw. */
interface TestHooks {
  ready: boolean;
  readonly method: Method;
  /** Cage handle positions, CSS pixels relative to the canvas. */
  cageScreen(): Point2[];
  /** Sum of all coordinates of the deformed shape. */
  shapeChecksum(): number;
}

declare global {
  interface Window {
    __somigliana?: TestHooks;
  }
}

// ---------------------------------------------------------------------------------------------
// The demo

class Demo2D {
  private readonly ctx: CanvasRenderingContext2D;
  private readonly cage: Cage;
  private readonly rest: Float64Array;
  private readonly shape: Shape;
  /** The deformed cage (world, rest vertex order). */
  private readonly deformed: Float64Array;
  /** The deformed shape (world), written in place by `deform`. */
  private readonly positions: Float32Array;
  /** The deformed shape in CSS pixels, refreshed on every draw. */
  private readonly screen: Float32Array;
  private deformer: CageDeformer | null = null;
  private method: Method;
  private params: Required<DeformParams> = { ...DEFAULT_PARAMS };
  private view = { cx: 0, cy: 0, scale: 1, width: 0, height: 0 };
  private drag: { index: number; pointerId: number; dx: number; dy: number } | null = null;
  private hover = -1;
  private drawPending = false;
  private precomputeMs = 0;
  private deformMs = 0;

  constructor(cage: Cage, rest: Float64Array) {
    const ctx = ui.canvas.getContext('2d');
    if (!ctx) throw new Error('main2d: this browser gives no 2D canvas context');
    this.ctx = ctx;
    this.cage = cage;
    this.rest = rest;
    this.deformed = Float64Array.from(rest);
    this.shape = buildShape(roundedRectangle(SHAPE));
    const inside = cage.inside(this.shape.points);
    const outside = inside.indexOf(0);
    if (outside >= 0) throw new Error(`main2d: shape vertex ${outside} is not strictly inside the cage`);
    this.positions = Float32Array.from(this.shape.points);
    this.screen = new Float32Array(this.positions.length);
    this.method = ui.method.value as Method;
    this.readControls();
    this.setMethod(this.method);
    this.bindEvents();
    this.resize();
  }

  /** Test hooks bound to this demo. */
  hooks(): TestHooks {
    const demo = this;
    return {
      ready: false,
      get method(): Method {
        return demo.method;
      },
      cageScreen: () => {
        const out: Point2[] = [];
        for (let i = 0; i < this.deformed.length; i += 2) out.push(this.toScreen(this.deformed[i], this.deformed[i + 1]));
        return out;
      },
      shapeChecksum: () => this.positions.reduce((s, v) => s + v, 0),
    };
  }

  // --- deformation -----------------------------------------------------------------------------

  /** Computes the coordinates of the shape for `method`; keeps the previous method on failure. */
  private setMethod(method: Method): void {
    const t0 = performance.now();
    let next: CageDeformer;
    try {
      next = CageDeformer.create(this.cage, this.shape.points, { method });
    } catch (e) {
      showError(e);
      ui.method.value = this.method;
      return;
    }
    this.precomputeMs = performance.now() - t0;
    this.deformer?.dispose();
    this.deformer = next;
    this.method = method;
    this.deform();
  }

  /** Deforms the shape for the current cage and parameters; on failure keeps the last shape. */
  private deform(): void {
    if (!this.deformer) return;
    const t0 = performance.now();
    try {
      this.deformer.deform(this.deformed, this.params, this.positions);
    } catch (e) {
      showError(e);
      return;
    }
    this.deformMs = performance.now() - t0;
    this.requestDraw();
  }

  private readControls(): void {
    this.params = {
      nu: Number(ui.nu.value),
      blend: Number(ui.blend.value),
      sigma: Number(ui.sigma.value),
      bulging: ui.bulging.value as Bulging,
    };
    ui.nuValue.textContent = this.params.nu.toFixed(2);
    ui.blendValue.textContent = this.params.blend.toFixed(2);
    ui.sigmaValue.textContent = this.params.sigma.toFixed(2);
  }

  private reset(): void {
    this.deformed.set(this.rest);
    this.drag = null;
    this.deform();
  }

  // --- input -----------------------------------------------------------------------------------

  private bindEvents(): void {
    ui.method.addEventListener('change', () => this.setMethod(ui.method.value as Method));
    for (const input of [ui.nu, ui.blend, ui.sigma, ui.bulging]) {
      input.addEventListener('input', () => {
        this.readControls();
        this.deform();
      });
    }
    ui.reset.addEventListener('click', () => this.reset());

    const canvas = ui.canvas;
    canvas.addEventListener('pointerdown', (ev) => {
      if (ev.button !== 0 || this.drag) return;
      const p = this.pointer(ev);
      const index = this.pick(p);
      if (index < 0) return;
      const h = this.toScreen(this.deformed[2 * index], this.deformed[2 * index + 1]);
      this.drag = { index, pointerId: ev.pointerId, dx: h.x - p.x, dy: h.y - p.y };
      canvas.setPointerCapture(ev.pointerId);
      canvas.classList.add('dragging');
      ev.preventDefault();
      this.requestDraw();
    });
    canvas.addEventListener('pointermove', (ev) => {
      const p = this.pointer(ev);
      if (this.drag && ev.pointerId === this.drag.pointerId) {
        const w = this.toWorld(p.x + this.drag.dx, p.y + this.drag.dy);
        this.deformed[2 * this.drag.index] = w.x;
        this.deformed[2 * this.drag.index + 1] = w.y;
        this.deform();
        return;
      }
      const hover = this.pick(p);
      if (hover !== this.hover) {
        this.hover = hover;
        canvas.classList.toggle('over-handle', hover >= 0);
        this.requestDraw();
      }
    });
    const end = (ev: PointerEvent): void => {
      if (!this.drag || ev.pointerId !== this.drag.pointerId) return;
      this.drag = null;
      canvas.classList.remove('dragging');
      if (canvas.hasPointerCapture(ev.pointerId)) canvas.releasePointerCapture(ev.pointerId);
      this.requestDraw();
    };
    canvas.addEventListener('pointerup', end);
    canvas.addEventListener('pointercancel', end);
    canvas.addEventListener('lostpointercapture', end);

    const observer = new ResizeObserver(() => this.resize());
    observer.observe(canvas);
    observer.observe(ui.toolbar);
  }

  private pointer(ev: PointerEvent): Point2 {
    const r = ui.canvas.getBoundingClientRect();
    return { x: ev.clientX - r.left, y: ev.clientY - r.top };
  }

  /** The handle nearest to `p` within `HIT_RADIUS`, or -1. */
  private pick(p: Point2): number {
    let best = -1;
    let bestD = HIT_RADIUS;
    for (let i = 0; i < this.deformed.length / 2; i++) {
      const h = this.toScreen(this.deformed[2 * i], this.deformed[2 * i + 1]);
      const d = Math.hypot(h.x - p.x, h.y - p.y);
      if (d <= bestD) {
        best = i;
        bestD = d;
      }
    }
    return best;
  }

  // --- view ------------------------------------------------------------------------------------

  private toScreen(x: number, y: number): Point2 {
    const v = this.view;
    return { x: v.cx + v.scale * x, y: v.cy - v.scale * y };
  }

  private toWorld(x: number, y: number): Point2 {
    const v = this.view;
    return { x: (x - v.cx) / v.scale, y: (v.cy - y) / v.scale };
  }

  private resize(): void {
    const canvas = ui.canvas;
    const width = canvas.clientWidth;
    const height = canvas.clientHeight;
    const dpr = window.devicePixelRatio || 1;
    canvas.width = Math.max(1, Math.round(width * dpr));
    canvas.height = Math.max(1, Math.round(height * dpr));
    // On a wide screen the drawing is centred in the space right of the toolbar.
    const left = width >= 640 ? Math.min(ui.toolbar.getBoundingClientRect().right, width / 2) : 0;
    const scale = Math.min(Math.min(width, height) * ZOOM, (width - left) / (2 * VIEW_HALF.x), height / (2 * VIEW_HALF.y));
    this.view = { cx: left + (width - left) / 2, cy: height / 2, scale: Math.max(scale, 1e-3), width, height };
    this.draw();
  }

  private requestDraw(): void {
    if (this.drawPending) return;
    this.drawPending = true;
    requestAnimationFrame(() => {
      this.drawPending = false;
      this.draw();
    });
  }

  // --- drawing ---------------------------------------------------------------------------------

  /** Draws everything now. */
  draw(): void {
    const { ctx, view } = this;
    const dpr = ui.canvas.width / Math.max(1, view.width);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.fillStyle = COLOURS.background;
    ctx.fillRect(0, 0, view.width, view.height);
    this.drawBackgroundGrid();
    this.drawCage(this.rest, COLOURS.restCage, [5, 5], 1);
    this.drawShape();
    this.drawCage(this.deformed, COLOURS.cage, [], 2);
    this.drawHandles();
    this.updateStatus();
  }

  private drawBackgroundGrid(): void {
    const { ctx, view } = this;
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

  private drawShape(): void {
    const { ctx, view, positions, screen } = this;
    const { triangles, colours } = this.shape;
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

  private drawCage(cage: Float64Array, colour: string, dash: number[], width: number): void {
    const { ctx } = this;
    ctx.beginPath();
    for (let i = 0; i < cage.length; i += 2) {
      const p = this.toScreen(cage[i], cage[i + 1]);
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

  private drawHandles(): void {
    const { ctx } = this;
    const active = this.drag?.index ?? this.hover;
    for (let i = 0; i < this.deformed.length / 2; i++) {
      const p = this.toScreen(this.deformed[2 * i], this.deformed[2 * i + 1]);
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

  private updateStatus(): void {
    const names: Record<Method, string> = { somigliana: 'Somigliana', green: 'Green', mvc: 'mean value' };
    const n = this.positions.length / 2;
    const t = this.shape.colours.length;
    ui.status.textContent =
      `${names[this.method]} · ${n} points, ${t} triangles, ${this.rest.length / 2} cage vertices · ` +
      `coordinates ${this.precomputeMs.toFixed(1)} ms · deform ${this.deformMs.toFixed(2)} ms`;
  }
}

// ---------------------------------------------------------------------------------------------

async function main(): Promise<void> {
  await init();
  const rest = roundedRectangle(CAGE);
  const cage = Cage.polygon(rest);
  const demo = new Demo2D(cage, rest);
  const hooks = demo.hooks();
  window.__somigliana = hooks;
  demo.draw();
  hooks.ready = true;
}

main().catch(showError);
