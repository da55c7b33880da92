// The teaching tool's state and its flow: the rest and deformed cage (validated by the library),
// the content inside it, the three deformers' results, the mode and the explanation step, and
// the frame loop that redraws the three panels, and the undo history of every edit (autosaved,
// and carried by the URL). Around it: coords.ts (content and coordinates), controls.ts (the
// toolbar and side panel), input.ts (the mouse on the panels), steps.ts (the explanation),
// pose.ts (the engine's pose values), state.ts (history and links), picture.ts (the user's
// picture, kept outside the link), export.ts (PNG and SVG).
import { Cage, CageError } from '../../src/index.ts';
import type { Bulging, CageDeformer, Method, Rotations } from '../../src/index.ts';
import { bindControls, fillPickOptions, showSettings, showValidation } from './controls.ts';
import { buildContent, disposeDeformers, measureArea } from './coords.ts';
import { findDefects, reversed } from './geometry.ts';
import type { Defects, GridMesh } from './geometry.ts';
import { bindInput } from './input.ts';
import { CanvasPainter } from './painter.ts';
import { enginePose } from './pose.ts';
import type { Pose, V2 } from './pose.ts';
import type { Highlight } from './explain.ts';
import { DEFAULT_PICTURE, Pictures, readPicture } from './picture.ts';
import type { Picture } from './picture.ts';
import { History, saveLocal, urlFor } from './state.ts';
import type { TeachState } from './state.ts';
import { drawPanel } from './render.ts';
import { METHODS } from './scene.ts';
import type { Content, Mode, PanelData, Pick, Scene, View } from './scene.ts';
import { buildStepButtons, updateNumbers } from './steps.ts';
import { showError, ui } from './page.ts';
import type { LabelBox, LegendItem } from './overlays.ts';

const TITLES: Record<Method, string> = { mvc: 'Mean value (MVC)', green: 'Green', somigliana: 'Somigliana' };
/** Half the side of the world box every panel shows. */
const WORLD_HALF = 1.45;

export interface Readout {
  area: number;
  flipped: number;
  pou: number;
  repro: number;
}

export interface Validation {
  ok: boolean;
  code: string;
  message: string;
  reoriented: boolean;
  defects: Defects;
}

export interface HeatStats {
  kind: 'vertex' | 'edge';
  index: number;
  min: number;
  max: number;
  negative: number;
}

export class Teach {
  rest: Float64Array = new Float64Array(0);
  deformed: Float64Array = new Float64Array(0);
  mode: Mode = 'deform';
  previousMode: Mode = 'deform';
  drawing: number[] = [];
  cursor: V2 | null = null;
  cage: Cage | null = null;
  validation: Validation = { ok: false, code: '', message: '', reoriented: false, defects: { crossings: [], shortEdges: [] } };
  content: Content = 'picture';
  /** The content: a grid mesh inside the cage, then the glyph outline's points. */
  mesh: GridMesh | null = null;
  points = new Float64Array(0);
  uv: Float64Array | null = null;
  glyphLoops: { start: number; count: number }[] = [];
  /** The picture in use, and every picture the undo history names. */
  texture: Picture;
  readonly pictures = new Pictures();
  deformers: Partial<Record<Method, CageDeformer>> = {};
  /** Each method's stored coordinates of every point, `rowLength` numbers per point. */
  rows: Partial<Record<Method, Float64Array>> = {};
  rowLength: Partial<Record<Method, number>> = {};
  out: Partial<Record<Method, Float64Array>> = {};
  params = { nu: 0.3, blend: 0, bulging: 'swept-volume' as Bulging, sigma: 0, rotations: 'vertex' as Rotations };
  pick: Pick = { kind: 'vertex', index: 0 };
  overlays = { field: false, normals: false, tractions: false, ghost: true };
  step = 0;
  pose: Pose | null = null;
  /** The mesh point whose step 7 the explanation shows. */
  probe = -1;
  probeOut: { x: V2; library: V2 } | null = null;
  /** The quantity a hovered glossary entry highlights on the Somigliana panel. */
  highlight: Highlight | null = null;
  /** The panel shown on a narrow screen (tabs). */
  tab: Method = 'somigliana';
  preset = 'star';
  history: History | null = null;
  /** What the last draw placed: step 4's edge labels, each panel's legend and colour bar. */
  labels: { shown: LabelBox[]; total: number } = { shown: [], total: 0 };
  legends: Partial<Record<Method, LegendItem[]>> = {};
  colourBars: Partial<Record<Method, { min: number; max: number } | null>> = {};
  readouts: Partial<Record<Method, Readout>> = {};
  heat: Partial<Record<Method, Float64Array | null>> = {};
  heatStats: Partial<Record<Method, HeatStats | null>> = {};
  views: Record<Method, View>;
  /** The handle being dragged and the one under the pointer. */
  active = -1;
  hover = -1;
  private framePending = false;
  rebuildPending = false;
  lastExport: { kind: string; bytes: number; text?: string } | null = null;
  draws = 0;

