// Somigliana — the 2D teaching tool. One cage, three deformers side by side (MVC | Green |
// Somigliana) on the same edit, with the coordinate functions, normals, tractions and the
// similarity fit drawn on demand, and an explanation panel that steps through spec §4 on the
// current cage. The deformations come from the library (its public entry, as a user would
// import it); the per-step numbers are recomputed for display in pipeline2.ts.

import 'katex/dist/katex.min.css';
import { init, Cage, CageDeformer, CageError, SomiglianaError } from '../../src/index.ts';
import type { Bulging, Method } from '../../src/index.ts';
import { STEPS, formulaHtml } from './explain.ts';
import { bounds, defaultPicture, findDefects, PRESETS, reversed, segmentDistance, traceGlyph, triangulateInside, twiceArea } from './geometry.ts';
import type { Defects, GridMesh } from './geometry.ts';
import { CanvasPainter, SvgPainter } from './painter.ts';
import { pose as computePose, solvePoint, tractionFactors } from './pipeline2.ts';
import type { Pose, V2 } from './pipeline2.ts';
import { drawPanel, toScreen, toWorld } from './render.ts';
import type { Content, Mode, PanelData, Pick, Scene, Texture, View } from './render.ts';

const METHODS: Method[] = ['mvc', 'green', 'somigliana'];
const TITLES: Record<Method, string> = { mvc: 'Mean value (MVC)', green: 'Green', somigliana: 'Somigliana' };
/** Half the side of the world box every panel shows. */
const WORLD_HALF = 1.45;
/** Grid cells across the cage's bounding box for the content mesh. */
const CELLS = 26;
const HIT = 10;

// ---------------------------------------------------------------------------------------------
// Page elements

function element<T extends HTMLElement>(id: string, type: new () => T): T {
  const el = document.getElementById(id);
  if (!(el instanceof type)) throw new Error(`teach: element #${id} is missing from the page`);
  return el;
}

const ui = {
  modeDraw: element('mode-draw', HTMLButtonElement),
  modeEdit: element('mode-edit', HTMLButtonElement),
  modeDeform: element('mode-deform', HTMLButtonElement),
  preset: element('preset', HTMLSelectElement),
  content: element('content', HTMLSelectElement),
  image: element('image', HTMLInputElement),
  pick: element('pick', HTMLSelectElement),
  field: element('show-field', HTMLInputElement),
  normals: element('show-normals', HTMLInputElement),
  tractions: element('show-tractions', HTMLInputElement),
  ghost: element('show-ghost', HTMLInputElement),
  nu: element('nu', HTMLInputElement),
  blend: element('blend', HTMLInputElement),
  sigma: element('sigma', HTMLInputElement),
  bulging: element('bulging', HTMLSelectElement),
  nuValue: element('nu-value', HTMLOutputElement),
  blendValue: element('blend-value', HTMLOutputElement),
  sigmaValue: element('sigma-value', HTMLOutputElement),
  reset: element('reset', HTMLButtonElement),
  exportPng: element('export-png', HTMLButtonElement),
  exportSvg: element('export-svg', HTMLButtonElement),
  stepPrev: element('step-prev', HTMLButtonElement),
  stepNext: element('step-next', HTMLButtonElement),
  stepButtons: element('step-buttons', HTMLSpanElement),
  stepTitle: element('step-title', HTMLHeadingElement),
  stepShows: element('step-shows', HTMLParagraphElement),
  stepFormula: element('step-formula', HTMLDivElement),
  stepNumbers: element('step-numbers', HTMLDivElement),
  validation: element('validation', HTMLElement),
  validationTitle: element('validation-title', HTMLDivElement),
  validationMessage: element('validation-message', HTMLDivElement),
  error: element('error', HTMLElement),
  errorTitle: element('error-title', HTMLHeadingElement),
  errorMessage: element('error-message', HTMLPreElement),
  canvases: {
    mvc: element('panel-mvc', HTMLCanvasElement),
    green: element('panel-green', HTMLCanvasElement),
    somigliana: element('panel-somigliana', HTMLCanvasElement),
  } as Record<Method, HTMLCanvasElement>,
};

const shownErrors: string[] = [];

/** Shows an error in the page's error panel. Library errors (typed, with a code) are expected user errors: no console. */
function showError(e: unknown): void {
  const err = e instanceof Error ? e : new Error(String(e));
  const title = err instanceof SomiglianaError ? `${err.name} [${err.code}]` : err.name || 'Error';
  ui.errorTitle.textContent = title;
  ui.errorMessage.textContent = err.message;
  ui.error.hidden = false;
  shownErrors.push(`${title}: ${err.message}`);
  if (!(err instanceof SomiglianaError)) console.error(err);
}

window.addEventListener('error', (ev) => showError(ev.error ?? ev.message));
window.addEventListener('unhandledrejection', (ev) => showError(ev.reason));

// ---------------------------------------------------------------------------------------------

interface Readout {
  area: number;
  flipped: number;
  pou: number;
  repro: number;
}

interface Validation {
  ok: boolean;
  code: string;
  message: string;
  reoriented: boolean;
  defects: Defects;
}

interface HeatStats {
  kind: 'vertex' | 'edge';
  index: number;
  min: number;
  max: number;
  negative: number;
}

