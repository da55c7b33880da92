// Somigliana — 2D: a cage around a checkered, triangulated shape. Drag the cage's handles and
// the shape follows, deformed by Somigliana, Green or mean value coordinates computed once
// for the shape's vertices. This page uses only the library's public entry, as a user would.
import { init, Cage, CageDeformer, DEFAULT_PARAMS } from '../src/index.ts';
import type { DeformParams, Method } from '../src/index.ts';
import { COLOURS, drawBackgroundGrid, drawCage, drawHandles, drawShape, toScreen, toWorld } from './2d/draw.ts';
import type { Point2, View2D } from './2d/draw.ts';
import { buildShape, CAGE, roundedRectangle, SHAPE } from './2d/shape.ts';
import type { Shape } from './2d/shape.ts';
import { element, errorPanel, readDeformControls } from './common/page.ts';

/** Pixels per world unit: at most this fraction of the smaller side of the canvas… */
const ZOOM = 0.32;
/** …and small enough that this box (world units, centred on the origin) fits beside the toolbar. */
const VIEW_HALF = { x: CAGE.halfW * 1.3, y: CAGE.halfH * 1.6 };
/** Pick radius of a handle, CSS pixels. */
const HIT_RADIUS = 10;

// ---------------------------------------------------------------------------------------------
// Page elements

const el = <T extends HTMLElement>(id: string, type: new () => T): T => element('main2d', id, type);

const ui = {
  canvas: el('view', HTMLCanvasElement),
  toolbar: el('toolbar', HTMLFormElement),
  method: el('method', HTMLSelectElement),
  nu: el('nu', HTMLInputElement),
  blend: el('blend', HTMLInputElement),
  sigma: el('sigma', HTMLInputElement),
  nuValue: el('nu-value', HTMLOutputElement),
  blendValue: el('blend-value', HTMLOutputElement),
  sigmaValue: el('sigma-value', HTMLOutputElement),
  bulging: el('bulging', HTMLSelectElement),
  rotations: el('rotations', HTMLSelectElement),
  reset: el('reset', HTMLButtonElement),
  status: el('status', HTMLDivElement),
  error: el('error', HTMLDivElement),
  errorTitle: el('error-title', HTMLElement),
  errorMessage: el('error-message', HTMLSpanElement),
  errorClose: el('error-close', HTMLButtonElement),
};

/** Shows an error in the page's error panel (and in the console, for developers). */
const showError = errorPanel(
  { panel: ui.error, title: ui.errorTitle, message: ui.errorMessage, close: ui.errorClose },
  { logAll: true },
).show;

// ---------------------------------------------------------------------------------------------
// Test hooks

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
  private view: View2D = { cx: 0, cy: 0, scale: 1, width: 0, height: 0 };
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
    this.params = readDeformControls(ui);
  }

  private reset(): void {
    this.deformed.set(this.rest);
    this.drag = null;
    this.deform();
  }

  // --- input -----------------------------------------------------------------------------------

  private bindEvents(): void {
    ui.method.addEventListener('change', () => this.setMethod(ui.method.value as Method));
    for (const input of [ui.nu, ui.blend, ui.sigma, ui.bulging, ui.rotations]) {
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
    return toScreen(this.view, x, y);
  }

  private toWorld(x: number, y: number): Point2 {
    return toWorld(this.view, x, y);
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
    drawBackgroundGrid(ctx, view);
    drawCage(ctx, view, this.rest, COLOURS.restCage, [5, 5], 1);
    drawShape(ctx, view, this.shape, this.positions, this.screen);
    drawCage(ctx, view, this.deformed, COLOURS.cage, [], 2);
    drawHandles(ctx, view, this.deformed, this.drag?.index ?? this.hover);
    this.updateStatus();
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