  get textureId(): string {
    return this.texture.id;
  }

  constructor() {
    this.texture = this.pictures.get(DEFAULT_PICTURE);
    const blank = { cx: 0, cy: 0, scale: 1, width: 1, height: 1 };
    this.views = { mvc: { ...blank }, green: { ...blank }, somigliana: { ...blank } };
    buildStepButtons(this);
    bindControls(this);
    bindInput(this);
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
    showValidation(this);
    fillPickOptions(this);
    if (this.validation.ok) {
      this.build();
    } else {
      disposeDeformers(this);
      this.deformed = Float64Array.from(rest);
      if (this.mode === 'deform') this.setMode('edit');
      this.requestFrame();
    }
  }

  /** Triangulates the content inside the cage, computes the three methods' coordinates and deforms. */
  build(): void {
    if (buildContent(this)) this.deform();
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
    try {
      this.pose = this.cage ? enginePose(this.cage, this.rest, this.deformed, this.params) : null;
    } catch (e) {
      this.pose = null;
      showError(e);
    }
    const som = this.out.somigliana;
    if (som && this.probe >= 0) {
      const p = this.probe;
      this.probeOut = { x: [this.points[2 * p], this.points[2 * p + 1]], library: [som[2 * p], som[2 * p + 1]] };
    }
    measureArea(this);
    this.requestFrame();
  }

  // --- history, autosave and links -----------------------------------------------------------

  snapshot(): TeachState {
    return { rest: Array.from(this.rest), deformed: Array.from(this.deformed), params: { ...this.params }, content: this.content, preset: this.preset, picture: this.texture.id };
  }

  /** After an edit: records it for undo, and saves it (localStorage and the URL). */
  commit(): void {
    const s = this.snapshot();
    if (!this.history) this.history = new History(s);
    else this.history.commit(s);
    this.pictures.keepOnly(this.history.states.map((h) => h.picture));
    this.save(s);
  }

  /** Shows the user's picture from `file` as the content: one undo step. */
  async loadPicture(file: File): Promise<void> {
    const p = await readPicture(file);
    this.pictures.add(p);
    this.texture = p;
    this.content = 'picture';
    ui.content.value = 'picture';
    if (this.validation.ok) this.build();
    this.requestFrame();
    this.commit();
  }

  save(s: TeachState = this.snapshot()): void {
    try {
      history.replaceState(null, '', urlFor(s));
    } catch {
      // a sandboxed frame may refuse: the localStorage copy remains
    }
    saveLocal(s);
    this.pictures.persist(this.texture);
    this.updateHistoryButtons();
  }

  updateHistoryButtons(): void {
    ui.undo.disabled = !this.history?.canUndo;
    ui.redo.disabled = !this.history?.canRedo;
  }

  /** Shows a state: controls, content, its picture and both cages. */
  applyState(s: TeachState): void {
    this.params = { ...s.params };
    this.content = s.content;
    this.preset = s.preset;
    this.texture = this.pictures.get(s.picture);
    showSettings(s);
    this.drawing = [];
    this.mode = 'edit';
    this.setRest(Float64Array.from(s.rest), Float64Array.from(s.deformed));
    if (this.validation.ok) this.setMode('deform');
    else this.setMode('edit');
  }

  undo(): void {
    const s = this.history?.undo();
    if (!s) return;
    this.applyState(s);
    this.save(s);
  }

  redo(): void {
    const s = this.history?.redo();
    if (!s) return;
    this.applyState(s);
    this.save(s);
  }

  // --- modes -----------------------------------------------------------------------------------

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

  // --- drawing ---------------------------------------------------------------------------------

  resize(): void {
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
      active: this.active,
      deformedProbe: this.probeOut?.library ?? null,
      highlight: this.highlight,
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
    const heatName = m === 'somigliana' ? '½ tr Tᵢ' : m === 'green' && this.pick.kind === 'edge' ? 'ψₖ' : 'φᵢ';
    return { method: m, title: TITLES[m], out: this.out[m] ?? null, readout, heat: this.overlays.field ? (this.heat[m] ?? null) : null, heatName, note };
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
      const drawn = drawPanel(new CanvasPainter(ctx, v.width, v.height), v, scene, this.panelData(m), m === 'somigliana');
      this.legends[m] = drawn.legend;
      this.colourBars[m] = drawn.bar;
      if (m === 'somigliana') this.labels = drawn.labels ?? { shown: [], total: 0 };
    }
    updateNumbers(this);
    this.draws++;
  }
}