interface Drag {
  method: Method;
  index: number;
  pointerId: number;
  x: number;
  y: number;
  moved: boolean;
}

function download(blob: Blob, name: string): void {
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

class Teach {
  rest: Float64Array = new Float64Array(0);
  deformed: Float64Array = new Float64Array(0);
  mode: Mode = 'deform';
  private previousMode: Mode = 'deform';
  drawing: number[] = [];
  private cursor: V2 | null = null;
  private cage: Cage | null = null;
  validation: Validation = { ok: false, code: '', message: '', reoriented: false, defects: { crossings: [], shortEdges: [] } };
  content: Content = 'picture';
  private mesh: GridMesh | null = null;
  private points = new Float64Array(0);
  private uv: Float64Array | null = null;
  private glyphLoops: { start: number; count: number }[] = [];
  private texture: Texture & { canvas: HTMLCanvasElement };
  private deformers: Partial<Record<Method, CageDeformer>> = {};
  private rows: Partial<Record<Method, Float64Array>> = {};
  private rowLength: Partial<Record<Method, number>> = {};
  out: Partial<Record<Method, Float64Array>> = {};
  params = { nu: 0.3, blend: 0, bulging: 'swept-volume' as Bulging, sigma: 0 };
  pick: Pick = { kind: 'vertex', index: 0 };
  overlays = { field: false, normals: false, tractions: false, ghost: true };
  step = 0;
  pose: Pose | null = null;
  private probe = -1;
  probeCheck: { x: V2; library: V2; recomputed: V2 } | null = null;
  readouts: Partial<Record<Method, Readout>> = {};
  heat: Partial<Record<Method, Float64Array | null>> = {};
  heatStats: Partial<Record<Method, HeatStats | null>> = {};
  views: Record<Method, View>;
  private drag: Drag | null = null;
  private hover = -1;
  private framePending = false;
  private rebuildPending = false;
  lastExport: { kind: string; bytes: number; text?: string } | null = null;
  draws = 0;

  get textureId(): string {
    return this.texture.id;
  }

  constructor() {
    const pic = defaultPicture();
    this.texture = { image: pic, canvas: pic, id: 'default', width: pic.width, height: pic.height };
    const blank = { cx: 0, cy: 0, scale: 1, width: 1, height: 1 };
    this.views = { mvc: { ...blank }, green: { ...blank }, somigliana: { ...blank } };
    this.buildStepButtons();
    this.bind();
    this.resize();
  }

  // --- the cage --------------------------------------------------------------------------------

  /**
   * Validates `rest` with the library (`Cage.polygon` throws a typed CageError) and, when it is
   * valid, makes it the rest cage (counter-clockwise: a clockwise loop is read backwards, the
   * deformed cage likewise) and recomputes the coordinates.
   */
  setRest(rest: Float64Array, deformed: Float64Array = Float64Array.from(rest)): void {
    this.cage?.dispose();
    this.cage = null;
    const defects = findDefects(rest);
    let reoriented = false;
    try {
      let cage = Cage.polygon(rest);
      if (cage.reoriented) {
        reoriented = true;
        cage.dispose();
        rest = reversed(rest);
        deformed = reversed(deformed);
        cage = Cage.polygon(rest);
      }
      this.cage = cage;
      this.validation = { ok: true, code: '', message: '', reoriented, defects: { crossings: [], shortEdges: [] } };
    } catch (e) {
      if (!(e instanceof CageError)) throw e;
      this.validation = { ok: false, code: e.code, message: e.message, reoriented: false, defects };
    }
    this.rest = rest;
    this.deformed = deformed;
    if (this.pick.index >= rest.length / 2) this.pick = { kind: 'vertex', index: 0 };
    this.showValidation();
    this.fillPickOptions();
    if (this.validation.ok) {
      this.build();
    } else {
      this.disposeDeformers();
      this.deformed = Float64Array.from(rest);
      if (this.mode === 'deform') this.setMode('edit');
      this.requestFrame();
    }
  }

  private showValidation(): void {
    const v = this.validation;
    const n = this.rest.length / 2;
    ui.validation.classList.toggle('bad', !v.ok);
    ui.validation.classList.toggle('note', v.ok && v.reoriented);
    if (v.ok) {
      ui.validationTitle.textContent = `valid cage · ${n} vertices · area ${(twiceArea(this.rest) / 2).toFixed(3)}`;
      ui.validationMessage.textContent = v.reoriented
        ? 'Orientation fixed: the cage was drawn clockwise, so its loop is read backwards (now counter-clockwise, outward normals point out).'
        : 'A simple polygon, counter-clockwise.';
    } else {
      const pairs = v.defects.crossings.map(([a, b]) => `edges ${a}–${(a + 1) % n} × ${b}–${(b + 1) % n}`);
      const short = v.defects.shortEdges.map((k) => `edge ${k}–${(k + 1) % n} has zero length`);
      ui.validationTitle.textContent = `CageError [${v.code}]`;
      ui.validationMessage.textContent = `${v.message}${pairs.length || short.length ? `\nhighlighted in red: ${[...pairs, ...short].join('; ')}` : ''}\nMove the vertices (“edit rest cage”) until the cage is valid.`;
    }
  }

  private fillPickOptions(): void {
    const n = this.rest.length / 2;
    const opts: string[] = [];
    for (let i = 0; i < n; i++) opts.push(`<option value="v${i}">vertex ${i}</option>`);
    for (let k = 0; k < n; k++) opts.push(`<option value="e${k}">edge ${k}–${(k + 1) % n}</option>`);
    ui.pick.innerHTML = opts.join('');
    ui.pick.value = `${this.pick.kind === 'vertex' ? 'v' : 'e'}${this.pick.index}`;
  }

  private disposeDeformers(): void {
    for (const m of METHODS) this.deformers[m]?.dispose();
    this.deformers = {};
    this.rows = {};
    this.out = {};
    this.pose = null;
    this.mesh = null;
  }

  /** Triangulates the content inside the cage and computes the three methods' coordinates. */
  private build(): void {
    const cage = this.cage;
    if (!cage) return;
    this.disposeDeformers();
    const mesh = triangulateInside(this.rest, CELLS, (pts) => cage.inside(pts));
    this.mesh = mesh;
    const glyph = this.glyphPoints(mesh, cage);
    const points = new Float64Array(mesh.points.length + glyph.points.length);
    points.set(mesh.points);
    points.set(glyph.points, mesh.points.length);
    this.points = points;
    const base = mesh.points.length / 2;
    this.glyphLoops = glyph.loops.map((l) => ({ start: base + l.start, count: l.count }));
    // Texture coordinates: the picture covers the rest cage's bounding square.
    const b = bounds(this.rest);
    const side = Math.max(b.maxX - b.minX, b.maxY - b.minY);
    const cx = (b.minX + b.maxX) / 2;
    const cy = (b.minY + b.maxY) / 2;
    const uv = new Float64Array(mesh.points.length);
    for (let i = 0; i < uv.length; i += 2) {
      uv[i] = ((mesh.points[i] - cx) / side + 0.5) * this.texture.width;
      uv[i + 1] = (0.5 - (mesh.points[i + 1] - cy) / side) * this.texture.height;
    }
    this.uv = uv;
    // The probe of step 7: the mesh point nearest the middle of the mesh.
    let mx = 0;
    let my = 0;
    for (let i = 0; i < base; i++) {
      mx += mesh.points[2 * i] / base;
      my += mesh.points[2 * i + 1] / base;
    }
    let best = Infinity;
    this.probe = -1;
    for (let i = 0; i < base; i++) {
      const d = Math.hypot(mesh.points[2 * i] - mx, mesh.points[2 * i + 1] - my);
      if (d < best) {
        best = d;
        this.probe = i;
      }
    }
    try {
      for (const m of METHODS) {
        const d = CageDeformer.create(cage, points, { method: m, precision: 'f64' });
        this.deformers[m] = d;
        const len = d.rowLength;
        const all = new Float64Array(len * d.count);
        for (let i = 0; i < d.count; i++) all.set(d.row(i), i * len);
        this.rows[m] = all;
        this.rowLength[m] = len;
      }
    } catch (e) {
      this.disposeDeformers();
      showError(e);
      this.requestFrame();
      return;
    }
    this.measureAccuracy();
    this.updateHeat();
    this.deform();
  }

  /** The glyph outline, fitted into the cage around its most interior mesh point. */
  private glyphPoints(mesh: GridMesh, cage: Cage): { points: Float64Array; loops: { start: number; count: number }[] } {
    const loops = traceGlyph('A', 160);
    if (!loops.length || !mesh.points.length) return { points: new Float64Array(0), loops: [] };
    const n = this.rest.length / 2;
    let centre: V2 = [0, 0];
    let radius = 0;
    for (let i = 0; i < mesh.points.length; i += 2) {
      let d = Infinity;
      for (let k = 0; k < n; k++) {
        const b = (k + 1) % n;
        d = Math.min(d, segmentDistance(mesh.points[i], mesh.points[i + 1], this.rest[2 * k], this.rest[2 * k + 1], this.rest[2 * b], this.rest[2 * b + 1]).d);
      }
      if (d > radius) {
        radius = d;
        centre = [mesh.points[i], mesh.points[i + 1]];
      }
    }
    const all = new Float64Array(loops.reduce((s, l) => s + l.length, 0));
    let at = 0;
    for (const l of loops) {
      all.set(l, at);
      at += l.length;
    }
    const g = bounds(all);
    const gx = (g.minX + g.maxX) / 2;
    const gy = (g.minY + g.maxY) / 2;
    const half = Math.hypot(g.maxX - g.minX, g.maxY - g.minY) / 2;
    for (let scale = (0.95 * radius) / half, tries = 0; tries < 8; tries++, scale *= 0.85) {
      const pts = new Float64Array(all.length);
      for (let i = 0; i < all.length; i += 2) {
        pts[i] = centre[0] + (all[i] - gx) * scale;
        pts[i + 1] = centre[1] - (all[i + 1] - gy) * scale;
      }
      if (cage.inside(pts).every((f) => f === 1)) {
        const out: { start: number; count: number }[] = [];
        let start = 0;
        for (const l of loops) {
          out.push({ start, count: l.length / 2 });
          start += l.length / 2;
        }
        return { points: pts, loops: out };
      }
    }
    return { points: new Float64Array(0), loops: [] };
  }

  /** Partition-of-unity and reproduction errors (Somigliana's depend on ν). */
  private measureAccuracy(): void {
    for (const m of METHODS) {
      const d = this.deformers[m];
      if (!d) continue;
      const rep = d.deformF64(this.rest, this.params);
      let err = 0;
      for (let i = 0; i < rep.length; i++) err = Math.max(err, Math.abs(rep[i] - this.points[i]));
      this.readouts[m] = { area: 1, flipped: 0, pou: d.partitionOfUnityError(this.params.nu), repro: err };
    }
  }

  /** The chosen coordinate's values at the mesh points, per method. */
  private updateHeat(): void {
    const mesh = this.mesh;
    if (!mesh) return;
    const count = mesh.points.length / 2;
    const n = this.rest.length / 2;
    const [c1, c2] = tractionFactors(this.params.nu);
    for (const m of METHODS) {
      const rows = this.rows[m];
      const len = this.rowLength[m] ?? 0;
      let column = -1;
      if (m === 'mvc') column = this.pick.kind === 'vertex' ? this.pick.index : -1;
      if (m === 'green') column = this.pick.kind === 'vertex' ? this.pick.index : n + this.pick.index;
      if (m === 'somigliana') column = this.pick.kind === 'vertex' ? 4 * this.pick.index : -1;
      if (!rows || column < 0) {
        this.heat[m] = null;
        this.heatStats[m] = null;
        continue;
      }
      const v = new Float64Array(count);
      let min = Infinity;
      let max = -Infinity;
      let negative = 0;
      for (let i = 0; i < count; i++) {
        // Somigliana: ½ tr T_i = (c₁ + c₂/2) q_i, its scalar (Green-like) part.
        const x = m === 'somigliana' ? (c1 + c2 / 2) * (rows[i * len + column] + rows[i * len + column + 1]) : rows[i * len + column];
        v[i] = x;
        min = Math.min(min, x);
        max = Math.max(max, x);
        if (x < 0) negative++;
      }
      this.heat[m] = v;
      this.heatStats[m] = { kind: this.pick.kind, index: this.pick.index, min, max, negative };
    }
  }

  // --- deformation -----------------------------------------------------------------------------

  deform(): void {
    if (!this.validation.ok || !this.mesh) return;
    try {
      for (const m of METHODS) {
        const d = this.deformers[m];
        if (d) this.out[m] = d.deformF64(this.deformed, this.params, this.out[m]?.length === this.points.length ? this.out[m] : undefined);
      }
    } catch (e) {
      showError(e);
      return;
    }
    this.pose = computePose(this.rest, this.deformed, this.params);
    const som = this.out.somigliana;
    const rows = this.rows.somigliana;
    const len = this.rowLength.somigliana ?? 0;
    if (som && rows && this.probe >= 0) {
      const p = this.probe;
      this.probeCheck = {
        x: [this.points[2 * p], this.points[2 * p + 1]],
        library: [som[2 * p], som[2 * p + 1]],
        recomputed: solvePoint(rows.subarray(p * len, (p + 1) * len), this.deformed, this.pose, this.params.nu),
      };
    }
    // Area change of the content mesh and fold-overs.
    const t = this.mesh.triangles;
    const P = this.mesh.points;
    const area = (q: ArrayLike<number>, a: number, b: number, c: number): number =>
      (q[2 * b] - q[2 * a]) * (q[2 * c + 1] - q[2 * a + 1]) - (q[2 * c] - q[2 * a]) * (q[2 * b + 1] - q[2 * a + 1]);
    let rest = 0;
    for (let k = 0; k < t.length; k += 3) rest += area(P, t[k], t[k + 1], t[k + 2]);
    for (const m of METHODS) {
      const o = this.out[m];
      const r = this.readouts[m];
      if (!o || !r) continue;
      let now = 0;
      let flipped = 0;
      for (let k = 0; k < t.length; k += 3) {
        const a = area(o, t[k], t[k + 1], t[k + 2]);
        now += a;
        if (a < 0) flipped++;
      }
      r.area = now / rest;
      r.flipped = flipped;
    }
    this.requestFrame();
  }

  // --- modes and edits -------------------------------------------------------------------------

  setMode(mode: Mode): void {
    if (mode === 'deform' && !this.validation.ok) return;
    if (mode === 'draw') {
      if (this.mode !== 'draw') this.previousMode = this.mode;
      this.drawing = [];
    }
    if (mode === 'edit' && this.mode === 'deform') {
      // Editing the rest cage starts from it: the deformation is reset.
      this.deformed = Float64Array.from(this.rest);
      this.deform();
    }
    this.mode = mode;
    ui.modeDraw.setAttribute('aria-pressed', String(mode === 'draw'));
    ui.modeEdit.setAttribute('aria-pressed', String(mode === 'edit'));
    ui.modeDeform.setAttribute('aria-pressed', String(mode === 'deform'));
    this.requestFrame();
  }

  private closeDrawing(): void {
    const flat = Float64Array.from(this.drawing);
    this.drawing = [];
    this.mode = 'edit';
    this.setRest(flat);
    this.setMode(this.validation.ok ? 'deform' : 'edit');
  }

  private insertVertex(edge: number, t: number): void {
    const n = this.rest.length / 2;
    const b = (edge + 1) % n;
    const lerp = (c: Float64Array): number[] => [c[2 * edge] + t * (c[2 * b] - c[2 * edge]), c[2 * edge + 1] + t * (c[2 * b + 1] - c[2 * edge + 1])];
    const ins = (c: Float64Array): Float64Array => {
      const out = Array.from(c);
      out.splice(2 * edge + 2, 0, ...lerp(c));
      return Float64Array.from(out);
    };
    this.pick = { kind: 'vertex', index: edge + 1 };
    this.setRest(ins(this.rest), ins(this.deformed));
  }

  private deleteVertex(i: number): void {
    if (this.rest.length / 2 <= 3) {
      showError(new CageError('too-few-vertices', 'teach: a cage needs at least 3 vertices; this one cannot lose another'));
      return;
    }
    const del = (c: Float64Array): Float64Array => {
      const out = Array.from(c);
      out.splice(2 * i, 2);
      return Float64Array.from(out);
    };
    this.pick = { kind: 'vertex', index: 0 };
    this.setRest(del(this.rest), del(this.deformed));
  }

  // --- input -----------------------------------------------------------------------------------

  private readParams(): void {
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

  private bind(): void {
    ui.modeDraw.addEventListener('click', () => this.setMode('draw'));
    ui.modeEdit.addEventListener('click', () => {
      if (this.mode === 'draw') this.drawing = [];
      this.setMode('edit');
    });
    ui.modeDeform.addEventListener('click', () => this.setMode('deform'));
    ui.preset.addEventListener('change', () => {
      this.drawing = [];
      this.mode = 'deform';
      this.setRest(PRESETS[ui.preset.value].make());
      this.setMode('deform');
    });
    ui.content.addEventListener('change', () => {
      this.content = ui.content.value as Content;
      this.requestFrame();
    });
    ui.image.addEventListener('change', () => {
      const file = ui.image.files?.[0];
      if (file) this.loadImage(file).catch(showError);
    });
    ui.pick.addEventListener('change', () => {
      const v = ui.pick.value;
      this.pick = { kind: v[0] === 'v' ? 'vertex' : 'edge', index: Number(v.slice(1)) };
      this.updateHeat();
      this.requestFrame();
    });
    const toggles: [HTMLInputElement, keyof Teach['overlays']][] = [
      [ui.field, 'field'],
      [ui.normals, 'normals'],
      [ui.tractions, 'tractions'],
      [ui.ghost, 'ghost'],
    ];
    for (const [input, key] of toggles) {
      input.addEventListener('change', () => {
        this.overlays[key] = input.checked;
        this.requestFrame();
      });
    }
    for (const input of [ui.nu, ui.blend, ui.sigma, ui.bulging]) {
      input.addEventListener('input', () => {
        const nu = this.params.nu;
        this.readParams();
        if (nu !== this.params.nu) {
          this.measureAccuracy();
          this.updateHeat();
        }
        this.deform();
      });
    }
    ui.reset.addEventListener('click', () => {
      this.deformed = Float64Array.from(this.rest);
      this.deform();
      this.requestFrame();
    });
    ui.exportPng.addEventListener('click', () => this.exportPng());
    ui.exportSvg.addEventListener('click', () => this.exportSvg());
    ui.stepPrev.addEventListener('click', () => this.setStep(this.step - 1));
    ui.stepNext.addEventListener('click', () => this.setStep(this.step + 1));
    window.addEventListener('keydown', (ev) => {
      if (ev.key === 'Escape' && this.mode === 'draw') {
        this.drawing = [];
        this.setMode(this.validation.ok ? this.previousMode : 'edit');
      }
    });

    for (const m of METHODS) {
      const canvas = ui.canvases[m];
      canvas.addEventListener('pointerdown', (ev) => this.onDown(m, ev));
      canvas.addEventListener('pointermove', (ev) => this.onMove(m, ev));
      canvas.addEventListener('pointerup', (ev) => this.onUp(ev));
      canvas.addEventListener('pointercancel', (ev) => this.onUp(ev));
      canvas.addEventListener('dblclick', (ev) => this.onDoubleClick(m, ev));
      canvas.addEventListener('contextmenu', (ev) => {
        ev.preventDefault();
        const i = this.vertexAt(m, this.pointer(m, ev));
        if (i >= 0 && this.mode !== 'draw') this.deleteVertex(i);
      });
      canvas.addEventListener('pointerleave', () => {
        this.cursor = null;
        this.requestFrame();
      });
      new ResizeObserver(() => this.resize()).observe(canvas);
    }
  }

  private pointer(m: Method, ev: MouseEvent): V2 {
    const r = ui.canvases[m].getBoundingClientRect();
    return [ev.clientX - r.left, ev.clientY - r.top];
  }

  private vertexAt(m: Method, p: V2): number {
    const v = this.views[m];
    let best = -1;
    let bestD = HIT;
    for (let i = 0; i < this.deformed.length / 2; i++) {
      const q = toScreen(v, this.deformed[2 * i], this.deformed[2 * i + 1]);
      const d = Math.hypot(q[0] - p[0], q[1] - p[1]);
      if (d <= bestD) {
        best = i;
        bestD = d;
      }
    }
    return best;
  }

  private edgeAt(m: Method, p: V2): { edge: number; t: number } | null {
    const v = this.views[m];
    const n = this.deformed.length / 2;
    let best: { edge: number; t: number } | null = null;
    let bestD = 7;
    for (let k = 0; k < n; k++) {
      const b = (k + 1) % n;
      const a0 = toScreen(v, this.deformed[2 * k], this.deformed[2 * k + 1]);
      const b0 = toScreen(v, this.deformed[2 * b], this.deformed[2 * b + 1]);
      const s = segmentDistance(p[0], p[1], a0[0], a0[1], b0[0], b0[1]);
      if (s.d < bestD) {
        bestD = s.d;
        best = { edge: k, t: s.t };
      }
    }
    return best;
  }

  private onDown(m: Method, ev: PointerEvent): void {
    if (ev.button !== 0) return;
    const p = this.pointer(m, ev);
    const w = toWorld(this.views[m], p[0], p[1]);
    if (this.mode === 'draw') {
      if (this.drawing.length >= 6) {
        const first = toScreen(this.views[m], this.drawing[0], this.drawing[1]);
        if (Math.hypot(first[0] - p[0], first[1] - p[1]) <= HIT) {
          this.closeDrawing();
          return;
        }
      }
      this.drawing.push(w[0], w[1]);
      this.requestFrame();
      return;
    }
    const i = this.vertexAt(m, p);
    if (i >= 0) {
      if (ev.shiftKey) {
        this.deleteVertex(i);
        return;
      }
      this.drag = { method: m, index: i, pointerId: ev.pointerId, x: p[0], y: p[1], moved: false };
      ui.canvases[m].setPointerCapture(ev.pointerId);
      ev.preventDefault();
      this.requestFrame();
      return;
    }
    const e = this.edgeAt(m, p);
    if (e) this.choose({ kind: 'edge', index: e.edge });
  }

  private onMove(m: Method, ev: PointerEvent): void {
    const p = this.pointer(m, ev);
    const w = toWorld(this.views[m], p[0], p[1]);
    if (this.mode === 'draw') {
      this.cursor = w;
      this.requestFrame();
      return;
    }
    const drag = this.drag;
    if (drag && drag.pointerId === ev.pointerId) {
      if (!drag.moved && Math.hypot(p[0] - drag.x, p[1] - drag.y) < 3) return;
      drag.moved = true;
      const dw = toWorld(this.views[drag.method], ...this.pointer(drag.method, ev));
      this.deformed[2 * drag.index] = dw[0];
      this.deformed[2 * drag.index + 1] = dw[1];
      if (this.mode === 'edit') {
        this.rest = Float64Array.from(this.deformed);
        this.rebuildPending = true;
        this.requestFrame();
      } else {
        this.deform();
      }
      return;
    }
    const hover = this.vertexAt(m, p);
    if (hover !== this.hover) {
      this.hover = hover;
      for (const c of Object.values(ui.canvases)) c.classList.toggle('over-handle', hover >= 0);
      this.requestFrame();
    }
  }

  private onUp(ev: PointerEvent): void {
    const drag = this.drag;
    if (!drag || drag.pointerId !== ev.pointerId) return;
    this.drag = null;
    const c = ui.canvases[drag.method];
    if (c.hasPointerCapture(ev.pointerId)) c.releasePointerCapture(ev.pointerId);
    if (!drag.moved) this.choose({ kind: 'vertex', index: drag.index });
    else if (this.mode === 'edit') {
      this.rebuildPending = false;
      this.setRest(Float64Array.from(this.deformed));
    }
    this.requestFrame();
  }

  private onDoubleClick(m: Method, ev: MouseEvent): void {
    if (this.mode === 'draw') return;
    const p = this.pointer(m, ev);
    if (this.vertexAt(m, p) >= 0) return;
    const e = this.edgeAt(m, p);
    if (e) this.insertVertex(e.edge, e.t);
  }

  private choose(pick: Pick): void {
    this.pick = pick;
    ui.pick.value = `${pick.kind === 'vertex' ? 'v' : 'e'}${pick.index}`;
    this.updateHeat();
    this.requestFrame();
  }

  private async loadImage(file: File): Promise<void> {
    const bitmap = await createImageBitmap(file);
    const k = Math.min(1, 1024 / Math.max(bitmap.width, bitmap.height));
    const c = document.createElement('canvas');
    c.width = Math.max(1, Math.round(bitmap.width * k));
    c.height = Math.max(1, Math.round(bitmap.height * k));
    c.getContext('2d')!.drawImage(bitmap, 0, 0, c.width, c.height);
    bitmap.close();
    this.texture = { image: c, canvas: c, id: `user${Date.now()}`, width: c.width, height: c.height };
    this.content = 'picture';
    ui.content.value = 'picture';
    if (this.validation.ok) this.build();
  }

  // --- explanation -----------------------------------------------------------------------------

  private buildStepButtons(): void {
    ui.stepButtons.innerHTML = STEPS.map((_, i) => `<button type="button" data-step="${i}">${i + 1}</button>`).join('');
    ui.stepButtons.addEventListener('click', (ev) => {
      const b = (ev.target as HTMLElement).closest('button');
      if (b?.dataset.step) this.setStep(Number(b.dataset.step));
    });
    this.setStep(0);
  }

  setStep(i: number): void {
    this.step = Math.max(0, Math.min(STEPS.length - 1, i));
    const s = STEPS[this.step];
    ui.stepTitle.textContent = s.title;
    ui.stepShows.textContent = `On the Somigliana panel: ${s.shows}.`;
    ui.stepFormula.innerHTML = formulaHtml(this.step);
    ui.stepPrev.disabled = this.step === 0;
    ui.stepNext.disabled = this.step === STEPS.length - 1;
    for (const b of ui.stepButtons.querySelectorAll('button')) b.setAttribute('aria-pressed', String(Number(b.dataset.step) === this.step));
    this.updateNumbers();
    this.requestFrame();
  }

  private updateNumbers(): void {
    if (!this.pose) {
      ui.stepNumbers.innerHTML = '<p class="hint">No valid cage yet.</p>';
      return;
    }
    ui.stepNumbers.innerHTML = STEPS[this.step].numbers({ pose: this.pose, params: this.params, probe: this.probeCheck });
  }

  // --- drawing ---------------------------------------------------------------------------------

  private resize(): void {
    for (const m of METHODS) {
      const c = ui.canvases[m];
      const width = c.clientWidth;
      const height = c.clientHeight;
      const dpr = window.devicePixelRatio || 1;
      c.width = Math.max(1, Math.round(width * dpr));
      c.height = Math.max(1, Math.round(height * dpr));
      const scale = Math.max(1e-3, Math.min(width, height - 40) / (2 * WORLD_HALF));
      this.views[m] = { cx: width / 2, cy: 20 + (height - 20) / 2, scale, width, height };
    }
    this.requestFrame();
  }

  requestFrame(): void {
    if (this.framePending) return;
    this.framePending = true;
    requestAnimationFrame(() => {
      this.framePending = false;
      if (this.rebuildPending) {
        this.rebuildPending = false;
        this.liveEdit();
      }
      this.draw();
    });
  }

  /** While a rest vertex is dragged: validate, and recompute the coordinates when the cage is valid. */
  private liveEdit(): void {
    const keep = this.mode;
    this.setRest(Float64Array.from(this.rest));
    if (keep === 'edit') this.mode = 'edit';
  }

  scene(): Scene {
    return {
      mode: this.mode,
      rest: this.rest,
      deformed: this.deformed,
      drawing: this.drawing,
      cursor: this.cursor,
      valid: this.validation.ok,
      defects: this.validation.defects,
      invalidMessage: this.validation.ok ? '' : `invalid cage: ${this.validation.code} — no deformation until it is fixed`,
      content: this.content,
      mesh: this.mesh,
      uv: this.uv,
      texture: this.texture,
      glyphLoops: this.glyphLoops,
      pick: this.pick,
      overlays: this.overlays,
      pose: this.pose,
      nu: this.params.nu,
      step: this.step,
      somRows: this.rows.somigliana ?? null,
      rowLength: this.rowLength.somigliana ?? 0,
      probe: this.probe,
      hover: this.hover,
      active: this.drag?.index ?? -1,
      deformedProbe: this.probeCheck?.library ?? null,
    };
  }

  panelData(m: Method): PanelData {
    const r = this.readouts[m];
    const readout =
      r && this.validation.ok
        ? `area ×${r.area.toFixed(3)}${r.flipped ? ` · ${r.flipped} flipped` : ''} · PoU err ${r.pou.toExponential(1)} · repro err ${r.repro.toExponential(1)}`
        : '';
    let note = '';
    const st = this.heatStats[m];
    if (this.overlays.field) {
      const name = this.pick.kind === 'vertex' ? `vertex ${this.pick.index}` : `edge ${this.pick.index}`;
      if (m === 'somigliana') note = this.pick.kind === 'vertex' ? `T of ${name}: frames (x red, y green), ellipses; violet: det < 0` : `K n⁰ of ${name} as arrows`;
      else if (st) note = `${m === 'green' && st.kind === 'edge' ? 'ψ' : 'φ'} of ${name}: min ${st.min.toFixed(3)}, max ${st.max.toFixed(3)}${st.negative ? ` · negative at ${st.negative} points (violet)` : ' · never negative'}`;
      else note = 'MVC has no edge coordinates';
    }
    return { method: m, title: TITLES[m], out: this.out[m] ?? null, readout, heat: this.overlays.field ? (this.heat[m] ?? null) : null, note };
  }

  draw(): void {
    const scene = this.scene();
    for (const m of METHODS) {
      const c = ui.canvases[m];
      const ctx = c.getContext('2d');
      if (!ctx) continue;
      const v = this.views[m];
      const dpr = c.width / Math.max(1, v.width);
      ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
      drawPanel(new CanvasPainter(ctx, v.width, v.height), v, scene, this.panelData(m), m === 'somigliana');
    }
    this.updateNumbers();
    this.draws++;
  }

  // --- export ----------------------------------------------------------------------------------

  private exportPng(): void {
    const cs = METHODS.map((m) => ui.canvases[m]);
    const gap = 8;
    const out = document.createElement('canvas');
    out.width = cs.reduce((s, c) => s + c.width, 0) + gap * (cs.length - 1);
    out.height = Math.max(...cs.map((c) => c.height));
    const g = out.getContext('2d')!;
    g.fillStyle = '#ffffff';
    g.fillRect(0, 0, out.width, out.height);
    let x = 0;
    for (const c of cs) {
      g.drawImage(c, x, 0);
      x += c.width + gap;
    }
    out.toBlob((blob) => {
      if (!blob) return showError(new Error('teach: the browser could not encode the PNG'));
      this.lastExport = { kind: 'png', bytes: blob.size };
      download(blob, 'somigliana-2d.png');
    }, 'image/png');
  }

  private exportSvg(): void {
    const scene = this.scene();
    const images = new Map<string, { url: string; width: number; height: number }>();
    images.set(this.texture.id, { url: this.texture.canvas.toDataURL('image/png'), width: this.texture.width, height: this.texture.height });
    const gap = 8;
    let x = 0;
    const defs: string[] = [];
    const groups: string[] = [];
    let height = 0;
    METHODS.forEach((m, i) => {
      const v = this.views[m];
      const p = new SvgPainter(v.width, v.height, images, `p${i}`);
      drawPanel(p, v, scene, this.panelData(m), m === 'somigliana');
      defs.push(...p.defs);
      groups.push(`<g transform="translate(${x} 0)"><svg width="${v.width}" height="${v.height}" overflow="hidden">${p.parts.join('')}</svg></g>`);
      x += v.width + gap;
      height = Math.max(height, v.height);
    });
    const svg =
      `<?xml version="1.0" encoding="UTF-8"?>\n<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="${x - gap}" height="${height}" viewBox="0 0 ${x - gap} ${height}">` +
      `<title>Somigliana 2D: MVC | Green | Somigliana</title><defs>${defs.join('')}</defs>${groups.join('')}</svg>\n`;
    const blob = new Blob([svg], { type: 'image/svg+xml' });
    this.lastExport = { kind: 'svg', bytes: blob.size, text: svg.slice(0, 400) };
    download(blob, 'somigliana-2d.svg');
  }
}

// ---------------------------------------------------------------------------------------------
// Test hooks

interface TeachHooks {
  ready: boolean;
  readonly mode: Mode;
  readonly step: number;
  readonly stepCount: number;
  readonly vertexCount: number;
  readonly validation: { ok: boolean; code: string; message: string; reoriented: boolean; crossings: [number, number][] };
  readonly pick: Pick;
  readonly content: Content;
  readonly draws: number;
  /** Id of the picture in use: 'default' or 'user…' after loading an image. */
  readonly textureId: string;
  /** Cage vertex positions of a panel, in client (viewport) CSS pixels. */
  screen(method: Method): { x: number; y: number }[];
  /** A world point in a panel's client coordinates. */
  worldToClient(method: Method, x: number, y: number): { x: number; y: number };
  /** Sum of every deformed coordinate of a panel's content (NaN before the first deformation). */
  checksum(method: Method): number;
  heat(method: Method): HeatStats | null;
  readouts(): Partial<Record<Method, Readout>>;
  /** |x̃ (library) − x̃ (this page's step 7 from the stored row)| at the probe point. */
  stepCheck(): number;
  pose(): Pose | null;
  readonly lastExport: { kind: string; bytes: number; text?: string } | null;
  readonly errors: string[];
}

declare global {
  interface Window {
    __teach?: TeachHooks;
  }
}

function hooks(app: Teach): TeachHooks {
  return {
    ready: false,
    get mode() {
      return app.mode;
    },
    get step() {
      return app.step;
    },
    stepCount: STEPS.length,
    get vertexCount() {
      return app.rest.length / 2;
    },
    get validation() {
      const v = app.validation;
      return { ok: v.ok, code: v.code, message: v.message, reoriented: v.reoriented, crossings: v.defects.crossings };
    },
    get pick() {
      return app.pick;
    },
    get content() {
      return app.content;
    },
    get draws() {
      return app.draws;
    },
    get textureId() {
      return app.textureId;
    },
    screen(m) {
      const r = ui.canvases[m].getBoundingClientRect();
      const out: { x: number; y: number }[] = [];
      for (let i = 0; i < app.deformed.length; i += 2) {
        const q = toScreen(app.views[m], app.deformed[i], app.deformed[i + 1]);
        out.push({ x: r.left + q[0], y: r.top + q[1] });
      }
      return out;
    },
    worldToClient(m, x, y) {
      const r = ui.canvases[m].getBoundingClientRect();
      const q = toScreen(app.views[m], x, y);
      return { x: r.left + q[0], y: r.top + q[1] };
    },
    checksum(m) {
      const o = app.out[m];
      return o ? o.reduce((s, v) => s + v, 0) : NaN;
    },
    heat(m) {
      return app.overlays.field ? (app.heatStats[m] ?? null) : null;
    },
    readouts: () => app.readouts,
    stepCheck() {
      const p = app.probeCheck;
      return p ? Math.hypot(p.library[0] - p.recomputed[0], p.library[1] - p.recomputed[1]) : NaN;
    },
    pose: () => app.pose,
    get lastExport() {
      return app.lastExport;
    },
    errors: shownErrors,
  };
}

async function main(): Promise<void> {
  await init();
  const app = new Teach();
  app.setRest(PRESETS[ui.preset.value].make());
  const h = hooks(app);
  window.__teach = h;
  app.draw();
  h.ready = true;
}

main().catch(showError);
